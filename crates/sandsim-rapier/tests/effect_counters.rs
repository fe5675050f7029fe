//! A world that enables only `quasi_static` never evaluates inertial drag or a
//! tangential term; enabling them makes the plugin evaluate them.
mod common;

use common::*;
use rapier3d::prelude::Vector;
use sandsim_law::{Effect, Effects, MediumParams};
use sandsim_rapier::{GranularForces, PluginStats};

/// Runs the shared cylinder, 1 cm deep and moving obliquely down (so that its
/// leading facets slide along the grains), for 200 steps in a medium with
/// `effects`; returns the plugin's counters.
fn counters(effects: Effects) -> PluginStats {
    let (mut world, body, _) = cylinder_world(0.01, 1e-3);
    world.bodies[body].set_linvel(Vector::new(0.05, 0.0, -0.05), true);
    let medium = MediumParams {
        drag: 2.0,
        effects,
        ..MediumParams::default()
    }
    .validate()
    .unwrap();
    let mut sand = GranularForces::new(medium);
    let collider = world.colliders.iter().next().unwrap().0;
    sand.track(&world.colliders, collider, Some(RADIUS as f64 / 50.0))
        .unwrap();
    for _ in 0..200 {
        step(&mut world, &mut sand);
    }
    sand.stats()
}

#[test]
fn disabled_effects_are_never_evaluated() {
    let quasi = counters(Effects::quasi_static());
    eprintln!("quasi_static only: {quasi:?}");
    assert_eq!(quasi.steps, 200);
    assert_eq!(quasi.bodies_evaluated, 200);
    assert_eq!(quasi.law_evaluations, 200, "one evaluation per step");
    assert!(quasi.quasi_static_facets >= 200);
    assert_eq!(quasi.drag_evaluations, 0);
    assert_eq!(quasi.drag_facets, 0);
    assert_eq!(quasi.tangential_facets, 0);

    let all = counters(
        Effects::quasi_static()
            .with(Effect::InertialDrag)
            .with(Effect::TangentialFriction),
    );
    eprintln!("all effects: {all:?}");
    // The rest once per step; the drag at the start of the step for the
    // end-velocity estimate, then at the start, middle and end of the step
    // (more where the adaptive integration refines).
    assert_eq!(all.law_evaluations, 200 + all.drag_evaluations);
    assert!(all.drag_evaluations >= 800, "{all:?}");
    assert!(all.drag_facets > 0);
    assert!(all.tangential_facets > 0);
}
