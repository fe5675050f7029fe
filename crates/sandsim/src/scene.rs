//! Scene files (`worlds/*.toml`): parsing and validation.
//!
//! Every error names the file and the field at fault, e.g.
//! `worlds/drop.toml: bodies[1].radius: must be > 0, got -0.01`.

use std::collections::HashSet;
use std::fmt;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use sandsim_exact::accuracy::{resolution_for, ExactShape};
use sandsim_law::{Effect, Effects, FacetMesh, Law, Medium, MediumParams, TriMesh};
use serde::Deserialize;

/// Facet edge length of generated primitives when a body gives no
/// `resolution`, as a fraction of its size (radius, or a cone's base radius).
pub const DEFAULT_EDGE_FRACTION: f64 = 1.0 / 50.0;

/// A scene-file error: the file, the dotted path of the field, and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The scene file.
    pub file: PathBuf,
    /// Dotted path of the field at fault, e.g. `bodies[0].radius` (empty for the whole file).
    pub field: String,
    /// What is wrong, one line.
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.field.is_empty() {
            write!(f, "{}: {}", self.file.display(), self.message)
        } else {
            write!(
                f,
                "{}: {}: {}",
                self.file.display(),
                self.field,
                self.message
            )
        }
    }
}

impl std::error::Error for SceneError {}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    simulation: Option<RawSimulation>,
    medium: Option<RawMedium>,
    #[serde(default)]
    bodies: Vec<RawBody>,
    #[serde(default)]
    robots: Vec<crate::robots::RawRobot>,
    ros2: Option<RawRos2>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRos2 {
    namespace: Option<String>,
    domain_id: Option<i64>,
    publish_rate: Option<f64>,
    real_time_factor: Option<f64>,
    mode: Option<String>,
    timeout: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSimulation {
    timestep: Option<f64>,
    duration: Option<f64>,
    gravity: Option<Vec<f64>>,
    tolerance: Option<f64>,
    substeps: Option<i64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMedium {
    alpha: Option<f64>,
    friction: Option<f64>,
    density: Option<f64>,
    surface: Option<f64>,
    floor: Option<f64>,
    airflow: Option<f64>,
    drag: Option<f64>,
    effects: Option<Vec<String>>,
    law: Option<String>,
    wall_friction: Option<f64>,
    saturation_depth: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBody {
    name: String,
    shape: String,
    radius: Option<f64>,
    height: Option<f64>,
    half_angle_deg: Option<f64>,
    size: Option<Vec<f64>>,
    mesh: Option<String>,
    mass: Option<f64>,
    position: Option<Vec<f64>>,
    orientation_rpy_deg: Option<Vec<f64>>,
    velocity: Option<Vec<f64>>,
    angular_velocity: Option<Vec<f64>>,
    motion: Option<String>,
    resolution: Option<f64>,
    tolerance: Option<f64>,
}

/// Time stepping of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation {
    /// Time step, s.
    pub timestep: f64,
    /// Simulated duration, s.
    pub duration: f64,
    /// Gravity, m/s^2, world frame (along -z).
    pub gravity: Vector3<f64>,
    /// Relative force tolerance for the generated bodies that set neither
    /// `resolution` nor `tolerance` (see [`Body::tolerance`]).
    pub tolerance: Option<f64>,
    /// Rapier's substeps per time step (its `num_solver_iterations`), 1 to
    /// [`SUBSTEPS_MAX`]; 4 (rapier's default) unless the scene says.
    pub substeps: usize,
}

/// Most substeps per time step a scene may ask for.
pub const SUBSTEPS_MAX: i64 = 64;

/// How a body moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// Integrated under gravity and the granular force.
    Dynamic,
    /// Prescribed constant velocity (e.g. quasi-static lowering).
    Kinematic,
}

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
}

/// A validated body.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Unique name.
    pub name: String,
    /// Geometry.
    pub shape: Shape,
    /// Mass, kg (needed to simulate a dynamic body).
    pub mass: Option<f64>,
    /// Initial pose of the body frame in the world.
    pub world_from_body: Isometry3<f64>,
    /// Initial velocity of the body origin, m/s, world frame.
    pub velocity: Vector3<f64>,
    /// Initial angular velocity, rad/s, world frame.
    pub angular_velocity: Vector3<f64>,
    /// How it moves.
    pub motion: Motion,
    /// Facet edge length of a generated primitive, m (`None` for meshes).
    pub resolution: Option<f64>,
    /// Whether `resolution` came from the default rule.
    pub default_resolution: bool,
    /// The force tolerance `resolution` was chosen for, if the body (or the
    /// world's `simulation.tolerance`) asked for one instead of a resolution.
    pub tolerance: Option<ToleranceChoice>,
    index: usize,
}

