//! The exact impact of a flat punch (`F = k z`, constant drag `b`): the
//! closed form against exact special cases, an independent stable evaluation
//! of `w(z)`, Lambert W, and the reference ODE over a grid of parameters.

use sandsim_exact::impact::*;

use super::*;
use std::f64::consts::PI;

/// Exact harmonic-oscillator stop for b = 0: z - z_eq = A sin(Omega t - alpha) with
/// z_eq = m g/k, Omega = sqrt(k/m), tan(alpha) = g sqrt(m/k)/v0; v = 0 when
/// Omega t - alpha = pi/2.
fn harmonic(m: f64, k: f64, v0: f64) -> (f64, f64) {
    let tau = (m / k).sqrt();
    let d = (m * G + (m * m * G * G + m * k * v0 * v0).sqrt()) / k;
    let t = if v0 == 0.0 {
        PI * tau // half a period: from rest at -A to rest at +A
    } else {
        tau * (PI / 2.0 + (G * tau / v0).atan())
    };
    (d, t)
}

const MASSES: [f64; 4] = [0.01, 0.07, 0.2, 5.0];
const STIFFNESSES: [f64; 3] = [10.0, 1e3, 1e5];
const DRAGS: [f64; 7] = [0.0, 1e-12, 1e-8, 1e-4, 1e-2, 1.0, 10.0];
const SPEEDS: [f64; 6] = [0.0, 0.1, 1.0, 3.0, 30.0, 100.0];

#[test]
fn no_drag_from_rest_stops_at_twice_static_depth() {
    for &m in &MASSES {
        for &k in &STIFFNESSES {
            let out = LinearImpact::new(m, G, k, 0.0, 0.0)
                .unwrap()
                .solve()
                .unwrap();
            // d = (m g + sqrt((m g)^2))/k: a handful of correctly rounded operations.
            assert!(rel(out.depth, 2.0 * m * G / k) < 4.0 * f64::EPSILON);
            // T = pi sqrt(m/k) (half a period; pi/2 sqrt(m/k) is the quarter period, which
            // applies for v0 -> infinity or g = 0): a few roundings in sqrt, atan2, products.
            assert!(rel(out.time, PI * (m / k).sqrt()) < 8.0 * f64::EPSILON);
        }
    }
}

#[test]
fn no_drag_matches_harmonic_oscillator() {
    let mut worst_ode = 0.0_f64;
    for &m in &MASSES {
        for &k in &STIFFNESSES {
            for &v0 in &SPEEDS {
                let (d, t) = harmonic(m, k, v0);
                let out = LinearImpact::new(m, G, k, 0.0, v0)
                    .unwrap()
                    .solve()
                    .unwrap();
                // closed forms on both sides; only rounding differs (atan vs atan2 etc.)
                assert!(rel(out.depth, d) < 1e-15, "m={m} k={k} v0={v0}");
                assert!(rel(out.time, t) < 1e-14, "m={m} k={k} v0={v0}");
                let ode = linear_ode(m, k, 0.0, v0);
                worst_ode = worst_ode.max(rel(ode.depth, d)).max(rel(ode.time, t));
            }
        }
    }
    eprintln!("harmonic: worst relative error of the ODE reference = {worst_ode:.2e}");
    // This calibrates the reference: it must be far below the 1e-9 used in the grids.
    assert!(worst_ode < 1e-10, "{worst_ode:e}");
}

/// Independent evaluation of the stable form of the speed squared.
fn stable_w(m: f64, k: f64, b: f64, v0: f64, z: f64) -> f64 {
    let x = 2.0 * b / m * z;
    let e1 = if x.abs() < 1e-8 {
        1.0 - x / 2.0
    } else {
        -(-x).exp_m1() / x
    };
    let e2 = if x.abs() < 0.5 {
        // 2 sum_{n>=0} (-x)^n/(n+2)!
        let (mut term, mut sum) = (1.0, 0.0);
        for n in 0..30 {
            sum += term;
            term *= -x / (n as f64 + 3.0);
        }
        sum
    } else {
        2.0 * ((-x).exp() - 1.0 + x) / (x * x)
    };
    v0 * v0 * (-x).exp() + 2.0 * G * z * e1 - k / m * z * z * e2
}

