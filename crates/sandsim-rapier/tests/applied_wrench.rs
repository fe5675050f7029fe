//! The wrench the plugin applies to a tilted, spinning body equals the law
//! crate's evaluation at the same state, and rapier receives it as the body's
//! user force and torque (about the centre of mass).
mod common;

use rapier3d::prelude::*;
use sandsim_law::{evaluate, BodyState, Medium};
use sandsim_rapier::adapter::{isometry_from_rapier, vector_from_rapier};
use sandsim_rapier::GranularForces;

#[test]
fn applied_wrench_is_the_law_at_the_same_state() {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    let dt = 1e-3f32;
    world.integration_parameters.dt = dt;
    // Fast enough that one step cannot stop it: the clamp leaves the impulse whole.
    let (body, collider) = world.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.1, -0.2, 0.0))
            .rotation(Vector::new(0.3, -0.2, 0.5))
            .linvel(Vector::new(0.4, 0.1, -1.5))
            .angvel(Vector::new(2.0, -1.0, 3.0)),
        ColliderBuilder::cuboid(0.03, 0.02, 0.01)
            .translation(Vector::new(0.01, 0.0, -0.005))
            .mass(0.5),
    );
    let mut sand = GranularForces::new(Medium::default());
    sand.track(&world.colliders, collider, None).unwrap();
    sand.apply(
        &mut world.bodies,
        &world.colliders,
        &world.integration_parameters,
        world.gravity,
    );

    let rb = &world.bodies[body];
    let co = &world.colliders[collider];
    let com = vector_from_rapier(rb.mass_properties().world_com);
    let w = vector_from_rapier(rb.angvel());
    let v = vector_from_rapier(rb.linvel());
    // The plugin evaluates at the pose (N - 1)/(2N) of a step ahead (N = 4 solver
    // iterations by default), moving with the body's centre of mass ...
    let n = world.integration_parameters.num_solver_iterations as f64;
    let ahead = (n - 1.0) / (2.0 * n) * dt as f64;
    let com_point = nalgebra::Point3::from(com);
    let predicted = nalgebra::Translation3::from(v * ahead)
        * nalgebra::Isometry3::rotation_wrt_point(
            nalgebra::UnitQuaternion::from_scaled_axis(w * ahead),
            com_point,
        );
    let world_from_collider = predicted
        * isometry_from_rapier(rb.position())
        * isometry_from_rapier(co.position_wrt_parent().unwrap());
    let origin = world_from_collider.translation.vector;
    // ... and at the velocity the body would have after the step without it.
    let v_free = v + vector_from_rapier(world.gravity) * dt as f64;
    let state = BodyState {
        world_from_body: world_from_collider,
        linear_velocity: v_free + w.cross(&(origin - com - v * ahead)),
        angular_velocity: w,
    };
    let expected = evaluate(sand.medium(), sand.facets(collider).unwrap(), &state).wrench;
    let applied = sand.collider_wrench(collider).unwrap();
    assert!(expected.force.norm() > 1.0, "the body must be in the sand");
    // Same f64 law at the same state; the poses are composed in another order: rounding only.
    let scale = expected.force.norm();
    assert!(
        (applied.force - expected.force).norm() < 1e-12 * scale,
        "{:?} vs {:?}",
        applied.force,
        expected.force
    );
    // The read-back torque is about the collider origin (the body-fixed point
    // where it was evaluated).
    assert!((applied.torque - expected.torque).norm() < 1e-12 * scale * 0.05);
    // Rapier holds it as f32, with the torque moved to the centre of mass
    // (where it is at the evaluated pose).
    let torque_com = expected.torque_about(&nalgebra::Point3::from(com + v * ahead));
    let user_force = vector_from_rapier(rb.user_force());
    let user_torque = vector_from_rapier(rb.user_torque());
    // f32 storage: 1e-6 relative.
    assert!((user_force - expected.force).norm() < 1e-6 * expected.force.norm());
    assert!((user_torque - torque_com).norm() < 1e-6 * expected.force.norm() * 0.05);
}

#[test]
fn user_forces_and_torques_do_not_accumulate_between_steps() {
    // rapier keeps user forces and torques between steps and resets them
    // separately: after two steps the body must hold only the last wrench.
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    world.integration_parameters.dt = 1e-3;
    let (body, collider) = world.insert(
        RigidBodyBuilder::dynamic()
            .rotation(Vector::new(0.3, -0.2, 0.5))
            .linvel(Vector::new(0.4, 0.1, -1.5))
            .angvel(Vector::new(2.0, -1.0, 3.0)),
        ColliderBuilder::cuboid(0.03, 0.02, 0.01).mass(0.5),
    );
    let mut sand = GranularForces::new(Medium::default());
    sand.track(&world.colliders, collider, None).unwrap();
    for _ in 0..2 {
        common::step(&mut world, &mut sand);
    }
    sand.apply(
        &mut world.bodies,
        &world.colliders,
        &world.integration_parameters,
        world.gravity,
    );
    let applied = sand.body_wrench(body).unwrap();
    let rb = &world.bodies[body];
    let scale = applied.force.norm();
    assert!(scale > 0.0);
    // f32 storage: 1e-6 relative.
    assert!((vector_from_rapier(rb.user_force()) - applied.force).norm() < 1e-6 * scale);
    assert!((vector_from_rapier(rb.user_torque()) - applied.torque).norm() < 1e-6 * scale * 0.05);
}

#[test]
fn user_forces_are_reset_while_the_body_is_above_the_sand() {
    // `apply` resets the user forces of every dynamic body it drives, also
    // when the body is culled above the surface (a robot's swing foot).
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    world.integration_parameters.dt = 1e-3;
    let (body, collider) = world.insert(
        RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, 1.0)),
        ColliderBuilder::ball(0.02).mass(0.3),
    );
    let mut sand = GranularForces::new(Medium::default());
    sand.track(&world.colliders, collider, None).unwrap();
    for _ in 0..5 {
        sand.apply(
            &mut world.bodies,
            &world.colliders,
            &world.integration_parameters,
            world.gravity,
        );
        world.bodies[body].add_force(Vector::new(1.0, 0.0, 0.0), true);
        world.step();
    }
    assert_eq!(sand.stats().bodies_culled, 5);
    // Only the last step's 1 N is left.
    assert_eq!(world.bodies[body].user_force(), Vector::new(1.0, 0.0, 0.0));
}
