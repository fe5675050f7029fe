//! A 100 m/s impact with inertial drag at dt = 1 ms: no velocity reversal, no
//! NaN, and the final depth within 2 % of the exact solution.
mod common;

use common::*;
use rapier3d::prelude::*;
use sandsim_exact::impact::LinearImpact;
use sandsim_law::{Effect, Effects, MediumParams};
use sandsim_rapier::{staggered_velocity, GranularForces};

#[test]
fn fast_impact_with_drag_stops_without_reversal() {
    let medium = MediumParams {
        drag: 2.0,
        effects: Effects::quasi_static().with(Effect::InertialDrag),
        ..MediumParams::default()
    }
    .validate()
    .unwrap();
    let b = medium.drag_density() * std::f64::consts::PI * (RADIUS as f64).powi(2);
    let v0 = 100.0f32;
    let exact = LinearImpact::new(MASS as f64, G as f64, stiffness(), b, v0 as f64)
        .unwrap()
        .depth()
        .unwrap();
    let dt = 1e-3f32;
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -G);
    world.integration_parameters.dt = dt;
    let (body, collider) = world.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, HALF_HEIGHT))
            .linvel(staggered_velocity(
                Vector::new(0.0, 0.0, -v0),
                Vector::new(0.0, 0.0, -G),
                &world.integration_parameters,
            )),
        // A long rod, so that the flat face alone leads however deep it goes.
        ColliderBuilder::cylinder(HALF_HEIGHT, RADIUS)
            .rotation(Vector::new(std::f32::consts::FRAC_PI_2, 0.0, 0.0))
            .mass(MASS),
    );
    let mut sand = GranularForces::new(medium);
    sand.track(&world.colliders, collider, Some(RADIUS as f64 / 50.0))
        .unwrap();
    let mut stopped = false;
    let mut before = v0;
    for _ in 0..2000 {
        step(&mut world, &mut sand);
        let v = world.bodies[body].linvel();
        assert!(v.is_finite());
        // No reversal: rapier stores the holding force in f32, which leaves a
        // residual of a few ulps of the velocity it cancels (1.5e-8 m/s seen
        // when cancelling 0.1 m/s: 2 ulps).
        let cancelled = before + G * dt;
        assert!(
            v.z <= 1e-6 * cancelled,
            "velocity reversed: {v:?} after {before} m/s"
        );
        before = v.length();
        if v.length() < 1e-6 * G * dt {
            stopped = true;
            break;
        }
    }
    assert!(stopped);
    let d = depth(&world, body);
    eprintln!(
        "100 m/s: depth {d:.5} m vs exact {exact:.5} m ({:.2e})",
        d / exact - 1.0
    );
    // The bound for this hard case (the first steps carry b v^2 dt / (m v) = 0.75).
    assert!((d / exact - 1.0).abs() < 0.02, "depth {d} vs {exact}");
    assert_eq!(sand.rejected(), 0);
}
