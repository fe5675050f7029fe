//! A robot whose gait starts after rapier has put it to sleep (at rest for
//! longer than rapier's 0.5 s, hanging in the air) follows its gait as one
//! whose gait starts at once: a servo given a new target wakes its multibody.
use sandsim_acceptance::robot_scene;
use sandsim_scene::model::Vec3;
use sandsim_scene::Sim;

/// The hexapod's hip angles (rad) after `gait` s of its gait started at
/// `start` s, hanging 5 m up in a gravity of 1 mm/s^2 (it drifts 0.13 mm
/// before rapier's 0.5 s without motion put it to sleep), and whether its
/// base was asleep at some step.
fn hips(start: f64, gait: f64) -> (Vec<f64>, bool) {
    let mut scene = robot_scene("hexapod", 1e-3, start + gait);
    scene.robots[0].position = Vec3([0.0, 0.0, 5.0]);
    scene.simulation.gravity = Vec3([0.0, 0.0, -1e-3]);
    scene.robots[0].controller.start = start;
    let mut sim = Sim::build(&scene).unwrap();
    let mut slept = false;
    while sim.steps_taken() < sim.steps_total() {
        sim.step().unwrap();
        slept |= sim.world().bodies[sim.robots()[0].root()].is_sleeping();
    }
    let angles = sim.joint_states(0).iter().map(|s| s.position).collect();
    (angles, slept)
}

#[test]
fn a_sleeping_robot_wakes_when_its_gait_starts() {
    let (at_once, woke) = hips(0.0, 0.4);
    let (after_sleep, slept) = hips(0.6, 0.4);
    // The case the test is about: rapier did put the late starter to sleep.
    assert!(
        slept && !woke,
        "asleep: late start {slept}, start at once {woke}"
    );
    for (i, (a, b)) in at_once.iter().zip(&after_sleep).enumerate() {
        // 0.4 s of the tripod gait turn every hip by 2.0 or 4.5 rad.
        assert!(a.abs() > 1.0, "hip {i} turned {a} rad");
        // The same motion, to rapier's f32 joint coordinates (4.8e-7 rad
        // apart at 4.5 rad; measured at most 2.4e-7): the drift before the
        // late start leaves the robot 0.13 mm lower, which its hips do not
        // feel. Before the servos woke it: 0 rad after sleep.
        assert!((a - b).abs() < 2e-6, "hip {i}: {b} rad against {a}");
    }
}
