//! The rules every scene field is checked by, and the bounds of the scene
//! format: each error names the scene file and the field.

use std::path::Path;

use nalgebra::Vector3;

use crate::error::SceneError;
use crate::model::Vec3;

/// Smallest time step of a scene, s (rapier steps in f32: below 1e-6 s the
/// step itself loses precision).
pub const TIMESTEP_MIN: f64 = 1e-6;
/// Largest time step, s.
pub const TIMESTEP_MAX: f64 = 1.0;
/// Most steps a scene may ask for.
pub const STEPS_MAX: f64 = 1e9;
/// Largest accepted length (radius, height, size, resolution), m.
pub const LENGTH_MAX: f64 = 1e3;
/// Smallest accepted length of a body's dimension, m.
pub const LENGTH_MIN: f64 = 1e-6;
/// Largest accepted coordinate (positions, surface, floor), m.
pub const COORDINATE_MAX: f64 = 1e4;
/// Largest accepted speed component, m/s.
pub const SPEED_MAX: f64 = 1e4;
/// Largest accepted angular speed component, rad/s.
pub const ANGULAR_SPEED_MAX: f64 = 1e5;

/// Makes the errors of one scene file.
pub(crate) struct Fail<'a> {
    pub file: &'a Path,
}

impl Fail<'_> {
    /// An error about `field`.
    pub fn at(&self, field: impl Into<String>, message: impl Into<String>) -> SceneError {
        SceneError::new(self.file, field, message)
    }

    pub fn finite(&self, field: &str, v: f64) -> Result<f64, SceneError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.at(field, format!("must be a finite number, got {v}")))
        }
    }

    pub fn positive(&self, field: &str, v: f64) -> Result<f64, SceneError> {
        self.finite(field, v)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.at(field, format!("must be > 0, got {}", num(v))))
        }
    }

    /// `v` finite within `[min, max]`.
    pub fn within(&self, field: &str, v: f64, min: f64, max: f64) -> Result<f64, SceneError> {
        if !v.is_finite() || v < min || v > max {
            return Err(self.at(
                field,
                format!("must be a finite number within [{min}, {max}], got {v}"),
            ));
        }
        Ok(v)
    }

    pub fn at_most(&self, field: &str, v: f64, max: f64, what: &str) -> Result<f64, SceneError> {
        if v.abs() > max {
            Err(self.at(
                field,
                format!(
                    "{what} must be within {} in magnitude, got {}",
                    num(max),
                    num(v)
                ),
            ))
        } else {
            Ok(v)
        }
    }

    /// A body dimension: a length from [`LENGTH_MIN`] to [`LENGTH_MAX`].
    pub fn length(&self, field: &str, v: f64) -> Result<f64, SceneError> {
        self.positive(field, v)?;
        if !(LENGTH_MIN..=LENGTH_MAX).contains(&v) {
            return Err(self.at(
                field,
                format!(
                    "must lie between {} and {} m, got {}",
                    num(LENGTH_MIN),
                    num(LENGTH_MAX),
                    num(v)
                ),
            ));
        }
        Ok(v)
    }

    /// Every component of `v` finite and at most `max` in magnitude.
    pub fn vector(
        &self,
        field: &str,
        v: &Vec3,
        max: f64,
        what: &str,
    ) -> Result<Vector3<f64>, SceneError> {
        for (i, x) in v.0.iter().enumerate() {
            self.finite(&format!("{field}[{i}]"), *x)?;
        }
        for (i, x) in v.0.iter().enumerate() {
            self.at_most(&format!("{field}[{i}]"), *x, max, what)?;
        }
        Ok(v.vector())
    }

    /// A relative force tolerance: a number in (0, 1).
    pub fn tolerance(&self, field: &str, t: f64) -> Result<f64, SceneError> {
        if t > 0.0 && t < 1.0 {
            Ok(t)
        } else {
            Err(self.at(
                field,
                format!("a relative force tolerance must be in (0, 1), got {t}"),
            ))
        }
    }
}

pub(crate) use sandsim_law::input::number as num;
