//! A body placed at rest where the yield force exceeds its weight does not
//! move; one placed where it does not sinks and stops where energy balance
//! says (m g (d - z0) = k (d^2 - z0^2)/2, so d = 2 m g / k - z0), then rests.
mod common;

use common::*;

/// Places the cylinder's bottom face at `depth` below the surface, at rest, and
/// runs 2 s at 1 ms. Returns the final depth.
fn settle(depth: f32) -> f64 {
    let (mut world, body, mut sand) = cylinder_world(depth, 1e-3);
    for _ in 0..2000 {
        step(&mut world, &mut sand);
    }
    let rb = &world.bodies[body];
    assert!(
        rb.linvel().length() < 1e-6 && rb.angvel().length() < 1e-6,
        "still moving: {:?}",
        rb.linvel()
    );
    common::depth(&world, body)
}

#[test]
fn yield_above_the_load_holds_and_below_it_sinks_to_the_energy_balance() {
    let k = stiffness();
    let balance = MASS as f64 * G as f64 / k; // 19 mm: yield equals weight
                                              // Deeper than the balance: held exactly where it was placed (f32 positions).
    for depth in [0.025f32, 0.03, 0.06] {
        let d = settle(depth);
        assert!(
            (d - depth as f64).abs() < 1e-7,
            "placed at {depth}, moved to {d}"
        );
    }
    // Shallower: sinks, overshoots the balance and stops at 2 m g / k - z0.
    for depth in [0.0f32, 0.005, 0.015] {
        let d = settle(depth);
        let exact = 2.0 * balance - depth as f64;
        // Second-order time integration at 1 ms plus the 315-gon's 6.6e-5 area error.
        assert!(
            (d / exact - 1.0).abs() < 1e-3,
            "placed at {depth}: stopped at {d}, exact {exact}"
        );
    }
}
