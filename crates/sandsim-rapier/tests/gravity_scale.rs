//! The plugin predicts the free motion with the gravity rapier actually
//! applies (times the body's gravity scale): a weightless body at rest in the
//! sand is not pushed out, and a body with half the gravity rests at the depth
//! where the yield carries half its weight.
mod common;

use common::*;

#[test]
fn weightless_body_at_rest_stays_put() {
    let (mut world, body, mut sand) = cylinder_world(0.02, 1e-3);
    world.bodies[body].set_gravity_scale(0.0, true);
    let start = depth(&world, body);
    for _ in 0..1000 {
        step(&mut world, &mut sand);
    }
    // Nothing moves it: no gravity, and the medium never pushes a body out.
    assert_eq!(depth(&world, body), start);
    assert_eq!(sand.body_wrench(body).unwrap().force.norm(), 0.0);
}

#[test]
fn half_gravity_release_sinks_to_twice_its_reduced_balance() {
    let (mut world, body, mut sand) = cylinder_world(0.0, 1e-3);
    world.bodies[body].set_gravity_scale(0.5, true);
    for _ in 0..2000 {
        step(&mut world, &mut sand);
    }
    let d = depth(&world, body);
    // h = 0 release under g/2: d = 2 m (g/2) / k.
    let exact = MASS as f64 * G as f64 / stiffness();
    let err = (d / exact - 1.0).abs();
    eprintln!("gravity scale 0.5: depth {d:.6} m vs {exact:.6} m ({err:.1e})");
    // The release test's bound at 1 ms (measured 9.8e-5 at full gravity).
    assert!(err < 5e-3, "{err:e}");
    assert!(world.bodies[body].linvel().length() < 1e-6);
}
