//! A robot simulated with impulse joints (`joints = "impulse"`, each foot
//! judged alone) holds together and tends to the multibody's gait as the step
//! shrinks: the walking hexapod's joints open by under 0.2 mm, its distance
//! comes nearer the multibody's from 1 to 0.25 ms, and standing it is
//! carried by its weight on average.
use sandsim_acceptance::{repo, robot_scene, standing_scene};
use sandsim_scene::model::{Coupling, JointModel};
use sandsim_scene::{Scene, Sim};
use sandsim_urdf::urdf_rs;

/// The scene with impulse joints, its coupling key left out: their default
/// is each foot alone (the world's `multibody` would be refused).
fn impulse(mut scene: Scene) -> Scene {
    scene.robots[0].joints = JointModel::Impulse;
    scene.robots[0].coupling = None;
    assert_eq!(scene.robots[0].effective_coupling(), Coupling::Links);
    scene
}

/// Runs `scene`; returns the distance walked (m), the largest gap between a
/// joint's place on its parent link and its child link's origin over the run
/// (m), over the last second the mean vertical force on the feet (N) and
/// its standard deviation (N), and the robot's weight (N).
fn run(scene: &Scene) -> (f64, f64, f64, f64, f64) {
    let urdf = urdf_rs::read_file(repo().join("robots/hexapod/hexapod.urdf")).unwrap();
    let mut sim = Sim::build(scene).unwrap_or_else(|e| panic!("{e}"));
    let start = sim.base_position(0);
    let mut gap: f64 = 0.0;
    let mut carried = Vec::new();
    let last_second = sim.steps_total() - (1.0 / sim.timestep()).round() as usize;
    while sim.steps_taken() < sim.steps_total() {
        sim.step().unwrap();
        let poses = sim.link_poses(0);
        let pose = |name: &str| poses.iter().find(|(n, _)| *n == name).unwrap().1;
        for joint in &urdf.joints {
            let [x, y, z] = joint.origin.xyz.0;
            let place = pose(&joint.parent.link) * nalgebra::Point3::new(x, y, z);
            let origin = pose(&joint.child.link).translation.vector;
            gap = gap.max((place.coords - origin).norm());
        }
        if sim.steps_taken() > last_second {
            let feet = sim.robots()[0].feet().len();
            carried.push((0..feet).map(|k| sim.foot_force(0, k).z).sum::<f64>());
        }
    }
    let end = sim.base_position(0);
    let distance = ((end - start).xy()).norm();
    let n = carried.len() as f64;
    let mean = carried.iter().sum::<f64>() / n;
    let std = (carried.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / n).sqrt();
    let weight = sim.robots()[0].mass() * -sim.gravity().z;
    (distance, gap, mean, std, weight)
}

#[test]
fn impulse_joints_hold_and_tend_to_the_multibody() {
    let reference = run(&robot_scene("hexapod", 2.5e-4, 5.0)).0;
    let (coarse, gap, ..) = run(&impulse(robot_scene("hexapod", 1e-3, 5.0)));
    let (fine, fine_gap, ..) = run(&impulse(robot_scene("hexapod", 2.5e-4, 5.0)));
    let error = |d: f64| (d - reference).abs() / reference;
    eprintln!(
        "impulse joints walk {coarse:.4} m at 1 ms ({:+.3}), {fine:.4} m at 0.25 ms ({:+.3}) against the multibody's {reference:.4} m at 0.25 ms; joints open by {:.1} um and {:.1} um",
        error(coarse),
        error(fine),
        gap * 1e6,
        fine_gap * 1e6
    );
    // Measured 0.09 mm at 1 ms (a hip's place on a 0.5 m body): 0.2 mm
    // bounds the joints' error, the impulse solver's price.
    assert!(gap < 2e-4 && fine_gap < 2e-4, "{gap} m, {fine_gap} m");
    // Measured +31 % at 1 ms and +14 % at 0.25 ms: each foot alone rings
    // (docs/plugin.md), its error first order with a large constant. The
    // bound says the error shrinks with the step, by more than 0.6.
    assert!(
        error(fine) < 0.6 * error(coarse),
        "{} at 0.25 ms against {} at 1 ms",
        error(fine),
        error(coarse)
    );
    let (_, _, carried, chatter, weight) = run(&impulse(standing_scene("hexapod", 1e-3, 3.0)));
    eprintln!(
        "standing at 1 ms: the feet carry {carried:.4} N of {weight:.4} N, std {chatter:.2} N"
    );
    // Measured 0.2 % over the mean of a second (the feet ring: std 6 N,
    // where the multibody's coupling holds it to 3e-6 N).
    assert!((carried / weight - 1.0).abs() < 0.01, "{carried} N");
}