/// A resolution chosen for a force tolerance by
/// [`sandsim_exact::accuracy::resolution_for`]: the coarsest facet edge of its
/// ladder whose largest relative force error over its check states (depths,
/// tilts, oblique motion) is within the tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToleranceChoice {
    /// The relative force tolerance asked for.
    pub requested: f64,
    /// Facets of the chosen mesh.
    pub facets: usize,
    /// The largest error measured over the check states.
    pub worst_error: f64,
}

impl Body {
    /// The body's place in the scene file, e.g. `bodies[2]`, for error messages.
    pub fn field(&self) -> String {
        format!("bodies[{}]", self.index)
    }

    /// Builds the body's facet mesh. Errors name the scene file, the field and the mesh file.
    pub fn facets(&self, scene_file: &Path) -> Result<FacetMesh, SceneError> {
        let mesh = self.mesh(scene_file)?;
        let field = match self.shape {
            Shape::Mesh { .. } => "mesh",
            _ => "shape",
        };
        FacetMesh::new(mesh).map_err(|e| {
            let message = match &self.shape {
                Shape::Mesh { path } => format!("{}: {e}", path.display()),
                _ => e.to_string(),
            };
            self.error(scene_file, field, message)
        })
    }

    /// The body's closed triangle mesh in its body frame (m): generated for
    /// a primitive at its resolution, read from the file for a mesh.
    pub fn mesh(&self, scene_file: &Path) -> Result<TriMesh, SceneError> {
        let edge = self.resolution.unwrap_or(f64::INFINITY);
        let generated = match &self.shape {
            Shape::Sphere { radius } => TriMesh::sphere(*radius, edge),
            Shape::Cylinder { radius, height } => TriMesh::cylinder(*radius, *height, edge),
            Shape::Cone { radius, height } => TriMesh::cone(*radius, *height, edge),
            Shape::Box { size } => TriMesh::cuboid(*size, edge),
            Shape::Mesh { path } => {
                return TriMesh::load(path).map_err(|e| {
                    self.error(scene_file, "mesh", format!("{}: {e}", path.display()))
                })
            }
        };
        generated.map_err(|e| self.error(scene_file, "resolution", e.to_string()))
    }

    /// An error about `field` of this body.
    pub fn error(&self, scene_file: &Path, field: &str, message: String) -> SceneError {
        SceneError {
            file: scene_file.to_path_buf(),
            field: format!("bodies[{}].{field}", self.index),
            message,
        }
    }
}

/// A validated scene.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The file it was read from.
    pub file: PathBuf,
    /// Time stepping.
    pub simulation: Simulation,
    /// The granular medium.
    pub medium: Medium,
    /// Height of the rigid floor of the bed, m, if any.
    pub floor: Option<f64>,
    /// The bodies.
    pub bodies: Vec<Body>,
    /// The robots.
    pub robots: Vec<crate::robots::Robot>,
    /// The ROS 2 bridge, if the world (or `sandsim run --ros2`) asks for it.
    pub ros2: Option<Ros2>,
    /// Where to record the bridge's messages (MCAP); set by `sandsim run
    /// --record FILE`, not a scene-file key.
    pub record: Option<PathBuf>,
}

/// The `[ros2]` table: how the bridge runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Ros2 {
    /// ROS 2 namespace of the robots' topics, e.g. `/sim`: a world's only
    /// robot publishes under it, several robots under `<namespace>/<robot>`;
    /// `None`: each robot under `/<robot name>`.
    pub namespace: Option<String>,
    /// DDS domain id (ROS_DOMAIN_ID), 0 to 232.
    pub domain_id: u16,
    /// Messages per second on every topic, Hz (at most one per step).
    pub publish_rate: f64,
    /// Free run paced at this multiple of real time; `None`: as fast as possible.
    pub real_time_factor: Option<f64>,
    /// Lockstep: after publishing the state at t, the run waits (at most this
    /// many seconds of wall time) for each robot's `joint_commands` stamped t.
    /// `None`: free run.
    pub lockstep_timeout: Option<f64>,
}

