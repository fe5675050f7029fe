//! The probe leg inserted into a rapier world (fixed base, free prismatic
//! joint) lets its foot fall into the sand, where it comes to rest carrying
//! its weight: the granular force read back on the foot equals m g.
mod common;

#[test]
fn the_foot_comes_to_rest_carrying_its_weight() {
    // Base 15 cm up: the foot frame starts 5 cm above the surface.
    let (mut world, mut sand, robot, handles) = common::probe_leg(0.15);
    assert_eq!(handles.feet.len(), 1);
    assert!(handles.joints.iter().all(|j| j.is_some()));
    let foot = handles.feet[0].body;
    for _ in 0..2000 {
        sand.apply(
            &mut world.bodies,
            &world.colliders,
            &world.integration_parameters,
            world.gravity,
        );
        world.step();
    }
    let rb = &world.bodies[foot];
    assert!(
        rb.linvel().length() < 1e-6,
        "still moving: {:?}",
        rb.linvel()
    );
    let lowest = rb.translation().z as f64
        - robot.feet[0].parts[0]
            .vertices
            .iter()
            .map(|p| -p.z)
            .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        lowest < 0.0,
        "the foot is in the sand (lowest point {lowest} m)"
    );
    let weight = rb.mass() as f64 * 9.81;
    let carried = sand.body_wrench(foot).unwrap().force.z;
    eprintln!("foot mass {} kg, lowest point {lowest:.5} m, granular force {carried:.6} N vs weight {weight:.6} N", rb.mass());
    assert!((rb.mass() - 0.05).abs() < 1e-6, "the URDF's inertial mass");
    // Held at rest, the medium cancels gravity exactly (f32 storage: 1e-6).
    assert!(
        (carried / weight - 1.0).abs() < 1e-5,
        "{carried} vs {weight}"
    );
}
