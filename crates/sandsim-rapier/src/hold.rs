//! The hold and the clamp: how much of the law's wrench a dynamic body gets,
//! so that the medium stops a body but never pushes it back out.
//!
//! If the law's wrench can dissipate the whole kinetic energy of the free
//! twist within the step (`-(v.F + w.T) dt >= v.M v + w.I w`), the medium
//! *holds* the body: the wrench that brings the twist exactly to zero.
//! Otherwise the law's wrench applies, scaled by
//! `lambda = min(1, -(u.J)/(J.M^-1 J))` (`J = W dt`) so that it cannot carry
//! the velocity past zero along `M^-1 J`. Either way the kinetic energy after
//! the step does not exceed that of the free twist.

use nalgebra::{Matrix3, Vector3};
use sandsim_law::Wrench;

/// A body's mass and inertia as the hold sees them (f64, world frame).
#[derive(Clone, Copy, Debug)]
pub(crate) struct BodyInertia {
    /// Mass, kg.
    pub mass: f64,
    /// Inverse inertia tensor, 1/(kg m^2) (rapier zeroes locked axes).
    pub inv_inertia: Matrix3<f64>,
    /// A pseudo-inverse of `inv_inertia` (the inertia of the free axes),
    /// kg m^2; `None` if even that failed.
    inertia: Option<Matrix3<f64>>,
}

impl BodyInertia {
    /// From a mass (kg) and a world-frame inverse inertia tensor.
    pub fn new(mass: f64, inv_inertia: Matrix3<f64>) -> Self {
        // A pseudo-inverse: rapier zeroes the inverse inertia of locked axes,
        // whose rotation then carries no kinetic energy, while the free axes keep theirs.
        let eps = 1e-12 * inv_inertia.norm();
        let inertia = inv_inertia
            .pseudo_inverse(eps)
            .ok()
            .filter(|m| m.iter().all(|x| x.is_finite()));
        BodyInertia {
            mass,
            inv_inertia,
            inertia,
        }
    }

    /// Of a rapier body.
    pub fn of(body: &rapier3d::prelude::RigidBody) -> Self {
        BodyInertia::new(body.mass() as f64, inverse_inertia(body))
    }

    /// The inertia tensor times `w` (zero if it could not be formed).
    pub fn inertia_times(&self, w: &Vector3<f64>) -> Vector3<f64> {
        self.inertia.map_or_else(Vector3::zeros, |i| i * w)
    }

    /// Whether the law's wrench `law` (torque about the centre of mass) can
    /// dissipate the whole kinetic energy of the free twist (`v_free`, `w`)
    /// within the step `dt`: `-(v.F + w.T) dt >= v.M v + w.I w`.
    pub fn holds(&self, law: &Wrench, v_free: &Vector3<f64>, w: &Vector3<f64>, dt: f64) -> bool {
        let mass = self.mass;
        if mass <= 0.0 || dt <= 0.0 {
            return false;
        }
        let needed = mass * v_free.norm_squared() + w.dot(&self.inertia_times(w));
        let available = -(v_free.dot(&law.force) + w.dot(&law.torque)) * dt;
        needed > 0.0 && available >= needed
    }

    /// The wrench the medium exerts on the body this step, from the law's
    /// wrench `law` (torque about the centre of mass) and the free twist
    /// (`v_free`, `w`), with the factor by which the law's wrench was scaled
    /// (for the per-collider read-back). See the module doc.
    pub fn resist(
        &self,
        law: &Wrench,
        v_free: &Vector3<f64>,
        w: &Vector3<f64>,
        dt: f64,
    ) -> (f64, Wrench) {
        let mass = self.mass;
        let zero = (0.0, Wrench::zero(law.point));
        if mass <= 0.0 || dt <= 0.0 {
            return zero;
        }
        if self.holds(law, v_free, w, dt) {
            // Hold: cancel the free twist exactly. Components below f32's smallest
            // normal number are left alone: rapier cannot apply so small a change
            // exactly (subnormal rounding), and cancelling them would swap their
            // sign every step instead of letting the body rest bit-identically.
            let normal = |x: f64| {
                if x.abs() < f32::MIN_POSITIVE as f64 {
                    0.0
                } else {
                    x
                }
            };
            let force = -v_free.map(normal) * (mass / dt);
            let torque = -self.inertia_times(&w.map(normal)) / dt;
            let f2 = law.force.norm_squared();
            let scale = if f2 > 0.0 {
                (force.dot(&law.force) / f2).max(0.0)
            } else {
                0.0
            };
            return (
                scale,
                Wrench {
                    force,
                    torque,
                    point: law.point,
                },
            );
        }
        let j_lin = law.force * dt;
        let j_ang = law.torque * dt;
        let quad = j_lin.dot(&(j_lin / mass)) + j_ang.dot(&(self.inv_inertia * j_ang));
        let work = -(v_free.dot(&j_lin) + w.dot(&j_ang));
        if quad.is_nan() || quad <= 0.0 {
            return zero;
        }
        let lambda = (work / quad).clamp(0.0, 1.0);
        (
            lambda,
            Wrench {
                force: law.force * lambda,
                torque: law.torque * lambda,
                point: law.point,
            },
        )
    }
}

