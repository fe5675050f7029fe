//! Drops into the bed from h in {0, 5, 20, 50} cm, without drag and with C = 2,
//! for the paper's flat cylinder and sphere: the simulated final depth agrees
//! with the exact solution (sandsim_exact::impact) within 0.5 % at dt = 1 ms and
//! 0.05 % at dt = 0.1 ms.
mod common;

use common::*;
use rapier3d::prelude::*;
use sandsim_exact::impact::{LinearImpact, SphereDrag, SphereImpact};
use sandsim_law::Medium;
use sandsim_rapier::{staggered_velocity, GranularForces};

/// Drops `collider` (on a body whose lowest point starts at the surface) with
/// entry speed `v0` (handed to rapier half a substep behind, see the crate doc); returns the depth of the lowest point when it stops.
fn drop(collider: ColliderBuilder, lowest: f32, medium: Medium, v0: f32, dt: f32) -> f64 {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -G);
    world.integration_parameters.dt = dt;
    let (body, handle) = world.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, lowest))
            .linvel(staggered_velocity(
                Vector::new(0.0, 0.0, -v0),
                Vector::new(0.0, 0.0, -G),
                &world.integration_parameters,
            )),
        collider,
    );
    let mut sand = GranularForces::new(medium);
    sand.track(&world.colliders, handle, Some(RADIUS as f64 / 50.0))
        .unwrap();
    for _ in 0..((2.0 / dt) as usize) {
        step(&mut world, &mut sand);
        if world.bodies[body].linvel().length() < 1e-9 {
            break;
        }
    }
    -(world.bodies[body].translation().z as f64 - lowest as f64)
}

#[test]
fn drops_stop_at_the_exact_depth() {
    let k_cyl = stiffness();
    let k = Medium::default().pressure_gradient();
    let sphere_mass = 0.07f32;
    for drag in [0.0, 2.0] {
        let m = beads(0.0, drag);
        let c_rho = m.drag_density();
        for h in [0.0f64, 0.05, 0.2, 0.5] {
            let v0 = (2.0 * G as f64 * h).sqrt();
            let cyl = LinearImpact::new(
                MASS as f64,
                G as f64,
                k_cyl,
                c_rho * std::f64::consts::PI * (RADIUS as f64).powi(2),
                v0,
            )
            .unwrap()
            .depth()
            .unwrap();
            let sph_drag = if drag > 0.0 {
                SphereDrag::Element { c_rho }
            } else {
                SphereDrag::None
            };
            let sph =
                SphereImpact::new(sphere_mass as f64, G as f64, RADIUS as f64, k, sph_drag, v0)
                    .unwrap()
                    .depth()
                    .unwrap();
            for (dt, tol) in [(1e-3f32, 5e-3), (1e-4, 5e-4)] {
                let cylinder = ColliderBuilder::cylinder(HALF_HEIGHT, RADIUS)
                    .rotation(Vector::new(std::f32::consts::FRAC_PI_2, 0.0, 0.0))
                    .mass(MASS);
                let d_cyl = drop(cylinder, HALF_HEIGHT, m.clone(), v0 as f32, dt);
                let ball = ColliderBuilder::ball(RADIUS).mass(sphere_mass);
                let d_sph = drop(ball, RADIUS, m.clone(), v0 as f32, dt);
                let (e_cyl, e_sph) = ((d_cyl / cyl - 1.0).abs(), (d_sph / sph - 1.0).abs());
                eprintln!("C={drag} h={h} dt={dt}: cylinder {d_cyl:.5} vs {cyl:.5} ({e_cyl:.1e}), sphere {d_sph:.5} vs {sph:.5} ({e_sph:.1e})");
                // The bounds. The meshes at R/50 are 6.6e-5 (cylinder)
                // and 3.5e-4 (sphere) low in force, ~1e-4 in the sphere's depth.
                assert!(e_cyl < tol, "cylinder C={drag} h={h} dt={dt}: {e_cyl:e}");
                assert!(e_sph < tol, "sphere C={drag} h={h} dt={dt}: {e_sph:e}");
            }
        }
    }
}
