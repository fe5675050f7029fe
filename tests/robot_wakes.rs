//! A robot whose gait starts after rapier has put it to sleep (at rest for
//! longer than rapier's 0.5 s, hanging in the air) follows its gait as one
//! whose gait starts at once: a servo given a new target wakes its multibody.
use sandsim_acceptance::robot_scene;
use sandsim_scene::model::Vec3;
use sandsim_scene::Sim;

/// The hexapod's hip angles (rad) after `gait` s of its gait started at
/// `start` s, hanging 5 m up in a gravity of 1 mm/s^2 (it moves 0.2 mm in
/// 0.6 s, far below rapier's sleep threshold).
fn hips(start: f64, gait: f64) -> Vec<f64> {
    let mut scene = robot_scene("hexapod", 1e-3, start + gait);
    scene.robots[0].position = Vec3([0.0, 0.0, 5.0]);
    scene.simulation.gravity = Vec3([0.0, 0.0, -1e-3]);
    scene.robots[0].controller.start = start;
    let mut sim = Sim::build(&scene).unwrap();
    while sim.steps_taken() < sim.steps_total() {
        sim.step().unwrap();
    }
    sim.joint_states(0).iter().map(|s| s.position).collect()
}

#[test]
fn a_sleeping_robot_wakes_when_its_gait_starts() {
    let at_once = hips(0.0, 0.4);
    let after_sleep = hips(0.6, 0.4);
    for (i, (a, b)) in at_once.iter().zip(&after_sleep).enumerate() {
        // 0.4 s of the tripod gait turn every hip by 2.0 or 4.5 rad.
        assert!(a.abs() > 1.0, "hip {i} turned {a} rad");
        // The same motion, to rapier's f32 joint coordinates (4.8e-7 rad
        // apart at 4.5 rad; measured at most 2.4e-7): the 0.6 s of drift
        // before the late start leave the robot 0.2 mm lower, which its
        // hips do not feel. Before the servos woke it: 0 rad after sleep.
        assert!((a - b).abs() < 2e-6, "hip {i}: {b} rad against {a}");
    }
}
