//! Handing rapier a body's granular wrench (its user force and torque).

use rapier3d::prelude::RigidBody;
use sandsim_law::Wrench;

use crate::adapter::vector_to_rapier;

/// Replaces the user force and torque of `body` by `applied` (torque about
/// the centre of mass); returns whether a non-zero wrench was set.
pub(crate) fn set_user_wrench(body: &mut RigidBody, applied: &Wrench) -> bool {
    body.reset_forces(false);
    body.reset_torques(false);
    if applied.force.norm() > 0.0 || applied.torque.norm() > 0.0 {
        body.add_force(vector_to_rapier(&applied.force), true);
        body.add_torque(vector_to_rapier(&applied.torque), true);
        true
    } else {
        false
    }
}
