//! Special functions of the closed forms: the series of E1, E2 and G, the
//! Lambert W function's principal branch, and the bracketed Newton solve of G.

use std::f64::consts::E;

// ---------------------------------------------------------------------------------------
// Special functions
// ---------------------------------------------------------------------------------------

/// `expm1(x)/x`, continuous at 0. `E1(x) = phi1(-x)`.
pub(super) fn phi1(x: f64) -> f64 {
    if x == 0.0 {
        1.0
    } else if x.abs() < 1e-5 {
        1.0 + x * (0.5 + x * (1.0 / 6.0 + x / 24.0))
    } else {
        x.exp_m1() / x
    }
}

/// `(expm1(x) - x)/x^2 = sum_{n>=0} x^n/(n+2)!`. `E2(x) = 2 phi2(-x)`.
pub(super) fn phi2(x: f64) -> f64 {
    if x.abs() < 1.0 {
        let mut term = 0.5_f64;
        let mut sum = 0.0_f64;
        let mut n = 2.0;
        for _ in 0..40 {
            sum += term;
            if term.abs() <= 1e-17 * sum.abs() {
                break;
            }
            n += 1.0;
            term *= x / n;
        }
        sum
    } else {
        (x.exp_m1() - x) / (x * x)
    }
}

/// `G(x) = 1 - (1 - x) e^x = sum_{n>=2} (n-1) x^n/n!` (non-negative for all `x`).
pub(super) fn g_fun(x: f64) -> f64 {
    if x.abs() < 1.0 {
        // x^2 sum_{n>=2} (n-1) x^{n-2}/n!
        let mut t = 0.5_f64; // x^{n-2}/n! at n = 2
        let mut sum = 0.0;
        let mut n = 2.0_f64;
        for _ in 0..40 {
            let term = (n - 1.0) * t;
            sum += term;
            if term.abs() <= 1e-17 * sum.abs() {
                break;
            }
            n += 1.0;
            t *= x / n;
        }
        x * x * sum
    } else {
        1.0 - (1.0 - x) * x.exp()
    }
}

/// Residual `ln(f_y(delta)/Q)` and its derivative, `f_y(delta) = G(delta) + y expm1(delta)`.
pub(super) fn gy_residual(delta: f64, y: f64, q: f64, ln_q: f64) -> (f64, f64) {
    if delta <= 1.0 {
        let f = g_fun(delta) + y * delta.exp_m1();
        let fp = (delta + y) * delta.exp();
        let phi = if q.is_finite() && q > 0.0 {
            (f / q).ln()
        } else {
            f.ln() - ln_q
        };
        (phi, fp / f)
    } else {
        // f = (1 - y) + (delta - 1 + y) e^delta = e^delta * rest
        let em = (-delta).exp();
        let rest = (delta - 1.0 + em) + y * (-(-delta).exp_m1());
        ((delta - ln_q) + rest.ln(), (delta + y) / rest)
    }
}

/// Root `delta >= 0` of `G(delta) + y (e^delta - 1) = Q` for `y >= 0`, `Q >= 0`.
///
/// `q` is `Q` (may be `+inf` when only `ln_q` is representable), `ln_q = ln Q`.
/// `ln f_y` is concave in `delta > 0`, so Newton on it converges monotonically once it is
/// left of the root; a bracket with bisection guards the first step.
pub(super) fn solve_gy(y: f64, q: f64, ln_q: f64) -> f64 {
    if q == 0.0 || ln_q == f64::NEG_INFINITY {
        return 0.0;
    }
    // Upper bounds: f_y >= y delta + delta^2/2, and f_y >= G >= ... gives 2 + ln Q for Q >= 1.
    let mut hi = f64::INFINITY;
    if q.is_finite() {
        let quad = if y == 0.0 {
            (2.0 * q).sqrt()
        } else {
            let disc = (y * y + 2.0 * q).sqrt();
            if disc.is_finite() {
                2.0 * q / (y + disc)
            } else {
                q / y
            }
        };
        if quad.is_finite() && quad > 0.0 {
            hi = quad;
        }
        if y > 0.0 {
            let lin = q / y;
            if lin > 0.0 && lin < hi {
                hi = lin;
            }
        }
    }
    if ln_q >= 0.0 {
        hi = hi.min(2.0 + ln_q);
    }
    if !(hi.is_finite() && hi > 0.0) {
        return f64::NAN;
    }
    let mut lo = 0.0_f64;
    let mut x = hi;
    for _ in 0..200 {
        let (phi, dphi) = gy_residual(x, y, q, ln_q);
        if phi == 0.0 {
            return x;
        }
        if phi > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let mut xn = x - phi / dphi;
        if !(xn > lo && xn < hi) {
            xn = 0.5 * (lo + hi);
        }
        if (xn - x).abs() <= 4.0 * f64::EPSILON * xn || hi - lo <= 4.0 * f64::EPSILON * hi {
            return xn;
        }
        x = xn;
    }
    x
}

