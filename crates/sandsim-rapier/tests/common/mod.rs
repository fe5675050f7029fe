//! Shared set-up of the plugin tests: the paper's flat cylinder in a z-up world.
#![allow(dead_code)]

use std::f32::consts::FRAC_PI_2;

use rapier3d::prelude::*;
use sandsim_law::{Effect, Effects, FacetMesh, Medium, MediumParams};
use sandsim_rapier::GranularForces;

/// Radius of the flat cylinder, m.
pub const RADIUS: f32 = 0.0127;
/// Half its height, m.
pub const HALF_HEIGHT: f32 = 0.05;
/// Its mass, kg.
pub const MASS: f32 = 0.2;
/// Gravity, m/s^2.
pub const G: f32 = 9.81;

/// `k = K pi R^2` of the flat face, N/m.
pub fn stiffness() -> f64 {
    Medium::default().pressure_gradient() * std::f64::consts::PI * (RADIUS as f64).powi(2)
}

/// A world with the cylinder upright, its bottom face `depth` below the
/// surface z = 0, at rest, stepped at `dt`; the plugin tracks it at R/50.
pub fn cylinder_world(depth: f32, dt: f32) -> (PhysicsWorld, RigidBodyHandle, GranularForces) {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -G);
    world.integration_parameters.dt = dt;
    // parry's cylinder axis is y, turned to z.
    let (body, collider) = world.insert(
        RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, HALF_HEIGHT - depth)),
        ColliderBuilder::cylinder(HALF_HEIGHT, RADIUS)
            .rotation(Vector::new(FRAC_PI_2, 0.0, 0.0))
            .mass(MASS),
    );
    let mut sand = GranularForces::new(Medium::default());
    sand.track(&world.colliders, collider, Some(RADIUS as f64 / 50.0))
        .unwrap();
    (world, body, sand)
}

/// Depth of the cylinder's bottom face below the surface, m.
pub fn depth(world: &PhysicsWorld, body: RigidBodyHandle) -> f64 {
    -(world.bodies[body].translation().z as f64 - HALF_HEIGHT as f64)
}

/// One step: granular forces, then rapier.
pub fn step(world: &mut PhysicsWorld, sand: &mut GranularForces) {
    sand.apply(
        &mut world.bodies,
        &world.colliders,
        &world.integration_parameters,
        world.gravity,
    );
    world.step();
}

/// The paper's glass beads at air up-flow `airflow` (U/Uc), with inertial
/// drag of coefficient `drag` (C) switched on if `drag > 0`.
pub fn beads(airflow: f64, drag: f64) -> Medium {
    let effects = if drag > 0.0 {
        Effects::quasi_static().with(Effect::InertialDrag)
    } else {
        Effects::quasi_static()
    };
    MediumParams {
        airflow,
        drag,
        effects,
        ..MediumParams::default()
    }
    .validate()
    .unwrap()
}

/// Area of a tracked cylinder mesh's bottom face, m^2 (it faces -y in
/// parry's cylinder frame): the exact solution for the mesh itself uses it.
pub fn bottom_area(facets: &FacetMesh) -> f64 {
    (0..facets.len())
        .filter(|&i| facets.normal(i).y < -1.0 + 1e-12)
        .map(|i| {
            let [a, b, c] = facets.facet(i);
            (b - a).cross(&(c - a)).norm() / 2.0
        })
        .sum()
}
