//! The actuators do what they are asked within the URDF's limits: a joint
//! asked to go far moves no faster than its `limit velocity` and pushes no
//! harder than its `limit effort` (the probe leg's slide: 0.5 m/s, 50 N); an
//! effort command pushes with exactly that effort, a free joint exerts
//! nothing, and a non-finite command never reaches rapier. With impulse
//! joints the slide keeps the same limits.
mod common;

use rapier3d::prelude::*;
use sandsim_rapier::GranularForces;
use sandsim_urdf::actuators::{Actuators, Command, Gains};
use sandsim_urdf::JointModel;

struct Leg {
    world: PhysicsWorld,
    sand: GranularForces,
    actuators: Actuators,
    foot: RigidBodyHandle,
}

/// The probe leg with its base fixed `height` up (the foot 0.1 m lower), its
/// slide servo stiff.
fn leg(height: f64) -> Leg {
    leg_with(height, JointModel::Multibody)
}

/// As [`leg`], the slide simulated as `joints` says.
fn leg_with(height: f64, joints: JointModel) -> Leg {
    let (world, sand, robot, handles) = common::probe_leg_with(height, joints);
    let gains = Gains {
        stiffness: 1e5,
        damping: 1e3,
    };
    let mut actuators = Actuators::new(&robot, &handles, gains);
    actuators.hold_current(&world);
    Leg {
        world,
        sand,
        actuators,
        foot: handles.feet[0].body,
    }
}

fn step(l: &mut Leg) {
    l.sand.apply(
        &mut l.world.bodies,
        &l.world.colliders,
        &l.world.integration_parameters,
        l.world.gravity,
    );
    l.actuators.apply(&mut l.world, 1e-3);
    l.world.step();
}

#[test]
fn the_velocity_limit_bounds_a_long_move() {
    long_move(JointModel::Multibody);
}

#[test]
fn the_velocity_limit_bounds_a_long_move_of_an_impulse_joint() {
    long_move(JointModel::Impulse);
}

fn long_move(joints: JointModel) {
    let mut l = leg_with(0.3, joints);
    assert_eq!(l.actuators.drives[0].velocity_limit, 0.5);
    // 15 cm down (the slide's axis is +z: down is negative), asked at once.
    l.actuators.drives[0].command = Command::Position {
        position: -0.15,
        velocity: 0.0,
    };
    let mut fastest: f64 = 0.0;
    for _ in 0..600 {
        step(&mut l);
        fastest = fastest.max(l.actuators.state(&l.world, 0).velocity.abs());
    }
    let reached = l.actuators.state(&l.world, 0).position;
    eprintln!("{joints:?}: fastest {fastest:.5} m/s, reached {reached:.5} m");
    // The reference moves at 0.5 m/s; the stiff servo follows it within 1 %.
    assert!(fastest < 0.5 * 1.01, "{fastest} m/s");
    assert!(
        fastest > 0.5 * 0.9,
        "it should move near its limit: {fastest}"
    );
    assert!((reached + 0.15).abs() < 1e-3, "{reached}");
}

#[test]
fn the_effort_limit_bounds_a_push_into_the_sand() {
    push(JointModel::Multibody);
}

#[test]
fn the_effort_limit_bounds_a_push_of_an_impulse_joint() {
    push(JointModel::Impulse);
}

fn push(joints: JointModel) {
    // The foot 5 cm deep; the slide reaches 20 cm further (its limit).
    let mut l = leg_with(0.05, joints);
    assert_eq!(l.actuators.drives[0].effort_limit, 50.0);
    // All the way down: 50 N stall the 2 cm pad some 19 cm deep (k = K pi
    // R^2 = 255 N/m), before the slide's limit.
    l.actuators.drives[0].command = Command::Position {
        position: -0.2,
        velocity: 0.0,
    };
    let mut strongest: f64 = 0.0;
    for _ in 0..3000 {
        step(&mut l);
        strongest = strongest.max(l.actuators.efforts(&l.world, 1e-3)[0].abs());
    }
    let pushed = l.sand.body_wrench(l.foot).unwrap().force.z;
    let weight = l.world.bodies[l.foot].mass() as f64 * 9.81;
    eprintln!(
        "{joints:?}: strongest effort {strongest:.4} N, sand holds the foot with {pushed:.4} N"
    );
    assert!(strongest <= 50.0, "{strongest}");
    // Stalled: the sand carries the servo's 50 N and the foot's weight
    // (f32 forces: 1e-4).
    assert!(((pushed - weight) / 50.0 - 1.0).abs() < 1e-4, "{pushed}");
    assert!(l.actuators.state(&l.world, 0).position > -0.2 + 1e-3);
}

#[test]
fn an_effort_command_pushes_with_exactly_that_effort() {
    let mut l = leg(0.05);
    l.actuators.drives[0].command = Command::Effort(-20.0);
    for _ in 0..3000 {
        step(&mut l);
    }
    let pushed = l.sand.body_wrench(l.foot).unwrap().force.z;
    let weight = l.world.bodies[l.foot].mass() as f64 * 9.81;
    eprintln!("effort 20 N: the sand holds the foot with {pushed:.5} N");
    // Stalled in the sand: it carries the 20 N and the foot's weight (f32: 1e-4).
    assert!(((pushed - weight) / 20.0 - 1.0).abs() < 1e-4, "{pushed}");
    assert_eq!(l.actuators.efforts(&l.world, 1e-3)[0], -20.0);
}

#[test]
fn a_free_joint_lets_the_foot_fall_into_the_sand() {
    // The foot 5 cm above the surface, its slide unactuated.
    let mut l = leg(0.15);
    l.actuators.drives[0].command = Command::Free;
    for _ in 0..2000 {
        step(&mut l);
    }
    let carried = l.sand.body_wrench(l.foot).unwrap().force.z;
    let weight = l.world.bodies[l.foot].mass() as f64 * 9.81;
    let z = l.world.bodies[l.foot].translation().z;
    eprintln!("free: foot at {z:.5} m, carrying {carried:.6} N of its {weight:.6} N");
    assert!(z < 0.0, "it fell into the sand");
    // At rest it carries its own weight and nothing else (f32: 1e-5).
    assert!(
        (carried / weight - 1.0).abs() < 1e-5,
        "{carried} vs {weight}"
    );
}

#[test]
fn a_non_finite_command_is_refused() {
    let mut l = leg(0.3);
    let before = l.actuators.state(&l.world, 0).position;
    l.actuators.drives[0].command = Command::Position {
        position: f64::NAN,
        velocity: 0.0,
    };
    for _ in 0..100 {
        step(&mut l);
    }
    assert_eq!(l.actuators.refused(), 1);
    let after = l.actuators.state(&l.world, 0);
    assert!(after.position.is_finite() && (after.position - before).abs() < 1e-4);
}
