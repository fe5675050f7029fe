//! A robot's servo follows the PD law of its gains, whichever joint model
//! simulates it: the hexapod's hip, its base fixed and the gravity all but
//! off, answers a step of its target as `I q'' = k (q_ref - q) - c q'` does,
//! with `I` the leg's inertia about the hip from the URDF (rapier's multibody
//! adds 0.1 N m s/rad of damping to every joint unless told otherwise), plus
//! the joint's armature where the scene gives one.
use sandsim_acceptance::{repo, robot_scene};
use sandsim_scene::model::{Armature, ControllerSpec, Coupling, JointModel, Vec3};
use sandsim_scene::Sim;
use sandsim_urdf::actuators::Command;
use sandsim_urdf::urdf_rs;

/// The target step, rad: the reference reaches it within one step (the
/// hips' velocity limit is 12 rad/s, 1.2e-3 rad in 0.1 ms).
const STEP: f64 = 1e-3;

/// The left front hip's angle (rad) at each of `times` (s) after its target
/// steps by [`STEP`] at t = 0, the other joints holding, the joints with
/// `armature` (kg m^2).
fn step_response(
    joints: JointModel,
    armature: &Option<Armature>,
    dt: f64,
    times: &[f64],
) -> Vec<f64> {
    let mut scene = robot_scene("hexapod", dt, 1.0);
    scene.robots[0].armature = armature.clone();
    scene.robots[0].position = Vec3([0.0, 0.0, 5.0]);
    scene.robots[0].fixed = true;
    // The scene format asks for a gravity along -z; 1e-9 m/s^2 is none.
    scene.simulation.gravity = Vec3([0.0, 0.0, -1e-9]);
    scene.robots[0].controller = ControllerSpec::default();
    scene.robots[0].joints = joints;
    scene.robots[0].coupling = Some(Coupling::Links);
    let mut sim = Sim::build(&scene).unwrap_or_else(|e| panic!("{e}"));
    let hip = sim.robots()[0].joint_index("hip_lf").unwrap();
    let target = Command::Position {
        position: STEP,
        velocity: 0.0,
    };
    assert!(sim.robots_mut()[0].override_joint(hip, target));
    times
        .iter()
        .map(|&t| {
            while sim.time() < t - 0.5 * dt {
                sim.step().unwrap();
            }
            sim.joint_states(0)[hip].position
        })
        .collect()
}

/// The leg's inertia about the hip, kg m^2.
fn leg_inertia() -> f64 {
    let urdf = urdf_rs::read_file(repo().join("robots/hexapod/hexapod.urdf")).unwrap();
    let leg = urdf.links.iter().find(|l| l.name == "leg_lf").unwrap();
    let (m, [x, _, z]) = (leg.inertial.mass.value, leg.inertial.origin.xyz.0);
    // The hip turns about the link's y axis through its origin.
    leg.inertial.inertia.iyy + m * (x * x + z * z)
}

/// The closed form of the overdamped servo's step response, rad, the leg's
/// inertia with `armature` (kg m^2) added.
fn exact(armature: f64, times: &[f64]) -> Vec<f64> {
    let inertia = leg_inertia() + armature;
    let gains = robot_scene("hexapod", 1e-3, 1.0).robots[0].gains;
    let (k, c) = (gains.stiffness, gains.damping);
    let root = ((c / inertia).powi(2) - 4.0 * k / inertia).sqrt();
    let (s1, s2) = ((-c / inertia + root) / 2.0, (-c / inertia - root) / 2.0);
    times
        .iter()
        .map(|t| STEP * (1.0 - (s2 * (s1 * t).exp() - s1 * (s2 * t).exp()) / (s2 - s1)))
        .collect()
}