#[test]
fn speed_squared_vanishes_at_the_depth_and_not_before() {
    for &m in &MASSES {
        for &k in &STIFFNESSES {
            for &b in &DRAGS {
                for &v0 in &SPEEDS {
                    let imp = LinearImpact::new(m, G, k, b, v0).unwrap();
                    let d = imp.depth().unwrap();
                    // scale of the terms that cancel in w(d) = 0
                    let scale = v0 * v0 + 2.0 * G * d + k / m * d * d;
                    let w = stable_w(m, k, b, v0, d);
                    // cancellation of O(scale) terms: rounding ~ a few eps * scale
                    assert!(w.abs() < 1e-14 * scale, "m={m} k={k} b={b} v0={v0} w={w:e}");
                    // the first zero: positive just before, negative just after
                    assert!(stable_w(m, k, b, v0, d * (1.0 - 1e-6)) > 0.0);
                    assert!(stable_w(m, k, b, v0, d * (1.0 + 1e-6)) < 0.0);
                    assert!(stable_w(m, k, b, v0, 0.5 * d) > 0.0);
                    // the public w agrees with the independent one at mid-depth
                    let mid = imp.speed_squared(0.5 * d);
                    assert!((mid - stable_w(m, k, b, v0, 0.5 * d)).abs() < 1e-13 * scale);
                    assert_eq!(imp.speed_squared(0.0), v0 * v0);
                }
            }
        }
    }
}

#[test]
fn omega_formulation_equals_one_plus_lambert_w0() {
    // Away from the branch point (b not tiny) 1 + W0(x) is well conditioned.
    for &m in &MASSES {
        for &k in &STIFFNESSES {
            for &b in &[1e-2, 1.0, 10.0] {
                for &v0 in &SPEEDS {
                    let eps = 2.0 * G * b / k;
                    let q = 2.0 * b * b / (m * k);
                    // x = -q (a - v0^2) e^{-q a} with q a = 1 + eps
                    let x = -(1.0 + eps - q * v0 * v0) * (-1.0 - eps).exp();
                    let w = lambert_w0(x).unwrap();
                    let omega = 1.0 + w;
                    let d_lw = m * G / k + m / (2.0 * b) * omega;
                    let d = LinearImpact::new(m, G, k, b, v0).unwrap().depth().unwrap();
                    // x carries a few ulps of rounding, which 1 + W0 amplifies near the
                    // branch point: d(1 + W)/dx ~ 1/(x omega), so the omega part of d
                    // gets a relative error ~ eps/omega^2 (this is exactly the
                    // cancellation the P-formulation avoids).
                    let tol = 16.0 * f64::EPSILON * (1.0 + 1.0 / (omega * omega));
                    assert!(rel(d_lw, d) < tol, "m={m} k={k} b={b} v0={v0}");
                }
            }
        }
    }
}

#[test]
fn linear_closed_form_matches_ode_grid() {
    let (mut worst_d, mut worst_t) = (0.0_f64, 0.0_f64);
    for &m in &MASSES {
        for &k in &STIFFNESSES {
            for &b in &DRAGS {
                for &v0 in &SPEEDS {
                    let out = LinearImpact::new(m, G, k, b, v0).unwrap().solve().unwrap();
                    let ode = linear_ode(m, k, b, v0);
                    let (ed, et) = (rel(out.depth, ode.depth), rel(out.time, ode.time));
                    worst_d = worst_d.max(ed);
                    worst_t = worst_t.max(et);
                    // 1e-9: the reference's own global error is < 1e-12 (see ODE_RTOL);
                    // the closed form is at ~1e-16 (checked offline against 90-digit
                    // arithmetic).
                    assert!(ed < 1e-9, "depth m={m} k={k} b={b} v0={v0}: {ed:e}");
                    // time: the stop instant is located to ~1e-12; 1e-8 as asked.
                    assert!(et < 1e-8, "time m={m} k={k} b={b} v0={v0}: {et:e}");
                }
            }
        }
    }
    eprintln!("linear grid: worst rel. error depth {worst_d:.2e}, time {worst_t:.2e}");
}

