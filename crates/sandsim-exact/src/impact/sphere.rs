//! Case 2: the sphere, `F(z)` cubic then linear, with its drag models.

use super::linear::*;
use super::quadrature::*;
use super::*;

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
pub(super) enum SphereStop {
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