/// Each joint model's error at each time, in units of the step.
fn errors(
    joints: JointModel,
    armature: &Option<Armature>,
    dt: f64,
    times: &[f64],
    exact: &[f64],
) -> Vec<f64> {
    let got = step_response(joints, armature, dt, times);
    let errors: Vec<f64> = got.iter().zip(exact).map(|(q, e)| (q - e) / STEP).collect();
    // A NaN would pass every bound below (the largest error ignores it).
    assert!(
        errors.iter().all(|e| e.is_finite()),
        "{got:?} against {exact:?}"
    );
    let urad = |q: &[f64]| {
        q.iter()
            .map(|x| format!("{:.2}", x * 1e6))
            .collect::<Vec<_>>()
    };
    eprintln!(
        "{joints:?}, armature {armature:?}, at dt {dt}: {:?} urad against {:?}, errors {errors:+.4?} of the step",
        urad(&got),
        urad(exact)
    );
    errors
}

#[test]
fn the_hip_servo_follows_the_pd_law_of_its_gains() {
    let times = [0.005, 0.01, 0.02, 0.05];
    let exact = exact(0.0, &times);
    let largest = |e: Vec<f64>| e.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    // The multibody converges to the law at first order (implicit Euler):
    // measured at most 0.94 % of the step at 1 ms and 0.10 % at 0.1 ms.
    // With rapier's default joint damping it was 7 % behind at 50 ms at both.
    let coarse = largest(errors(JointModel::Multibody, &None, 1e-3, &times, &exact));
    let fine = largest(errors(JointModel::Multibody, &None, 1e-4, &times, &exact));
    assert!(coarse < 0.02, "multibody at 1 ms: {coarse}");
    assert!(fine < 0.003, "multibody at 0.1 ms: {fine}");
    // Impulse joints lag by some 1.5 % of the step at every dt (measured
    // 1.65 % at 1 ms, 1.55 % at 0.1 ms): the joint's locked axes are soft
    // constraints in rapier's solver, and the leg, whose centre of mass is
    // off the hip axis, moves them a little. A bound of 2.5 % holds both.
    for dt in [1e-3, 1e-4] {
        let e = largest(errors(JointModel::Impulse, &None, dt, &times, &exact));
        assert!(e < 0.025, "impulse joints at {dt} s: {e}");
    }
}

#[test]
fn a_joints_armature_is_inertia_the_servo_drives() {
    // Half as much again as the leg's own inertia (1.54e-3 kg m^2): the
    // response is that of a leg half as heavy again, still overdamped.
    let armature = 0.5 * leg_inertia();
    let times = [0.005, 0.01, 0.02, 0.05];
    let with = exact(armature, &times);
    let without = exact(0.0, &times);
    let largest = |e: Vec<f64>| e.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let every = Some(Armature::Every(armature));
    // First order again (implicit Euler), as without armature: within 2 %
    // of the step at 1 ms, 0.3 % at 0.1 ms (the bounds of the test above;
    // measured 0.91 % and 0.09 %).
    let coarse = largest(errors(JointModel::Multibody, &every, 1e-3, &times, &with));
    let fine = largest(errors(JointModel::Multibody, &every, 1e-4, &times, &with));
    assert!(coarse < 0.02, "at 1 ms: {coarse}");
    assert!(fine < 0.003, "at 0.1 ms: {fine}");
    // The armature matters: the fine run is at least 1 % of the step from
    // the closed form without it (3.7 % at 10 ms), ten times its error
    // against the closed form with it.
    let apart = largest(errors(
        JointModel::Multibody,
        &every,
        1e-4,
        &times,
        &without,
    ));
    assert!(
        apart > 0.01,
        "the run is only {apart} of the step from the leg without armature"
    );
    // Named by joint, it reaches that joint and no other: the stepped hip
    // with its own armature answers as above, with only another hip's as
    // without any.
    let named = |joint: &str| Some(Armature::Joints([(joint.to_string(), armature)].into()));
    let own = largest(errors(
        JointModel::Multibody,
        &named("hip_lf"),
        1e-4,
        &times,
        &with,
    ));
    let other = largest(errors(
        JointModel::Multibody,
        &named("hip_rf"),
        1e-4,
        &times,
        &without,
    ));
    assert!(
        own < 0.003 && other < 0.003,
        "its own {own}, another's {other}"
    );
}
