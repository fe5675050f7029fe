//! The exact impact of a sphere (cubic, then linear resistance, with each
//! drag model): against the reference ODE, smooth across full immersion, and
//! obeying the energy balance.

use sandsim_exact::impact::*;

use super::*;
use std::f64::consts::PI;

/// The paper's glass beads: K = alpha mu rho g (1 - U/Uc) with alpha = 35, mu = 0.40,
/// rho = 1480 kg/m^3 [N/m^3].
const K_PAPER: f64 = 35.0 * 0.40 * 1480.0 * 9.81;
const R_PAPER: f64 = 0.0127;
const RHO: f64 = 1480.0;
const C_DRAG: f64 = 2.0;

// ------------------------------------------------------------------------------------
// Sphere
// ------------------------------------------------------------------------------------

fn sphere_force(k: f64, r: f64, z: f64) -> f64 {
    if z <= r {
        k * PI * (r - z / 3.0) * z * z
    } else {
        k * PI * (z - r / 3.0) * r * r
    }
}

fn sphere_drag(drag: SphereDrag, r: f64, z: f64) -> f64 {
    match drag {
        SphereDrag::None => 0.0,
        SphereDrag::Constant(b) => b,
        SphereDrag::Element { c_rho } => {
            if z >= r {
                c_rho * PI * r * r / 2.0
            } else {
                c_rho * PI * r * r / 2.0 * (1.0 - (1.0 - z / r).powi(4))
            }
        }
    }
}

#[test]
fn sphere_matches_ode_all_drags() {
    let r = R_PAPER;
    let drags = [
        SphereDrag::None,
        SphereDrag::Constant(0.3),
        SphereDrag::Element {
            c_rho: C_DRAG * RHO,
        },
    ];
    let (mut before, mut after) = (0, 0);
    let (mut worst_d, mut worst_t) = (0.0_f64, 0.0_f64);
    for &m in &[0.002, 0.01, 0.07, 0.5] {
        for &drag in &drags {
            for &v0 in &[0.0, 0.5, 2.0, 5.0, 30.0] {
                let imp = SphereImpact::new(m, G, r, K_PAPER, drag, v0).unwrap();
                let out = imp.solve().unwrap();
                let ode = integrate_drop_ode(
                    m,
                    G,
                    |z| sphere_force(K_PAPER, r, z),
                    |z| sphere_drag(drag, r, z),
                    v0,
                    ODE_RTOL,
                )
                .unwrap();
                if out.depth < r {
                    before += 1;
                } else {
                    after += 1;
                }
                let (ed, et) = (rel(out.depth, ode.depth), rel(out.time, ode.time));
                worst_d = worst_d.max(ed);
                worst_t = worst_t.max(et);
                // same budget as the linear grid: reference ~1e-12, solver ~1e-14.
                assert!(ed < 1e-9, "depth m={m} {drag:?} v0={v0}: {ed:e}");
                assert!(et < 1e-8, "time m={m} {drag:?} v0={v0}: {et:e}");
                assert_eq!(imp.depth().unwrap(), out.depth);
                // w vanishes at the stop (inner quadratures at 1e-14 of the L1 scale)
                let w = imp.speed_squared(out.depth);
                let scale = v0 * v0
                    + 2.0 * G * out.depth
                    + 2.0 * sphere_force(K_PAPER, r, out.depth) / m * out.depth;
                assert!(w.abs() < 1e-12 * scale, "w(d) = {w:e}");
            }
        }
    }
    eprintln!(
        "sphere grid: {before} stops before R, {after} after; worst rel. error depth {worst_d:.2e}, time {worst_t:.2e}"
    );
    assert!(before >= 5 && after >= 5, "both regimes must be exercised");
}

