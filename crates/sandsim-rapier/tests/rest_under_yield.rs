//! A body placed at rest where the yield force exceeds its weight does not
//! move; one placed where it does not sinks and stops where energy balance
//! says (m g (d - z0) = k (d^2 - z0^2)/2, so d = 2 m g / k - z0), then rests.
use std::f32::consts::FRAC_PI_2;

use rapier3d::prelude::*;
use sandsim_law::Medium;
use sandsim_rapier::GranularForces;

const RADIUS: f32 = 0.0127;
const HALF_HEIGHT: f32 = 0.05;
const MASS: f32 = 0.2;
const G: f32 = 9.81;

/// Places the cylinder's bottom face at `depth` below the surface, at rest, and
/// runs 2 s at 1 ms. Returns the final depth.
fn settle(depth: f32) -> f64 {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -G);
    world.integration_parameters.dt = 1e-3;
    let (body, collider) = world.insert(
        RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, HALF_HEIGHT - depth)),
        ColliderBuilder::cylinder(HALF_HEIGHT, RADIUS)
            .rotation(Vector::new(FRAC_PI_2, 0.0, 0.0))
            .mass(MASS),
    );
    let mut sand = GranularForces::new(Medium::default());
    sand.track(&world.colliders, collider, Some(RADIUS as f64 / 50.0))
        .unwrap();
    for _ in 0..2000 {
        sand.apply(
            &mut world.bodies,
            &world.colliders,
            &world.integration_parameters,
            world.gravity,
        );
        world.step();
    }
    let rb = &world.bodies[body];
    assert!(
        rb.linvel().length() < 1e-6 && rb.angvel().length() < 1e-6,
        "still moving: {:?}",
        rb.linvel()
    );
    -(rb.translation().z as f64 - HALF_HEIGHT as f64)
}

#[test]
fn yield_above_the_load_holds_and_below_it_sinks_to_the_energy_balance() {
    let k = Medium::default().pressure_gradient() * std::f64::consts::PI * (RADIUS as f64).powi(2);
    let balance = MASS as f64 * G as f64 / k; // 19 mm: yield equals weight
                                              // Deeper than the balance: held exactly where it was placed (f32 positions).
    for depth in [0.025f32, 0.03, 0.06] {
        let d = settle(depth);
        assert!(
            (d - depth as f64).abs() < 1e-7,
            "placed at {depth}, moved to {d}"
        );
    }
    // Shallower: sinks, overshoots the balance and stops at 2 m g / k - z0.
    for depth in [0.0f32, 0.005, 0.015] {
        let d = settle(depth);
        let exact = 2.0 * balance - depth as f64;
        // Second-order time integration at 1 ms plus the 315-gon's 6.6e-5 area error.
        assert!(
            (d / exact - 1.0).abs() < 1e-3,
            "placed at {depth}: stopped at {d}, exact {exact}"
        );
    }
}
