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
//! use sandsim_exact::impact::{LinearImpact, SphereDrag, SphereImpact};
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
//! # Ok::<(), sandsim_exact::impact::ImpactError>(())
//! ```

mod linear;
mod ode;
mod quadrature;
mod special;
mod sphere;

pub use linear::LinearImpact;
pub use ode::integrate_drop_ode;
pub use special::lambert_w0;
pub use sphere::{SphereDrag, SphereImpact};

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
