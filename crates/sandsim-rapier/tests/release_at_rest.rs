//! A flat cylinder released at the surface (h = 0) without drag sinks to
//! d = 2 m g / k (the exact solution of m z'' = m g - k z from rest), stops,
//! and then stays: |v| < 1e-6 m/s and drift < 1 um over 10 s of simulated time.
mod common;

use common::*;
use sandsim_exact::impact::LinearImpact;

/// Returns (final depth of the bottom face, largest |v| and largest drift over
/// the 10 s after it stopped).
fn release(dt: f32) -> (f64, f64, f64) {
    let (mut world, body, mut sand) = cylinder_world(0.0, dt);
    let mut stopped_at = None;
    let (mut max_speed, mut max_drift) = (0.0f64, 0.0f64);
    let steps = ((12.0 / dt) as usize).max(1);
    for n in 0..steps {
        step(&mut world, &mut sand);
        let v = world.bodies[body].linvel().length() as f64;
        match stopped_at {
            None if n > 10 && v < 1e-6 => stopped_at = Some((n, depth(&world, body))),
            Some((s, d)) if (n - s) as f32 * dt <= 10.0 => {
                max_speed = max_speed.max(v);
                max_drift = max_drift.max((depth(&world, body) - d).abs());
            }
            _ => {}
        }
    }
    let (_, d) = stopped_at.expect("the cylinder stops");
    (d, max_speed, max_drift)
}

#[test]
fn released_cylinder_sinks_to_twice_the_static_depth_and_rests() {
    let k = stiffness();
    let exact = LinearImpact::new(MASS as f64, G as f64, k, 0.0, 0.0)
        .unwrap()
        .depth()
        .unwrap();
    assert!((exact - 2.0 * MASS as f64 * G as f64 / k).abs() < 1e-12 * exact);
    for dt in [1e-4, 1e-3, 5e-3, 1e-2] {
        let (d, speed, drift) = release(dt);
        let err = (d / exact - 1.0).abs();
        eprintln!("dt {dt}: depth {d:.6} m vs {exact:.6} m (error {err:.2e}), max |v| at rest {speed:.1e} m/s, drift {drift:.1e} m");
        // The bound for h = 0; the 315-gon's area is 6.6e-5 small, the
        // rest is the stopping step of the time integration.
        assert!(err < 5e-3, "dt {dt}: error {err:e}");
        assert!(speed < 1e-6, "dt {dt}: moving at rest: {speed:e} m/s");
        assert!(drift < 1e-6, "dt {dt}: drift {drift:e} m");
    }
}
