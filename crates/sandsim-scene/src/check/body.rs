//! `[[bodies]]`: each body's shape, mass, pose, twist and resolution.

use std::path::PathBuf;

use nalgebra::{Isometry3, Translation3, Vector3};
use sandsim_exact::accuracy::ExactShape;

use super::rules::{
    ANGULAR_SPEED_MAX, COORDINATE_MAX, Fail, LENGTH_MAX, LENGTH_MIN, SPEED_MAX, num,
};
use crate::error::SceneError;
use crate::model::{Body, Motion, Scene, ShapeKind};

/// Facet edge length of generated primitives when a body gives no
/// `resolution`, as a fraction of its size (radius, or a cone's base radius).
pub const DEFAULT_EDGE_FRACTION: f64 = 1.0 / 50.0;

/// The geometry of a body, in its body frame (m).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Sphere of `radius`, centred on the origin.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// Cylinder along z, centred on the origin.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Height, m.
        height: f64,
    },
    /// Cone along z, apex down at -height/2, base at +height/2.
    Cone {
        /// Base radius, m.
        radius: f64,
        /// Height, m.
        height: f64,
    },
    /// Box centred on the origin.
    Box {
        /// Full edge lengths, m.
        size: Vector3<f64>,
    },
    /// A closed triangle mesh from a file, used as written in its own frame.
    Mesh {
        /// Path of the mesh file (resolved against the scene file's folder).
        path: PathBuf,
    },
}

impl Shape {
    /// Characteristic size (m) for the default resolution: the radius (a
    /// cone's base radius), a box's longest edge; `None` for a mesh.
    pub fn size(&self) -> Option<f64> {
        match self {
            Shape::Sphere { radius }
            | Shape::Cylinder { radius, .. }
            | Shape::Cone { radius, .. } => Some(*radius),
            Shape::Box { size } => Some(size.max()),
            Shape::Mesh { .. } => None,
        }
    }

    /// The shape whose force `sandsim-exact` knows exactly (not a mesh).
    pub fn exact(&self) -> Option<ExactShape> {
        match *self {
            Shape::Sphere { radius } => Some(ExactShape::Sphere { radius }),
            Shape::Cylinder { radius, height } => Some(ExactShape::Cylinder { radius, height }),
            Shape::Cone { radius, height } => Some(ExactShape::Cone { radius, height }),
            Shape::Box { size } => Some(ExactShape::Cuboid { size }),
            Shape::Mesh { .. } => None,
        }
    }
}

/// How a body's facets are sized.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum ResolutionChoice {
    /// A mesh file, used as written.
    AsWritten,
    /// Generated at this facet edge, m.
    Edge(f64),
    /// Generated at the coarsest edge of the ladder that meets a relative
    /// force tolerance (asked for by the scene field `field`).
    Tolerance {
        requested: f64,
        field: String,
        exact: ExactShape,
    },
}

/// A validated body.
#[derive(Clone, Debug)]
pub(crate) struct CheckedBody {
    pub index: usize,
    pub shape: Shape,
    pub mass: Option<f64>,
    pub world_from_body: Isometry3<f64>,
    /// Of the body origin, m/s, world frame.
    pub velocity: Vector3<f64>,
    /// rad/s, world frame.
    pub angular_velocity: Vector3<f64>,
    pub motion: Motion,
    pub resolution: ResolutionChoice,
}

impl CheckedBody {
    /// The body's place in the scene file, e.g. `bodies[2]`.
    pub fn field(&self) -> String {
        format!("bodies[{}]", self.index)
    }
}