impl Default for Ros2 {
    fn default() -> Self {
        Ros2 {
            namespace: None,
            domain_id: 0,
            publish_rate: 100.0,
            real_time_factor: Some(1.0),
            lockstep_timeout: None,
        }
    }
}

fn ros2(raw: RawRos2, fail: Fail) -> Result<Ros2, SceneError> {
    let d = Ros2::default();
    let domain_id = match raw.domain_id {
        None => d.domain_id,
        Some(id) if (0..=232).contains(&id) => id as u16,
        Some(id) => {
            return Err(fail(
                "ros2.domain_id".into(),
                format!("must be a DDS domain id from 0 to 232, got {id}"),
            ))
        }
    };
    let publish_rate = match raw.publish_rate {
        None => d.publish_rate,
        Some(r) => positive(fail, "ros2.publish_rate", r)?,
    };
    let real_time_factor = match raw.real_time_factor {
        None => d.real_time_factor,
        Some(0.0) => None,
        Some(f) => Some(positive(fail, "ros2.real_time_factor", f)?),
    };
    let timeout = match raw.timeout {
        None => 10.0,
        Some(t) => positive(fail, "ros2.timeout", t)?,
    };
    let lockstep_timeout = match raw.mode.as_deref() {
        None | Some("free_run") => {
            if raw.timeout.is_some() {
                return Err(fail(
                    "ros2.timeout".into(),
                    "is used by mode = \"lockstep\" only".into(),
                ));
            }
            None
        }
        Some("lockstep") => Some(timeout),
        Some(other) => {
            return Err(fail(
                "ros2.mode".into(),
                format!("unknown mode {other:?}, expected \"free_run\" or \"lockstep\""),
            ))
        }
    };
    let namespace = match raw.namespace {
        None => None,
        Some(ns) => {
            let valid = ns.starts_with('/')
                && ns[1..].split('/').all(|part| {
                    part.chars()
                        .next()
                        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
                        && part.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                });
            if !valid {
                return Err(fail(
                    "ros2.namespace".into(),
                    format!("{ns:?} is not a ROS 2 namespace: /name[/name...], names of letters, digits and _ not starting with a digit"),
                ));
            }
            Some(ns)
        }
    };
    Ok(Ros2 {
        namespace,
        domain_id,
        publish_rate,
        real_time_factor,
        lockstep_timeout,
    })
}

/// Smallest and largest time step of a scene, s (rapier steps in f32: below
/// 1e-6 s the step itself loses precision).
pub const TIMESTEP_MIN: f64 = 1e-6;
/// Largest time step, s.
pub const TIMESTEP_MAX: f64 = 1.0;
/// Most steps a scene may ask for.
pub const STEPS_MAX: f64 = 1e9;

/// Reads and validates a scene file.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| SceneError {
        file: path.to_path_buf(),
        field: String::new(),
        message: format!("cannot read the scene file: {e}"),
    })?;
    parse(&text, path)
}

/// Line and column (1-based) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// A TOML error's message on one line, with its line and column.
fn located(text: &str, e: &toml::de::Error) -> String {
    let at = e
        .span()
        .map(|s| {
            let (l, c) = line_col(text, s.start);
            format!(" (line {l}, column {c})")
        })
        .unwrap_or_default();
    format!("{}{at}", e.message().trim())
}

/// Parses and validates scene text; `path` names the file in errors and
/// anchors relative mesh paths.
pub fn parse(text: &str, path: &Path) -> Result<Scene, SceneError> {
    let fail = |field: String, message: String| SceneError {
        file: path.to_path_buf(),
        field,
        message,
    };
    let de = toml::Deserializer::parse(text).map_err(|e| {
        fail(
            String::new(),
            format!("malformed TOML: {}", located(text, &e)),
        )
    })?;
    let raw: RawScene = serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        let field = if field == "." { String::new() } else { field };
        fail(field, located(text, &e.into_inner()))
    })?;
    let ros2 = raw.ros2.map(|r| ros2(r, &fail)).transpose()?;
    let simulation = simulation(raw.simulation, &fail)?;
    let (medium, floor) = medium(raw.medium, simulation.gravity.norm(), &fail)?;
    let dir = path.parent().unwrap_or_else(|| Path::new(""));
    let mut names = HashSet::new();
    let mut bodies = Vec::with_capacity(raw.bodies.len());
    for (index, b) in raw.bodies.into_iter().enumerate() {
        let body = body(b, index, dir, simulation.tolerance, &fail)?;
        if !names.insert(body.name.clone()) {
            return Err(fail(
                format!("bodies[{index}].name"),
                format!("duplicate body name {:?}", body.name),
            ));
        }
        bodies.push(body);
    }
    let robots = crate::robots::parse(raw.robots, dir, &fail)?;
    if ros2.is_some() && robots.is_empty() {
        return Err(fail(
            "ros2".into(),
            "the ROS 2 bridge publishes robots' feet and joints: this world has no [[robots]]"
                .into(),
        ));
    }
    Ok(Scene {
        file: path.to_path_buf(),
        simulation,
        medium,
        floor,
        bodies,
        robots,
        ros2,
        record: None,
    })
}

