//! Shared set-up of the URDF tests: the probe leg in a z-up world at 1 ms.
#![allow(dead_code)]

use std::path::Path;

use nalgebra::Isometry3;
use rapier3d::prelude::*;
use sandsim_law::Medium;
use sandsim_rapier::GranularForces;
use sandsim_urdf::{describe, JointModel, RobotDescription, RobotHandles};

/// The probe leg (robots/probes/probe_leg.urdf) with its base fixed `height`
/// up (m; its foot frame 0.1 m lower), in the paper's glass beads.
pub fn probe_leg(height: f64) -> (PhysicsWorld, GranularForces, RobotDescription, RobotHandles) {
    probe_leg_with(height, JointModel::Multibody)
}

/// As [`probe_leg`], its slide simulated as `joints` says.
pub fn probe_leg_with(
    height: f64,
    joints: JointModel,
) -> (PhysicsWorld, GranularForces, RobotDescription, RobotHandles) {
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots");
    let robot = describe(
        &robots.join("probes/probe_leg.urdf"),
        &["foot".to_string()],
        std::slice::from_ref(&robots),
        None,
    )
    .unwrap();
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    world.integration_parameters.dt = 1e-3;
    let mut sand = GranularForces::new(Medium::default());
    let handles = robot
        .insert(
            &mut world,
            &mut sand,
            &Isometry3::translation(0.0, 0.0, height),
            true,
            joints,
        )
        .unwrap();
    (world, sand, robot, handles)
}
