//! The mobility against rapier itself: an impulse on one link of a
//! multibody changes each link's twist by `A_ij p`, and a servo's target
//! changes its velocity by `(M + C)^-1` times its push.
//!
//! A link's twist is read from the multibody's generalised velocity (`J q'`):
//! after a step, rapier's rigid bodies of a multibody still carry the
//! velocities of the start of its last substep (one step old at one
//! substep), while `q'` and the poses are the step's end.

use rapier3d::prelude::*;

use super::*;

/// A 2 kg base and a 0.1 kg leg on a revolute hip (axis y), at rest,
/// no gravity; the hip's servo with damping `c` (N m s/rad).
fn world(c: f32) -> (PhysicsWorld, RigidBodyHandle, RigidBodyHandle) {
    servo_world(0.0, 0.0, 0.0, c, f32::MAX)
}

/// As [`world`], the hip's servo with stiffness `k` (N m/rad) and damping
/// `c` following the target angle `q_ref` (rad) at `v_ref` (rad/s), within
/// `max_force` (N m).
fn servo_world(
    q_ref: f32,
    v_ref: f32,
    k: f32,
    c: f32,
    max_force: f32,
) -> (PhysicsWorld, RigidBodyHandle, RigidBodyHandle) {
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
    if c > 0.0 || k > 0.0 {
        hip = hip
            .motor_model(MotorModel::ForceBased)
            .motor(q_ref, v_ref, k, c)
            .motor_max_force(max_force);
    }
    let handle = world.multibody_joints.insert(base, leg, hip, true).unwrap();
    // No passive joint damping, as in sandsim's robots (rapier's default is
    // 0.1 N m s/rad on every angular coordinate).
    let (multibody, _) = world.multibody_joints.get_mut(handle).unwrap();
    multibody.damping_mut().fill(0.0);
    // One step so that rapier has its mass matrix and Jacobians.
    world.step();
    (world, base, leg)
}

fn twist(world: &PhysicsWorld, b: RigidBodyHandle) -> Vector6<f64> {
    let body = &world.bodies[b];
    let (v, w) = (body.linvel(), body.angvel());
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z).map(|x| x as f64)
}

/// The twists (`J q'`) of `links` of multibody `m`, from its generalised velocity.
fn twists(world: &PhysicsWorld, m: MultibodyIndex, links: &[usize]) -> Vec<Vector6<f64>> {
    let mb = world.multibody_joints.get_multibody(m).unwrap();
    let q: Vec<f64> = mb
        .generalized_velocity()
        .iter()
        .map(|&x| x as f64)
        .collect();
    links
        .iter()
        .map(|&l| {
            let j = mb.body_jacobian(l);
            Vector6::from_fn(|r, _| (0..q.len()).map(|c| j[(r, c)] as f64 * q[c]).sum())
        })
        .collect()
}

/// Multibody `m`'s generalised velocity, f64.
fn generalised_velocity(world: &PhysicsWorld, m: MultibodyIndex) -> nalgebra::DVector<f64> {
    let mb = world.multibody_joints.get_multibody(m).unwrap();
    nalgebra::DVector::from_iterator(
        mb.ndofs(),
        mb.generalized_velocity().iter().map(|&x| x as f64),
    )
}

/// The world's multibody, its two links' ids (base, leg) and their
/// joint-space operators over the coming step.
fn joint_space(
    world: &PhysicsWorld,
    base: RigidBodyHandle,
    leg: RigidBodyHandle,
) -> (MultibodyIndex, [usize; 2], JointSpace) {
    let link = |b| world.multibody_joints.rigid_body_link(b).unwrap().id;
    let ids = [link(base), link(leg)];
    let m = world
        .multibody_joints
        .rigid_body_link(leg)
        .unwrap()
        .multibody;
    let step = Step::new(&world.integration_parameters, Vector::ZERO);
    let multibody = world.multibody_joints.get_multibody(m).unwrap();
    let servos = Servos::of(multibody, &step);
    let joints = JointSpace::of(multibody, &ids, &step, servos.damping).unwrap();
    (m, ids, joints)
}

