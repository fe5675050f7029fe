//! `[[robots]]`: what can be checked without the URDF (the URDF itself, the
//! feet patterns and the controller's joints are checked when the robot is built).

use nalgebra::{Isometry3, Translation3};
use sandsim_urdf::JointModel;
use sandsim_urdf::actuators::Gains;

use super::rules::{COORDINATE_MAX, Fail};
use crate::error::SceneError;
use crate::model::{Armature, Coupling, Robot};

/// The largest armature a joint may have, kg m^2 (kg): an industrial arm's
/// base axis reflects some 20 kg m^2; far beyond that the multibody's mass
/// matrix (rapier's, in f32) loses the links' own inertia to rounding.
const ARMATURE_MAX: f64 = 100.0;

/// A robot whose numbers are checked.
#[derive(Clone, Debug)]
pub(crate) struct CheckedRobot {
    pub index: usize,
    /// Pose of the root link in the world.
    pub world_from_root: Isometry3<f64>,
    pub resolution: sandsim_urdf::Resolution,
}

impl CheckedRobot {
    /// The robot's place in the scene file, e.g. `robots[0]`.
    pub fn field(&self) -> String {
        format!("robots[{}]", self.index)
    }
}

/// Checks robot `index`.
pub(crate) fn check(r: &Robot, index: usize, fail: &Fail) -> Result<CheckedRobot, SceneError> {
    let at = |name: &str| format!("robots[{index}].{name}");
    if r.feet.is_empty() {
        return Err(fail.at(
            at("feet"),
            "must name at least one link pattern: a robot without feet never touches the sand",
        ));
    }
    let mut resolution = sandsim_urdf::Resolution {
        default: r
            .resolution
            .map(|e| fail.within(&at("resolution"), e, 1e-6, 1e3))
            .transpose()?,
        links: Vec::new(),
    };
    for (i, l) in r.link_resolution.iter().enumerate() {
        let edge = fail.within(
            &at(&format!("link_resolution[{i}].edge")),
            l.edge,
            1e-6,
            1e3,
        )?;
        resolution.links.push((l.links.clone(), edge));
    }
    if let Some(name) = &r.name {
        if name.trim().is_empty() {
            return Err(fail.at(at("name"), "must not be empty"));
        }
    }
    let position = fail.vector(
        &at("position"),
        &r.position,
        COORDINATE_MAX,
        "a coordinate (m)",
    )?;
    for (i, x) in r.orientation_rpy_deg.0.iter().enumerate() {
        fail.finite(&format!("{}[{i}]", at("orientation_rpy_deg")), *x)?;
    }
    if r.coupling == Some(Coupling::Multibody) && r.joints != JointModel::Multibody {
        return Err(fail.at(
            at("coupling"),
            "\"multibody\" needs joints = \"multibody\": the feet are held together through the multibody's mass matrix (with impulse joints use coupling = \"links\" or leave the key out)",
        ));
    }
    match &r.armature {
        Some(Armature::Every(a)) => {
            fail.within(&at("armature"), *a, 0.0, ARMATURE_MAX)?;
        }
        Some(Armature::Joints(joints)) => {
            if joints.is_empty() {
                return Err(fail.at(
                    at("armature"),
                    "an empty table gives no joint an armature: name joints, or leave the key out",
                ));
            }
            for (name, a) in joints {
                fail.within(&at(&format!("armature.{name}")), *a, 0.0, ARMATURE_MAX)?;
            }
        }
        None => {}
    }
    if r.armature.is_some() && r.joints != JointModel::Multibody {
        return Err(fail.at(
            at("armature"),
            "needs joints = \"multibody\": rapier's impulse joints have no joint coordinate to add a rotor's inertia to",
        ));
    }
    let Gains { stiffness, damping } = r.gains;
    fail.within(&at("gains.stiffness"), stiffness, 0.0, 1e9)?;
    fail.within(&at("gains.damping"), damping, 0.0, 1e9)?;
    let controller = &r.controller;
    fail.within(&at("controller.start"), controller.start, 0.0, 1e9)?;
    controller
        .gait
        .check()
        .map_err(|e| fail.at(at(&format!("controller.{}", e.field)), e.message))?;
    Ok(CheckedRobot {
        index,
        world_from_root: Isometry3::from_parts(
            Translation3::from(position),
            r.orientation_rpy_deg.rpy_deg_rotation(),
        ),
        resolution,
    })
}
