//! Adaptive Gauss-Legendre quadrature and the time-to-stop integrals.

use std::sync::OnceLock;

// ---------------------------------------------------------------------------------------
// Quadrature
// ---------------------------------------------------------------------------------------

pub(super) const GL_N: usize = 16;

/// Gauss-Legendre nodes and weights on [-1, 1], computed once by Newton's method.
pub(super) fn gl_rule() -> &'static ([f64; GL_N], [f64; GL_N]) {
    static RULE: OnceLock<([f64; GL_N], [f64; GL_N])> = OnceLock::new();
    RULE.get_or_init(|| {
        let n = GL_N;
        let legendre = |t: f64| -> (f64, f64) {
            let (mut p0, mut p1) = (1.0, t);
            for j in 2..=n {
                let jf = j as f64;
                let p2 = ((2.0 * jf - 1.0) * t * p1 - (jf - 1.0) * p0) / jf;
                p0 = p1;
                p1 = p2;
            }
            let dp = n as f64 * (t * p1 - p0) / (t * t - 1.0);
            (p1, dp)
        };
        let mut xs = [0.0; GL_N];
        let mut ws = [0.0; GL_N];
        for i in 0..n / 2 {
            let mut t = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            for _ in 0..100 {
                let (p, dp) = legendre(t);
                let dt = p / dp;
                t -= dt;
                if dt.abs() < 1e-17 {
                    break;
                }
            }
            let (_, dp) = legendre(t);
            let w = 2.0 / ((1.0 - t * t) * dp * dp);
            xs[i] = -t;
            xs[n - 1 - i] = t;
            ws[i] = w;
            ws[n - 1 - i] = w;
        }
        (xs, ws)
    })
}

pub(super) fn gl_panel<F: FnMut(f64) -> f64>(f: &mut F, a: f64, b: f64) -> (f64, f64) {
    let (xs, ws) = gl_rule();
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let mut sum = 0.0;
    let mut l1 = 0.0;
    for (x, w) in xs.iter().zip(ws.iter()) {
        let v = w * f(c + h * x);
        sum += v;
        l1 += v.abs();
    }
    (sum * h, l1 * h)
}

/// Adaptive 16-point Gauss-Legendre quadrature of `f` on `[a, b]`.
///
/// A panel is accepted when its estimate and the sum over its two halves differ by at
/// most `rtol` times the panel's integral of `|f|`; the (more accurate) halves are kept.
/// At most `max_splits` panels are split, which bounds the work for pathological
/// (e.g. noisy or extremely multi-scale) integrands; the remaining panels are then
/// accepted as they are.
pub(super) fn integrate<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    rtol: f64,
    max_splits: usize,
) -> f64 {
    if a.is_nan() || b.is_nan() {
        return f64::NAN;
    }
    if b <= a {
        return 0.0;
    }
    const MAX_DEPTH: u32 = 50;
    let mut total = 0.0;
    let mut splits = 0usize;
    let (whole, _) = gl_panel(&mut f, a, b);
    let mut stack: Vec<(f64, f64, f64, u32)> = vec![(a, b, whole, 0)];
    while let Some((a, b, whole, depth)) = stack.pop() {
        if splits >= max_splits {
            total += whole;
            continue;
        }
        splits += 1;
        let m = 0.5 * (a + b);
        let (left, l1l) = gl_panel(&mut f, a, m);
        let (right, l1r) = gl_panel(&mut f, m, b);
        let both = left + right;
        let err = (both - whole).abs();
        if err <= rtol * (l1l + l1r) || depth >= MAX_DEPTH || !err.is_finite() {
            total += both;
        } else {
            stack.push((a, m, left, depth + 1));
            stack.push((m, b, right, depth + 1));
        }
    }
    total
}

/// Relative tolerance of the inner quadratures (speed squared of the sphere).
pub(super) const RTOL_INNER: f64 = 1e-14;
/// Relative tolerance of the time-to-stop quadratures (closed-form integrand).
pub(super) const RTOL_TIME: f64 = 1e-13;
/// Relative tolerance of the sphere's time quadratures, whose integrand carries the
/// ~1e-15 rounding noise of the inner quadratures.
pub(super) const RTOL_TIME_NESTED: f64 = 1e-13;
/// Work bounds (panel splits) of the quadratures.
pub(super) const SPLITS_INNER: usize = 200;
pub(super) const SPLITS_OUTER: usize = 2000;
/// Below this value of `max(|eps|, sqrt(q) v0)` the drag changes `d` and `T` by less than
/// one part in 1e20 and the exact `b = 0` formulas are used.
pub(super) const SMALL_DRAG: f64 = 1e-20;

/// Behaviour of `w` at one end of a time integral: `w ~ value + slope * s`, `s` the
/// distance from that end into the interval [m^2/s^2, m/s^2].
#[derive(Debug, Clone, Copy)]
pub(super) struct EndBehaviour {
    pub(super) value: f64,
    pub(super) slope: f64,
}

/// `integral_0^len dz / sqrt(w)` for `w > 0` inside, with `w(z, s)` given both the
/// distance `z` from the start and `s = len - z` from the end (each accurate).
///
/// Each half is integrated in `tau` with `x = tau (tau + 2c)`, `x` the distance from its
/// end and `c = sqrt(value/slope)`: then `w = (sqrt(value) + sqrt(slope) tau)^2 + O(x^2)`
/// and `dx/sqrt(w) = 2 (tau + c) dtau / sqrt(w)` is smooth, uniformly in `value >= 0`:
/// the exact `1/sqrt` singularity (`value = 0`) and the near-singularity of a small
/// `value` are both removed, so adaptive quadrature cannot miss them.
pub(super) fn time_integral<W: Fn(f64, f64) -> f64>(
    w: W,
    len: f64,
    start: EndBehaviour,
    end: EndBehaviour,
    rtol: f64,
) -> f64 {
    if len.is_nan() || len <= 0.0 {
        return 0.0;
    }
    let half = 0.5 * len;
    let part = |e: EndBehaviour, from_start: bool| -> f64 {
        let point = |x: f64| {
            if from_start {
                w(x, len - x)
            } else {
                w(len - x, x)
            }
        };
        let c = if e.slope > 0.0 && e.value >= 0.0 {
            (e.value / e.slope).sqrt()
        } else {
            f64::INFINITY
        };
        if c.is_finite() && c < 1e8 * half {
            let tau_max = half / (c + (c * c + half).sqrt());
            integrate(
                |tau| {
                    let x = tau * (tau + 2.0 * c);
                    let wv = point(x);
                    if wv > 0.0 {
                        2.0 * (tau + c) / wv.sqrt()
                    } else {
                        0.0
                    }
                },
                0.0,
                tau_max,
                rtol,
                SPLITS_OUTER,
            )
        } else {
            integrate(
                |x| {
                    let wv = point(x);
                    if wv > 0.0 { 1.0 / wv.sqrt() } else { 0.0 }
                },
                0.0,
                half,
                rtol,
                SPLITS_OUTER,
            )
        }
    };
    part(start, true) + part(end, false)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_rule_is_exact_for_degree_31() {
        let (xs, ws) = gl_rule();
        let sum: f64 = ws.iter().sum();
        assert!((sum - 2.0).abs() < 1e-15);
        // integral_{-1}^{1} x^30 = 2/31
        let s: f64 = xs.iter().zip(ws).map(|(x, w)| w * x.powi(30)).sum();
        assert!((s - 2.0 / 31.0).abs() < 1e-15);
    }
}
