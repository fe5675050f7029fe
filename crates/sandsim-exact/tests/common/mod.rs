//! Helpers shared by the integration tests: poses, descending states, relative errors.
#![allow(dead_code)]

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use sandsim_law::BodyState;

/// Pose from a translation (m) and roll, pitch, yaw (rad, fixed axes x, y, z).
pub fn pose(t: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(t[0], t[1], t[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// A state moving down at `speed` (m/s).
pub fn descending(world_from_body: Isometry3<f64>, speed: f64) -> BodyState {
    BodyState::translating(world_from_body, Vector3::new(0.0, 0.0, -speed))
}

/// Relative difference |a - b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
