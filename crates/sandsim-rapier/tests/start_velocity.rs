//! `start_velocity` staggers a body by half a substep of gravity unless the
//! medium holds it where it starts: a held body starts at its velocity and,
//! at rest, never moves at any step; staggered by gravity instead, it would
//! rise by `g h^2 (N - 1) / 4` in its first step (`h = dt / N`).
mod common;

use common::*;
use rapier3d::prelude::*;
use sandsim_rapier::staggered_velocity;

#[test]
fn a_held_body_starts_at_rest_and_never_moves() {
    // 3 cm deep the yield (3.09 N) exceeds the cylinder's weight (1.96 N).
    for dt in [1e-4f32, 1e-3, 1e-2, 5e-2] {
        for substeps in [1, 4] {
            let (mut world, body, mut sand) = cylinder_world(0.03, dt);
            world.integration_parameters.num_solver_iterations = substeps;
            let params = world.integration_parameters;
            let v = sand.start_velocity(
                &world.bodies,
                &world.colliders,
                body,
                Vector::ZERO,
                &params,
                world.gravity,
            );
            assert_eq!(v, Vector::ZERO, "dt {dt}, {substeps} substeps");
            world.bodies[body].set_linvel(v, true);
            let start = *world.bodies[body].position();
            for _ in 0..50 {
                step(&mut world, &mut sand);
            }
            // Exactly: the hold cancels the step's whole motion.
            assert_eq!(*world.bodies[body].position(), start, "dt {dt}");
        }
    }
}

#[test]
fn staggered_by_gravity_a_held_body_would_rise() {
    // What the scenes did before: the body, held, rises within its first
    // step by g h^2 (N - 1) / 4, 11.5 um at 5 ms with 4 substeps.
    let dt = 5e-3f32;
    let (mut world, body, mut sand) = cylinder_world(0.03, dt);
    let params = world.integration_parameters;
    assert_eq!(params.num_solver_iterations, 4);
    let v = staggered_velocity(Vector::ZERO, world.gravity, &params);
    world.bodies[body].set_linvel(v, true);
    let before = depth(&world, body);
    step(&mut world, &mut sand);
    let risen = before - depth(&world, body);
    let h = dt as f64 / 4.0;
    let expected = G as f64 * h * h * 3.0 / 4.0;
    // f32 positions near 5 cm: 4e-9 m.
    assert!(
        (risen - expected).abs() < 1e-8,
        "{risen} against {expected}"
    );
}

#[test]
fn a_body_above_the_sand_is_staggered_by_gravity() {
    let (world, body, sand) = cylinder_world(-0.1, 1e-3);
    let params = world.integration_parameters;
    let start = Vector::new(0.0, 0.0, -2.0);
    let v = sand.start_velocity(
        &world.bodies,
        &world.colliders,
        body,
        start,
        &params,
        world.gravity,
    );
    assert_eq!(v, staggered_velocity(start, world.gravity, &params));
    // Not held: a body whose load exceeds the yield where it starts (5 mm
    // deep: 0.51 N against 1.96 N) falls from its start, staggered.
    let (world, body, sand) = cylinder_world(0.005, 1e-3);
    let v = sand.start_velocity(
        &world.bodies,
        &world.colliders,
        body,
        Vector::ZERO,
        &params,
        world.gravity,
    );
    assert_eq!(v, staggered_velocity(Vector::ZERO, world.gravity, &params));
}
