//! Quasi-static lowering of kinematic intruders (sphere, flat cylinder, cone)
//! reads back the analytic force F(z) within the facet meshes' own error, and
//! a kinematic body's motion is untouched by the granular force.
use std::f32::consts::FRAC_PI_2;

use rapier3d::prelude::*;
use sandsim_exact::analytic;
use sandsim_law::Medium;
use sandsim_rapier::GranularForces;

/// Lowers `collider` (lowest point `lowest` below the body origin) at 1 cm/s
/// from the surface to 4 cm depth (past 3 R for the sphere, past the cone's
/// base); returns the worst relative error of the read-back vertical force
/// against `exact(depth)` for depths >= R/4 (the range `sandsim validate`
/// measures: shallower, few facets are submerged and the tessellation error grows).
fn lower(collider: ColliderBuilder, lowest: f32, exact: impl Fn(f64) -> f64) -> f64 {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    let dt = 1e-3f32;
    world.integration_parameters.dt = dt;
    let speed = 0.01f32;
    let (body, handle) = world.insert(
        RigidBodyBuilder::kinematic_velocity_based()
            .translation(Vector::new(0.0, 0.0, lowest))
            .linvel(Vector::new(0.0, 0.0, -speed)),
        collider,
    );
    let mut sand = GranularForces::new(Medium::default());
    sand.track(&world.colliders, handle, Some(0.0127 / 50.0))
        .unwrap();
    let mut worst = 0.0f64;
    let steps = (0.04 / (speed * dt)) as usize;
    for _ in 0..steps {
        sand.apply(
            &mut world.bodies,
            &world.colliders,
            &world.integration_parameters,
            world.gravity,
        );
        // The plugin evaluates kinematic bodies at their pose before the step.
        let depth = -(world.bodies[body].translation().z as f64 - lowest as f64);
        let force = sand.body_wrench(body).unwrap().force;
        if depth >= 0.0127 / 4.0 {
            let err = (force.z / exact(depth) - 1.0).abs();
            worst = worst.max(err);
            // Vertical descent of an axisymmetric body: no side force.
            assert!(force.xy().norm() < 1e-9 * force.z, "side force {force:?}");
        }
        world.step();
        // Kinematic: the prescribed velocity is kept, the force only read back.
        assert_eq!(world.bodies[body].linvel(), Vector::new(0.0, 0.0, -speed));
    }
    worst
}

#[test]
fn lowering_reads_back_the_analytic_force() {
    let k = Medium::default().pressure_gradient();
    let r = 0.0127f32;
    let half_height = 0.05f32;
    let sphere = lower(ColliderBuilder::ball(r), r, |z| {
        analytic::sphere_force(k, r as f64, z)
    });
    let cylinder = lower(
        ColliderBuilder::cylinder(half_height, r).rotation(Vector::new(FRAC_PI_2, 0.0, 0.0)),
        half_height,
        |z| analytic::cylinder_force(k, r as f64, z),
    );
    // parry's cone has its apex at +y: turn it to -z (apex down).
    let cone_half_height = 0.02f32;
    let half_angle = (r as f64 / (2.0 * cone_half_height as f64)).atan();
    let cone = lower(
        ColliderBuilder::cone(cone_half_height, r).rotation(Vector::new(-FRAC_PI_2, 0.0, 0.0)),
        cone_half_height,
        |z| analytic::cone_force(k, half_angle, 2.0 * cone_half_height as f64, z),
    );
    eprintln!(
        "worst relative error: sphere {sphere:.2e}, cylinder {cylinder:.2e}, cone {cone:.2e}"
    );
    // `sandsim validate` measures the tessellation error at edge R/50 as
    // 3.5e-4 (spheres) and 6.6e-5 (cylinders, cones) for depths >= R/4;
    // rapier's f32 poses add < 1e-6 there. The bounds sit just above those figures.
    assert!(sphere < 5e-4, "sphere {sphere:e}");
    assert!(cylinder < 1e-4, "cylinder {cylinder:e}");
    assert!(cone < 1e-4, "cone {cone:e}");
}
