//! The quadruped's trot does not depend on the time step: at 1 ms every
//! figure of `sandsim converge` (distance, work, sinkage, each foot's peak,
//! mean and jitter of the vertical force and its impulse per stride) is
//! within its tolerance of a 1/8 ms run, and at 2 ms within 5 % (or the
//! tolerance's absolute bound).
use sandsim_acceptance::robot_scene;
use sandsim_scene::convergence::study;

#[test]
fn the_quadrupeds_trot_at_one_ms_is_its_trot_at_an_eighth() {
    let scene = robot_scene("quadruped", 1e-3, 4.0);
    let study = study(&scene, &[2e-3, 1e-3, 1.25e-4], |_| {}).unwrap();
    let mut misses = Vec::new();
    for f in &study.figures {
        let finest = f.values[2];
        // A NaN would pass the bounds below.
        assert!(
            f.values.iter().all(|v| v.is_finite()),
            "{}: {:?}",
            f.name,
            f.values
        );
        eprintln!(
            "{}: {:.5} / {:.5} against {finest:.5} {}",
            f.name, f.values[0], f.values[1], f.unit
        );
        // The bounds, the study's tolerances: at 1 ms 2 % or an
        // absolute bound (half a millimetre for lengths, 1 % of the robot's
        // weight for forces, that over a stride for impulses; the jitter
        // 25 % or 1 % of the weight); at 2 ms 5 % or the same absolute bound.
        // Measured against 1/16 ms (docs/convergence/quadruped): the largest
        // error at 1 ms 57 % of its bound (the left front foot's peak); at
        // 2 ms every figure within 3.0 % but the jitters (up to 11.5 %, an
        // error of at most 0.033 N against the 0.23 N bound).
        if !f.within[1] {
            misses.push(format!(
                "{} at 1 ms: {} against {finest}",
                f.name, f.values[1]
            ));
        }
        let allowed_2ms = (0.05 * finest.abs()).max(f.tolerance.absolute);
        if f.errors[0].abs() > allowed_2ms {
            misses.push(format!(
                "{} at 2 ms: {} against {finest}",
                f.name, f.values[0]
            ));
        }
    }
    assert!(misses.is_empty(), "{misses:#?}");
    assert!(study.figures.len() >= 40, "{} figures", study.figures.len());
}
