//! A servo settles its joint in its apparent inertia over its damping: the
//! probe leg's slide, its base fixed, moves the 0.05 kg foot alone, and an
//! armature adds to that mass; impulse joints have no such coordinate.
mod common;

use sandsim_urdf::actuators::{Actuators, Gains};
use sandsim_urdf::JointModel;

/// The foot's mass in robots/probes/probe_leg.urdf, kg.
const FOOT: f64 = 0.05;

const GAINS: Gains = Gains {
    stiffness: 1e3,
    damping: 2.0,
};

#[test]
fn the_slide_settles_in_the_foots_mass_over_its_damping() {
    let (mut world, _sand, robot, handles) = common::probe_leg_with(0.5, JointModel::Multibody);
    let actuators = Actuators::new(&robot, &handles, GAINS);
    let settling = actuators.settling(&world);
    assert_eq!(settling.len(), 1, "{settling:?}");
    let s = &settling[0];
    eprintln!("{s:?}");
    assert!(s.linear && s.joint == "slide");
    // rapier's mass matrix is f32: 1e-6 of the mass.
    assert!((s.inertia - FOOT).abs() < 1e-6 * FOOT, "{}", s.inertia);
    assert!(
        (s.time() - FOOT / GAINS.damping).abs() < 1e-6 * s.time(),
        "{}",
        s.time()
    );
    // With an armature of twice the foot's mass it settles three times slower.
    assert!(actuators.set_armature(&mut world, 0, 2.0 * FOOT));
    let geared = &actuators.settling(&world)[0];
    assert!(
        (geared.inertia - 3.0 * FOOT).abs() < 1e-6 * FOOT,
        "{}",
        geared.inertia
    );
}

#[test]
fn impulse_joints_have_no_settling_time_and_take_no_armature() {
    let (mut world, _sand, robot, handles) = common::probe_leg_with(0.5, JointModel::Impulse);
    let actuators = Actuators::new(&robot, &handles, GAINS);
    assert!(actuators.settling(&world).is_empty());
    assert!(!actuators.set_armature(&mut world, 0, FOOT));
}

#[test]
fn a_bad_armature_is_refused() {
    let (mut world, _sand, robot, handles) = common::probe_leg_with(0.5, JointModel::Multibody);
    let actuators = Actuators::new(&robot, &handles, GAINS);
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        assert!(!actuators.set_armature(&mut world, 0, bad), "{bad}");
    }
    // Nothing changed: the slide still moves the foot alone.
    let s = &actuators.settling(&world)[0];
    assert!((s.inertia - FOOT).abs() < 1e-6 * FOOT, "{}", s.inertia);
}
