//! A multibody's force-based servos over the coming step, as the coupling
//! models them: an explicit push and an implicit damping, or, where the
//! servo's force limit binds, a constant push at the limit.
//!
//! rapier's force-based motor of stiffness `k` and damping `c`, target
//! `(q_ref, v_ref)`, gives over a substep `h` the impulse
//! `h (k (q_ref + v_ref h - q) + c v_ref) - (c + k h) h q'_end`, bounded by
//! `max_force h`. The first term is the push, the second the damping `C`
//! that [`JointSpace`](super::JointSpace) adds to the mass matrix. A servo
//! whose force at the current velocity already reaches its limit (an effort
//! command's saturated servo, a free joint's zero limit) pushes with the
//! limit and resists no change of velocity within the step.

use nalgebra::DVector;
use rapier3d::prelude::{MotorModel, Multibody};

use crate::predict::Step;

/// The servos of one multibody over the coming step.
pub(crate) struct Servos {
    /// The explicit generalised impulse over the step, N m s or N s per
    /// degree of freedom (zero where there is no force-based motor).
    pub push: DVector<f64>,
    /// The diagonal of `C`: the implicit damping times the step, kg m^2 or
    /// kg per degree of freedom, `(N + 1)/(2N) (c + k h) dt` over `N`
    /// substeps (zero for a saturated servo).
    pub damping: Vec<f64>,
}

impl Servos {
    /// The servos of `multibody` with the targets they hold now: set the
    /// motors before the plugin's `apply` for these to be the step's.
    pub fn of(multibody: &Multibody, step: &Step) -> Servos {
        let ndofs = multibody.ndofs();
        let velocity = multibody.generalized_velocity();
        let substeps = (step.dt / step.substep).round().max(1.0);
        let weight = (substeps + 1.0) / (2.0 * substeps) * step.dt;
        let mut push = DVector::zeros(ndofs);
        let mut damping = vec![0.0; ndofs];
        for link in multibody.links() {
            let joint = link.joint();
            let data = &joint.data;
            let mut dof = link.assembly_id();
            for (axis, &coord) in joint.coords().iter().enumerate() {
                if (data.locked_axes.bits() >> axis) & 1 == 1 {
                    continue;
                }
                let motor = &data.motors[axis];
                let motored = (data.motor_axes.bits() >> axis) & 1 == 1;
                if motored && motor.model == MotorModel::ForceBased && dof < ndofs {
                    let (c, k) = (motor.damping as f64, motor.stiffness as f64);
                    let (q_ref, v_ref) = (motor.target_pos as f64, motor.target_vel as f64);
                    let explicit = k * (q_ref + v_ref * step.substep - coord as f64) + c * v_ref;
                    let implicit = (c + k * step.substep).max(0.0);
                    // A negative or NaN limit is none (rapier's own bound
                    // would then be meaningless too).
                    let limit = match motor.max_force as f64 {
                        l if l >= 0.0 => l,
                        _ => f64::INFINITY,
                    };
                    let total = explicit - implicit * velocity[dof] as f64;
                    if total.abs() >= limit {
                        push[dof] = step.dt * limit.copysign(total);
                    } else {
                        push[dof] = step.dt * explicit;
                        damping[dof] = weight * implicit;
                    }
                }
                dof += 1;
            }
        }
        Servos { push, damping }
    }
}