/// Low part of Euler's number: `e = E + E_LO` to about 1e-32.
pub(super) const E_LO: f64 = 1.445_646_891_729_250_2e-16;

/// Principal branch `W0(x)` of the Lambert W function: the solution `w >= -1` of
/// `w e^w = x` for `x >= -1/e` (dimensionless).
///
/// Returns `None` for NaN and for `x < -1/e` (beyond a few ulps of rounding tolerance,
/// within which `-1` is returned). Full double precision: near the branch point the
/// quantity `1 + e x` is formed with a fused multiply-add and a two-part `e`, and `1 + W`
/// is solved for directly; elsewhere Halley's iteration on `w e^w - x` (or on
/// `w + ln w - ln x` for `x > e`, which cannot overflow). `W0(+inf) = +inf`.
pub fn lambert_w0(x: f64) -> Option<f64> {
    if x.is_nan() {
        return None;
    }
    if x == f64::INFINITY {
        return Some(f64::INFINITY);
    }
    if x == 0.0 {
        return Some(0.0);
    }
    let p = E.mul_add(x, 1.0) + E_LO * x; // 1 + e x
    if p < 0.0 {
        return if p > -4.0 * f64::EPSILON {
            Some(-1.0)
        } else {
            None
        };
    }
    if p < 0.25 {
        // omega = 1 + W solves G(omega) = p, omega in [0, 0.6]
        let omega = solve_gy(0.0, p, p.ln());
        return Some(omega - 1.0);
    }
    if x.abs() < 1e-5 {
        return Some(x * (1.0 + x * (-1.0 + x * (1.5 + x * (-8.0 / 3.0)))));
    }
    if x <= E {
        let l = x.ln_1p();
        let mut w = l * (1.0 - l.ln_1p() / (2.0 + l));
        for _ in 0..50 {
            let ew = w.exp();
            let f = w * ew - x;
            let wp1 = w + 1.0;
            let dw = f / (ew * wp1 - (w + 2.0) * f / (2.0 * wp1));
            w -= dw;
            if dw.abs() <= 4.0 * f64::EPSILON * w.abs() {
                break;
            }
        }
        Some(w)
    } else {
        let lx = x.ln();
        let ll = lx.ln();
        let mut w = lx - ll + ll / lx;
        for _ in 0..50 {
            let h = w + w.ln() - lx;
            let hp = 1.0 + 1.0 / w;
            let hpp = -1.0 / (w * w);
            let dw = h / (hp - h * hpp / (2.0 * hp));
            w -= dw;
            if dw.abs() <= 4.0 * f64::EPSILON * w.abs() {
                break;
            }
        }
        Some(w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_match_direct_forms() {
        for &x in &[0.9, 0.5, 0.1, -0.1, -0.5, -0.9] {
            let g_direct = 1.0 - (1.0 - x) * f64::exp(x);
            assert!((g_fun(x) - g_direct).abs() < 1e-15, "G({x})");
            let p2_direct = (f64::exp_m1(x) - x) / (x * x);
            assert!((phi2(x) - p2_direct).abs() < 1e-14, "phi2({x})");
        }
        // continuity at the switch |x| = 1
        assert!((g_fun(1.0 - 1e-15) - g_fun(1.0)).abs() < 1e-14);
        assert!((phi2(-1.0 + 1e-15) - phi2(-1.0)).abs() < 1e-14);
    }

    #[test]
    fn solve_gy_inverts() {
        for &y in &[0.0, 1e-6, 0.3, 5.0, 200.0] {
            for &q in &[1e-30, 1e-8, 0.01, 1.0, 30.0, 1e10, 1e200] {
                let d = solve_gy(y, q, f64::ln(q));
                let (phi, _) = gy_residual(d, y, q, q.ln());
                // phi is a difference of logarithms: rounding ~ eps (1 + |ln q|)
                assert!(
                    phi.abs() < 8.0 * f64::EPSILON * (1.0 + q.ln().abs()),
                    "y={y} q={q} d={d} phi={phi}"
                );
            }
        }
    }
}
