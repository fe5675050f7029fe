//! `[[bodies]]`: rigid intruders of a primitive shape or a mesh.

use std::path::PathBuf;

use serde::Deserialize;

use super::Vec3;

/// A rigid body. Every primitive is centred on the body origin with its axis
/// along body z (a cone's origin is the midpoint of its axis: apex at
/// `-height/2`, pointing down at identity orientation); a mesh is used as
/// written in its own file's frame. Which of the geometry fields a shape
/// takes: sphere `radius`; cylinder `radius`, `height`; cone `height` and
/// `radius` or `half_angle_deg`; box `size`; mesh `mesh`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Unique name.
    pub name: String,
    /// The kind of shape.
    pub shape: ShapeKind,
    /// Radius (a cone's base radius), m.
    #[serde(default)]
    pub radius: Option<f64>,
    /// Height of a cylinder or cone, m.
    #[serde(default)]
    pub height: Option<f64>,
    /// A cone's half angle at the apex, degrees (instead of `radius`).
    #[serde(default)]
    pub half_angle_deg: Option<f64>,
    /// A box's full edge lengths, m.
    #[serde(default)]
    pub size: Option<Vec3>,
    /// A mesh file (STL or OBJ), relative to the scene file's folder.
    #[serde(default)]
    pub mesh: Option<PathBuf>,
    /// Mass, kg (a dynamic body needs one; uniform density).
    #[serde(default)]
    pub mass: Option<f64>,
    /// World position of the body origin, m.
    #[serde(default)]
    pub position: Vec3,
    /// Roll, pitch, yaw about the fixed x, y, z axes, degrees.
    #[serde(default)]
    pub orientation_rpy_deg: Vec3,
    /// Initial velocity of the body origin, m/s, world frame.
    #[serde(default)]
    pub velocity: Vec3,
    /// Initial angular velocity, rad/s, world frame.
    #[serde(default)]
    pub angular_velocity: Vec3,
    /// How it moves (default dynamic).
    #[serde(default)]
    pub motion: Motion,
    /// Facet edge length of a generated primitive, m (default 1/50 of its
    /// radius; a box is exact at any resolution and gets one facet per face).
    #[serde(default)]
    pub resolution: Option<f64>,
    /// Relative force tolerance the primitive's facets are chosen for
    /// (instead of `resolution`).
    #[serde(default)]
    pub tolerance: Option<f64>,
}

/// The kind of a body's shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShapeKind {
    /// A sphere of `radius`.
    Sphere,
    /// A cylinder of `radius` and `height` along z.
    Cylinder,
    /// A cone along z, apex down.
    Cone,
    /// A box of full edge lengths `size`.
    Box,
    /// A closed triangle mesh from a file.
    Mesh,
}

impl ShapeKind {
    /// The name scene files use.
    pub fn name(self) -> &'static str {
        match self {
            ShapeKind::Sphere => "sphere",
            ShapeKind::Cylinder => "cylinder",
            ShapeKind::Cone => "cone",
            ShapeKind::Box => "box",
            ShapeKind::Mesh => "mesh",
        }
    }
}

/// How a body moves.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Motion {
    /// Integrated under gravity and the granular force.
    #[default]
    Dynamic,
    /// Prescribed constant velocity (e.g. quasi-static lowering): the
    /// granular force on it is read back.
    Kinematic,
}

impl Body {
    /// The pose of the body frame in the world: `position` (m), then
    /// `orientation_rpy_deg` about the fixed axes.
    pub fn world_from_body(&self) -> nalgebra::Isometry3<f64> {
        nalgebra::Isometry3::from_parts(
            self.position.vector().into(),
            self.orientation_rpy_deg.rpy_deg_rotation(),
        )
    }

    /// A body of `shape` named `name` at rest at the origin, every optional
    /// field unset (set the shape's geometry fields before use).
    pub fn new(name: &str, shape: ShapeKind) -> Self {
        Body {
            name: name.to_string(),
            shape,
            radius: None,
            height: None,
            half_angle_deg: None,
            size: None,
            mesh: None,
            mass: None,
            position: Vec3::ZERO,
            orientation_rpy_deg: Vec3::ZERO,
            velocity: Vec3::ZERO,
            angular_velocity: Vec3::ZERO,
            motion: Motion::Dynamic,
            resolution: None,
            tolerance: None,
        }
    }
}
