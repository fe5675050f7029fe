//! Tilted and spinning intruders: kinetic plus potential energy never
//! increases from one step to the next (the medium is dissipative), and the
//! body ends at rest.
mod common;

use common::*;
use rapier3d::prelude::*;
use sandsim_rapier::GranularForces;

fn energy(world: &PhysicsWorld, body: RigidBodyHandle) -> f64 {
    let rb = &world.bodies[body];
    let m = rb.mass() as f64;
    let v = rb.linvel();
    let w = rb.angvel();
    let iw = rb
        .mass_properties()
        .effective_world_inv_inertia
        .inverse_unchecked()
        * w;
    let kinetic = 0.5 * m * v.length_squared() as f64 + 0.5 * w.dot(iw) as f64;
    kinetic + m * G as f64 * rb.mass_properties().world_com.z as f64
}

#[test]
fn tilted_spinning_intruders_only_lose_energy() {
    for drag in [0.0, 2.0] {
        let medium = beads(0.0, drag);
        for (shape, spin) in [
            (
                ColliderBuilder::cylinder(HALF_HEIGHT, RADIUS).mass(MASS),
                Vector::new(3.0, -2.0, 5.0),
            ),
            (
                ColliderBuilder::cuboid(0.02, 0.015, 0.01).mass(MASS),
                Vector::new(-4.0, 1.0, 2.0),
            ),
            (
                ColliderBuilder::cone(0.03, 0.015).mass(MASS),
                Vector::new(0.5, 6.0, -1.0),
            ),
        ] {
            let mut world = PhysicsWorld::new();
            world.gravity = Vector::new(0.0, 0.0, -G);
            world.integration_parameters.dt = 1e-3;
            let (body, collider) = world.insert(
                RigidBodyBuilder::dynamic()
                    .translation(Vector::new(0.0, 0.0, 0.02))
                    .rotation(Vector::new(0.4, -0.3, 0.2))
                    .linvel(Vector::new(0.3, -0.2, -1.0))
                    .angvel(spin),
                shape,
            );
            let mut sand = GranularForces::new(medium.clone());
            sand.track(&world.colliders, collider, None).unwrap();
            let mut previous = energy(&world, body);
            for n in 0..3000 {
                step(&mut world, &mut sand);
                let e = energy(&world, body);
                // Resolution of this check: rapier's substepped integration changes the
                // discrete energy of even a free body by m g^2 dt^2 (c - 1/2) per step
                // (c = 5/8 for 4 substeps), so a step can show rises of that order that no
                // force caused; 1 % above it, plus 1e-8 J for the f32 state (E ~ 0.04 J).
                let n_sub = world.integration_parameters.num_solver_iterations as f64;
                let c = (n_sub + 1.0) / (2.0 * n_sub);
                let resolution = 1.01 * MASS as f64 * (G as f64).powi(2) * 1e-6 * (c - 0.5) + 1e-8;
                assert!(
                    e <= previous + resolution,
                    "C={drag} step {n}: energy rose from {previous} to {e} J"
                );
                previous = e;
            }
            let rb = &world.bodies[body];
            assert!(
                rb.linvel().length() < 1e-6 && rb.angvel().length() < 1e-5,
                "C={drag}: not at rest: {:?} {:?}",
                rb.linvel(),
                rb.angvel()
            );
            assert_eq!(sand.rejected(), 0);
        }
    }
}
