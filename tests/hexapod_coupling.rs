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
    scene.robots[0].coupling = coupling;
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
    let (coupled_fine, _) = walk(Coupling::Multibody, 2.5e-4);
    let (alone, alone_std) = walk(Coupling::Links, 1e-3);
    let (alone_fine, _) = walk(Coupling::Links, 2.5e-4);
    let error = |d: f64, fine: f64| (d - fine).abs() / fine;
    let (e_coupled, e_alone) = (error(coupled, coupled_fine), error(alone, alone_fine));
    eprintln!(
        "distance 1 ms against 0.25 ms: coupled {coupled:.4} / {coupled_fine:.4} m ({e_coupled:.3}), \
         links {alone:.4} / {alone_fine:.4} m ({e_alone:.3}); stance force std {coupled_std:.2} N against {alone_std:.2} N"
    );
    // Measured at the world's one substep 2.2 % coupled against 5.9 % alone
    // (3.9 % against 8.8 % at four substeps): the bound 3 % keeps the gain,
    // and half the other's error says which is better.
    assert!(e_coupled < 0.03, "coupled: {e_coupled}");
    assert!(
        e_coupled < 0.5 * e_alone,
        "coupled {e_coupled}, alone {e_alone}"
    );
    // Measured 1.9 N against 16.9 N (the 27 Hz ringing; 2.4 N against 14.2 N
    // at four substeps): below 4 N, and below a third of the other.
    assert!(coupled_std < 4.0, "coupled std {coupled_std} N");
    assert!(
        coupled_std < alone_std / 3.0,
        "{coupled_std} N against {alone_std} N"
    );
}
