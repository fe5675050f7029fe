//! Vertical impact of a rigid body into a granular bed: final depth and time to stop.
//!
//! # Model
//!
//! A body of mass `m` \[kg\] enters a granular bed vertically. `z >= 0` \[m\] is the depth of
//! its lowest point below the free surface (down positive) and `v = dz/dt >= 0` \[m/s\].
//! While it moves,
//!
//! `m dv/dt = m g - F(z) - b(z) v^2`,
//!
//! with the depth-dependent quasi-static resistance `F(z)` \[N\] and the inertial drag
//! coefficient `b(z)` \[kg/m\]. The body enters at `z = 0` with speed `v0 >= 0`
//! (`v0 = sqrt(2 g h)` after a drop from height `h`, see [`drop_speed`]). It stops at the
//! final depth `d`, the first depth where `v = 0`; afterwards static friction in the
//! grains holds it. `T` \[s\] is the time from entry to stop.
//!
//! With `w = v^2` \[m^2/s^2\] and `dz` as the independent variable the equation is linear:
//!
//! `(m/2) w'(z) + b(z) w = m g - F(z)`,  `w(0) = v0^2`,  `d = min { z > 0 : w(z) = 0 }`,
//!
//! and `T = integral_0^d dz / sqrt(w(z))`.
//!
//! # Case 1: flat punch, `F = k z`, constant `b` ([`LinearImpact`])
//!
//! With `beta = 2 b / m` \[1/m\],
//!
//! `w(z) = v0^2 e^{-beta z} + 2 g z E1(beta z) - (k/m) z^2 E2(beta z)`,
//! `E1(x) = (1 - e^{-x})/x`, `E2(x) = 2 (e^{-x} - 1 + x)/x^2`,
//!
//! which is free of cancellation as `b -> 0` (`E1, E2 -> 1`). Setting `w(d) = 0` gives a
//! Lambert equation whose physical root is on the principal branch:
//!
//! `d = m g/k + (m/(2b)) omega`,  `omega = 1 + W0(x)`,  `x = -q (a - v0^2) e^{-q a}`,
//!
//! with `a = (2 g + k/b) m/(2b)`, `q = 2 b^2/(m k)`. As `b -> 0`, `x -> -1/e` and
//! `1 + W0(x)` cancels catastrophically, so `omega` is computed from
//! `P = 1 + e x = [1 - (1 + eps) e^{-eps}] + q v0^2 e^{-eps}` (`eps = 2 g b/k`, the
//! bracket by its series for small `|eps|`) as the root `omega >= 0` of
//!
//! `G(omega) = 1 - (1 - omega) e^{omega} = P`,  `G'(omega) = omega e^{omega}`.
//!
//! Since `m g/k = eps/beta`, `d = (eps + omega)/beta`: a sum of non-negative terms for
//! `g >= 0`. For a negative (effective) gravity, `eps < 0`, write `omega = -eps + delta`;
//! then `d = delta/beta` exactly and `delta >= 0` solves, without cancellation or overflow,
//!
//! `G(delta) + (-eps) (e^{delta} - 1) = q v0^2`.
//!
//! Both equations are solved by a bracketed Newton iteration on the logarithm of the left
//! side, which is concave (so Newton converges monotonically) and well conditioned.
//! For `b = 0`: `d = (m g + sqrt(m^2 g^2 + m k v0^2))/k` and, the motion being harmonic,
//! `T = sqrt(m/k) (pi/2 + atan2(g sqrt(m/k), v0))` (`= pi sqrt(m/k)` for `v0 = 0`, a half
//! period).
//!
//! # Time to stop
//!
//! `T = integral_0^d dz/sqrt(w)` has an inverse-square-root singularity at `d`
//! (`w(d) = 0`), another at `0` when `v0 = 0`, and a near-singularity when `v0` (or, for
//! the sphere, `w(R)`) is small but positive. Each half of the interval is integrated in
//! `tau` with `x = tau (tau + 2c)`, `x` the distance from the end and
//! `c = sqrt(w_end/w'_end)`, which makes the integrand smooth uniformly in `w_end >= 0`
//! (for `w_end = 0` it is the usual `x = tau^2`), by adaptive 16-point Gauss-Legendre
//! quadrature. Near `d` the speed squared is evaluated in the cancellation-free backward
//! form `w = (2k/m) s [D E1(-beta s) - s E2(-beta s)/2]`, `s = d - z`, `D = d - m g/k`.
//! Internally everything is per unit mass (`k/m`, `b/m`) so that products like `m k`
//! cannot overflow.
//!
//! # Case 2: sphere of radius `R` ([`SphereImpact`])
//!
//! `F(z) = K pi (R - z/3) z^2` for `z <= R` and `F(z) = K pi (z - R/3) R^2` beyond, with
//! `K = alpha mu rho g (1 - U/Uc)` \[N/m^3\]. The drag is [`SphereDrag`]. On `[0, R]`,
//!
//! `w(z) = v0^2 e^{-B(z)} + integral_0^z (2 g - 2 F(s)/m) e^{B(s) - B(z)} ds`,
//! `B(z) = integral_0^z 2 b(s)/m ds` (a polynomial, integrated exactly),
//!
//! evaluated by adaptive Gauss-Legendre quadrature in `t = z - s` (with the exponent
//! `B(z - t) - B(z)` from its exact Taylor polynomial in `t`, so that a strong drag does
//! not cancel). If `w(R) <= 0` the stop lies in `(0, R]` and is found by a bracketed
//! Newton/bisection iteration (`w' = 2 g - 2 F/m - 2 b w/m`); near it `w` is evaluated
//! backward from the stop, `w(z) = integral_z^d (2 F(s)/m - 2 g) e^{B(s) - B(z)} ds`.
//! Otherwise the motion continues with `F` linear and `b` constant, which is Case 1 in
//! `z' = z - R` with stiffness `K pi R^2`, entry speed `sqrt(w(R))` and effective gravity
//! `g' = g - (2/3) K pi R^3/m` (possibly negative; then the `delta` form above applies).
//!
//! # Reference integrator
//!
//! [`integrate_drop_ode`] integrates the equation of motion in time with an adaptive
//! Dormand-Prince 5(4) scheme and locates the stop by re-stepping from the last accepted
//! state; it is an independent check of the closed forms.
//!
//! # Accuracy
//!
//! Depths are accurate to a few ulps (checked against 90-digit arithmetic), times to
//! about 1e-15 for Case 1 and 1e-14 for the sphere. The reference integrator at
//! `rtol = 1e-13` agrees to ~1e-12.
//!
//! # Example
//!
//! ```
//! use sandsim_law::impact::{LinearImpact, SphereDrag, SphereImpact};
//!
//! let k_res = 35.0 * 0.40 * 1480.0 * 9.81; // K \[N/m^3\]
//! let r = 0.0127; // \[m\]
//! let drag = SphereDrag::Element { c_rho: 2.0 * 1480.0 };
//! let sphere = SphereImpact::from_drop_height(0.07, 9.81, r, k_res, drag, 0.2)?;
//! let out = sphere.solve()?;
//! assert!(out.depth > r && out.time > 0.0);
//!
//! // flat punch without drag from rest: d = 2 m g / k
//! let punch = LinearImpact::new(0.2, 9.81, 100.0, 0.0, 0.0)?;
//! assert!((punch.depth()? - 2.0 * 0.2 * 9.81 / 100.0).abs() < 1e-15);
//! # Ok::<(), sandsim_law::impact::ImpactError>(())
//! ```

