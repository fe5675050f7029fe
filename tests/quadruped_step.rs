//! The quadruped's trot does not depend on the time step: at 1 ms every
//! figure of `sandsim converge` (distance, work, sinkage, each foot's peak,
//! mean and jitter of the vertical force and its impulse per stride) is
//! within its tolerance of a 1/8 ms run, under the paper's law and under
//! RFT; under the paper's law at 2 ms within 5 % (or the tolerance's
//! absolute bound) too.
use sandsim_acceptance::{outside_tolerance, robot_scene};
use sandsim_law::Law;
use sandsim_scene::convergence::study;

/// The figures of the quadruped world under `law` at `steps` (s, the
/// finest last) that miss their bound: at 1 ms (the second step) the
/// study's tolerance, and at `steps[0]`, if it is 2 ms, 5 % or the
/// tolerance's absolute bound.
fn misses(law: Law, steps: &[f64]) -> Vec<String> {
    let mut scene = robot_scene("quadruped", 1e-3, 4.0);
    scene.medium.law = law;
    let study = study(&scene, steps, |_| {}).unwrap();
    let mut misses = outside_tolerance(&study, steps.len() - 2);
    if steps.len() > 2 {
        for f in &study.figures {
            let best = f.values[steps.len() - 1];
            let allowed_2ms = (0.05 * best.abs()).max(f.tolerance.absolute);
            if f.errors[0].abs() > allowed_2ms {
                misses.push(format!(
                    "{} at 2 ms: {} against {best}",
                    f.name, f.values[0]
                ));
            }
        }
    }
    assert!(study.figures.len() >= 40, "{} figures", study.figures.len());
    misses
}

#[test]
fn the_quadrupeds_trot_at_one_ms_is_its_trot_at_an_eighth() {
    // The bounds, the study's tolerances: at 1 ms 2 % or an
    // absolute bound (half a millimetre for lengths, 1 % of the robot's
    // weight for forces, that over a stride for impulses; the jitter
    // 25 % or 1 % of the weight); at 2 ms 5 % or the same absolute bound.
    // Measured against 1/16 ms (docs/convergence/quadruped): the largest
    // error at 1 ms 57 % of its bound (the left front foot's peak); at
    // 2 ms every figure within 3.0 % but the jitters (up to 11.5 %, an
    // error of at most 0.033 N against the 0.23 N bound).
    let misses = misses(Law::Normal, &[2e-3, 1e-3, 1.25e-4]);
    assert!(misses.is_empty(), "{misses:#?}");
}

#[test]
fn on_rft_the_quadrupeds_trot_at_one_ms_is_its_trot_at_an_eighth() {
    // The same tolerances at 1 ms. Measured against 1/16 ms
    // (docs/convergence/quadruped_rft): every figure within, the distance
    // +1.6 % and the sinkage -1.2 %; with the hull's rounds instead of the
    // settling ones (`couple/settle.rs`) +9.7 % and -9.2 %. At 2 ms RFT
    // misses 5 % on four strides' impulses (up to 10.4 %): not asserted.
    let misses = misses(Law::Rft, &[1e-3, 1.25e-4]);
    assert!(misses.is_empty(), "{misses:#?}");
}