type Fail<'a> = &'a dyn Fn(String, String) -> SceneError;

fn finite(fail: Fail, field: &str, v: f64) -> Result<f64, SceneError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(fail(
            field.into(),
            format!("must be a finite number, got {v}"),
        ))
    }
}

fn positive(fail: Fail, field: &str, v: f64) -> Result<f64, SceneError> {
    finite(fail, field, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(fail(field.into(), format!("must be > 0, got {}", num(v))))
    }
}

fn vec3(
    fail: Fail,
    field: &str,
    v: Option<Vec<f64>>,
    default: [f64; 3],
) -> Result<Vector3<f64>, SceneError> {
    let Some(v) = v else {
        return Ok(Vector3::from(default));
    };
    if v.len() != 3 {
        return Err(fail(
            field.into(),
            format!("must have exactly 3 components [x, y, z], got {}", v.len()),
        ));
    }
    for (i, x) in v.iter().enumerate() {
        finite(fail, &format!("{field}[{i}]"), *x)?;
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
}

/// A number for an error message: plain when readable, scientific otherwise.
fn num(v: f64) -> String {
    if v == 0.0 || (1e-4..1e7).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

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

fn at_most(fail: Fail, field: &str, v: f64, max: f64, what: &str) -> Result<f64, SceneError> {
    if v.abs() > max {
        Err(fail(
            field.into(),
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

fn length(fail: Fail, field: &str, v: f64) -> Result<f64, SceneError> {
    positive(fail, field, v)?;
    if !(LENGTH_MIN..=LENGTH_MAX).contains(&v) {
        return Err(fail(
            field.into(),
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

fn bounded3(
    fail: Fail,
    field: &str,
    v: Vector3<f64>,
    max: f64,
    what: &str,
) -> Result<Vector3<f64>, SceneError> {
    for i in 0..3 {
        at_most(fail, &format!("{field}[{i}]"), v[i], max, what)?;
    }
    Ok(v)
}

/// A relative force tolerance: a number in (0, 1).
fn tolerance_value(fail: Fail, field: &str, t: f64) -> Result<f64, SceneError> {
    if t > 0.0 && t < 1.0 {
        Ok(t)
    } else {
        Err(fail(
            field.into(),
            format!("a relative force tolerance must be in (0, 1), got {t}"),
        ))
    }
}

fn simulation(raw: Option<RawSimulation>, fail: Fail) -> Result<Simulation, SceneError> {
    let raw = raw.unwrap_or(RawSimulation {
        timestep: None,
        duration: None,
        gravity: None,
        tolerance: None,
        substeps: None,
    });
    let timestep = positive(fail, "simulation.timestep", raw.timestep.unwrap_or(0.001))?;
    if !(TIMESTEP_MIN..=TIMESTEP_MAX).contains(&timestep) {
        return Err(fail(
            "simulation.timestep".into(),
            format!("must be between {TIMESTEP_MIN} and {TIMESTEP_MAX} s, got {timestep}"),
        ));
    }
    let duration = positive(fail, "simulation.duration", raw.duration.unwrap_or(1.0))?;
    if duration / timestep > STEPS_MAX {
        return Err(fail(
            "simulation.duration".into(),
            format!(
                "{duration} s at a timestep of {timestep} s is {:.3e} steps, more than {STEPS_MAX:e}",
                duration / timestep
            ),
        ));
    }
    let gravity = vec3(fail, "simulation.gravity", raw.gravity, [0.0, 0.0, -9.81])?;
    at_most(
        fail,
        "simulation.gravity",
        gravity.norm(),
        1e3,
        "a gravity (m/s^2)",
    )?;
    if gravity.x != 0.0 || gravity.y != 0.0 || gravity.z >= 0.0 {
        return Err(fail(
            "simulation.gravity".into(),
            format!(
                "must point along -z (z is up, the free surface is horizontal), got {gravity:?}"
            ),
        ));
    }
    let tolerance = raw
        .tolerance
        .map(|t| tolerance_value(fail, "simulation.tolerance", t))
        .transpose()?;
    let substeps = match raw.substeps {
        None => 4,
        Some(n) if (1..=SUBSTEPS_MAX).contains(&n) => n as usize,
        Some(n) => {
            return Err(fail(
                "simulation.substeps".into(),
                format!("must be a whole number from 1 to {SUBSTEPS_MAX}, got {n}"),
            ))
        }
    };
    Ok(Simulation {
        timestep,
        duration,
        gravity,
        tolerance,
        substeps,
    })
}

fn medium(raw: Option<RawMedium>, g: f64, fail: Fail) -> Result<(Medium, Option<f64>), SceneError> {
    let d = MediumParams::default();
    let Some(raw) = raw else {
        let params = MediumParams { gravity: g, ..d };
        return params
            .validate()
            .map(|m| (m, None))
            .map_err(|e| fail("medium".into(), e.to_string()));
    };
    let mut effects = Effects::none();
    match &raw.effects {
        None => effects = Effects::quasi_static(),
        Some(list) => {
            for (i, name) in list.iter().enumerate() {
                let field = format!("medium.effects[{i}]");
                if name == "depth_saturation" {
                    return Err(fail(
                        field,
                        "effect \"depth_saturation\" is not implemented in this version of sandsim"
                            .into(),
                    ));
                }
                let effect = Effect::from_name(name).ok_or_else(|| {
                    fail(
                        field.clone(),
                        format!(
                            "unknown effect {name:?}, expected one of \"quasi_static\", \"inertial_drag\", \"tangential_friction\""
                        ),
                    )
                })?;
                if effects.contains(effect) {
                    return Err(fail(field, format!("effect {name:?} is listed twice")));
                }
                effects = effects.with(effect);
            }
        }
    }
    let law = match raw.law.as_deref() {
        None => Law::Normal,
        Some(name) => Law::from_name(name).ok_or_else(|| {
            fail(
                "medium.law".into(),
                format!("unknown law {name:?}, expected \"normal\" or \"tangential\""),
            )
        })?,
    };
    let params = MediumParams {
        alpha: raw.alpha.unwrap_or(d.alpha),
        friction: raw.friction.unwrap_or(d.friction),
        density: raw.density.unwrap_or(d.density),
        gravity: g,
        surface: raw.surface.unwrap_or(d.surface),
        airflow: raw.airflow.unwrap_or(d.airflow),
        drag: raw.drag.unwrap_or(d.drag),
        law,
        effects,
        wall_friction: raw.wall_friction.unwrap_or(d.wall_friction),
    };
    let medium = params.validate().map_err(|e| {
        let field = match &e {
            sandsim_law::MediumError::NonFinite { field, .. }
            | sandsim_law::MediumError::NotPositive { field, .. }
            | sandsim_law::MediumError::Negative { field, .. } => field,
            sandsim_law::MediumError::Fluidised { .. } => "airflow",
            sandsim_law::MediumError::FrictionWithoutPressure => "effects",
        };
        let text = e.to_string();
        let text = text
            .split_once(' ')
            .map_or(text.as_str(), |(_, rest)| rest)
            .to_string();
        fail(format!("medium.{field}"), text)
    })?;
    if raw.saturation_depth.is_some() {
        return Err(fail(
            "medium.saturation_depth".into(),
            "is used by the effect \"depth_saturation\", which this version of sandsim does not implement".into(),
        ));
    }
    at_most(
        fail,
        "medium.surface",
        medium.surface(),
        COORDINATE_MAX,
        "a height (m)",
    )?;
    // Physical ranges, far beyond any granular medium: they keep every force
    // of a scene within f32, which rapier stores.
    let p = medium.params();
    at_most(fail, "medium.alpha", p.alpha, 1e4, "alpha")?;
    at_most(
        fail,
        "medium.friction",
        p.friction,
        1e2,
        "a friction coefficient",
    )?;
    at_most(fail, "medium.density", p.density, 1e5, "a density (kg/m^3)")?;
    at_most(
        fail,
        "medium.airflow",
        p.airflow,
        1e3,
        "an airflow ratio U/Uc",
    )?;
    at_most(fail, "medium.drag", p.drag, 1e4, "a drag coefficient")?;
    at_most(
        fail,
        "medium.wall_friction",
        p.wall_friction,
        1e2,
        "a wall friction coefficient",
    )?;
    let floor = match raw.floor {
        None => None,
        Some(f) => {
            finite(fail, "medium.floor", f)?;
            at_most(fail, "medium.floor", f, COORDINATE_MAX, "a height (m)")?;
            if f >= medium.surface() {
                return Err(fail(
                    "medium.floor".into(),
                    format!(
                        "must lie below the free surface ({} m), got {f}",
                        medium.surface()
                    ),
                ));
            }
            Some(f)
        }
    };
    Ok((medium, floor))
}

fn body(
    b: RawBody,
    index: usize,
    dir: &Path,
    world_tolerance: Option<f64>,
    fail: Fail,
) -> Result<Body, SceneError> {
    let at = |name: &str| format!("bodies[{index}].{name}");
    if b.name.trim().is_empty() {
        return Err(fail(at("name"), "must not be empty".into()));
    }
    // Which of the optional geometry fields each shape takes.
    let given = [
        ("radius", b.radius.is_some()),
        ("height", b.height.is_some()),
        ("half_angle_deg", b.half_angle_deg.is_some()),
        ("size", b.size.is_some()),
        ("mesh", b.mesh.is_some()),
    ];
    let allowed: &[&str] = match b.shape.as_str() {
        "sphere" => &["radius"],
        "cylinder" => &["radius", "height"],
        "cone" => &["radius", "height", "half_angle_deg"],
        "box" => &["size"],
        "mesh" => &["mesh"],
        other => {
            return Err(fail(
                at("shape"),
                format!("unknown shape {other:?}, expected one of \"sphere\", \"cylinder\", \"cone\", \"box\", \"mesh\""),
            ))
        }
    };
    for (name, present) in given {
        if present && !allowed.contains(&name) {
            return Err(fail(
                at(name),
                format!("is not used by shape {:?}", b.shape),
            ));
        }
    }
    let need = |name: &str, v: Option<f64>| -> Result<f64, SceneError> {
        let v = v.ok_or_else(|| {
            fail(
                at(name),
                format!("missing, required by shape {:?}", b.shape),
            )
        })?;
        length(fail, &at(name), v)
    };
    let shape = match b.shape.as_str() {
        "sphere" => Shape::Sphere {
            radius: need("radius", b.radius)?,
        },
        "cylinder" => Shape::Cylinder {
            radius: need("radius", b.radius)?,
            height: need("height", b.height)?,
        },
        "cone" => {
            let height = need("height", b.height)?;
            let radius = match (b.radius, b.half_angle_deg) {
                (Some(_), Some(_)) => {
                    return Err(fail(
                        at("half_angle_deg"),
                        "give either radius or half_angle_deg, not both".into(),
                    ))
                }
                (Some(r), None) => length(fail, &at("radius"), r)?,
                (None, Some(deg)) => {
                    let deg = positive(fail, &at("half_angle_deg"), deg)?;
                    if deg >= 90.0 {
                        return Err(fail(
                            at("half_angle_deg"),
                            format!("must be < 90, got {deg}"),
                        ));
                    }
                    // The base radius this angle implies must itself be a sane length.
                    let radius = height * deg.to_radians().tan();
                    length(fail, &at("half_angle_deg"), radius).map_err(|_| {
                        fail(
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
                    return Err(fail(
                        at("radius"),
                        "missing: a cone needs radius or half_angle_deg".into(),
                    ))
                }
            };
            Shape::Cone { radius, height }
        }
        "box" => {
            if b.size.is_none() {
                return Err(fail(
                    at("size"),
                    "missing, required by shape \"box\"".into(),
                ));
            }
            let size = vec3(fail, &at("size"), b.size, [0.0; 3])?;
            for i in 0..3 {
                length(fail, &format!("{}[{i}]", at("size")), size[i])?;
            }
            Shape::Box { size }
        }
        _ => {
            let mesh = b
                .mesh
                .as_deref()
                .ok_or_else(|| fail(at("mesh"), "missing, required by shape \"mesh\"".into()))?;
            if mesh.trim().is_empty() {
                return Err(fail(at("mesh"), "must name a mesh file".into()));
            }
            Shape::Mesh {
                path: dir.join(mesh),
            }
        }
    };
    let mass = b.mass.map(|m| positive(fail, &at("mass"), m)).transpose()?;
    if let Some(m) = mass {
        at_most(fail, &at("mass"), m, 1e6, "a mass (kg)")?;
    }
    let position = vec3(fail, &at("position"), b.position, [0.0; 3])?;
    let position = bounded3(
        fail,
        &at("position"),
        position,
        COORDINATE_MAX,
        "a coordinate (m)",
    )?;
    let rpy = vec3(
        fail,
        &at("orientation_rpy_deg"),
        b.orientation_rpy_deg,
        [0.0; 3],
    )?;
    let velocity = vec3(fail, &at("velocity"), b.velocity, [0.0; 3])?;
    let velocity = bounded3(fail, &at("velocity"), velocity, SPEED_MAX, "a speed (m/s)")?;
    let angular_velocity = vec3(fail, &at("angular_velocity"), b.angular_velocity, [0.0; 3])?;
    let angular_velocity = bounded3(
        fail,
        &at("angular_velocity"),
        angular_velocity,
        ANGULAR_SPEED_MAX,
        "an angular speed (rad/s)",
    )?;
    let motion = match b.motion.as_deref() {
        None | Some("dynamic") => Motion::Dynamic,
        Some("kinematic") => Motion::Kinematic,
        Some(other) => {
            return Err(fail(
                at("motion"),
                format!("unknown motion {other:?}, expected \"dynamic\" or \"kinematic\""),
            ))
        }
    };
    if b.resolution.is_some() && b.tolerance.is_some() {
        return Err(fail(
            at("tolerance"),
            "give a resolution or a tolerance, not both".into(),
        ));
    }
    if let (Shape::Mesh { .. }, Some(_)) = (&shape, b.tolerance) {
        return Err(fail(
            at("tolerance"),
            "a mesh is used as written (its facets are the shape); tolerance applies to generated shapes".into(),
        ));
    }
    let requested = match b.tolerance {
        Some(t) => Some(tolerance_value(fail, &at("tolerance"), t)?),
        None if b.resolution.is_none() => world_tolerance,
        None => None,
    };
    let exact = match shape {
        Shape::Sphere { radius } => Some(ExactShape::Sphere { radius }),
        Shape::Cylinder { radius, height } => Some(ExactShape::Cylinder { radius, height }),
        Shape::Cone { radius, height } => Some(ExactShape::Cone { radius, height }),
        Shape::Box { size } => Some(ExactShape::Cuboid { size }),
        Shape::Mesh { .. } => None,
    };
    let mut tolerance = None;
    let (resolution, default_resolution) = match (&shape, b.resolution, requested.zip(exact)) {
        (Shape::Mesh { .. }, Some(_), _) => {
            return Err(fail(
                at("resolution"),
                "a mesh is used as written; resolution applies to generated shapes".into(),
            ))
        }
        (Shape::Mesh { .. }, None, _) => (None, false),
        (_, Some(r), _) => (
            Some(length(fail, &at("resolution"), r).or_else(|e| {
                // Finer than LENGTH_MIN is allowed; the mesh generator bounds the facet count.
                if r > 0.0 && r.is_finite() && r < LENGTH_MIN {
                    Ok(r)
                } else {
                    Err(e)
                }
            })?),
            false,
        ),
        (_, None, Some((t, exact))) => {
            let field = if b.tolerance.is_some() {
                at("tolerance")
            } else {
                "simulation.tolerance".into()
            };
            let choice = resolution_for(&exact, t).map_err(|e| fail(field, e.to_string()))?;
            tolerance = Some(ToleranceChoice {
                requested: t,
                facets: choice.facets,
                worst_error: choice.worst_error,
            });
            (Some(choice.edge_length), false)
        }
        // Flat faces are integrated exactly: a box needs no subdivision.
        (Shape::Box { size }, None, None) => (Some(size.max()), true),
        (s, None, None) => (s.size().map(|size| size * DEFAULT_EDGE_FRACTION), true),
    };
    let world_from_body = Isometry3::from_parts(
        Translation3::from(position),
        UnitQuaternion::from_euler_angles(
            rpy.x.to_radians(),
            rpy.y.to_radians(),
            rpy.z.to_radians(),
        ),
    );
    Ok(Body {
        name: b.name,
        shape,
        mass,
        world_from_body,
        velocity,
        angular_velocity,
        motion,
        resolution,
        default_resolution,
        tolerance,
        index,
    })
}
