//! The hexapod's walk does not depend on the time step: at 2 and 1 ms its
//! distance, work and sinkage are those of a 1/8 ms run (under RFT: every
//! figure of `sandsim converge`, at 1 ms within its tolerance, at 2 ms
//! within 5 %), because each coupled foot's law is asked again at the twist
//! it ends the step with.
use sandsim_acceptance::{outside_at_coarsest, outside_tolerance, robot_scene};
use sandsim_law::Law;
use sandsim_scene::convergence::study;
use sandsim_scene::simulate;

/// Distance (m), actuator work (J) and base sinkage (m) of the hexapod
/// world at `dt`, its feet's law asked again `rounds` times a step.
fn walk(dt: f64, rounds: u32) -> (f64, f64, f64) {
    let mut scene = robot_scene("hexapod", dt, 5.0);
    scene.simulation.leading_rounds = rounds;
    let run = simulate(&scene, &mut []).unwrap();
    let robot = &run.robots[0];
    let sinkage = robot.start_position.z - robot.final_position.z;
    (robot.distance, robot.work, sinkage)
}

#[test]
fn the_hexapods_walk_at_two_and_one_ms_is_its_walk_at_an_eighth() {
    let (distance, work, sinkage) = walk(1.25e-4, 2);
    for dt in [2e-3, 1e-3] {
        let (d, w, s) = walk(dt, 2);
        eprintln!(
            "{} ms: {d:.5} m, {w:.3} J, {:.3} mm against {distance:.5} m, {work:.3} J, {:.3} mm",
            dt * 1e3,
            s * 1e3,
            sinkage * 1e3
        );
        // Measured (docs/convergence/hexapod): 0.2 % and 0.2 % on the
        // distance, 0.0 % and 0.3 % on the work, 0.1 mm on the sinkage. The
        // steps finer than 1/8 ms themselves differ by up to 0.4 % (when a
        // facet enters the sand decides a few steps' leading sets): 1 %
        // on distance and work; the sinkage within the 0.5 mm.
        assert!((d - distance).abs() < 0.01 * distance, "{dt}: distance {d}");
        assert!((w - work).abs() < 0.01 * work, "{dt}: work {w}");
        assert!((s - sinkage).abs() < 5e-4, "{dt}: sinkage {s}");
    }
    // With the law taken once, at each foot's free twist, the same walk at
    // 1 ms is first-order off (+3.9 % against the 1/16 ms run): over 2 %.
    let (once, _, _) = walk(1e-3, 0);
    eprintln!("1 ms, the law taken once: {once:.5} m");
    assert!(once > 1.02 * distance, "{once}");
}

#[test]
fn on_rft_every_figure_of_the_hexapods_walk_at_two_and_one_ms_is_that_at_an_eighth() {
    let mut scene = robot_scene("hexapod", 1e-3, 5.0);
    scene.medium.law = Law::Rft;
    let study = study(&scene, &[2e-3, 1e-3, 1.25e-4], |_| {}).unwrap();
    // The study's tolerances at 1 ms (2 %, 0.5 mm for lengths, 1 % of the
    // weight for forces), 5 % or the same absolute bounds at 2 ms. Measured
    // against 1/16 ms (docs/convergence/hexapod_rft): at 1 ms 45 of 45
    // within, the distance -0.4 %, the sinkage +1.8 %; at 2 ms every figure
    // within, the distance -0.6 %, the sinkage +2.1 %. With the hull's
    // rounds instead of the settling ones (`couple/settle.rs`) 33 of 45
    // within at 1 ms, the distance -3.8 %; with settling rounds that moved
    // half-way every round from the free twist's law, the sinkage was
    // +9.1 % and a foot's peak +19 % off at 2 ms.
    let mut misses = outside_tolerance(&study, 1);
    misses.extend(outside_at_coarsest(&study, 0.05));
    assert!(study.figures.len() >= 40, "{} figures", study.figures.len());
    assert!(misses.is_empty(), "{misses:#?}");
}