#[test]
fn drag_to_zero_is_continuous_and_smooth() {
    for &m in &MASSES {
        for &k in &STIFFNESSES {
            for &v0 in &SPEEDS {
                let at = |b: f64| LinearImpact::new(m, G, k, b, v0).unwrap().solve().unwrap();
                let zero = at(0.0);
                let tiny = at(1e-12);
                // The drag changes d and T at first order in the dimensionless drag
                // beta d = 2 b d/m (it is ~1e-12 d'(0) in absolute terms): the relative
                // change is bounded by beta d, and below 1e-10 whenever beta d is.
                let beta_d = 2.0 * 1e-12 * zero.depth / m;
                let bound = beta_d.max(1e-10);
                assert!(rel(tiny.depth, zero.depth) < bound, "m={m} k={k} v0={v0}");
                assert!(rel(tiny.time, zero.time) < bound, "m={m} k={k} v0={v0}");
                // Smoothness: the finite-difference slope (d(b) - d(0))/b at b = 1e-12
                // equals the one at b = 1e-8 up to O(b d/m) <= 1e-5 curvature terms and the
                // rounding of d, amplified by 1/b: 4 eps d/1e-12.
                let slope = |b: f64| (at(b).depth - zero.depth) / b;
                let (s12, s8) = (slope(1e-12), slope(1e-8));
                let noise = 4.0 * f64::EPSILON * zero.depth / 1e-12;
                assert!(
                    (s12 - s8).abs() < 1e-4 * s8.abs() + noise,
                    "m={m} k={k} v0={v0}: {s12} {s8}"
                );
                // more drag, shallower stop
                assert!(s8 < 0.0 && at(1e-4).depth < zero.depth);
            }
        }
    }
}

#[test]
fn tiny_entry_speed_is_resolved() {
    // A small v0 > 0 makes 1/sqrt(w) nearly singular at entry (width ~ v0^2/g); the time
    // quadrature must resolve it, not step over it.
    for &v0 in &[1e-4, 1e-7, 1e-10] {
        for &(m, k) in &[(0.07, 1e3), (5.0, 10.0)] {
            // b = 1e-12 takes the quadrature path; the b = 0 harmonic time is within
            // beta d ~ 1e-11 of it (see the continuity test).
            let out = LinearImpact::new(m, G, k, 1e-12, v0)
                .unwrap()
                .solve()
                .unwrap();
            let (d, t) = harmonic(m, k, v0);
            assert!(
                rel(out.depth, d) < 1e-10 && rel(out.time, t) < 1e-10,
                "v0={v0}"
            );
            let out = LinearImpact::new(m, G, k, 0.05, v0)
                .unwrap()
                .solve()
                .unwrap();
            let ode = linear_ode(m, k, 0.05, v0);
            // budgets as in the grid
            assert!(rel(out.depth, ode.depth) < 1e-9 && rel(out.time, ode.time) < 1e-8);
        }
    }
}

#[test]
fn drop_height_constructor() {
    let a = LinearImpact::from_drop_height(0.2, G, 100.0, 1.0, 0.2).unwrap();
    let b = LinearImpact::new(0.2, G, 100.0, 1.0, (2.0 * G * 0.2_f64).sqrt()).unwrap();
    assert_eq!(a, b);
    assert_eq!(drop_speed(G, 0.0).unwrap(), 0.0);
}