/// World-frame inverse inertia tensor of a body (1/(kg m^2)).
pub(crate) fn inverse_inertia(body: &rapier3d::prelude::RigidBody) -> Matrix3<f64> {
    let i = body.mass_properties().effective_world_inv_inertia;
    let c = |x: f32| x as f64;
    Matrix3::new(
        c(i.m11),
        c(i.m12),
        c(i.m13),
        c(i.m12),
        c(i.m22),
        c(i.m23),
        c(i.m13),
        c(i.m23),
        c(i.m33),
    )
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;
    use proptest::prelude::*;

    use super::*;

    /// A 2 kg body with a diagonal inertia (kg m^2).
    fn body() -> BodyInertia {
        BodyInertia::new(
            2.0,
            Matrix3::from_diagonal(&Vector3::new(1.0 / 0.01, 1.0 / 0.02, 1.0 / 0.03)),
        )
    }

    fn up(force: f64) -> Wrench {
        Wrench {
            force: Vector3::new(0.0, 0.0, force),
            torque: Vector3::zeros(),
            point: Point3::origin(),
        }
    }

    /// Kinetic energy of a twist, J (times 2: `v.M v + w.I w`).
    fn energy(b: &BodyInertia, v: &Vector3<f64>, w: &Vector3<f64>) -> f64 {
        b.mass * v.norm_squared() + w.dot(&b.inertia_times(w))
    }

    #[test]
    fn a_vertical_load_is_held_exactly_up_to_the_yield_force() {
        // At rest under gravity the free velocity is g dt: held iff m g <= F.
        let (b, g, dt) = (body(), 9.81, 1e-3);
        let v_free = Vector3::new(0.0, 0.0, -g * dt);
        let w = Vector3::zeros();
        let weight = b.mass * g;
        // 1e-12: a few ulps of the products on either side of equality.
        assert!(b.holds(&up(weight * (1.0 + 1e-12)), &v_free, &w, dt));
        assert!(!b.holds(&up(weight * (1.0 - 1e-12)), &v_free, &w, dt));
    }

    #[test]
    fn a_hold_cancels_the_free_twist() {
        let (b, dt) = (body(), 1e-3);
        let v_free = Vector3::new(0.01, -0.02, -0.05);
        let w = Vector3::new(0.3, -0.1, 0.2);
        let law = Wrench {
            force: Vector3::new(-50.0, 80.0, 400.0),
            torque: Vector3::new(-40.0, 10.0, -30.0),
            point: Point3::origin(),
        };
        assert!(b.holds(&law, &v_free, &w, dt));
        let (_, applied) = b.resist(&law, &v_free, &w, dt);
        let v_after = v_free + applied.force * (dt / b.mass);
        let w_after = w + b.inv_inertia * applied.torque * dt;
        // Rounding of m/dt times dt/m: a few ulps of the inputs.
        assert!(v_after.norm() < 1e-15, "{v_after}");
        assert!(w_after.norm() < 1e-14, "{w_after}");
    }

    #[test]
    fn subnormal_twist_components_are_left_alone() {
        // Cancelling 1e-40 rad/s would be rounded by rapier's f32 into a sign flip.
        let b = body();
        let v_free = Vector3::new(0.0, 0.0, -1e-5);
        let w = Vector3::new(1e-40, 0.0, 0.0);
        let (_, applied) = b.resist(&up(1e3), &v_free, &w, 1e-3);
        assert_eq!(applied.torque, Vector3::zeros());
        assert!(applied.force.z > 0.0);
    }

    #[test]
    fn the_clamp_stops_at_zero_velocity_along_the_impulse() {
        // A head-on force too weak to hold: applied whole.
        let (b, dt) = (body(), 1e-3);
        let v_free = Vector3::new(0.0, 0.0, -1.0);
        let w = Vector3::zeros();
        let (lambda, applied) = b.resist(&up(100.0), &v_free, &w, dt);
        assert_eq!((lambda, applied.force.z), (1.0, 100.0));
        // Pushing along the motion: never applied (it would add energy).
        let (lambda, applied) = b.resist(&up(-100.0), &v_free, &w, dt);
        assert_eq!((lambda, applied.force), (0.0, Vector3::zeros()));
    }

    #[test]
    fn a_wrench_too_strong_sideways_is_scaled_to_stop_along_its_impulse() {
        // Sinking at 1 m/s against an upward 1 kN (too weak to hold: it could
        // take 1 J of the 2 J) with a 10 kN sideways part: applied whole it
        // would throw the body sideways. Scaled by lambda = -(u.J)/(J.M^-1 J),
        // the velocity along M^-1 J ends exactly at zero.
        let (b, dt) = (body(), 1e-3);
        let v_free = Vector3::new(0.0, 0.0, -1.0);
        let w = Vector3::zeros();
        let law = Wrench {
            force: Vector3::new(1e4, 0.0, 1e3),
            torque: Vector3::zeros(),
            point: Point3::origin(),
        };
        assert!(!b.holds(&law, &v_free, &w, dt));
        let (lambda, applied) = b.resist(&law, &v_free, &w, dt);
        let j = law.force * dt;
        let expected = -v_free.dot(&j) / (j.norm_squared() / b.mass);
        assert!(lambda > 0.0 && lambda < 0.05, "{lambda}");
        // The same formula, rounding only.
        assert!(
            (lambda / expected - 1.0).abs() < 1e-14,
            "{lambda} vs {expected}"
        );
        let v_after = v_free + applied.force * (dt / b.mass);
        // Along J the velocity is zero (to rounding of the 1 m/s it started with).
        assert!(v_after.dot(&j).abs() < 1e-15 * j.norm(), "{v_after}");
        assert!(energy(&b, &v_after, &w) < energy(&b, &v_free, &w));
    }

    #[test]
    fn a_massless_body_or_zero_step_gets_nothing() {
        let v = Vector3::new(0.0, 0.0, -1.0);
        let massless = BodyInertia::new(0.0, Matrix3::zeros());
        assert_eq!(
            massless.resist(&up(1.0), &v, &Vector3::zeros(), 1e-3).0,
            0.0
        );
        assert_eq!(body().resist(&up(1.0), &v, &Vector3::zeros(), 0.0).0, 0.0);
    }

    #[test]
    fn locked_axes_carry_no_rotational_energy() {
        // rapier zeroes the inverse inertia of a locked axis: the pseudo-inverse
        // keeps the free axes' inertia and gives the locked one none.
        let b = BodyInertia::new(1.0, Matrix3::from_diagonal(&Vector3::new(100.0, 0.0, 50.0)));
        let i = b.inertia_times(&Vector3::new(1.0, 1.0, 1.0));
        // 1e-12: the pseudo-inverse's SVD rounding.
        assert!((i - Vector3::new(0.01, 0.0, 0.02)).norm() < 1e-12, "{i}");
    }

    proptest! {
        /// Whatever the law's wrench, the step never ends with more kinetic
        /// energy than the free twist had: the medium is dissipative.
        #[test]
        fn the_medium_never_adds_energy(
            v in prop::array::uniform3(-2.0f64..2.0),
            w in prop::array::uniform3(-20.0f64..20.0),
            f in prop::array::uniform3(-1e4f64..1e4),
            t in prop::array::uniform3(-1e2f64..1e2),
            dt in 1e-4f64..1e-2,
        ) {
            let b = body();
            let (v, w) = (Vector3::from(v), Vector3::from(w));
            let law = Wrench { force: Vector3::from(f), torque: Vector3::from(t), point: Point3::origin() };
            let (_, applied) = b.resist(&law, &v, &w, dt);
            let v_after = v + applied.force * (dt / b.mass);
            let w_after = w + b.inv_inertia * applied.torque * dt;
            let (before, after) = (energy(&b, &v, &w), energy(&b, &v_after, &w_after));
            // 1e-12 relative: rounding of the sums of squares.
            prop_assert!(after <= before * (1.0 + 1e-12) + 1e-300, "{after} > {before}");
        }
    }
}
