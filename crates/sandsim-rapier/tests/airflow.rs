//! Near fluidisation: at U/Uc = 0.95 a released cylinder sinks to the exact
//! depth and stops; at U/Uc = 0.999 a sphere reaches the bed floor and rests on it.
//! Nothing non-finite appears on the way.
mod common;

use common::*;
use rapier3d::prelude::*;
use sandsim_exact::impact::LinearImpact;
use sandsim_law::Medium;
use sandsim_rapier::GranularForces;

/// Drops the shared cylinder, or a sphere of the same radius if `ball`, from
/// `h` (m, lowest point above the surface: entry speed sqrt(2 g h)) into
/// `medium`, with a rigid bed floor at z = `floor` if given; asserts that every
/// state and wrench stays finite. Returns the depth of the lowest point and the
/// speed at the end.
fn run(
    medium: Medium,
    h: f64,
    floor: Option<f32>,
    dt: f32,
    seconds: f32,
    ball: bool,
) -> (f64, f32) {
    let (mut world, body) = if ball {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -G);
        world.integration_parameters.dt = dt;
        let (body, _) = world.insert(
            RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, RADIUS)),
            ColliderBuilder::ball(RADIUS).mass(0.07),
        );
        (world, body)
    } else {
        let (world, body, _) = cylinder_world(0.0, dt);
        (world, body)
    };
    let v0 = (2.0 * G as f64 * h).sqrt() as f32;
    // Entering at v0: handed to rapier half a substep behind (crate doc).
    let start = sandsim_rapier::staggered_velocity(
        Vector::new(0.0, 0.0, -v0),
        world.gravity,
        &world.integration_parameters,
    );
    world.bodies[body].set_linvel(start, true);
    if let Some(z) = floor {
        let bed = world
            .bodies
            .insert(RigidBodyBuilder::fixed().translation(Vector::new(0.0, 0.0, z - 0.5)));
        world.colliders.insert_with_parent(
            ColliderBuilder::cuboid(1.0, 1.0, 0.5),
            bed,
            &mut world.bodies,
        );
    }
    let mut sand = GranularForces::new(medium);
    let collider = world.bodies[body].colliders()[0];
    sand.track(&world.colliders, collider, Some(RADIUS as f64 / 50.0))
        .unwrap();
    for _ in 0..(seconds / dt) as usize {
        step(&mut world, &mut sand);

        let b = &world.bodies[body];
        assert!(
            b.translation().is_finite() && b.linvel().is_finite() && b.angvel().is_finite(),
            "non-finite state"
        );
        let w = sand.body_wrench(body).unwrap();
        assert!(w.is_finite(), "non-finite wrench");
    }
    assert_eq!(sand.rejected(), 0);
    let lowest = if ball { RADIUS } else { HALF_HEIGHT };
    let depth = -(world.bodies[body].translation().z as f64 - lowest as f64);
    (depth, world.bodies[body].linvel().length())
}

#[test]
fn nearly_fluidised_bed_stops_the_cylinder_at_the_exact_depth() {
    for drag in [0.0, 2.0] {
        let m = beads(0.95, drag);
        let b = m.drag_density() * std::f64::consts::PI * (RADIUS as f64).powi(2);
        for h in [0.0, 0.05] {
            let exact =
                LinearImpact::from_drop_height(MASS as f64, G as f64, stiffness() * 0.05, b, h)
                    .unwrap()
                    .depth()
                    .unwrap();
            let (d, speed) = run(m.clone(), h, None, 1e-3, 3.0, false);
            let err = (d / exact - 1.0).abs();
            eprintln!("U/Uc = 0.95, C = {drag}, h = {h}: depth {d:.5} m vs exact {exact:.5} m ({err:.1e}), final speed {speed:.1e} m/s");
            // The drop tests' bound at dt = 1 ms (0.5 %).
            assert!(err < 5e-3, "C={drag} h={h}: {err:e}");
            assert!(speed < 1e-6, "still moving at {speed} m/s");
        }
    }
}

#[test]
fn at_the_fluidisation_limit_a_sphere_rests_on_the_bed_floor() {
    let floor = -0.2f32;
    let m = beads(0.999, 0.0);
    // The granular force alone could not hold the sphere above
    // m g / (K' pi R^2) + R/3 = 6.7 m (K' = K (1 - 0.999)): far below the floor.
    let k = Medium::default().pressure_gradient()
        * 0.001
        * std::f64::consts::PI
        * (RADIUS as f64).powi(2);
    assert!(0.07 * G as f64 / k > 5.0);
    // A sphere: the paper's slender cylinder, stopped by the floor at 2 m/s
    // with nothing to hold it upright, may topple (rapier's contact, not the
    // medium).
    for dt in [1e-3f32, 1e-2] {
        let (d, speed) = run(m.clone(), 0.0, Some(floor), dt, 3.0, true);
        eprintln!("U/Uc = 0.999, dt = {dt}: lowest point at depth {d:.6} m (floor 0.2 m), final speed {speed:.1e} m/s");
        // On the floor: rapier lets contacts penetrate by up to its allowed
        // linear error (1 mm by default) and keeps a small contact skin.
        assert!((d - 0.2).abs() < 1e-3, "depth {d}");
        assert!(speed < 1e-6, "still moving at {speed} m/s");
    }
}