#[test]
fn sphere_time_is_smooth_across_full_immersion() {
    // At the critical entry speed the sphere arrives at z = R with zero speed. The time
    // is split there into two segments whose sqrt(w(R)) terms must cancel; a missed
    // near-singularity would show up as a jump of order sqrt(w(R)).
    let r = R_PAPER;
    for &drag in &[
        SphereDrag::None,
        SphereDrag::Element {
            c_rho: C_DRAG * RHO,
        },
    ] {
        let m = 0.01;
        let make = |v0: f64| SphereImpact::new(m, G, r, K_PAPER, drag, v0).unwrap();
        let (mut lo, mut hi) = (0.0, 10.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if make(mid).speed_squared(r) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let mut times = Vec::new();
        for &f in &[-1e-6, -1e-9, -1e-12, 0.0, 1e-12, 1e-9, 1e-6] {
            let v0 = hi * (1.0 + f);
            let out = make(v0).solve().unwrap();
            let ode = integrate_drop_ode(
                m,
                G,
                |z| sphere_force(K_PAPER, r, z),
                |z| sphere_drag(drag, r, z),
                v0,
                ODE_RTOL,
            )
            .unwrap();
            // grid budgets (the solver is at ~1e-14 here)
            assert!(rel(out.depth, ode.depth) < 1e-9, "{drag:?} f={f}");
            assert!(rel(out.time, ode.time) < 1e-8, "{drag:?} f={f}");
            times.push(out.time);
        }
        // T is smooth in v0 with |dT/dv0| v0 / T < 1: a relative step of 1e-12 in v0
        // moves T by < 1e-12 (plus quadrature noise ~1e-14).
        for pair in times[2..5].windows(2) {
            assert!(rel(pair[0], pair[1]) < 1e-12, "{drag:?}: {pair:?}");
        }
    }
}

/// `integral_0^d F(z) dz` for the sphere [J].
fn sphere_work(k: f64, r: f64, d: f64) -> f64 {
    if d <= r {
        k * PI * (r * d.powi(3) / 3.0 - d.powi(4) / 12.0)
    } else {
        k * PI * r.powi(4) / 4.0 + k * PI * r * r * ((d * d - r * r) / 2.0 - r / 3.0 * (d - r))
    }
}

#[test]
fn sphere_without_drag_obeys_energy_balance() {
    let r = R_PAPER;
    for &m in &[0.002, 0.01, 0.07, 0.5, 3.0] {
        for &v0 in &[0.0, 0.5, 2.0, 5.0, 30.0] {
            // (1/2) m v0^2 + m g d = integral_0^d F, solved by bisection (the excess
            // work is negative before the stop and increasing after the equilibrium).
            let excess = |d: f64| sphere_work(K_PAPER, r, d) - m * G * d - 0.5 * m * v0 * v0;
            let mut hi = r;
            while excess(hi) < 0.0 {
                hi *= 2.0;
            }
            let mut lo = 0.0;
            if v0 == 0.0 {
                lo = hi * 1e-300; // skip the trivial root d = 0
                while excess(lo) >= 0.0 && lo < hi {
                    lo *= 2.0;
                }
            }
            for _ in 0..2000 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if excess(mid) < 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let d_energy = 0.5 * (lo + hi);
            let d = SphereImpact::new(m, G, r, K_PAPER, SphereDrag::None, v0)
                .unwrap()
                .depth()
                .unwrap();
            // The energy root is conditioned by the cancellation of the O(m g d) terms at the
            // root (~1e-15); the solver's inner quadrature is at 1e-14: 1e-12 is ample.
            assert!(rel(d, d_energy) < 1e-12, "m={m} v0={v0}: {d} vs {d_energy}");
        }
    }
}

#[test]
fn paper_numbers_table() {
    let r = R_PAPER;
    let k_cyl = K_PAPER * PI * r * r;
    let b_cyl = C_DRAG * RHO * PI * r * r;
    eprintln!("K = {K_PAPER:.1} N/m^3, R = {r} m");
    eprintln!(
        "{:<26} {:>6} {:>8} {:>12} {:>12} {:>9} {:>9}",
        "body", "h [m]", "v0 [m/s]", "d [m]", "T [s]", "rel d", "rel T"
    );
    for &h in &[0.0, 0.05, 0.2, 0.5] {
        let cyl = LinearImpact::from_drop_height(0.2, G, k_cyl, b_cyl, h).unwrap();
        let out = cyl.solve().unwrap();
        let ode = linear_ode(0.2, k_cyl, b_cyl, cyl.entry_speed());
        let (ed, et) = (rel(out.depth, ode.depth), rel(out.time, ode.time));
        eprintln!(
            "{:<26} {:>6} {:>8.4} {:>12.6e} {:>12.6e} {:>9.1e} {:>9.1e}",
            "cylinder m=0.2 kg",
            h,
            cyl.entry_speed(),
            out.depth,
            out.time,
            ed,
            et
        );
        // budgets as in the grids above
        assert!(ed < 1e-9 && et < 1e-8);

        let drag = SphereDrag::Element {
            c_rho: C_DRAG * RHO,
        };
        let sph = SphereImpact::from_drop_height(0.07, G, r, K_PAPER, drag, h).unwrap();
        let out = sph.solve().unwrap();
        let ode = integrate_drop_ode(
            0.07,
            G,
            |z| sphere_force(K_PAPER, r, z),
            |z| sphere_drag(drag, r, z),
            sph.entry_speed(),
            ODE_RTOL,
        )
        .unwrap();
        let (ed, et) = (rel(out.depth, ode.depth), rel(out.time, ode.time));
        eprintln!(
            "{:<26} {:>6} {:>8.4} {:>12.6e} {:>12.6e} {:>9.1e} {:>9.1e}",
            "sphere m=0.07 kg, C rho",
            h,
            sph.entry_speed(),
            out.depth,
            out.time,
            ed,
            et
        );
        assert!(ed < 1e-9 && et < 1e-8);
    }
}

// ------------------------------------------------------------------------------------
// Lambert W
// ------------------------------------------------------------------------------------

#[test]
fn lambert_w0_known_values() {
    let e = std::f64::consts::E;
    // reference values to 17 digits; tolerance: a couple of ulps
    let cases = [
        (1.0, 0.567_143_290_409_784),
        (e, 1.0),
        (10.0, 1.745_528_002_740_699_4),
        (-0.3, -0.489_402_227_180_214_9),
        (1e-3, 9.990_014_973_385_308e-4),
    ];
    for (x, w) in cases {
        let got = lambert_w0(x).unwrap();
        assert!(rel(got, w) < 4.0 * f64::EPSILON, "W({x}) = {got}, want {w}");
    }
    assert_eq!(lambert_w0(0.0), Some(0.0));
    assert_eq!(lambert_w0(-1.0 / e), Some(-1.0));
    assert_eq!(lambert_w0(-0.37), None);
    assert_eq!(lambert_w0(f64::NAN), None);
    assert_eq!(lambert_w0(f64::INFINITY), Some(f64::INFINITY));
    assert_eq!(lambert_w0(f64::NEG_INFINITY), None);
}

#[test]
fn lambert_w0_residuals() {
    let e = std::f64::consts::E;
    let mut xs: Vec<f64> = vec![
        -1.0 / e + 1e-15,
        -1.0 / e + 1e-10,
        -1.0 / e + 1e-5,
        -0.25,
        -0.1,
    ];
    xs.extend((-300..=300).map(|i| 10f64.powf(i as f64 * 0.5 + 0.013)));
    xs.extend((-40..=-2).map(|i| -10f64.powf(i as f64 * 0.4)));
    xs.push(f64::MAX);
    for x in xs {
        let w = lambert_w0(x).unwrap();
        assert!(w >= -1.0);
        if x.abs() < 1e10 {
            // w e^w = x: the rounding of w (relative eps) propagates with the factor
            // (1 + w), plus a few roundings in exp and the product.
            let res = (w * w.exp() - x).abs() / x.abs();
            assert!(
                res < 4.0 * f64::EPSILON * (2.0 + w.abs()),
                "x={x:e} w={w} res={res:e}"
            );
        } else {
            // log form, no overflow: w + ln w = ln x
            let res = (w + w.ln() - x.ln()).abs() / x.ln();
            assert!(res < 4.0 * f64::EPSILON, "x={x:e} w={w} res={res:e}");
        }
    }
    // monotone on a fine grid through the branch-point switch and the Halley region
    let mut prev = -1.0;
    for i in 1..=2000 {
        let x = -1.0 / e + i as f64 * 1e-3;
        let w = lambert_w0(x).unwrap();
        assert!(w > prev, "not increasing at x={x}");
        prev = w;
    }
    assert!(prev > 0.0);
}

// ------------------------------------------------------------------------------------
// Validation and robustness
// ------------------------------------------------------------------------------------

#[test]
fn constructors_reject_bad_parameters() {
    use ImpactError::*;
    assert!(matches!(
        LinearImpact::new(0.0, G, 1.0, 0.0, 0.0),
        Err(NonPositiveMass(_))
    ));
    assert!(matches!(
        LinearImpact::new(1.0, -1.0, 1.0, 0.0, 0.0),
        Err(NegativeGravity(_))
    ));
    assert!(matches!(
        LinearImpact::new(1.0, G, 0.0, 0.0, 0.0),
        Err(NonPositiveStiffness(_))
    ));
    assert!(matches!(
        LinearImpact::new(1.0, G, 1.0, -1e-9, 0.0),
        Err(NegativeDrag(_))
    ));
    assert!(matches!(
        LinearImpact::new(1.0, G, 1.0, 0.0, -1.0),
        Err(NegativeSpeed(_))
    ));
    assert!(matches!(
        LinearImpact::new(f64::NAN, G, 1.0, 0.0, 0.0),
        Err(NonFinite { name: "mass", .. })
    ));
    assert!(matches!(
        LinearImpact::new(1.0, G, f64::INFINITY, 0.0, 0.0),
        Err(NonFinite {
            name: "stiffness",
            ..
        })
    ));
    assert!(matches!(
        LinearImpact::from_drop_height(1.0, G, 1.0, 0.0, -0.1),
        Err(NegativeHeight(_))
    ));
    let none = SphereDrag::None;
    assert!(matches!(
        SphereImpact::new(1.0, G, 0.0, 1.0, none, 0.0),
        Err(NonPositiveRadius(_))
    ));
    assert!(matches!(
        SphereImpact::new(1.0, G, 0.01, -1.0, none, 0.0),
        Err(NonPositiveResistance(_))
    ));
    assert!(matches!(
        SphereImpact::new(1.0, G, 0.01, 1.0, SphereDrag::Element { c_rho: -1.0 }, 0.0),
        Err(NegativeDrag(_))
    ));
    assert!(matches!(
        SphereImpact::new(1.0, G, 0.01, 1.0, SphereDrag::Constant(f64::NAN), 0.0),
        Err(NonFinite { name: "drag", .. })
    ));
    assert!(matches!(
        integrate_drop_ode(1.0, G, |z| z, |_| 0.0, 0.0, 0.0),
        Err(InvalidTolerance(_))
    ));
    // a body that never stops (no resistance) is reported, not looped on forever
    assert!(matches!(
        integrate_drop_ode(1.0, G, |_| 0.0, |_| 0.0, 1.0, 1e-6),
        Err(OdeDidNotStop { .. }) | Err(OdeStepUnderflow { .. })
    ));
    // errors print their parameter
    let msg = LinearImpact::new(1.0, G, 1.0, 0.0, -2.0)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("v0"), "{msg}");
}