/// With `substeps` and a hip servo of damping `c` (N m s/rad): each link's
/// relative error, the change of its twist over the step in which a wrench
/// acts on the leg against the model's `A p` (safety factor taken out).
fn errors(c: f32, substeps: usize) -> [f64; 2] {
    let (mut world, base, leg) = world(c);
    world.integration_parameters.num_solver_iterations = substeps;
    world.step();
    let (m, ids, joints) = joint_space(&world, base, leg);
    let mobility = joints.among(&[0, 1]).unwrap();
    let before = twists(&world, m, &ids);
    // 2 N down and 1 N sideways on the leg, 0.05 N m about x, for one step.
    world.bodies[leg].add_force(Vector::new(1.0, 0.0, -2.0), true);
    world.bodies[leg].add_torque(Vector::new(0.05, 0.0, 0.0), true);
    world.step();
    let after = twists(&world, m, &ids);
    let p = [
        Vector6::zeros(),
        Vector6::new(1.0, 0.0, -2.0, 0.05, 0.0, 0.0) * 1e-3,
    ];
    let safety = mobility_safety(substeps as f64);
    [0, 1].map(|k| {
        let predicted = mobility.response(k, &p) / safety;
        (after[k] - before[k] - predicted).norm() / predicted.norm()
    })
}

#[test]
fn at_one_substep_the_mobility_is_rapiers_step() {
    // Without a servo, with a light one and with the hexapod's damping
    // (0.5 N m s/rad against the leg's ~7e-4 kg m^2 about the hip): rapier's
    // f32 arithmetic and nothing else (measured 1.4e-7 to 1.7e-7 on the
    // base, 2.0e-5 on the leg; bound 1e-4).
    for c in [0.0, 0.05, 0.5] {
        let e = errors(c, 1);
        assert!(e.iter().all(|&e| e < 1e-4), "c {c}: {e:?}");
    }
}

#[test]
fn over_four_substeps_the_mobility_is_within_five_percent() {
    // Rapier's substeps update the servos within the step, which the model
    // does not: measured 3e-5 without a servo, 4e-4 on the leg with a light
    // one and 0.34 % on the base, 2.6 % on the leg with the hexapod's damping
    // (1.0 % and 5.3 to 7.0 % while the test world kept rapier's default
    // joint damping of 0.1 N m s/rad). Bound 5 %, twice the largest.
    for c in [0.0, 0.05, 0.5] {
        let e = errors(c, 4);
        assert!(e.iter().all(|&e| e < 0.05), "c {c}: {e:?}");
    }
}

#[test]
fn rapiers_link_bodies_carry_the_velocity_of_the_last_substeps_start() {
    // At one substep a link body's velocity after the step is the one before
    // it (the wrench's effect is in `q'` only): why the coupling reads `q'`.
    let (mut world, base, leg) = world(0.0);
    world.integration_parameters.num_solver_iterations = 1;
    world.step();
    let m = world
        .multibody_joints
        .rigid_body_link(leg)
        .unwrap()
        .multibody;
    let ids = [base, leg].map(|b| world.multibody_joints.rigid_body_link(b).unwrap().id);
    let read = |world: &PhysicsWorld| [twist(world, base), twist(world, leg)];
    let (bodies_before, q_before) = (read(&world), twists(&world, m, &ids));
    world.bodies[leg].add_force(Vector::new(1.0, 0.0, -2.0), true);
    world.step();
    let (bodies_after, q_after) = (read(&world), twists(&world, m, &ids));
    for k in 0..2 {
        assert_eq!(bodies_after[k], bodies_before[k], "link {k}");
        assert!((q_after[k] - q_before[k]).norm() > 1e-4, "link {k}");
    }
}

#[test]
fn the_prediction_and_the_mobility_are_one_operator() {
    // The free motion's velocity change `(M + C)^-1 x` and the blocks
    // `J_i (M + C)^-1 J_j^T` come from the same factor by different solves:
    // `J_i (M + C)^-1 (J_j^T p)` must be `A_ij p`, here for the leg's impulse
    // seen at the base and at the leg, with the hexapod's servo damping.
    let (world, base, leg) = world(0.5);
    let (_, _, joints) = joint_space(&world, base, leg);
    let mobility = joints.among(&[0, 1]).unwrap();
    let p = Vector6::new(1.0, 0.0, -2.0, 0.05, 0.0, 0.0) * 1e-3;
    let dq = joints.velocity_change(&joints.jacobians_t[1] * p).unwrap();
    for k in 0..2 {
        let by_prediction = joints.jacobians_t[k].tr_mul(&dq);
        let by_blocks = mobility.block(k, 1) * p;
        // Two orders of the same f64 sums: 1e-12 of the response.
        let error = (Vector6::from_fn(|r, _| by_prediction[r]) - by_blocks).norm();
        assert!(error <= 1e-12 * by_blocks.norm(), "link {k}: {error}");
    }
}

