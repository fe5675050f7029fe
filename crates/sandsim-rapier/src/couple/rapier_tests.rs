//! The mobility against rapier itself: an impulse on one link of a
//! multibody changes each link's twist by `A_ij p`.

use rapier3d::prelude::*;

use super::*;

/// A 2 kg base and a 0.1 kg leg on a revolute hip (axis y), at rest,
/// no gravity; the hip's servo with damping `c` (N m s/rad).
fn world(c: f32) -> (PhysicsWorld, RigidBodyHandle, RigidBodyHandle) {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters.dt = 1e-3;
    let base = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, 0.2))
            .can_sleep(false),
    );
    world.colliders.insert_with_parent(
        ColliderBuilder::cuboid(0.2, 0.1, 0.03).mass(2.0),
        base,
        &mut world.bodies,
    );
    let leg = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.15, 0.12, 0.12))
            .can_sleep(false),
    );
    world.colliders.insert_with_parent(
        ColliderBuilder::cuboid(0.01, 0.01, 0.06)
            .mass(0.1)
            .collision_groups(InteractionGroups::none()),
        leg,
        &mut world.bodies,
    );
    let mut hip = RevoluteJointBuilder::new(Vector::Y)
        .local_anchor1(Vector::new(0.15, 0.12, 0.0))
        .local_anchor2(Vector::new(0.0, 0.0, 0.08));
    if c > 0.0 {
        hip = hip
            .motor_model(MotorModel::ForceBased)
            .motor_velocity(0.0, c);
    }
    world.multibody_joints.insert(base, leg, hip, true).unwrap();
    // One step so that rapier has its mass matrix and Jacobians.
    world.step();
    (world, base, leg)
}

fn twist(world: &PhysicsWorld, b: RigidBodyHandle) -> Vector6<f64> {
    let body = &world.bodies[b];
    let (v, w) = (body.linvel(), body.angvel());
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z).map(|x| x as f64)
}

fn check(c: f32, tolerance: f64, both_steps: bool) {
    let (mut world, base, leg) = world(c);
    let link = |b| world.multibody_joints.rigid_body_link(b).unwrap().id;
    let ids = [link(base), link(leg)];
    let m = world
        .multibody_joints
        .rigid_body_link(leg)
        .unwrap()
        .multibody;
    let step = Step::new(&world.integration_parameters, Vector::ZERO);
    let mobility = JointSpace::of(
        world.multibody_joints.get_multibody(m).unwrap(),
        &ids,
        &step,
    )
    .unwrap()
    .among(&[0, 1])
    .unwrap();
    let before = [twist(&world, base), twist(&world, leg)];
    // 2 N down and 1 N sideways on the leg, 0.05 N m about x, for one step.
    let force = Vector::new(1.0, 0.0, -2.0);
    let torque = Vector::new(0.05, 0.0, 0.0);
    world.bodies[leg].add_force(force, true);
    world.bodies[leg].add_torque(torque, true);
    world.step();
    let after_one = [twist(&world, base), twist(&world, leg)];
    world.bodies[leg].reset_forces(true);
    world.bodies[leg].reset_torques(true);
    world.step();
    let dt = 1e-3;
    let p = [
        Vector6::zeros(),
        Vector6::new(1.0, 0.0, -2.0, 0.05, 0.0, 0.0) * dt,
    ];
    for (k, b) in [base, leg].into_iter().enumerate() {
        // The model's mobility, without the safety factor.
        let predicted = mobility.response(k, &p) / MOBILITY_SAFETY;
        // Rapier's multibody applies a user force a substep late: 3/4 of
        // it in the step it was set for (4 substeps), 1/4 in the next.
        let first = after_one[k] - before[k];
        let error = (first - predicted * 0.75).norm() / predicted.norm();
        assert!(
            error < tolerance,
            "link {k}, first step: {first} against 3/4 of {predicted}: {error}"
        );
        if both_steps && k == 0 {
            // The rest arrives in the next step's first substep: along the
            // predicted response of the base, a quarter of it (measured
            // 0.25; the leg's own next step carries 0.13 along its
            // response, the hip's motion turning the rest).
            let second = twist(&world, b) - after_one[k];
            let share = second.dot(&predicted) / predicted.norm_squared();
            assert!(
                (share - 0.25).abs() < 0.02,
                "link {k}, second step: {share} of {predicted}"
            );
        }
    }
}

#[test]
fn the_mobility_is_what_rapier_does_without_a_servo() {
    // Measured: the base 0.5 %, the leg 3.4 % below 3/4 of the predicted
    // response (the mass matrix rapier keeps is a substep old, and within
    // the step the velocity increments use its Coriolis-augmented one): 5 %.
    check(0.0, 0.05, true);
}

#[test]
fn the_mobility_holds_the_servo_implicit() {
    // A damper of 0.05 N m s/rad against the leg's ~1e-3 kg m^2 about the
    // hip: the substeps' exact response against the first-order weight,
    // a few per cent (3 %). Over the first step only: in the next the
    // servo also brakes the motion the impulse left.
    check(0.05, 0.03, false);
}
