//! The quadruped's trot does not depend on the time step: at 1 ms every
//! figure of `sandsim converge` (distance, work, sinkage, each foot's peak,
//! mean and jitter of the vertical force and its impulse per stride) is
//! within its tolerance of a 1/8 ms run (under RFT, 1/16 ms), and at 2 ms
//! within 5 % (or the tolerance's absolute bound), under the paper's law and
//! under RFT.
use sandsim_acceptance::{outside_at_coarsest, outside_tolerance, robot_scene};
use sandsim_law::Law;
use sandsim_scene::convergence::study;

/// The figures of the quadruped world under `law` at 2 and 1 ms that miss
/// their bound against a run at `finest` (s): at 1 ms the study's
/// tolerance, at 2 ms 5 % or the tolerance's absolute bound.
fn misses(law: Law, finest: f64) -> Vec<String> {
    let mut scene = robot_scene("quadruped", 1e-3, 4.0);
    scene.medium.law = law;
    let study = study(&scene, &[2e-3, 1e-3, finest], |_| {}).unwrap();
    let mut misses = outside_tolerance(&study, 1);
    misses.extend(outside_at_coarsest(&study, 0.05));
    assert!(study.figures.len() >= 40, "{} figures", study.figures.len());
    misses
}

#[test]
fn the_quadrupeds_trot_at_two_and_one_ms_is_its_trot_at_an_eighth() {
    // The bounds, the study's tolerances: at 1 ms 2 % or an
    // absolute bound (half a millimetre for lengths, 1 % of the robot's
    // weight for forces, that over a stride for impulses; the jitter
    // 25 % or 1 % of the weight); at 2 ms 5 % or the same absolute bound.
    // Measured against 1/16 ms (docs/convergence/quadruped): the largest
    // error at 1 ms 57 % of its bound (the left front foot's peak); at
    // 2 ms every figure within 3.0 % but the jitters (up to 11.5 %, an
    // error of at most 0.033 N against the 0.23 N bound).
    let misses = misses(Law::Normal, 1.25e-4);
    assert!(misses.is_empty(), "{misses:#?}");
}

#[test]
fn on_rft_the_quadrupeds_trot_at_two_and_one_ms_is_its_trot_at_a_sixteenth() {
    // The same tolerances, against 1/16 ms as the issue asks
    // (docs/convergence/quadruped_rft). Measured: at 1 ms every figure
    // within, the distance +1.4 % and the sinkage -1.3 %; at 2 ms every
    // figure within 5 % or its absolute bound, the distance +2.7 % and the
    // sinkage -3.1 % (0.63 of its bound, the largest). With six settling
    // rounds at most instead of four, the right front foot's first stride
    // impulse was -4.9 % off at 2 ms (0.99 of its bound). Before the
    // settling rounds halved their moves at reversals and started from the
    // last step's law (`couple/settle.rs`), four strides' impulses missed
    // 5 % at 2 ms (up to 10.4 %); with the hull's rounds instead of the
    // settling ones, the distance was +9.7 % off at 1 ms.
    let misses = misses(Law::Rft, 6.25e-5);
    assert!(misses.is_empty(), "{misses:#?}");
}