#[test]
fn at_one_substep_the_servos_push_and_damping_are_rapiers_step() {
    // The hexapod's gains, the target 0.05 rad ahead and moving at 2 rad/s:
    // over a step rapier changes q' by (M + C)^-1 (push - C q'), from rest
    // and again once the leg moves (safety factor taken out).
    let (mut world, base, leg) = servo_world(0.05, 2.0, 20.0, 0.5, f32::MAX);
    world.integration_parameters.num_solver_iterations = 1;
    let link = world.multibody_joints.rigid_body_link(leg).unwrap();
    let m = link.multibody;
    let velocity = |world: &PhysicsWorld| generalised_velocity(world, m);
    for step in 0..3 {
        let (_, _, joints) = joint_space(&world, base, leg);
        let mb = world.multibody_joints.get_multibody(m).unwrap();
        let push = Servos::of(mb, &Step::new(&world.integration_parameters, Vector::ZERO)).push;
        let before = velocity(&world);
        let damping = nalgebra::DVector::<f64>::from_iterator(
            before.len(),
            before.iter().zip(&joints.servo).map(|(v, c)| v * c),
        );
        let predicted = joints.velocity_change(push - damping).unwrap() / joints.safety_factor();
        world.step();
        let change = velocity(&world) - before;
        // Measured 4.9e-4, 2.0e-3 and 5.6e-3 of the change (the hip's 0.83,
        // 0.43 and 0.19 rad/s each within 2.3e-4 rad/s): what is left is the
        // turning leg's Coriolis force, which the test leaves out (the plugin
        // takes it from the last step). Without the push the prediction
        // would miss the whole change.
        let error = (&change - &predicted).norm() / change.norm();
        let hip = change.len() - 1;
        eprintln!(
            "step {step}: error {error:.2e}, hip {:.6} against {:.6} rad/s",
            change[hip], predicted[hip]
        );
        assert!(change.norm() > 1e-3, "step {step}: the servo moved nothing");
        assert!(
            error < 1e-2,
            "step {step}: {error} ({change} against {predicted})"
        );
    }
}

#[test]
fn a_servo_at_its_force_limit_pushes_with_the_limit_and_does_not_damp() {
    // The target a radian ahead asks for 20 N m; the limit is 2 N m, then
    // 0 (a free joint). rapier's step changes q' by M^-1 times the limit's
    // impulse, which is the model's push with no damping.
    for limit in [2.0, 0.0] {
        let (mut world, base, leg) = servo_world(1.0, 0.0, 20.0, 0.5, limit);
        world.integration_parameters.num_solver_iterations = 1;
        let step = Step::new(&world.integration_parameters, Vector::ZERO);
        let m = world
            .multibody_joints
            .rigid_body_link(leg)
            .unwrap()
            .multibody;
        let mb = world.multibody_joints.get_multibody(m).unwrap();
        let servos = Servos::of(mb, &step);
        let hip = servos.push.len() - 1;
        assert_eq!(servos.push[hip], limit as f64 * step.dt, "limit {limit}");
        assert!(servos.damping.iter().all(|&d| d == 0.0), "limit {limit}");
        let (_, _, joints) = joint_space(&world, base, leg);
        let velocity = |world: &PhysicsWorld| generalised_velocity(world, m);
        let before = velocity(&world);
        let predicted =
            joints.velocity_change(servos.push.clone()).unwrap() / joints.safety_factor();
        world.step();
        let change = velocity(&world) - before;
        // What is left is the turning leg's Coriolis force (the world's
        // first step set it turning), as in the test above: measured 1.5e-4
        // of the change at 2 N m, 0 for the free joint. Bound 1e-3.
        let error = (&change - &predicted).norm();
        eprintln!(
            "limit {limit} N m: hip {:.6} against {:.6} rad/s",
            change[hip], predicted[hip]
        );
        assert!(
            error <= 1e-3 * change.norm(),
            "limit {limit}: {change} against {predicted}"
        );
    }
}
