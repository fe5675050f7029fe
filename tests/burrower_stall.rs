//! Past its stall the burrower stays put under either law: the sand holds
//! its rig and its probe without lifting either. The rig never rises above
//! the lowest it has been, the tip never climbs above the deepest it has
//! reached, beyond the hold's discretisation at 1 ms.
use sandsim_acceptance::robot_scene;
use sandsim_law::Law;
use sandsim_scene::simulate;

/// Runs the burrower world for 12 s under `law` (its tip stalls at 7 s
/// under the paper's law and 9 s under RFT) and checks it from 1 s on.
fn check_under(law: Law) {
    let mut scene = robot_scene("burrower", 1e-3, 12.0);
    scene.medium.law = law;
    let run = simulate(&scene, &mut []).unwrap();
    let r = &run.robots[0];
    let probe = r.feet.iter().position(|f| f.link == "probe").unwrap();
    let (mut lowest, mut deepest) = (f64::INFINITY, 0.0f64);
    let (mut rise, mut climb) = (0.0f64, 0.0f64);
    for s in r.samples.iter().filter(|s| s.time >= 1.0) {
        lowest = lowest.min(s.base.z);
        deepest = deepest.max(s.feet[probe].depth);
        rise = rise.max(s.base.z - lowest);
        climb = climb.max(deepest - s.feet[probe].depth);
    }
    let depth_at = |t: f64| {
        let s = r.samples.iter().rev().find(|s| s.time <= t + 1e-9).unwrap();
        s.feet[probe].depth
    };
    let (at_10, at_12) = (depth_at(10.0), depth_at(12.0));
    eprintln!(
        "{law:?}: the rig rose {rise:.2e} m at most, the tip climbed {climb:.2e} m; tip {at_10:.5} m at 10 s, {at_12:.5} m at 12 s"
    );
    // Measured at 1 ms: 3.1e-5 m and 8-9e-5 m under both laws, within a
    // cycle, shrinking to 2.5e-6 m and 4.4e-6 m at 0.25 ms (RFT): the hold's
    // discretisation, second order. Judged link by link (`coupling =
    // "links"`), RFT's rig rose 1.6 mm a cycle after its stall, the tip with it.
    assert!(rise < 1e-4, "{law:?}: the rig rose {rise} m");
    assert!(climb < 2e-4, "{law:?}: the tip climbed {climb} m");
    // Stalled: the last two cycles gain under 1 mm (a cycle gained 4-6 cm
    // before the stall).
    assert!(
        (at_12 - at_10).abs() < 1e-3,
        "{law:?}: {at_10} -> {at_12} m"
    );
}

#[test]
fn past_its_stall_the_burrower_stays_put_on_the_papers_law() {
    check_under(Law::Normal);
}

#[test]
fn past_its_stall_the_burrower_stays_put_on_rft() {
    check_under(Law::Rft);
}
