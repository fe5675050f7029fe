//! Case 1: the flat punch, `F = k z` with constant drag `b`.

use std::f64::consts::FRAC_PI_2;

use super::quadrature::*;
use super::special::*;
use super::*;

// ---------------------------------------------------------------------------------------
// Case 1 core (gravity may be negative here)
// ---------------------------------------------------------------------------------------

/// Case 1 per unit mass (so that products such as `m k` cannot overflow):
/// `w' + 2 c w = 2 g - 2 kappa z`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Lin {
    /// gravity (may be negative: effective gravity of the sphere's second segment) \[m/s^2\]
    pub(super) g: f64,
    /// k/m \[1/s^2\]
    pub(super) kappa: f64,
    /// b/m \[1/m\]
    pub(super) c: f64,
    /// speed squared at entry \[m^2/s^2\]
    pub(super) w0: f64,
}

#[derive(Debug, Clone, Copy)]
pub(super) struct LinDepth {
    /// final depth \[m\]
    pub(super) d: f64,
    /// d - g/kappa \[m\] (>= 0)
    pub(super) dd: f64,
    /// the b = 0 formulas were used
    pub(super) no_drag: bool,
}

impl Lin {
    pub(super) fn new(m: f64, g: f64, k: f64, b: f64, w0: f64) -> Result<Self, ImpactError> {
        let (kappa, c) = (k / m, b / m);
        if kappa.is_finite() && kappa > 0.0 && c.is_finite() {
            Ok(Self { g, kappa, c, w0 })
        } else {
            Err(ImpactError::Overflow {
                quantity: "stiffness or drag per unit mass",
            })
        }
    }

    pub(super) fn depth(&self) -> Result<LinDepth, ImpactError> {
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
    pub(super) fn w_forward(&self, z: f64) -> f64 {
        let x = 2.0 * self.c * z;
        self.w0 * (-x).exp() + 2.0 * self.g * z * phi1(-x) - 2.0 * self.kappa * z * z * phi2(-x)
    }

    /// Backward form of `w` at distance `s = d - z` before the stop (no cancellation for
    /// small `s`): `w = 2 kappa s [D phi1(beta s) - s phi2(beta s)]`.
    pub(super) fn w_backward(&self, s: f64, dd: f64) -> f64 {
        let y = 2.0 * self.c * s;
        2.0 * self.kappa * s * (dd * phi1(y) - s * phi2(y))
    }

    /// `w` at depth `z = d - s`, choosing the accurate form.
    pub(super) fn w_at(&self, z: f64, s: f64, ld: &LinDepth) -> f64 {
        if z <= s || 2.0 * self.c * s > 2.0 {
            self.w_forward(z)
        } else {
            self.w_backward(s, ld.dd)
        }
    }

    pub(super) fn stop_time(&self, ld: &LinDepth) -> f64 {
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

    pub(super) fn speed_squared(&self, z: f64) -> f64 {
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

    pub(super) fn core(&self) -> Result<Lin, ImpactError> {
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
