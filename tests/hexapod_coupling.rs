//! Holding the hexapod's feet together (`coupling = "multibody"`, its world's
//! setting) makes its gait depend less on the time step than judging each
//! foot by itself (`coupling = "links"`), and its feet stop ringing.
use sandsim_acceptance::robot_scene;
use sandsim_scene::model::Coupling;
use sandsim_scene::simulate;

/// Distance walked (m) and the standard deviation of the left front foot's
/// vertical force over 0.55-0.75 s, mid-stance (N), at `dt`.
fn walk(coupling: Coupling, dt: f64) -> (f64, f64) {
    let mut scene = robot_scene("hexapod", dt, 5.0);
    scene.robots[0].coupling = Some(coupling);
    let run = simulate(&scene, &mut []).unwrap();
    let robot = &run.robots[0];
    let stance: Vec<f64> = robot
        .samples
        .iter()
        .filter(|s| (0.55..=0.75).contains(&s.time))
        .map(|s| s.feet[0].force.z)
        .collect();
    let n = stance.len() as f64;
    let mean = stance.iter().sum::<f64>() / n;
    let std = (stance.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / n).sqrt();
    (robot.distance, std)
}

#[test]
fn held_together_the_hexapod_converges_faster_and_its_feet_do_not_ring() {
    let (coupled, coupled_std) = walk(Coupling::Multibody, 1e-3);
    let (fine, _) = walk(Coupling::Multibody, 2.5e-4);
    let (alone, alone_std) = walk(Coupling::Links, 1e-3);
    // Both couplings are one model as dt -> 0; the coupled one is the
    // nearer to it at every step, so its 0.25 ms distance (0.4 % from its
    // 1/16 ms one, docs/convergence/) is the reference for both.
    let error = |d: f64| (d - fine).abs() / fine;
    let (e_coupled, e_alone) = (error(coupled), error(alone));
    eprintln!(
        "distance at 1 ms against {fine:.4} m at 0.25 ms: coupled {coupled:.4} m ({e_coupled:.3}), \
         links {alone:.4} m ({e_alone:.3}); stance force std {coupled_std:.2} N against {alone_std:.2} N"
    );
    // Measured 0.4 % coupled against 13.8 % alone: the bound 1 % is the
    // spread of the fine steps themselves (0.4 %, docs/convergence/) with
    // a margin, and half the other's error says which is better.
    assert!(e_coupled < 0.01, "coupled: {e_coupled}");
    assert!(
        e_coupled < 0.5 * e_alone,
        "coupled {e_coupled}, alone {e_alone}"
    );
    // Measured 1.8 N against 18.9 N (the 27 Hz ringing): below 4 N, and
    // below a third of the other.
    assert!(coupled_std < 4.0, "coupled std {coupled_std} N");
    assert!(
        coupled_std < alone_std / 3.0,
        "{coupled_std} N against {alone_std} N"
    );
}