/// Checks body `index` of `scene`.
pub(crate) fn check(
    b: &Body,
    index: usize,
    scene: &Scene,
    fail: &Fail,
) -> Result<CheckedBody, SceneError> {
    let at = |name: &str| format!("bodies[{index}].{name}");
    if b.name.trim().is_empty() {
        return Err(fail.at(at("name"), "must not be empty"));
    }
    // Which of the optional geometry fields each shape takes.
    let given = [
        ("radius", b.radius.is_some()),
        ("height", b.height.is_some()),
        ("half_angle_deg", b.half_angle_deg.is_some()),
        ("size", b.size.is_some()),
        ("mesh", b.mesh.is_some()),
    ];
    let allowed: &[&str] = match b.shape {
        ShapeKind::Sphere => &["radius"],
        ShapeKind::Cylinder => &["radius", "height"],
        ShapeKind::Cone => &["radius", "height", "half_angle_deg"],
        ShapeKind::Box => &["size"],
        ShapeKind::Mesh => &["mesh"],
    };
    let kind = b.shape.name();
    for (name, present) in given {
        if present && !allowed.contains(&name) {
            return Err(fail.at(at(name), format!("is not used by shape {kind:?}")));
        }
    }
    let need = |name: &str, v: Option<f64>| -> Result<f64, SceneError> {
        let v =
            v.ok_or_else(|| fail.at(at(name), format!("missing, required by shape {kind:?}")))?;
        fail.length(&at(name), v)
    };
    let shape = match b.shape {
        ShapeKind::Sphere => Shape::Sphere {
            radius: need("radius", b.radius)?,
        },
        ShapeKind::Cylinder => Shape::Cylinder {
            radius: need("radius", b.radius)?,
            height: need("height", b.height)?,
        },
        ShapeKind::Cone => {
            let height = need("height", b.height)?;
            let radius = match (b.radius, b.half_angle_deg) {
                (Some(_), Some(_)) => {
                    return Err(fail.at(
                        at("half_angle_deg"),
                        "give either radius or half_angle_deg, not both",
                    ));
                }
                (Some(r), None) => fail.length(&at("radius"), r)?,
                (None, Some(deg)) => {
                    let deg = fail.positive(&at("half_angle_deg"), deg)?;
                    if deg >= 90.0 {
                        return Err(
                            fail.at(at("half_angle_deg"), format!("must be < 90, got {deg}"))
                        );
                    }
                    // The base radius this angle implies must itself be a sane length.
                    let radius = height * deg.to_radians().tan();
                    fail.length(&at("half_angle_deg"), radius).map_err(|_| {
                        fail.at(
                            at("half_angle_deg"),
                            format!(
                                "gives a base radius of {} m for height {} m, outside {} to {} m",
                                num(radius),
                                num(height),
                                num(LENGTH_MIN),
                                num(LENGTH_MAX)
                            ),
                        )
                    })?
                }
                (None, None) => {
                    return Err(fail.at(
                        at("radius"),
                        "missing: a cone needs radius or half_angle_deg",
                    ));
                }
            };
            Shape::Cone { radius, height }
        }
        ShapeKind::Box => {
            let size = b
                .size
                .ok_or_else(|| fail.at(at("size"), "missing, required by shape \"box\""))?;
            for (i, x) in size.0.iter().enumerate() {
                fail.finite(&format!("{}[{i}]", at("size")), *x)?;
            }
            for (i, x) in size.0.iter().enumerate() {
                fail.length(&format!("{}[{i}]", at("size")), *x)?;
            }
            Shape::Box {
                size: size.vector(),
            }
        }
        ShapeKind::Mesh => {
            let mesh = b
                .mesh
                .as_deref()
                .ok_or_else(|| fail.at(at("mesh"), "missing, required by shape \"mesh\""))?;
            if mesh.to_string_lossy().trim().is_empty() {
                return Err(fail.at(at("mesh"), "must name a mesh file"));
            }
            Shape::Mesh {
                path: scene.folder().join(mesh),
            }
        }
    };
    let mass = b.mass.map(|m| fail.positive(&at("mass"), m)).transpose()?;
    if let Some(m) = mass {
        fail.at_most(&at("mass"), m, 1e6, "a mass (kg)")?;
    }
    let position = fail.vector(
        &at("position"),
        &b.position,
        COORDINATE_MAX,
        "a coordinate (m)",
    )?;
    for (i, x) in b.orientation_rpy_deg.0.iter().enumerate() {
        fail.finite(&format!("{}[{i}]", at("orientation_rpy_deg")), *x)?;
    }
    let velocity = fail.vector(&at("velocity"), &b.velocity, SPEED_MAX, "a speed (m/s)")?;
    let angular_velocity = fail.vector(
        &at("angular_velocity"),
        &b.angular_velocity,
        ANGULAR_SPEED_MAX,
        "an angular speed (rad/s)",
    )?;
    let resolution = resolution(b, &shape, index, scene, fail)?;
    Ok(CheckedBody {
        index,
        world_from_body: Isometry3::from_parts(
            Translation3::from(position),
            b.orientation_rpy_deg.rpy_deg_rotation(),
        ),
        shape,
        mass,
        velocity,
        angular_velocity,
        motion: b.motion,
        resolution,
    })
}

/// How the body's facets are sized: its resolution, its tolerance, the
/// world's tolerance, or the default rule.
fn resolution(
    b: &Body,
    shape: &Shape,
    index: usize,
    scene: &Scene,
    fail: &Fail,
) -> Result<ResolutionChoice, SceneError> {
    let at = |name: &str| format!("bodies[{index}].{name}");
    if b.resolution.is_some() && b.tolerance.is_some() {
        return Err(fail.at(
            at("tolerance"),
            "give a resolution or a tolerance, not both",
        ));
    }
    if let (Shape::Mesh { .. }, Some(_)) = (shape, b.tolerance) {
        return Err(fail.at(
            at("tolerance"),
            "a mesh is used as written (its facets are the shape); tolerance applies to generated shapes",
        ));
    }
    let requested = match b.tolerance {
        Some(t) => Some((fail.tolerance(&at("tolerance"), t)?, at("tolerance"))),
        None if b.resolution.is_none() => scene
            .simulation
            .tolerance
            .map(|t| (t, "simulation.tolerance".to_string())),
        None => None,
    };
    Ok(match (shape, b.resolution, requested.zip(shape.exact())) {
        (Shape::Mesh { .. }, Some(_), _) => {
            return Err(fail.at(
                at("resolution"),
                "a mesh is used as written; resolution applies to generated shapes",
            ));
        }
        (Shape::Mesh { .. }, None, _) => ResolutionChoice::AsWritten,
        (_, Some(r), _) => {
            ResolutionChoice::Edge(fail.length(&at("resolution"), r).or_else(|e| {
                // Finer than LENGTH_MIN is allowed; the mesh generator bounds the facet count.
                if r > 0.0 && r.is_finite() && r < LENGTH_MIN {
                    Ok(r)
                } else {
                    Err(e)
                }
            })?)
        }
        (_, None, Some(((requested, field), exact))) => ResolutionChoice::Tolerance {
            requested,
            field,
            exact,
        },
        // Flat faces are integrated exactly: a box needs no subdivision.
        (Shape::Box { size }, None, None) => ResolutionChoice::Edge(size.max()),
        (s, None, None) => ResolutionChoice::Edge(
            s.size()
                .map_or(f64::INFINITY, |size| size * DEFAULT_EDGE_FRACTION),
        ),
    })
}
