//! A robot whose feet are all above the sand costs the plugin nothing but
//! the culling test: no law evaluation and no joint-space mobility, while
//! its legs turn; once its feet are in the sand, both are computed every step.
use sandsim_acceptance::robot_scene;
use sandsim_scene::model::Vec3;
use sandsim_scene::Sim;

/// The plugin's counters after `duration` s of the hexapod's gait, its hips
/// `height` m up.
fn counters(height: f64, duration: f64) -> sandsim_scene::PluginStats {
    let mut scene = robot_scene("hexapod", 1e-3, duration);
    scene.robots[0].position = Vec3([0.0, 0.0, height]);
    // The legs turn from the first step.
    scene.robots[0].controller.start = 0.0;
    let mut sim = Sim::build(&scene).unwrap();
    while sim.steps_taken() < sim.steps_total() {
        sim.step().unwrap();
    }
    sim.stats()
}

#[test]
fn a_robot_above_the_sand_is_only_culled() {
    // Hips 1 m up: the C-legs (16 cm from hip to tip) fall 0.2 m in 0.2 s
    // and stay 0.6 m above the surface.
    let stats = counters(1.0, 0.2);
    assert_eq!(stats.steps, 200);
    assert_eq!(stats.law_evaluations, 0);
    assert_eq!(stats.joint_spaces, 0);
    assert_eq!(stats.bodies_culled, 6 * 200);
}

#[test]
fn a_robot_in_the_sand_is_solved_every_step() {
    // The world's start: the legs' tips on the surface at rest, which the
    // first step culls (nothing below the surface yet); from the second on
    // the robot sinks in and its mobility is computed every step.
    let stats = counters(0.16, 0.2);
    assert_eq!(stats.joint_spaces, 199);
    assert!(stats.law_evaluations >= 200, "{stats:?}");
}
