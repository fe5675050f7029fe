//! Every number of a URDF finite and within what rapier (f32) can hold
//! meaningfully; sizes positive; joint axes not zero; limits ordered.

use std::path::Path;

use crate::urdf_rs::{self, Geometry, JointType};
use crate::UrdfError;
use sandsim_law::input::number;

/// Largest coordinate of an origin, and largest size of a geometry, m.
pub const LENGTH_MAX: f64 = 1e3;
/// Largest angle of an origin's roll, pitch or yaw, rad (rapier holds
/// angles in f32: within 100 rad their rounding stays below 1e-5 rad).
pub const ANGLE_MAX: f64 = 100.0;
/// Largest mass of a link, kg (as a scene body's).
pub const MASS_MAX: f64 = 1e6;
/// Largest entry of a link's inertia tensor, kg m^2.
pub const INERTIA_MAX: f64 = 1e9;
/// Largest joint limit, rad or m, and largest effort (N m or N) and speed
/// (rad/s or m/s) limit.
pub const LIMIT_MAX: f64 = 1e6;

/// Every number finite and within its bound, every size and mass positive.
pub(crate) fn check(file: &Path, robot: &urdf_rs::Robot) -> Result<(), UrdfError> {
    let fail = |place: String, message: String| UrdfError::BadValue {
        file: file.to_path_buf(),
        place,
        message,
    };
    let bounded = |place: String, values: &[f64], max: f64, what: &str| match values
        .iter()
        .find(|v| !v.is_finite())
    {
        Some(v) => Err(fail(place, format!("{v} is not a finite number"))),
        None => match values.iter().find(|v| v.abs() > max) {
            Some(&v) => Err(fail(
                place,
                format!(
                    "{} is beyond the largest {what}, {}",
                    number(v),
                    number(max)
                ),
            )),
            None => Ok(()),
        },
    };
    let origin = |place: String, o: &urdf_rs::Pose| -> Result<(), UrdfError> {
        bounded(
            place.clone() + " origin xyz",
            &o.xyz.0,
            LENGTH_MAX,
            "coordinate (m)",
        )?;
        bounded(place + " origin rpy", &o.rpy.0, ANGLE_MAX, "angle (rad)")
    };
    let geometry = |place: String, g: &Geometry| -> Result<(), UrdfError> {
        let sizes: Vec<f64> = match g {
            Geometry::Box { size } => size.0.to_vec(),
            Geometry::Cylinder { radius, length } | Geometry::Capsule { radius, length } => {
                vec![*radius, *length]
            }
            Geometry::Sphere { radius } => vec![*radius],
            Geometry::Mesh { scale, .. } => {
                if let Some(s) = scale {
                    bounded(place.clone() + " mesh scale", &s.0, LENGTH_MAX, "scale")?;
                    if s.0.contains(&0.0) {
                        return Err(fail(place + " mesh scale", "has a zero component".into()));
                    }
                }
                vec![]
            }
        };
        match sizes.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
            Some(v) => Err(fail(place, format!("size {v} must be a positive number"))),
            None => bounded(place, &sizes, LENGTH_MAX, "size (m)"),
        }
    };
    for link in &robot.links {
        let l = format!("link {}", crate::shown(&link.name));
        let i = &link.inertial;
        origin(format!("{l} inertial"), &i.origin)?;
        bounded(
            format!("{l} inertial mass"),
            &[i.mass.value],
            MASS_MAX,
            "mass (kg)",
        )?;
        if i.mass.value < 0.0 {
            return Err(fail(
                format!("{l} inertial mass"),
                format!("{} must not be negative", i.mass.value),
            ));
        }
        let t = &i.inertia;
        bounded(
            format!("{l} inertia"),
            &[t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz],
            INERTIA_MAX,
            "moment of inertia (kg m^2)",
        )?;
        for (k, v) in link.visual.iter().enumerate() {
            origin(format!("{l} visual[{k}]"), &v.origin)?;
            geometry(format!("{l} visual[{k}] geometry"), &v.geometry)?;
        }
        for (k, c) in link.collision.iter().enumerate() {
            origin(format!("{l} collision[{k}]"), &c.origin)?;
            geometry(format!("{l} collision[{k}] geometry"), &c.geometry)?;
        }
    }
    for joint in &robot.joints {
        let j = format!("joint {}", crate::shown(&joint.name));
        origin(j.clone(), &joint.origin)?;
        let axis = &joint.axis.xyz.0;
        bounded(j.clone() + " axis", axis, LENGTH_MAX, "axis component")?;
        let moves = !matches!(joint.joint_type, JointType::Fixed | JointType::Floating);
        if moves && axis.iter().all(|&a| a == 0.0) {
            return Err(fail(j + " axis", "must not be zero".into()));
        }
        let lim = &joint.limit;
        bounded(
            j.clone() + " limit",
            &[lim.lower, lim.upper, lim.effort, lim.velocity],
            LIMIT_MAX,
            "limit",
        )?;
        if lim.effort < 0.0 || lim.velocity < 0.0 {
            return Err(fail(
                j + " limit",
                format!(
                    "effort {} and velocity {} must not be negative",
                    lim.effort, lim.velocity
                ),
            ));
        }
        let limited = matches!(joint.joint_type, JointType::Revolute | JointType::Prismatic);
        if limited && lim.lower > lim.upper {
            return Err(fail(
                j + " limit",
                format!("lower {} is above upper {}", lim.lower, lim.upper),
            ));
        }
        if let Some(d) = &joint.dynamics {
            bounded(
                j.clone() + " dynamics",
                &[d.damping, d.friction],
                LIMIT_MAX,
                "value",
            )?;
            if d.damping < 0.0 || d.friction < 0.0 {
                return Err(fail(
                    j + " dynamics",
                    "damping and friction must not be negative".into(),
                ));
            }
        }
    }
    Ok(())
}
