//! What the plugin knows of the coming step, and the twist a body would have
//! at its end without the granular force (its *free* twist).
//!
//! By default the free twist knows gravity only. A body that follows its
//! constraints ([`GranularForces::follow_constraints`](crate::GranularForces::follow_constraints))
//! is predicted with the constraint wrench it received over the last step,
//! measured from its change of twist: `J = m (v - v_before)/dt - m g - F_before`.

use nalgebra::Vector3;
use rapier3d::prelude::{IntegrationParameters, RigidBody, Vector};

use crate::adapter::vector_from_rapier;
use crate::hold::inverse_inertia;

/// What `apply` knows of the coming step.
pub(crate) struct Step {
    /// Gravity, m/s^2, world frame.
    pub gravity: Vector3<f64>,
    /// Time step, s.
    pub dt: f64,
    /// How far ahead the pose is predicted, s: `(N - 1)/(2N) dt` for rapier's
    /// `N` substeps (the pose that makes the step area-preserving, see docs/plugin.md).
    pub ahead: f64,
    /// Rapier's substep `dt / num_solver_iterations`, s.
    pub substep: f64,
}

impl Step {
    /// The step rapier will take with `params` under `gravity` (m/s^2).
    pub fn new(params: &IntegrationParameters, gravity: Vector) -> Step {
        let dt = params.dt as f64;
        let n = params.num_solver_iterations.max(1) as f64;
        Step {
            gravity: vector_from_rapier(gravity),
            dt,
            ahead: (n - 1.0) / (2.0 * n) * dt,
            substep: dt / n,
        }
    }
}

/// What a body did at the last `apply`: its twist then and the granular
/// wrench it was given (about its centre of mass).
#[derive(Clone, Copy)]
pub(crate) struct Before {
    pub linvel: Vector3<f64>,
    pub angvel: Vector3<f64>,
    pub force: Vector3<f64>,
    pub torque: Vector3<f64>,
}

/// A body's twist now and without the granular force at the step's end
/// (velocity of the centre of mass, m/s; angular velocity, rad/s; world frame).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Twist {
    /// Velocity now.
    pub v: Vector3<f64>,
    /// Angular velocity now.
    pub w: Vector3<f64>,
    /// Free velocity at the end of the step.
    pub v_free: Vector3<f64>,
    /// Free angular velocity at the end of the step.
    pub w_free: Vector3<f64>,
}

impl Twist {
    /// The free twist of `body` under gravity `g` (already times its gravity
    /// scale) over `dt`: kinematic bodies keep theirs; a body that follows its
    /// constraints and moved last step adds the constraint wrench measured then.
    pub fn predict(
        body: &RigidBody,
        dynamic: bool,
        follow: Option<&Before>,
        g: &Vector3<f64>,
        dt: f64,
    ) -> Twist {
        let v = vector_from_rapier(body.linvel());
        let w = vector_from_rapier(body.angvel());
        let mut w_free = w;
        let v_free = match (dynamic, follow) {
            (true, Some(b)) if body.mass() > 0.0 => {
                w_free = w + (w - b.angvel) - inverse_inertia(body) * b.torque * dt;
                v + (v - b.linvel) - b.force * (dt / body.mass() as f64)
            }
            (true, _) => v + g * dt,
            (false, _) => v,
        };
        Twist {
            v,
            w,
            v_free,
            w_free,
        }
    }
}

/// The velocity to give rapier for a body that should start at `velocity`
/// (m/s) under acceleration `acceleration` (m/s^2, usually gravity): rapier's
/// velocity lags its position by half a substep (its substeps are symplectic
/// Euler), so this is `velocity - acceleration h / 2` with
/// `h = dt / num_solver_iterations`. Without it a body launched into the sand
/// at `v0` carries an energy error `m v0 . a h / 2` and its final depth is
/// first order in `dt` instead of second.
///
/// ```
/// use rapier3d::prelude::*;
/// let params = IntegrationParameters { dt: 1e-3, ..IntegrationParameters::default() };
/// let v = sandsim_rapier::staggered_velocity(
///     Vector::new(0.0, 0.0, -1.0),
///     Vector::new(0.0, 0.0, -9.81),
///     &params,
/// );
/// // 4 substeps of 0.25 ms: 9.81 * 0.125e-3 m/s less downward speed.
/// assert!((v.z - (-1.0 + 9.81 * 0.125e-3)).abs() < 1e-7);
/// ```
pub fn staggered_velocity(
    velocity: Vector,
    acceleration: Vector,
    params: &IntegrationParameters,
) -> Vector {
    let h = params.dt / params.num_solver_iterations.max(1) as f32;
    velocity - acceleration * (h / 2.0)
}
