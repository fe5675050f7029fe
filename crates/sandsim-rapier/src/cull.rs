//! Culling: a body whose tracked colliders lie wholly above the free surface,
//! even after this step's motion, gets exactly the zero wrench without any
//! evaluation. Two tests, both conservative: a quick one in rapier's f32 on
//! the untouched body, then an exact one in f64 with the free twist.

use nalgebra::{Isometry3, Point3};
use rapier3d::prelude::{ColliderSet, RigidBody};

use crate::adapter::{collider_offset, vector_to_rapier};
use crate::predict::Step;
use crate::tracked::Tracked;

/// How far a body can move before its predicted pose.
pub(crate) struct Motion {
    /// Centre of mass, world frame, m.
    pub com: Point3<f64>,
    /// Largest speed of the centre of mass over the step, m/s.
    pub speed: f64,
    /// Angular speed, rad/s.
    pub spin: f64,
    /// How far ahead the pose is predicted, s.
    pub ahead: f64,
}

/// Whether every tracked collider `members` of a body lies wholly above the
/// free surface `surface` (m) at any pose up to `motion.ahead` seconds on:
/// then the law gives exactly zero and nothing needs evaluating.
pub(crate) fn above_surface(
    tracked: &[Tracked],
    colliders: &ColliderSet,
    members: &[usize],
    world_from_body: &Isometry3<f64>,
    motion: &Motion,
    surface: f64,
) -> bool {
    let Motion {
        com,
        speed,
        spin,
        ahead,
    } = *motion;
    members.iter().all(|&i| {
        let t = &tracked[i];
        let Some(collider) = colliders.get(t.collider) else {
            return true;
        };
        let center = world_from_body * (collider_offset(collider) * t.facets.center());
        let radius = t.facets.center_radius();
        // How far any point of the collider can move before the predicted pose.
        let travel = ahead * (speed + spin * ((center - com).norm() + radius));
        let margin = 1e-9 * (1.0 + radius);
        center.z - radius - travel - margin > surface
    })
}

/// The quick culling test, in rapier's f32: every tracked collider's
/// bounding sphere lies above the surface, with a margin for the rounding,
/// at any pose up to `horizon` seconds on. Conservative: where it says
/// yes, the exact test would too.
pub(crate) fn surely_above(
    tracked: &[Tracked],
    colliders: &ColliderSet,
    members: &[usize],
    body: &RigidBody,
    step: &Step,
    horizon: f64,
    surface: f64,
) -> bool {
    let surface = surface as f32;
    let pose = body.position();
    let com = body.mass_properties().world_com;
    let v = body.linvel();
    let g = vector_to_rapier(&step.gravity) * body.gravity_scale();
    let speed = v.length().max((v + g * step.dt as f32).length());
    let spin = body.angvel().length();
    let horizon = horizon as f32;
    if !(speed.is_finite() && spin.is_finite()) {
        return false;
    }
    // Plain scalars: glam's vector temporaries stalled on store forwarding here.
    let rotate = |q: &rapier3d::math::Rotation, p: [f32; 3]| -> [f32; 3] {
        // p + 2 w (u x p) + 2 u x (u x p), u the vector part of q.
        let (w, u) = (q.w, [q.x, q.y, q.z]);
        let t = [
            2.0 * (u[1] * p[2] - u[2] * p[1]),
            2.0 * (u[2] * p[0] - u[0] * p[2]),
            2.0 * (u[0] * p[1] - u[1] * p[0]),
        ];
        [
            p[0] + w * t[0] + (u[1] * t[2] - u[2] * t[1]),
            p[1] + w * t[1] + (u[2] * t[0] - u[0] * t[2]),
            p[2] + w * t[2] + (u[0] * t[1] - u[1] * t[0]),
        ]
    };
    let transform = |pose: &rapier3d::math::Pose, p: [f32; 3]| -> [f32; 3] {
        let r = rotate(&pose.rotation, p);
        [
            r[0] + pose.translation.x,
            r[1] + pose.translation.y,
            r[2] + pose.translation.z,
        ]
    };
    let (cx, cy, cz) = (com.x, com.y, com.z);
    members.iter().all(|&i| {
        let t = &tracked[i];
        let Some(collider) = colliders.get(t.collider) else {
            return true;
        };
        let (local, radius) = t.sphere;
        let local = [local.x, local.y, local.z];
        let in_body = match collider.position_wrt_parent() {
            Some(offset) => transform(offset, local),
            None => local,
        };
        let c = transform(pose, in_body);
        let lever = ((c[0] - cx).powi(2) + (c[1] - cy).powi(2) + (c[2] - cz).powi(2)).sqrt();
        let travel = horizon * (speed + spin * (lever + radius));
        // f32 rounding of the poses and of these sums, generously.
        let size = c[0].abs().max(c[1].abs()).max(c[2].abs());
        let margin = 1e-5 * (size + radius + surface.abs()) + 1e-9;
        c[2] - radius - travel - margin > surface
    })
}
