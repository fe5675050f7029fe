//! The one place where rapier's glam types (f32) meet the law crate's
//! nalgebra types (f64).

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rapier3d::math::{Pose, Vector};

/// A rapier vector (f32) as an f64 nalgebra vector.
pub fn vector_from_rapier(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x as f64, v.y as f64, v.z as f64)
}

/// An f64 nalgebra vector as a rapier vector (f32; the caller checks finiteness).
pub fn vector_to_rapier(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

/// A rapier pose as an f64 isometry (the quaternion is renormalised in f64).
pub fn isometry_from_rapier(p: &Pose) -> Isometry3<f64> {
    let q = p.rotation;
    Isometry3::from_parts(
        Translation3::from(vector_from_rapier(p.translation)),
        UnitQuaternion::from_quaternion(Quaternion::new(
            q.w as f64, q.x as f64, q.y as f64, q.z as f64,
        )),
    )
}

/// An f64 isometry as a rapier pose (f32; the caller checks finiteness).
pub fn isometry_to_rapier(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        vector_to_rapier(&iso.translation.vector),
        rapier3d::math::Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32)
            .normalize(),
    )
}

/// The pose of a collider in its parent body's frame (identity for a
/// collider without an offset).
pub fn collider_offset(collider: &rapier3d::prelude::Collider) -> Isometry3<f64> {
    collider
        .position_wrt_parent()
        .map(isometry_from_rapier)
        .unwrap_or_else(Isometry3::identity)
}
