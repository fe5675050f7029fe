//! A robot joint's state and its motor, the same for a multibody link and an
//! impulse joint.
//!
//! A multibody keeps the joint's coordinate (unwrapped) and velocity; an
//! impulse joint has only its two bodies, so its angle or slide is read from
//! their poses (angles within (-pi, pi]) and its rate from their velocities.

use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::{GenericJoint, Multibody, PhysicsWorld, RigidBodyHandle};
use sandsim_rapier::adapter::{isometry_from_rapier, vector_from_rapier, vector_to_rapier};

use crate::JointHandle;

/// A joint's position along its axis (rad, wrapped into (-pi, pi], for an
/// impulse joint; unwrapped for a multibody's; m for a slide) and its rate
/// (rad/s or m/s). `None` if the joint or its bodies are gone.
pub(crate) fn read(world: &PhysicsWorld, handle: JointHandle, linear: bool) -> Option<(f64, f64)> {
    match handle {
        JointHandle::Multibody(h) => {
            let (multibody, link) = world.multibody_joints.get(h)?;
            let link = multibody.link(link)?;
            let coord = if linear { 0 } else { 3 };
            let velocity = multibody
                .generalized_velocity()
                .get(link.assembly_id())
                .copied()
                .unwrap_or(0.0);
            Some((link.joint().coords()[coord] as f64, velocity as f64))
        }
        JointHandle::Impulse(h) => {
            let joint = world.impulse_joints.get(h)?;
            let b1 = world.bodies.get(joint.body1())?;
            let b2 = world.bodies.get(joint.body2())?;
            let frame1: Isometry3<f64> = isometry_from_rapier(b1.position())
                * isometry_from_rapier(&joint.data.local_frame1);
            let frame2: Isometry3<f64> = isometry_from_rapier(b2.position())
                * isometry_from_rapier(&joint.data.local_frame2);
            // The joint's axis is its frames' x (rapier's URDF loader puts it there).
            let axis = frame1.rotation * Vector3::x();
            let relative = frame1.inverse() * frame2;
            if linear {
                // The slide: frame 2's origin in frame 1; its rate, the
                // velocity of that point on body 2 relative to body 1.
                let at = vector_to_rapier(&frame2.translation.vector);
                let velocity_at =
                    |b: &rapier3d::prelude::RigidBody| vector_from_rapier(b.velocity_at_point(at));
                let rate = (velocity_at(b2) - velocity_at(b1)).dot(&axis);
                Some((relative.translation.vector.x, rate))
            } else {
                let q = relative.rotation.quaternion();
                // q and -q are one rotation: the angle in (-pi, pi].
                let (x, w) = if q.w < 0.0 { (-q.i, -q.w) } else { (q.i, q.w) };
                let angle = 2.0 * x.atan2(w);
                let rate =
                    (vector_from_rapier(b2.angvel()) - vector_from_rapier(b1.angvel())).dot(&axis);
                Some((angle, rate))
            }
        }
    }
}

/// Hands the joint's description to `edit` (to set its motor) and returns the
/// rigid body of its child link (to wake it), or `None` if it is gone.
pub(crate) fn edit(
    world: &mut PhysicsWorld,
    handle: JointHandle,
    edit: impl FnOnce(&mut GenericJoint),
) -> Option<RigidBodyHandle> {
    match handle {
        JointHandle::Multibody(h) => {
            let (multibody, link) = world.multibody_joints.get_mut(h)?;
            let link = multibody.link_mut(link)?;
            edit(&mut link.joint.data);
            Some(link.rigid_body_handle())
        }
        JointHandle::Impulse(h) => {
            let joint = world.impulse_joints.get_mut(h, false)?;
            edit(&mut joint.data);
            Some(joint.body2())
        }
    }
}

/// Sets the armature of a multibody joint's coordinate (kg m^2 for a turning
/// joint, kg for a slide): rapier adds it to the joint's diagonal of the
/// multibody's mass matrix. Returns false if the joint is not a multibody's
/// (an impulse joint has no joint coordinate to add it to) or is gone.
pub(crate) fn set_armature(world: &mut PhysicsWorld, handle: JointHandle, armature: f64) -> bool {
    let JointHandle::Multibody(h) = handle else {
        return false;
    };
    let Some((multibody, link)) = world.multibody_joints.get_mut(h) else {
        return false;
    };
    let Some(dof) = multibody.link(link).map(|l| l.assembly_id()) else {
        return false;
    };
    match multibody.armature_mut().get_mut(dof) {
        Some(a) => {
            *a = armature as f32;
            true
        }
        None => false,
    }
}

/// The apparent inertia of each multibody joint of `handles` (kg m^2, or
/// kg for a slide) with every other coordinate of its multibody free:
/// `1 / (M^-1)_ii` at the current pose, armature included (rapier's
/// `Multibody::dof_inverse_inertia`). Computed on copies of the bodies (their
/// mass properties brought up to date, which rapier does only when it steps)
/// and of each multibody: the world is not changed. `None` for an impulse
/// joint, a joint that is gone or a value that is not finite and positive.
pub(crate) fn apparent_inertias(world: &PhysicsWorld, handles: &[JointHandle]) -> Vec<Option<f64>> {
    let mut bodies = world.bodies.clone();
    // Per multibody (by its root's body): its copy, whose coordinates are
    // resolved (a fixed root loses its six), and the diagonal of M^-1.
    let mut diagonals: Vec<(RigidBodyHandle, Multibody, Vec<f64>)> = Vec::new();
    let mut inertia = |handle: JointHandle| {
        let JointHandle::Multibody(h) = handle else {
            return None;
        };
        let (multibody, link) = world.multibody_joints.get(h)?;
        let root = multibody.root().rigid_body_handle();
        if !diagonals.iter().any(|(r, _, _)| *r == root) {
            for l in multibody.links() {
                if let Some(body) = bodies.get_mut(l.rigid_body_handle()) {
                    body.recompute_mass_properties_from_colliders(&world.colliders);
                }
            }
            let mut copy = multibody.clone();
            let diagonal = copy.dof_inverse_inertia(&bodies);
            diagonals.push((root, copy, diagonal.iter().map(|&x| x as f64).collect()));
        }
        let (_, copy, diagonal) = diagonals.iter().find(|(r, _, _)| *r == root)?;
        let inverse = *diagonal.get(copy.link(link)?.assembly_id())?;
        (inverse.is_finite() && inverse > 0.0).then(|| 1.0 / inverse)
    };
    handles.iter().map(|&h| inertia(h)).collect()
}

/// `angle` wrapped into (-pi, pi].
pub(crate) fn wrapped(angle: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let w = angle - two_pi * (angle / two_pi).round();
    if w <= -std::f64::consts::PI {
        w + two_pi
    } else {
        w
    }
}
