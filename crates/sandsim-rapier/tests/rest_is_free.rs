//! A body at rest in the sand costs (almost) nothing: while it is held the
//! drag is not evaluated (it cannot change a hold), and once rapier leaves its
//! pose and twist bit-identical the last wrench is applied again without
//! evaluating the law, which keeps it exactly where it is.
mod common;

use common::*;
use sandsim_law::{Effect, Effects, MediumParams};
use sandsim_rapier::GranularForces;

#[test]
fn resting_bodies_reuse_their_wrench_and_skip_the_drag() {
    for drag in [0.0, 2.0] {
        let (mut world, body, _) = cylinder_world(0.0, 1e-3);
        let medium = beads(0.0, drag);
        let mut sand = GranularForces::new(medium);
        let collider = world.bodies[body].colliders()[0];
        sand.track(&world.colliders, collider, Some(RADIUS as f64 / 50.0))
            .unwrap();
        // Released at the surface it stops within 0.2 s (exact: 0.139 s at C = 2).
        for _ in 0..300 {
            step(&mut world, &mut sand);
        }
        assert!(world.bodies[body].linvel().length() < 1e-6);
        let at_rest = depth(&world, body);
        let held = sand.body_wrench(body).unwrap();
        sand.reset_stats();
        for _ in 0..1000 {
            step(&mut world, &mut sand);
        }
        let s = sand.stats();
        eprintln!("C = {drag}: over 1000 steps at rest {s:?}");
        assert_eq!(s.bodies_evaluated + s.bodies_reused, 1000);
        // At most a few steps while rapier's f32 residuals die out.
        assert!(s.bodies_reused >= 990, "{s:?}");
        assert_eq!(s.drag_evaluations, 0, "drag evaluated on a held body");
        assert_eq!(s.law_evaluations, s.bodies_evaluated);
        // Nothing moved, and the medium still carries the weight exactly as before.
        assert_eq!(depth(&world, body), at_rest);
        assert_eq!(sand.body_wrench(body).unwrap(), held);
        let weight = MASS as f64 * G as f64;
        // The hold cancels g dt in f64; rapier's f32 gravity differs by an ulp.
        assert!((held.force.z / weight - 1.0).abs() < 1e-6, "{held:?}");
    }
}

#[test]
fn a_held_body_is_not_charged_for_the_drag() {
    // At rest 4 cm deep the yield k z = 4.1 N exceeds the weight 1.96 N.
    let (mut world, body, _) = cylinder_world(0.04, 1e-3);
    let medium = MediumParams {
        drag: 2.0,
        effects: Effects::quasi_static().with(Effect::InertialDrag),
        ..MediumParams::default()
    }
    .validate()
    .unwrap();
    let mut sand = GranularForces::new(medium);
    let collider = world.bodies[body].colliders()[0];
    sand.track(&world.colliders, collider, Some(RADIUS as f64 / 50.0))
        .unwrap();
    step(&mut world, &mut sand);
    let s = sand.stats();
    // Evaluated once (new state), held by the quasi-static term alone.
    assert_eq!(
        (s.bodies_evaluated, s.law_evaluations, s.drag_evaluations),
        (1, 1, 0),
        "{s:?}"
    );
    assert!(world.bodies[body].linvel().length() < 1e-6);
}