use std::f64::consts::{E, FRAC_PI_2};
use std::sync::OnceLock;

/// Errors from parameter validation and from the numerical solvers.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ImpactError {
    /// A parameter is NaN or infinite.
    #[error("parameter `{name}` must be finite, got {value}")]
    NonFinite {
        /// Name of the offending parameter.
        name: &'static str,
        /// The value given (SI units of that parameter).
        value: f64,
    },
    /// The mass must be strictly positive \[kg\].
    #[error("mass must be > 0 kg, got {0}")]
    NonPositiveMass(f64),
    /// The stiffness `k` of the linear resistance `F = k z` must be strictly positive \[N/m\].
    #[error("stiffness k must be > 0 N/m, got {0}")]
    NonPositiveStiffness(f64),
    /// The resistance coefficient `K` of the sphere must be strictly positive \[N/m^3\].
    #[error("resistance coefficient K must be > 0 N/m^3, got {0}")]
    NonPositiveResistance(f64),
    /// The sphere radius must be strictly positive \[m\].
    #[error("radius must be > 0 m, got {0}")]
    NonPositiveRadius(f64),
    /// A drag coefficient (`b` \[kg/m\] or `C rho` \[kg/m^3\]) must be non-negative.
    #[error("drag coefficient must be >= 0, got {0}")]
    NegativeDrag(f64),
    /// The entry speed must be non-negative \[m/s\].
    #[error("entry speed v0 must be >= 0 m/s, got {0}")]
    NegativeSpeed(f64),
    /// The drop height must be non-negative \[m\].
    #[error("drop height must be >= 0 m, got {0}")]
    NegativeHeight(f64),
    /// The gravitational acceleration must be non-negative \[m/s^2\].
    #[error("gravity must be >= 0 m/s^2, got {0}")]
    NegativeGravity(f64),
    /// The relative tolerance of the ODE integrator must lie in (0, 1) \[-\].
    #[error("relative tolerance must be in (0, 1), got {0}")]
    InvalidTolerance(f64),
    /// A user-supplied force or drag function returned a non-finite value at entry.
    #[error("`{what}` is not finite at entry (z = 0)")]
    NonFiniteModel {
        /// Which function (`force` or `drag`).
        what: &'static str,
    },
    /// The ODE integrator took its maximum number of steps without the body stopping.
    #[error("the body did not stop within {steps} steps (t = {time} s)")]
    OdeDidNotStop {
        /// Number of steps taken.
        steps: usize,
        /// Simulated time reached \[s\].
        time: f64,
    },
    /// The ODE step size collapsed (non-finite or too stiff right-hand side).
    #[error("ODE step size underflow at t = {time} s")]
    OdeStepUnderflow {
        /// Simulated time reached \[s\].
        time: f64,
    },
    /// An intermediate or final quantity is outside the range of `f64`.
    #[error("`{quantity}` overflowed the f64 range")]
    Overflow {
        /// Which quantity.
        quantity: &'static str,
    },
}

/// Result of an impact computation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactOutcome {
    /// Final penetration depth `d` below the free surface \[m\].
    pub depth: f64,
    /// Time from entry (`z = 0`) until the body stops \[s\].
    pub time: f64,
}

fn check_finite(name: &'static str, value: f64) -> Result<f64, ImpactError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ImpactError::NonFinite { name, value })
    }
}

fn check_mass(m: f64) -> Result<f64, ImpactError> {
    check_finite("mass", m)?;
    if m > 0.0 {
        Ok(m)
    } else {
        Err(ImpactError::NonPositiveMass(m))
    }
}

fn check_gravity(g: f64) -> Result<f64, ImpactError> {
    check_finite("gravity", g)?;
    if g >= 0.0 {
        Ok(g)
    } else {
        Err(ImpactError::NegativeGravity(g))
    }
}

fn check_speed(v0: f64) -> Result<f64, ImpactError> {
    check_finite("entry_speed", v0)?;
    if v0 >= 0.0 {
        Ok(v0)
    } else {
        Err(ImpactError::NegativeSpeed(v0))
    }
}

fn check_drag(name: &'static str, b: f64) -> Result<f64, ImpactError> {
    check_finite(name, b)?;
    if b >= 0.0 {
        Ok(b)
    } else {
        Err(ImpactError::NegativeDrag(b))
    }
}

/// Impact speed \[m/s\] after a free fall from `height` \[m\] under `gravity` \[m/s^2\]:
/// `sqrt(2 g h)`.
pub fn drop_speed(gravity: f64, height: f64) -> Result<f64, ImpactError> {
    let g = check_gravity(gravity)?;
    check_finite("height", height)?;
    if height < 0.0 {
        return Err(ImpactError::NegativeHeight(height));
    }
    let v = (2.0 * g * height).sqrt();
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ImpactError::Overflow {
            quantity: "drop speed",
        })
    }
}

