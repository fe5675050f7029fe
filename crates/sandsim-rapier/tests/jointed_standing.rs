//! A body standing in the sand on jointed feet (one rapier multibody: a base on
//! four feet, each on a position-controlled prismatic joint) is held by the
//! medium with its whole weight once the plugin follows the feet's
//! constraints: the feet's granular forces add up to the weight, nothing sinks,
//! nothing chatters, at 1 ms and 2 ms. Judged on each foot alone (its own
//! mass, gravity only), the same robot sinks for ever.
mod common;

use std::f32::consts::{FRAC_PI_2, TAU};

use rapier3d::prelude::*;
use sandsim_law::Medium;
use sandsim_rapier::GranularForces;

const BASE_MASS: f32 = 2.0;
const FOOT_MASS: f32 = 0.1;
const FOOT_RADIUS: f32 = 0.02;
const FOOT_HALF_HEIGHT: f32 = 0.02;

struct Robot {
    world: PhysicsWorld,
    sand: GranularForces,
    base: RigidBodyHandle,
    feet: Vec<RigidBodyHandle>,
}

/// The robot with its feet' bottoms at the surface, at rest.
fn robot(dt: f32, follow: bool) -> Robot {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -common::G);
    world.integration_parameters.dt = dt;
    let base = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, 0.12))
            .can_sleep(false),
    );
    world.colliders.insert_with_parent(
        ColliderBuilder::cuboid(0.1, 0.1, 0.02).mass(BASE_MASS),
        base,
        &mut world.bodies,
    );
    let mut sand = GranularForces::new(Medium::default());
    let mut feet = Vec::new();
    for i in 0..4 {
        let a = i as f32 / 4.0 * TAU;
        let (x, y) = (0.08 * a.cos(), 0.08 * a.sin());
        let foot = world.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(x, y, FOOT_HALF_HEIGHT))
                .can_sleep(false),
        );
        let collider = world.colliders.insert_with_parent(
            ColliderBuilder::cylinder(FOOT_HALF_HEIGHT, FOOT_RADIUS)
                .rotation(Vector::new(FRAC_PI_2, 0.0, 0.0))
                .mass(FOOT_MASS)
                .collision_groups(InteractionGroups::none()),
            foot,
            &mut world.bodies,
        );
        // A stiff, damped position servo holding the foot 10 cm below the base.
        let leg = GenericJointBuilder::new(JointAxesMask::LOCKED_PRISMATIC_AXES)
            .local_axis1(Vector::Z)
            .local_axis2(Vector::Z)
            .local_anchor1(Vector::new(x, y, -0.1))
            .motor_model(JointAxis::LinX, MotorModel::ForceBased)
            .motor_position(JointAxis::LinX, 0.0, 2000.0, 50.0)
            .motor_max_force(JointAxis::LinX, 100.0)
            .build();
        world
            .multibody_joints
            .insert(base, foot, leg, true)
            .unwrap();
        sand.track(&world.colliders, collider, Some(0.002)).unwrap();
        if follow {
            assert!(sand.follow_constraints(foot));
        }
        feet.push(foot);
    }
    Robot {
        world,
        sand,
        base,
        feet,
    }
}

/// Steps for `seconds`; returns, per step, the base height (m) and the sum of
/// the feet's vertical granular forces (N).
fn run(r: &mut Robot, seconds: f32) -> Vec<(f64, f64)> {
    let steps = (seconds / r.world.integration_parameters.dt).round() as usize;
    (0..steps)
        .map(|_| {
            common::step(&mut r.world, &mut r.sand);
            let carried: f64 = r
                .feet
                .iter()
                .map(|&f| r.sand.body_wrench(f).unwrap().force.z)
                .sum();
            (r.world.bodies[r.base].translation().z as f64, carried)
        })
        .collect()
}

#[test]
fn following_the_constraints_the_feet_carry_the_robot() {
    let weight = ((BASE_MASS + 4.0 * FOOT_MASS) * common::G) as f64;
    for dt in [1e-3, 2e-3] {
        let mut r = robot(dt, true);
        run(&mut r, 2.0); // settle
        let held = run(&mut r, 1.0);
        let n = held.len() as f64;
        let mean = held.iter().map(|s| s.1).sum::<f64>() / n;
        let std = (held.iter().map(|s| (s.1 - mean).powi(2)).sum::<f64>() / n).sqrt();
        let sink = held[0].0 - held[held.len() - 1].0;
        eprintln!(
            "dt {dt}: feet carry {mean:.6} N of {weight:.6} N, std {std:.2e} N, base sank {sink:.2e} m in 1 s"
        );
        // f32 state and forces: 1e-5 of the weight.
        assert!((mean / weight - 1.0).abs() < 1e-5, "{mean} vs {weight}");
        assert!(std < 1e-5 * weight, "chatter: std {std} N");
        // Held at rest: rapier's state does not change at all.
        assert_eq!(sink, 0.0, "the base sank {sink} m");
        // Four feet under a rigid base share the load in a statically
        // indeterminate way (it depends on how they sank in): each carries some.
        for &f in &r.feet {
            let share = r.sand.body_wrench(f).unwrap().force.z;
            assert!(share > 0.1 * weight / 4.0, "a foot carries only {share} N");
        }
    }
}

#[test]
fn judged_on_its_own_mass_a_foot_lets_the_robot_sink() {
    let mut r = robot(1e-3, false);
    run(&mut r, 2.0);
    let later = run(&mut r, 1.0);
    let sink = later[0].0 - later[later.len() - 1].0;
    eprintln!("without following: the base sank {sink:.4} m in 1 s");
    // Each foot is held against its own weight only; the rest of the robot's
    // weight pushes it through at the yield force: it sinks centimetres per second.
    assert!(sink > 0.01, "{sink}");
}