#[test]
fn degenerate_and_extreme_inputs_do_not_panic() {
    // at rest without gravity: nothing moves
    let out = LinearImpact::new(1.0, 0.0, 1.0, 1.0, 0.0)
        .unwrap()
        .solve()
        .unwrap();
    assert_eq!((out.depth, out.time), (0.0, 0.0));
    let out = SphereImpact::new(1.0, 0.0, 0.01, 1.0, SphereDrag::None, 0.0)
        .unwrap()
        .solve()
        .unwrap();
    assert_eq!((out.depth, out.time), (0.0, 0.0));
    // no gravity: quarter period for b = 0
    let out = LinearImpact::new(2.0, 0.0, 8.0, 0.0, 1.0)
        .unwrap()
        .solve()
        .unwrap();
    assert!(rel(out.depth, 0.5) < 1e-15 && rel(out.time, PI / 4.0) < 1e-15);
    let vals = [1e-300, 1e-30, 1e-3, 1.0, 1e3, 1e30, 1e300];
    for &m in &vals {
        for &k in &vals {
            for &b in &[0.0, 1e-300, 1e-30, 1.0, 1e30, 1e300] {
                for &v0 in &[0.0, 1e-300, 1.0, 1e300] {
                    if let Ok(imp) = LinearImpact::new(m, G, k, b, v0) {
                        if let Ok(out) = imp.solve() {
                            assert!(out.depth >= 0.0 && out.time >= 0.0);
                            assert!(out.depth.is_finite() && out.time.is_finite());
                        }
                    }
                }
            }
        }
    }
    for &m in &[1e-30, 1.0, 1e30] {
        for &k in &[1e-30, 1.0, 1e30] {
            for &v0 in &[0.0, 1.0, 1e30] {
                let imp = SphereImpact::new(m, G, 0.01, k, SphereDrag::Element { c_rho: 1e3 }, v0)
                    .unwrap();
                if let Ok(out) = imp.solve() {
                    assert!(out.depth >= 0.0 && out.time >= 0.0);
                }
            }
        }
    }
}
