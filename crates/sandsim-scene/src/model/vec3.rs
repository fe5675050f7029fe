//! The one vector of the scene format: `[x, y, z]`, and roll-pitch-yaw angles.

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Deserializer};

/// Three components `[x, y, z]` of a scene vector, in the units of its field
/// (m, m/s, rad/s, m/s^2, or degrees for roll, pitch, yaw).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vec3(pub [f64; 3]);

impl Vec3 {
    /// The zero vector.
    pub const ZERO: Vec3 = Vec3([0.0; 3]);

    /// As an nalgebra vector.
    pub fn vector(&self) -> Vector3<f64> {
        Vector3::from(self.0)
    }

    /// Roll, pitch, yaw in degrees about the fixed x, y, z axes (the URDF
    /// convention) as a rotation.
    pub fn rpy_deg_rotation(&self) -> UnitQuaternion<f64> {
        let [r, p, y] = self.0.map(f64::to_radians);
        UnitQuaternion::from_euler_angles(r, p, y)
    }
}

impl From<Vector3<f64>> for Vec3 {
    fn from(v: Vector3<f64>) -> Self {
        Vec3([v.x, v.y, v.z])
    }
}

impl<'de> Deserialize<'de> for Vec3 {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        match <[f64; 3]>::try_from(v.as_slice()) {
            Ok(a) => Ok(Vec3(a)),
            Err(_) => Err(serde::de::Error::custom(format!(
                "must have exactly 3 components [x, y, z], got {}",
                v.len()
            ))),
        }
    }
}