// ---------------------------------------------------------------------------------------
// Special functions
// ---------------------------------------------------------------------------------------

/// `expm1(x)/x`, continuous at 0. `E1(x) = phi1(-x)`.
fn phi1(x: f64) -> f64 {
    if x == 0.0 {
        1.0
    } else if x.abs() < 1e-5 {
        1.0 + x * (0.5 + x * (1.0 / 6.0 + x / 24.0))
    } else {
        x.exp_m1() / x
    }
}

/// `(expm1(x) - x)/x^2 = sum_{n>=0} x^n/(n+2)!`. `E2(x) = 2 phi2(-x)`.
fn phi2(x: f64) -> f64 {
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
fn g_fun(x: f64) -> f64 {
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
fn gy_residual(delta: f64, y: f64, q: f64, ln_q: f64) -> (f64, f64) {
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
fn solve_gy(y: f64, q: f64, ln_q: f64) -> f64 {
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
const E_LO: f64 = 1.445_646_891_729_250_2e-16;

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

// ---------------------------------------------------------------------------------------
// Quadrature
// ---------------------------------------------------------------------------------------

const GL_N: usize = 16;

/// Gauss-Legendre nodes and weights on [-1, 1], computed once by Newton's method.
fn gl_rule() -> &'static ([f64; GL_N], [f64; GL_N]) {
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

fn gl_panel<F: FnMut(f64) -> f64>(f: &mut F, a: f64, b: f64) -> (f64, f64) {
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
fn integrate<F: FnMut(f64) -> f64>(mut f: F, a: f64, b: f64, rtol: f64, max_splits: usize) -> f64 {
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
const RTOL_INNER: f64 = 1e-14;
/// Relative tolerance of the time-to-stop quadratures (closed-form integrand).
const RTOL_TIME: f64 = 1e-13;
/// Relative tolerance of the sphere's time quadratures, whose integrand carries the
/// ~1e-15 rounding noise of the inner quadratures.
const RTOL_TIME_NESTED: f64 = 1e-13;
/// Work bounds (panel splits) of the quadratures.
const SPLITS_INNER: usize = 200;
const SPLITS_OUTER: usize = 2000;
/// Below this value of `max(|eps|, sqrt(q) v0)` the drag changes `d` and `T` by less than
/// one part in 1e20 and the exact `b = 0` formulas are used.
const SMALL_DRAG: f64 = 1e-20;

/// Behaviour of `w` at one end of a time integral: `w ~ value + slope * s`, `s` the
/// distance from that end into the interval [m^2/s^2, m/s^2].
#[derive(Debug, Clone, Copy)]
struct EndBehaviour {
    value: f64,
    slope: f64,
}

/// `integral_0^len dz / sqrt(w)` for `w > 0` inside, with `w(z, s)` given both the
/// distance `z` from the start and `s = len - z` from the end (each accurate).
///
/// Each half is integrated in `tau` with `x = tau (tau + 2c)`, `x` the distance from its
/// end and `c = sqrt(value/slope)`: then `w = (sqrt(value) + sqrt(slope) tau)^2 + O(x^2)`
/// and `dx/sqrt(w) = 2 (tau + c) dtau / sqrt(w)` is smooth, uniformly in `value >= 0`:
/// the exact `1/sqrt` singularity (`value = 0`) and the near-singularity of a small
/// `value` are both removed, so adaptive quadrature cannot miss them.
fn time_integral<W: Fn(f64, f64) -> f64>(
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
                    if wv > 0.0 {
                        1.0 / wv.sqrt()
                    } else {
                        0.0
                    }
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

// ---------------------------------------------------------------------------------------
// Case 1 core (gravity may be negative here)
// ---------------------------------------------------------------------------------------

/// Case 1 per unit mass (so that products such as `m k` cannot overflow):
/// `w' + 2 c w = 2 g - 2 kappa z`.
#[derive(Debug, Clone, Copy)]
struct Lin {
    /// gravity (may be negative: effective gravity of the sphere's second segment) \[m/s^2\]
    g: f64,
    /// k/m \[1/s^2\]
    kappa: f64,
    /// b/m \[1/m\]
    c: f64,
    /// speed squared at entry \[m^2/s^2\]
    w0: f64,
}

#[derive(Debug, Clone, Copy)]
struct LinDepth {
    /// final depth \[m\]
    d: f64,
    /// d - g/kappa \[m\] (>= 0)
    dd: f64,
    /// the b = 0 formulas were used
    no_drag: bool,
}

impl Lin {
    fn new(m: f64, g: f64, k: f64, b: f64, w0: f64) -> Result<Self, ImpactError> {
        let (kappa, c) = (k / m, b / m);
        if kappa.is_finite() && kappa > 0.0 && c.is_finite() {
            Ok(Self { g, kappa, c, w0 })
        } else {
            Err(ImpactError::Overflow {
                quantity: "stiffness or drag per unit mass",
            })
        }
    }

    fn depth(&self) -> Result<LinDepth, ImpactError> {
        let Lin { g, kappa, c, w0 } = *self;
        let eps = 2.0 * g * c / kappa;
        let sq = c * (2.0 * w0 / kappa).sqrt(); // sqrt(q v0^2)
        let out = if c == 0.0 || eps.abs().max(sq) < SMALL_DRAG {
            // amplitude of the harmonic motion about g/kappa
            let amp = (g / kappa).hypot((w0 / kappa).sqrt());
            let d = if g >= 0.0 {
                g / kappa + amp
            } else if amp - g / kappa > 0.0 {
                (w0 / kappa) / (amp - g / kappa)
            } else {
                0.0
            };
            LinDepth {
                d,
                dd: amp,
                no_drag: true,
            }
        } else {
            let q = sq * sq;
            let ln_q = if sq == 0.0 {
                f64::NEG_INFINITY
            } else if sq.is_finite() {
                2.0 * sq.ln()
            } else {
                2.0 * c.ln() + (2.0_f64.ln() + w0.ln() - kappa.ln())
            };
            let inv_beta = 0.5 / c;
            if eps >= 0.0 {
                // q e^{-eps}, without inf * 0 when q alone overflows
                let tail = if q.is_finite() {
                    q * (-eps).exp()
                } else {
                    (ln_q - eps).exp()
                };
                let p = g_fun(-eps) + tail;
                let ln_p = if p.is_finite() { p.ln() } else { ln_q - eps };
                let omega = solve_gy(0.0, p, ln_p);
                LinDepth {
                    d: (eps + omega) * inv_beta,
                    dd: omega * inv_beta,
                    no_drag: false,
                }
            } else {
                let y = -eps;
                let delta = solve_gy(y, q, ln_q);
                LinDepth {
                    d: delta * inv_beta,
                    dd: (y + delta) * inv_beta,
                    no_drag: false,
                }
            }
        };
        if out.d.is_finite() && out.dd.is_finite() && out.d >= 0.0 {
            Ok(out)
        } else {
            Err(ImpactError::Overflow {
                quantity: "penetration depth",
            })
        }
    }

    /// Stable forward form of `w(z)`.
    fn w_forward(&self, z: f64) -> f64 {
        let x = 2.0 * self.c * z;
        self.w0 * (-x).exp() + 2.0 * self.g * z * phi1(-x) - 2.0 * self.kappa * z * z * phi2(-x)
    }

    /// Backward form of `w` at distance `s = d - z` before the stop (no cancellation for
    /// small `s`): `w = 2 kappa s [D phi1(beta s) - s phi2(beta s)]`.
    fn w_backward(&self, s: f64, dd: f64) -> f64 {
        let y = 2.0 * self.c * s;
        2.0 * self.kappa * s * (dd * phi1(y) - s * phi2(y))
    }

    /// `w` at depth `z = d - s`, choosing the accurate form.
    fn w_at(&self, z: f64, s: f64, ld: &LinDepth) -> f64 {
        if z <= s || 2.0 * self.c * s > 2.0 {
            self.w_forward(z)
        } else {
            self.w_backward(s, ld.dd)
        }
    }

    fn stop_time(&self, ld: &LinDepth) -> f64 {
        let d = ld.d;
        if d <= 0.0 {
            return 0.0;
        }
        if ld.no_drag {
            let tau = 1.0 / self.kappa.sqrt();
            return tau * (FRAC_PI_2 + (self.g * tau).atan2(self.w0.sqrt()));
        }
        let start = EndBehaviour {
            value: self.w0,
            slope: 2.0 * self.g - 2.0 * self.c * self.w0,
        };
        let end = EndBehaviour {
            value: 0.0,
            slope: 2.0 * self.kappa * ld.dd,
        };
        time_integral(|z, s| self.w_at(z, s, ld), d, start, end, RTOL_TIME)
    }

    fn speed_squared(&self, z: f64) -> f64 {
        if let Ok(ld) = self.depth() {
            if z >= 0.0 && z <= ld.d {
                return self.w_at(z, ld.d - z, &ld);
            }
        }
        self.w_forward(z)
    }
}

// ---------------------------------------------------------------------------------------
// Case 1: public type
// ---------------------------------------------------------------------------------------

/// Vertical impact with linear resistance `F = k z` and constant drag `b` (flat punch,
/// e.g. a cylinder entering end-first). See the module docs for the closed form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearImpact {
    mass: f64,
    gravity: f64,
    stiffness: f64,
    drag: f64,
    entry_speed: f64,
}

impl LinearImpact {
    /// Validated parameters: `mass` `m > 0` \[kg\], `gravity` `g >= 0` \[m/s^2\],
    /// `stiffness` `k > 0` \[N/m\], `drag` `b >= 0` \[kg/m\], `entry_speed` `v0 >= 0` \[m/s\].
    pub fn new(
        mass: f64,
        gravity: f64,
        stiffness: f64,
        drag: f64,
        entry_speed: f64,
    ) -> Result<Self, ImpactError> {
        let mass = check_mass(mass)?;
        let gravity = check_gravity(gravity)?;
        check_finite("stiffness", stiffness)?;
        if stiffness <= 0.0 {
            return Err(ImpactError::NonPositiveStiffness(stiffness));
        }
        let drag = check_drag("drag", drag)?;
        let entry_speed = check_speed(entry_speed)?;
        Ok(Self {
            mass,
            gravity,
            stiffness,
            drag,
            entry_speed,
        })
    }

    /// As [`LinearImpact::new`], with the entry speed of a drop from `height` \[m\]
    /// (`v0 = sqrt(2 g h)`).
    pub fn from_drop_height(
        mass: f64,
        gravity: f64,
        stiffness: f64,
        drag: f64,
        height: f64,
    ) -> Result<Self, ImpactError> {
        let v0 = drop_speed(gravity, height)?;
        Self::new(mass, gravity, stiffness, drag, v0)
    }

    /// Mass `m` \[kg\].
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Gravitational acceleration `g` \[m/s^2\].
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// Stiffness `k` of `F = k z` \[N/m\].
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }

    /// Drag coefficient `b` \[kg/m\].
    pub fn drag(&self) -> f64 {
        self.drag
    }

    /// Entry speed `v0` at `z = 0` \[m/s\].
    pub fn entry_speed(&self) -> f64 {
        self.entry_speed
    }

    fn core(&self) -> Result<Lin, ImpactError> {
        Lin::new(
            self.mass,
            self.gravity,
            self.stiffness,
            self.drag,
            self.entry_speed * self.entry_speed,
        )
    }

    /// Final depth `d` \[m\] from the closed form (no quadrature).
    pub fn depth(&self) -> Result<f64, ImpactError> {
        Ok(self.core()?.depth()?.d)
    }

    /// Final depth \[m\] and time to stop \[s\].
    pub fn solve(&self) -> Result<ImpactOutcome, ImpactError> {
        let core = self.core()?;
        let ld = core.depth()?;
        let time = core.stop_time(&ld);
        if !time.is_finite() {
            return Err(ImpactError::Overflow {
                quantity: "time to stop",
            });
        }
        Ok(ImpactOutcome { depth: ld.d, time })
    }

    /// Speed squared `w(z) = v(z)^2` \[m^2/s^2\] at depth `z` \[m\] of the solution of the
    /// linear equation for `w`; it is zero at the final depth and negative beyond it
    /// (the analytic continuation, not a physical state). NaN if `k/m` or `b/m` overflow.
    pub fn speed_squared(&self, z: f64) -> f64 {
        match self.core() {
            Ok(core) => core.speed_squared(z),
            Err(_) => f64::NAN,
        }
    }
}

// ---------------------------------------------------------------------------------------
// Case 2: sphere
// ---------------------------------------------------------------------------------------

/// Inertial drag model of a sphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SphereDrag {
    /// No inertial drag, `b = 0`.
    None,
    /// Depth-independent drag coefficient `b` \[kg/m\].
    Constant(f64),
    /// Sum of `C rho (n . v)^2` over the immersed leading surface:
    /// `b(z) = c_rho (pi R^2/2) (1 - (1 - z/R)^4)` for `z < R`, `c_rho pi R^2/2` beyond.
    Element {
        /// `C rho` \[kg/m^3\]: dimensionless drag coefficient times grain bulk density.
        c_rho: f64,
    },
}

/// Vertical impact of a sphere of radius `R` into the granular bed with the resistance
/// `F(z) = K pi (R - z/3) z^2` (`z <= R`), `K pi (z - R/3) R^2` (`z >= R`) and drag
/// [`SphereDrag`]. See the module docs for the method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereImpact {
    mass: f64,
    gravity: f64,
    radius: f64,
    resistance: f64,
    drag: SphereDrag,
    entry_speed: f64,
}

/// Where a sphere stops and the data to finish the computation.
enum SphereStop {
    /// stops at `d <= R`
    Before(f64),
    /// passes `z = R` with speed squared `w(R) > 0`
    After(f64),
}

impl SphereImpact {
    /// Validated parameters: `mass` `m > 0` \[kg\], `gravity` `g >= 0` \[m/s^2\],
    /// `radius` `R > 0` \[m\], `resistance` `K > 0` \[N/m^3\]
    /// (`K = alpha mu rho g (1 - U/Uc)`), `drag` (coefficients `>= 0`), `entry_speed`
    /// `v0 >= 0` \[m/s\].
    pub fn new(
        mass: f64,
        gravity: f64,
        radius: f64,
        resistance: f64,
        drag: SphereDrag,
        entry_speed: f64,
    ) -> Result<Self, ImpactError> {
        let mass = check_mass(mass)?;
        let gravity = check_gravity(gravity)?;
        check_finite("radius", radius)?;
        if radius <= 0.0 {
            return Err(ImpactError::NonPositiveRadius(radius));
        }
        check_finite("resistance", resistance)?;
        if resistance <= 0.0 {
            return Err(ImpactError::NonPositiveResistance(resistance));
        }
        match drag {
            SphereDrag::None => {}
            SphereDrag::Constant(b) => {
                check_drag("drag", b)?;
            }
            SphereDrag::Element { c_rho } => {
                check_drag("c_rho", c_rho)?;
            }
        }
        let entry_speed = check_speed(entry_speed)?;
        Ok(Self {
            mass,
            gravity,
            radius,
            resistance,
            drag,
            entry_speed,
        })
    }

    /// As [`SphereImpact::new`], with the entry speed of a drop from `height` \[m\].
    pub fn from_drop_height(
        mass: f64,
        gravity: f64,
        radius: f64,
        resistance: f64,
        drag: SphereDrag,
        height: f64,
    ) -> Result<Self, ImpactError> {
        let v0 = drop_speed(gravity, height)?;
        Self::new(mass, gravity, radius, resistance, drag, v0)
    }

    /// Entry speed `v0` \[m/s\].
    pub fn entry_speed(&self) -> f64 {
        self.entry_speed
    }

    /// Sphere radius `R` \[m\].
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Quasi-static resistance `F(z)` \[N\] at depth `z` \[m\] (0 for `z <= 0`).
    pub fn force(&self, z: f64) -> f64 {
        let (r, kp) = (self.radius, self.resistance * std::f64::consts::PI);
        if z <= 0.0 {
            0.0
        } else if z <= r {
            kp * (r - z / 3.0) * z * z
        } else {
            kp * (z - r / 3.0) * r * r
        }
    }

    /// Drag coefficient `b(z)` \[kg/m\] at depth `z` \[m\] (0 for `z <= 0`).
    pub fn drag_coefficient(&self, z: f64) -> f64 {
        let r = self.radius;
        match self.drag {
            SphereDrag::None => 0.0,
            SphereDrag::Constant(b) => b,
            SphereDrag::Element { c_rho } => {
                let full = c_rho * std::f64::consts::PI * r * r / 2.0;
                if z <= 0.0 {
                    0.0
                } else if z >= r {
                    full
                } else {
                    let u = z / r;
                    // 1 - (1 - u)^4 without cancellation
                    full * u * (4.0 + u * (-6.0 + u * (4.0 - u)))
                }
            }
        }
    }

    /// `B(z) = integral_0^z 2 b(s)/m ds` for `0 <= z <= R`.
    fn big_b(&self, z: f64) -> f64 {
        let (m, r) = (self.mass, self.radius);
        match self.drag {
            SphereDrag::None => 0.0,
            SphereDrag::Constant(b) => 2.0 * b * z / m,
            SphereDrag::Element { c_rho } => {
                let u = z / r;
                let c = c_rho * std::f64::consts::PI * r * r / m;
                // integral of (1 - (1-u)^4) = R u^2 (2 - 2u + u^2 - u^3/5)
                c * r * u * u * (2.0 + u * (-2.0 + u * (1.0 - u / 5.0)))
            }
        }
    }

    /// `2 g - 2 F(z)/m` \[m/s^2\] for `0 <= z <= R`.
    fn accel2(&self, z: f64) -> f64 {
        let kpm = self.resistance / self.mass * std::f64::consts::PI;
        2.0 * self.gravity - 2.0 * kpm * (self.radius - z / 3.0) * z * z
    }

    /// `B(z + t) - B(z)` for `0 <= z, z + t <= R`, by the exact Taylor polynomial in `t`
    /// (accurate for `|t| << z`, where the plain difference would cancel).
    fn delta_b(&self, z: f64, t: f64) -> f64 {
        let (m, r) = (self.mass, self.radius);
        match self.drag {
            SphereDrag::None => 0.0,
            SphereDrag::Constant(b) => 2.0 * b * t / m,
            SphereDrag::Element { c_rho } => {
                let c = c_rho * std::f64::consts::PI * r * r / m;
                let u = z / r;
                let a = 1.0 - u;
                let tau = t / r;
                let one_minus_a4 = u * (4.0 + u * (-6.0 + u * (4.0 - u)));
                // P(u + tau) - P(u), P(u) = 2u^2 - 2u^3 + u^4 - u^5/5
                c * r
                    * tau
                    * (one_minus_a4
                        + tau * (2.0 * a * a * a + tau * (-2.0 * a * a + tau * (a - tau / 5.0))))
            }
        }
    }

    /// Length `L` of the retained range `[z - L, z]` of the forward integral: below it
    /// `e^{B(s) - B(z)} < e^{-cut}`, and the discarded part is below `e^{-40}` of the
    /// retained one.
    fn forward_range(&self, z: f64, bz: f64) -> f64 {
        let r = self.radius;
        let beta_max = 2.0 * self.drag_coefficient(r) / self.mass;
        let cut = 40.0 + (r * beta_max).ln_1p();
        if bz.is_nan() || bz <= cut {
            return z;
        }
        // -delta_b(z, -t) increases with t: bisection for the cut
        let (mut lo, mut hi) = (0.0_f64, z);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if -self.delta_b(z, -mid) < cut {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        hi
    }

    /// Speed squared on `[0, R]`, forward from the entry, integrated in `t = z - s`.
    fn w_forward(&self, z: f64) -> f64 {
        if z <= 0.0 {
            return self.entry_speed * self.entry_speed;
        }
        let bz = self.big_b(z);
        let v0 = self.entry_speed;
        v0 * v0 * (-bz).exp()
            + integrate(
                |t| self.accel2(z - t) * self.delta_b(z, -t).exp(),
                0.0,
                self.forward_range(z, bz),
                RTOL_INNER,
                SPLITS_INNER,
            )
    }

    /// Speed squared at `z`, a distance `s` before the stop `d = z + s <= R` (where
    /// `w(d) = 0`), backward from the stop, integrated in `t` from `z`.
    fn w_backward(&self, z: f64, s: f64) -> f64 {
        integrate(
            |t| -self.accel2(z + t) * self.delta_b(z, t).exp(),
            0.0,
            s,
            RTOL_INNER,
            SPLITS_INNER,
        )
    }

    /// Speed squared before a stop at `d <= R`: backward form near the stop (no
    /// cancellation), unless the drag amplifies it there (`B(d) - B(z) > 2`).
    /// `z` and `s = d - z` are both passed so that neither loses accuracy.
    fn w_in_first(&self, z: f64, s: f64) -> f64 {
        if z <= s || self.delta_b(z, s) > 2.0 {
            self.w_forward(z)
        } else {
            self.w_backward(z, s)
        }
    }

    /// Speed squared on `[0, R]` when the sphere passes `z = R` with `w(R) = w_r > 0`:
    /// near `R` the backward form `w_r e^{B(R) - B(z)} + integral_z^R (-2g + 2F/m)
    /// e^{B(s) - B(z)} ds`, which stays accurate relative to a small `w_r`.
    /// `s = R - z` is passed for accuracy near `R`.
    fn w_through(&self, z: f64, s: f64, w_r: f64) -> f64 {
        let grow = self.delta_b(z, s);
        if z <= s || grow > 2.0 {
            self.w_forward(z)
        } else {
            w_r * grow.exp()
                + integrate(
                    |t| -self.accel2(z + t) * self.delta_b(z, t).exp(),
                    0.0,
                    s,
                    RTOL_INNER,
                    SPLITS_INNER,
                )
        }
    }

    /// `w` and `w'` at entry.
    fn entry_behaviour(&self) -> EndBehaviour {
        let w0 = self.entry_speed * self.entry_speed;
        EndBehaviour {
            value: w0,
            slope: self.accel2(0.0) - 2.0 * self.drag_coefficient(0.0) / self.mass * w0,
        }
    }

    /// Case 1 beyond `z = R`: `k' = K pi R^2`, `g' = g - (2/3) K pi R^3/m`, `b' = b(R)`.
    fn second_segment(&self, w_r: f64) -> Result<Lin, ImpactError> {
        let r = self.radius;
        let kp = self.resistance * std::f64::consts::PI;
        let g2 = self.gravity
            - 2.0 / 3.0 * (self.resistance / self.mass) * std::f64::consts::PI * r * r * r;
        Lin::new(self.mass, g2, kp * r * r, self.drag_coefficient(r), w_r)
    }

    fn locate_stop(&self) -> Result<SphereStop, ImpactError> {
        let r = self.radius;
        let w_r = self.w_forward(r);
        if !w_r.is_finite() {
            return Err(ImpactError::Overflow {
                quantity: "speed squared at z = R",
            });
        }
        if w_r > 0.0 {
            return Ok(SphereStop::After(w_r));
        }
        if self.entry_speed == 0.0 && self.gravity == 0.0 {
            return Ok(SphereStop::Before(0.0));
        }
        // w > 0 on (0, d), w < 0 on (d, R]: safeguarded Newton from z = R.
        let (mut lo, mut hi) = (0.0_f64, r);
        let mut x = r;
        let mut wx = w_r;
        for _ in 0..200 {
            let dw = self.accel2(x) - 2.0 * self.drag_coefficient(x) / self.mass * wx;
            let mut xn = x - wx / dw;
            if !(xn > lo && xn < hi) {
                xn = 0.5 * (lo + hi);
            }
            if (xn - x).abs() <= 2.0 * f64::EPSILON * xn || hi - lo <= 2.0 * f64::EPSILON * hi {
                return Ok(SphereStop::Before(xn));
            }
            let wn = self.w_forward(xn);
            if wn > 0.0 {
                lo = xn;
            } else {
                hi = xn;
            }
            x = xn;
            wx = wn;
        }
        Ok(SphereStop::Before(x))
    }

    /// Final depth `d` \[m\].
    pub fn depth(&self) -> Result<f64, ImpactError> {
        let d = match self.locate_stop()? {
            SphereStop::Before(d) => d,
            SphereStop::After(w_r) => self.radius + self.second_segment(w_r)?.depth()?.d,
        };
        if d.is_finite() {
            Ok(d)
        } else {
            Err(ImpactError::Overflow {
                quantity: "penetration depth",
            })
        }
    }

    /// Final depth \[m\] and time to stop \[s\].
    pub fn solve(&self) -> Result<ImpactOutcome, ImpactError> {
        let r = self.radius;
        let out = match self.locate_stop()? {
            SphereStop::Before(d) => {
                let time = if d > 0.0 {
                    let end = EndBehaviour {
                        value: 0.0,
                        slope: -self.accel2(d),
                    };
                    time_integral(
                        |z, s| self.w_in_first(z, s),
                        d,
                        self.entry_behaviour(),
                        end,
                        RTOL_TIME_NESTED,
                    )
                } else {
                    0.0
                };
                ImpactOutcome { depth: d, time }
            }
            SphereStop::After(w_r) => {
                let end = EndBehaviour {
                    value: w_r,
                    slope: -(self.accel2(r) - 2.0 * self.drag_coefficient(r) / self.mass * w_r),
                };
                let t1 = time_integral(
                    |z, s| self.w_through(z, s, w_r),
                    r,
                    self.entry_behaviour(),
                    end,
                    RTOL_TIME_NESTED,
                );
                let seg = self.second_segment(w_r)?;
                let ld = seg.depth()?;
                ImpactOutcome {
                    depth: r + ld.d,
                    time: t1 + seg.stop_time(&ld),
                }
            }
        };
        if out.depth.is_finite() && out.time.is_finite() {
            Ok(out)
        } else {
            Err(ImpactError::Overflow {
                quantity: "sphere impact outcome",
            })
        }
    }

    /// Speed squared `w(z)` \[m^2/s^2\] at depth `z >= 0` \[m\] (negative beyond the stop: the
    /// analytic continuation of the linear equation for `w`).
    pub fn speed_squared(&self, z: f64) -> f64 {
        let r = self.radius;
        if z <= r {
            self.w_forward(z)
        } else {
            match self.second_segment(self.w_forward(r)) {
                Ok(seg) => seg.w_forward(z - r),
                Err(_) => f64::NAN,
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Reference ODE integrator
// ---------------------------------------------------------------------------------------

/// Integrates `m dv/dt = m g - force(z) - drag(z) v^2`, `dz/dt = v` from `z = 0`,
/// `v = v0` with an adaptive Dormand-Prince 5(4) method until `v` first reaches 0, and
/// returns the stopping depth \[m\] and time \[s\].
///
/// `mass` \[kg\] > 0; `gravity` \[m/s^2\] any finite value (negative allowed, for effective
/// gravities); `force(z)` \[N\] and `drag(z)` \[kg/m\] are evaluated at the depths `z` \[m\]
/// of the Runge-Kutta stages (`z >= 0` up to stage overshoot); the drag term is
/// `drag(z) v^2`, analytic through `v = 0`, which the stop location relies on;
/// `v0` \[m/s\] >= 0; `rtol` in (0, 1) is the per-step relative tolerance (values below
/// 1e-15 are raised to 1e-15). The absolute tolerances are `rtol` times the largest
/// depth and speed reached so far. The stop is located by re-stepping from the last
/// accepted state with the step size that makes `v` vanish (Illinois iteration), so it
/// has the accuracy of the integrator itself. If `v0 = 0` and the net force at entry is
/// not downward the body does not move and `(0, 0)` is returned.
pub fn integrate_drop_ode<F, B>(
    mass: f64,
    gravity: f64,
    force: F,
    drag: B,
    v0: f64,
    rtol: f64,
) -> Result<ImpactOutcome, ImpactError>
where
    F: Fn(f64) -> f64,
    B: Fn(f64) -> f64,
{
    let m = check_mass(mass)?;
    let g = check_finite("gravity", gravity)?;
    let v0 = check_speed(v0)?;
    check_finite("rtol", rtol)?;
    if !(rtol > 0.0 && rtol < 1.0) {
        return Err(ImpactError::InvalidTolerance(rtol));
    }
    let rtol = rtol.max(1e-15);
    let f0 = force(0.0);
    if !f0.is_finite() {
        return Err(ImpactError::NonFiniteModel { what: "force" });
    }
    if !drag(0.0).is_finite() {
        return Err(ImpactError::NonFiniteModel { what: "drag" });
    }
    let rhs = |y: [f64; 2]| -> [f64; 2] {
        let (z, v) = (y[0], y[1]);
        [v, g - force(z) / m - drag(z) * v * v / m]
    };
    let a0 = rhs([0.0, v0])[1];
    if v0 == 0.0 && a0 <= 0.0 {
        return Ok(ImpactOutcome {
            depth: 0.0,
            time: 0.0,
        });
    }

    const MAX_STEPS: usize = 5_000_000;
    let mut y = [0.0, v0];
    let mut t = 0.0_f64;
    let mut h = if v0 > 0.0 && a0.abs() > 0.0 {
        1e-3 * v0 / a0.abs()
    } else {
        1e-6
    };
    let mut zmax = 0.0_f64;
    let mut vmax = v0;
    let mut steps = 0usize;
    loop {
        if steps >= MAX_STEPS {
            return Err(ImpactError::OdeDidNotStop { steps, time: t });
        }
        if h.is_nan() || h <= 1e-15 * t.max(1e-300) {
            return Err(ImpactError::OdeStepUnderflow { time: t });
        }
        steps += 1;
        let (yn, err) = dopri_step(&rhs, y, h);
        let mut norm = 0.0;
        for i in 0..2 {
            let scale = if i == 0 { zmax } else { vmax };
            let sc = rtol * scale.max(y[i].abs()).max(yn[i].abs()).max(1e-300);
            norm += (err[i] / sc) * (err[i] / sc);
        }
        let norm = (0.5 * norm).sqrt();
        if !norm.is_finite() || !yn[0].is_finite() || !yn[1].is_finite() {
            h *= 0.2;
            continue;
        }
        if norm <= 1.0 {
            if yn[1] <= 0.0 {
                let (s, z_stop) = locate_zero_speed(&rhs, y, h, t);
                return Ok(ImpactOutcome {
                    depth: z_stop,
                    time: t + s,
                });
            }
            t += h;
            y = yn;
            zmax = zmax.max(y[0].abs());
            vmax = vmax.max(y[1].abs());
            let fac = if norm == 0.0 {
                5.0
            } else {
                (0.9 * norm.powf(-0.2)).clamp(0.2, 5.0)
            };
            h *= fac;
        } else {
            h *= (0.9 * norm.powf(-0.2)).clamp(0.2, 0.9);
        }
    }
}

/// One Dormand-Prince 5(4) step: the 5th-order solution and the error estimate.
fn dopri_step<R: Fn([f64; 2]) -> [f64; 2]>(rhs: &R, y: [f64; 2], h: f64) -> ([f64; 2], [f64; 2]) {
    const A21: f64 = 1.0 / 5.0;
    const A31: f64 = 3.0 / 40.0;
    const A32: f64 = 9.0 / 40.0;
    const A41: f64 = 44.0 / 45.0;
    const A42: f64 = -56.0 / 15.0;
    const A43: f64 = 32.0 / 9.0;
    const A51: f64 = 19372.0 / 6561.0;
    const A52: f64 = -25360.0 / 2187.0;
    const A53: f64 = 64448.0 / 6561.0;
    const A54: f64 = -212.0 / 729.0;
    const A61: f64 = 9017.0 / 3168.0;
    const A62: f64 = -355.0 / 33.0;
    const A63: f64 = 46732.0 / 5247.0;
    const A64: f64 = 49.0 / 176.0;
    const A65: f64 = -5103.0 / 18656.0;
    const B1: f64 = 35.0 / 384.0;
    const B3: f64 = 500.0 / 1113.0;
    const B4: f64 = 125.0 / 192.0;
    const B5: f64 = -2187.0 / 6784.0;
    const B6: f64 = 11.0 / 84.0;
    const E1: f64 = 71.0 / 57600.0;
    const E3: f64 = -71.0 / 16695.0;
    const E4: f64 = 71.0 / 1920.0;
    const E5: f64 = -17253.0 / 339200.0;
    const E6: f64 = 22.0 / 525.0;
    const E7: f64 = -1.0 / 40.0;
    let add = |c: &[(f64, [f64; 2])]| -> [f64; 2] {
        let mut out = y;
        for i in 0..2 {
            let mut s = 0.0;
            for (a, k) in c {
                s += a * k[i];
            }
            out[i] += h * s;
        }
        out
    };
    let k1 = rhs(y);
    let k2 = rhs(add(&[(A21, k1)]));
    let k3 = rhs(add(&[(A31, k1), (A32, k2)]));
    let k4 = rhs(add(&[(A41, k1), (A42, k2), (A43, k3)]));
    let k5 = rhs(add(&[(A51, k1), (A52, k2), (A53, k3), (A54, k4)]));
    let k6 = rhs(add(&[
        (A61, k1),
        (A62, k2),
        (A63, k3),
        (A64, k4),
        (A65, k5),
    ]));
    let yn = add(&[(B1, k1), (B3, k3), (B4, k4), (B5, k5), (B6, k6)]);
    let k7 = rhs(yn);
    let mut err = [0.0; 2];
    for (i, e) in err.iter_mut().enumerate() {
        *e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
    }
    (yn, err)
}

/// Step size `s in (0, h]` from state `y` (with `v > 0`) at which the Dormand-Prince step
/// gives `v = 0`, and the depth there.
fn locate_zero_speed<R: Fn([f64; 2]) -> [f64; 2]>(
    rhs: &R,
    y: [f64; 2],
    h: f64,
    t: f64,
) -> (f64, f64) {
    let (mut a, mut fa) = (0.0_f64, y[1]);
    let end = dopri_step(rhs, y, h).0;
    let (mut b, mut fb) = (h, end[1]);
    let mut zb = end[0];
    if fb == 0.0 {
        return (h, zb);
    }
    let mut za = y[0];
    let mut side = 0i8;
    for _ in 0..200 {
        let mut s = (a * fb - b * fa) / (fb - fa);
        if !(s > a && s < b) {
            s = 0.5 * (a + b);
        }
        let ys = dopri_step(rhs, y, s).0;
        let fs = ys[1];
        if fs == 0.0 {
            return (s, ys[0]);
        }
        if fs > 0.0 {
            a = s;
            fa = fs;
            za = ys[0];
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        } else {
            b = s;
            fb = fs;
            zb = ys[0];
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        }
        if b - a <= 4.0 * f64::EPSILON * (t + b) {
            break;
        }
    }
    // the depth is stationary at the stop: either end of the tiny bracket will do
    if fa.abs() < fb.abs() {
        (a, za)
    } else {
        (b, zb)
    }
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
    fn delta_b_matches_difference_of_b() {
        let s = SphereImpact::new(
            0.05,
            9.81,
            0.01,
            1e5,
            SphereDrag::Element { c_rho: 3e3 },
            1.0,
        )
        .unwrap();
        for &z in &[0.0, 0.001, 0.004, 0.0099] {
            for &t in &[1e-4, 0.003, -0.0009] {
                if z + t < 0.0 || z + t > 0.01 {
                    continue;
                }
                let direct = s.big_b(z + t) - s.big_b(z);
                let taylor = s.delta_b(z, t);
                assert!(
                    (direct - taylor).abs() < 1e-15 * s.big_b(0.01),
                    "z={z} t={t}"
                );
            }
        }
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
