//! Robots of a scene (`[[robots]]`): parsing and validation against their
//! URDF, insertion into the rapier world with actuators and a controller,
//! and what `sandsim run` records and reports of them.
//!
//! ```toml
//! [[robots]]
//! name = "hexapod"                          # default: the URDF's robot name
//! urdf = "robots/hexapod/hexapod.urdf"      # found from the scene's folder up
//! position = [0.0, 0.0, 0.16]               # m, world position of the root link
//! orientation_rpy_deg = [0.0, 0.0, 0.0]
//! fixed = false                             # true: the root link is fixed in the world
//! feet = ["leg_.*"]                         # links that touch the sand (regexes)
//! resolution = 0.004                        # m, facet edge of the feet's primitives
//! link_resolution = [{ links = "leg_l.*", edge = 0.003 }]
//! gains = { stiffness = 20.0, damping = 0.5 }   # N m/rad, N m s/rad (N/m, N s/m)
//! [robots.controller]
//! type = "tripod"                           # hold | tripod | trot | burrow | velocity
//! start = 0.5                               # s: stand until then
//! ```

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::{PhysicsWorld, RigidBodyHandle};
use sandsim_law::FacetMesh;
use sandsim_rapier::adapter::{isometry_from_rapier, vector_from_rapier};
use sandsim_rapier::GranularForces;
use sandsim_urdf::actuators::{Actuators, Command, Gains};
use sandsim_urdf::controllers::{Controller, Gait};
use sandsim_urdf::urdf_rs::JointType;
use sandsim_urdf::{describe, RobotDescription, UrdfError};
use serde::Deserialize;
use serde_json::{json, Value};

use crate::scene::{Scene, SceneError};

/// Default servo gains: stiffness N m/rad (N/m), damping N m s/rad (N s/m).
pub const DEFAULT_GAINS: Gains = Gains {
    stiffness: 20.0,
    damping: 0.5,
};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRobot {
    name: Option<String>,
    urdf: String,
    position: Option<Vec<f64>>,
    orientation_rpy_deg: Option<Vec<f64>>,
    #[serde(default)]
    fixed: bool,
    feet: Vec<String>,
    resolution: Option<f64>,
    #[serde(default)]
    link_resolution: Vec<RawLinkResolution>,
    gains: Option<RawGains>,
    controller: Option<RawController>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLinkResolution {
    links: String,
    edge: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGains {
    stiffness: f64,
    damping: f64,
}

#[derive(Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
enum RawController {
    Hold {
        start: Option<f64>,
    },
    Tripod {
        start: Option<f64>,
        period: Option<f64>,
        stance_sweep_deg: Option<f64>,
        duty: Option<f64>,
        tripod_a: Option<Vec<String>>,
        tripod_b: Option<Vec<String>>,
        direction: Option<f64>,
    },
    Trot {
        start: Option<f64>,
        period: Option<f64>,
        hip_amplitude_deg: Option<f64>,
        knee_lift_deg: Option<f64>,
        pair_a: Option<Vec<[String; 2]>>,
        pair_b: Option<Vec<[String; 2]>>,
    },
    Burrow {
        start: Option<f64>,
        ram: Option<String>,
        stroke: Option<f64>,
        period: Option<f64>,
        push: Option<f64>,
    },
    Velocity {
        start: Option<f64>,
        joints: Vec<String>,
        velocity: f64,
    },
}

/// A controller of a scene robot, with joints by URDF name.
pub type GaitSpec = Gait<String>;

/// A validated scene robot.
#[derive(Clone, Debug)]
pub struct Robot {
    /// Unique name (among robots).
    pub name: String,
    /// The checked URDF, feet and their facet meshes.
    pub description: RobotDescription,
    /// Pose of the root link in the world.
    pub world_from_root: Isometry3<f64>,
    /// Whether the root link is fixed in the world.
    pub fixed: bool,
    /// Servo gains of every actuated joint.
    pub gains: Gains,
    /// The controller.
    pub gait: GaitSpec,
    /// Until when (s) the robot holds its initial pose.
    pub start: f64,
    /// Total mass from the URDF's inertials, kg.
    pub mass: f64,
    index: usize,
}

type Fail<'a> = &'a dyn Fn(String, String) -> SceneError;

/// Where a relative path of a scene is looked for: the scene's folder, then
/// each folder above it (so `robots/...` works from `worlds/`).
fn find(dir: &Path, relative: &str) -> Option<PathBuf> {
    let path = Path::new(relative);
    if path.is_absolute() {
        return Some(path.to_path_buf());
    }
    dir.ancestors().map(|d| d.join(path)).find(|p| p.is_file())
}

/// Package folders for `package://` meshes: every `robots/` folder from the
/// scene's folder up, and the URDF's own package folder's parent.
fn packages(dir: &Path) -> Vec<PathBuf> {
    dir.ancestors()
        .map(|d| d.join("robots"))
        .filter(|p| p.is_dir())
        .collect()
}

fn number(fail: Fail, field: &str, v: f64, min: f64, max: f64) -> Result<f64, SceneError> {
    if !v.is_finite() || v < min || v > max {
        return Err(fail(
            field.into(),
            format!("must be a finite number within [{min}, {max}], got {v}"),
        ));
    }
    Ok(v)
}

fn vec3(fail: Fail, field: &str, v: Option<Vec<f64>>) -> Result<Vector3<f64>, SceneError> {
    let Some(v) = v else {
        return Ok(Vector3::zeros());
    };
    if v.len() != 3 {
        return Err(fail(
            field.into(),
            format!("must have exactly 3 components, got {}", v.len()),
        ));
    }
    for (i, x) in v.iter().enumerate() {
        number(fail, &format!("{field}[{i}]"), *x, -1e4, 1e4)?;
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
}

/// Validates the `[[robots]]` of a scene in `dir` (the scene file's folder).
pub(crate) fn parse(raw: Vec<RawRobot>, dir: &Path, fail: Fail) -> Result<Vec<Robot>, SceneError> {
    let mut robots: Vec<Robot> = Vec::new();
    for (index, r) in raw.into_iter().enumerate() {
        let at = |name: &str| format!("robots[{index}].{name}");
        let urdf = find(dir, &r.urdf).ok_or_else(|| {
            fail(
                at("urdf"),
                format!(
                    "URDF file {:?} not found (looked in {} and the folders above it)",
                    r.urdf,
                    dir.display()
                ),
            )
        })?;
        if r.feet.is_empty() {
            return Err(fail(
                at("feet"),
                "must name at least one link pattern: a robot without feet never touches the sand"
                    .into(),
            ));
        }
        let mut resolution = sandsim_urdf::Resolution {
            default: r
                .resolution
                .map(|e| number(fail, &at("resolution"), e, 1e-6, 1e3))
                .transpose()?,
            links: Vec::new(),
        };
        for (i, l) in r.link_resolution.iter().enumerate() {
            let edge = number(
                fail,
                &at(&format!("link_resolution[{i}].edge")),
                l.edge,
                1e-6,
                1e3,
            )?;
            resolution.links.push((l.links.clone(), edge));
        }
        let description = describe(&urdf, &r.feet, &packages(dir), resolution).map_err(|e| {
            // The field at fault: the pattern's list, else the URDF itself.
            let field = match &e {
                UrdfError::NoMatch {
                    what: "resolution", ..
                } => "link_resolution",
                UrdfError::NoMatch { .. } | UrdfError::FootWithoutCollision { .. } => "feet",
                UrdfError::BadPattern { pattern, .. } if r.feet.contains(pattern) => "feet",
                UrdfError::BadPattern { .. } => "link_resolution",
                _ => "urdf",
            };
            fail(at(field), e.to_string())
        })?;
        let name = r
            .name
            .clone()
            .unwrap_or_else(|| description.robot.name.clone());
        if name.trim().is_empty() {
            return Err(fail(at("name"), "must not be empty".into()));
        }
        if robots.iter().any(|o| o.name == name) {
            return Err(fail(at("name"), format!("duplicate robot name {name:?}")));
        }
        let position = vec3(fail, &at("position"), r.position)?;
        let rpy = vec3(fail, &at("orientation_rpy_deg"), r.orientation_rpy_deg)?;
        let world_from_root = Isometry3::from_parts(
            Translation3::from(position),
            UnitQuaternion::from_euler_angles(
                rpy.x.to_radians(),
                rpy.y.to_radians(),
                rpy.z.to_radians(),
            ),
        );
        let gains = match r.gains {
            Some(g) => Gains {
                stiffness: number(fail, &at("gains.stiffness"), g.stiffness, 0.0, 1e9)?,
                damping: number(fail, &at("gains.damping"), g.damping, 0.0, 1e9)?,
            },
            None => DEFAULT_GAINS,
        };
        let (gait, start) = controller(r.controller, &description, &at("controller"), fail)?;
        let mass = description
            .robot
            .links
            .iter()
            .map(|l| l.inertial.mass.value)
            .sum();
        robots.push(Robot {
            name,
            description,
            world_from_root,
            fixed: r.fixed,
            gains,
            gait,
            start,
            mass,
            index,
        });
    }
    Ok(robots)
}

/// Checks that `name` is an actuated joint (revolute, continuous or
/// prismatic) of the robot.
fn joint(d: &RobotDescription, name: &str, field: &str, fail: Fail) -> Result<String, SceneError> {
    let moving = |j: &&sandsim_urdf::urdf_rs::Joint| {
        matches!(
            j.joint_type,
            JointType::Revolute | JointType::Continuous | JointType::Prismatic
        )
    };
    if d.robot.joints.iter().filter(moving).any(|j| j.name == name) {
        return Ok(name.to_string());
    }
    let names: Vec<&str> = d
        .robot
        .joints
        .iter()
        .filter(moving)
        .map(|j| j.name.as_str())
        .collect();
    Err(fail(
        field.into(),
        format!(
            "{name:?} is not an actuated joint of {} (its revolute, continuous and prismatic joints: {})",
            d.urdf.display(),
            names.join(", ")
        ),
    ))
}

/// As [`joint`], and the joint must slide (its stroke is a length).
fn prismatic(
    d: &RobotDescription,
    name: &str,
    field: &str,
    fail: Fail,
) -> Result<String, SceneError> {
    let name = joint(d, name, field, fail)?;
    match d.robot.joints.iter().find(|j| j.name == name) {
        Some(j) if j.joint_type == JointType::Prismatic => Ok(name),
        _ => Err(fail(
            field.into(),
            format!("{name:?} must be a prismatic joint: the burrowing stroke is a length"),
        )),
    }
}

fn joints(
    d: &RobotDescription,
    names: &[String],
    field: &str,
    fail: Fail,
) -> Result<Vec<String>, SceneError> {
    names
        .iter()
        .enumerate()
        .map(|(i, n)| joint(d, n, &format!("{field}[{i}]"), fail))
        .collect()
}

fn strings(names: &[&str]) -> Vec<String> {
    names.iter().map(|s| s.to_string()).collect()
}

fn controller(
    raw: Option<RawController>,
    d: &RobotDescription,
    at: &str,
    fail: Fail,
) -> Result<(GaitSpec, f64), SceneError> {
    let f = |name: &str| format!("{at}.{name}");
    let start = |s: Option<f64>| number(fail, &f("start"), s.unwrap_or(0.0), 0.0, 1e9);
    let period =
        |p: Option<f64>, default: f64| number(fail, &f("period"), p.unwrap_or(default), 1e-3, 1e6);
    let fraction = |name: &str, v: f64, closed: bool| {
        let v = number(fail, &f(name), v, 0.0, 1.0)?;
        if v <= 0.0 || (!closed && v >= 1.0) {
            return Err(fail(
                f(name),
                format!("must lie strictly between 0 and 1, got {v}"),
            ));
        }
        Ok(v)
    };
    Ok(match raw {
        None => (GaitSpec::Hold, 0.0),
        Some(RawController::Hold { start: s }) => (GaitSpec::Hold, start(s)?),
        Some(RawController::Tripod {
            start: s,
            period: p,
            stance_sweep_deg,
            duty,
            tripod_a,
            tripod_b,
            direction,
        }) => {
            let direction = direction.unwrap_or(1.0);
            if direction != 1.0 && direction != -1.0 {
                return Err(fail(
                    f("direction"),
                    format!("must be 1 or -1, got {direction}"),
                ));
            }
            let sweep = number(
                fail,
                &f("stance_sweep_deg"),
                stance_sweep_deg.unwrap_or(60.0),
                1.0,
                359.0,
            )?;
            let a = tripod_a.unwrap_or_else(|| strings(&["hip_lf", "hip_rm", "hip_lh"]));
            let b = tripod_b.unwrap_or_else(|| strings(&["hip_rf", "hip_lm", "hip_rh"]));
            (
                GaitSpec::Tripod {
                    period: period(p, 1.0)?,
                    stance_sweep: sweep.to_radians(),
                    duty: fraction("duty", duty.unwrap_or(0.5), false)?,
                    tripod_a: joints(d, &a, &f("tripod_a"), fail)?,
                    tripod_b: joints(d, &b, &f("tripod_b"), fail)?,
                    direction,
                },
                start(s)?,
            )
        }
        Some(RawController::Trot {
            start: s,
            period: p,
            hip_amplitude_deg,
            knee_lift_deg,
            pair_a,
            pair_b,
        }) => {
            let pairs = |v: Option<Vec<[String; 2]>>, default: [[&str; 2]; 2], name: &str| {
                let v = v.unwrap_or_else(|| {
                    default
                        .iter()
                        .map(|[h, k]| [h.to_string(), k.to_string()])
                        .collect()
                });
                v.iter()
                    .enumerate()
                    .map(|(i, [h, k])| {
                        Ok((
                            joint(d, h, &f(&format!("{name}[{i}][0]")), fail)?,
                            joint(d, k, &f(&format!("{name}[{i}][1]")), fail)?,
                        ))
                    })
                    .collect::<Result<Vec<_>, SceneError>>()
            };
            (
                GaitSpec::Trot {
                    period: period(p, 0.5)?,
                    hip_amplitude: number(
                        fail,
                        &f("hip_amplitude_deg"),
                        hip_amplitude_deg.unwrap_or(20.0),
                        0.0,
                        90.0,
                    )?
                    .to_radians(),
                    knee_lift: number(
                        fail,
                        &f("knee_lift_deg"),
                        knee_lift_deg.unwrap_or(40.0),
                        -120.0,
                        120.0,
                    )?
                    .to_radians(),
                    pair_a: pairs(
                        pair_a,
                        [["hip_lf", "knee_lf"], ["hip_rh", "knee_rh"]],
                        "pair_a",
                    )?,
                    pair_b: pairs(
                        pair_b,
                        [["hip_rf", "knee_rf"], ["hip_lh", "knee_lh"]],
                        "pair_b",
                    )?,
                },
                start(s)?,
            )
        }
        Some(RawController::Burrow {
            start: s,
            ram,
            stroke,
            period: p,
            push,
        }) => (
            GaitSpec::Burrow {
                ram: prismatic(d, ram.as_deref().unwrap_or("ram"), &f("ram"), fail)?,
                stroke: number(fail, &f("stroke"), stroke.unwrap_or(0.05), 1e-6, 1e3)?,
                period: period(p, 1.0)?,
                push: fraction("push", push.unwrap_or(0.5), true)?,
            },
            start(s)?,
        ),
        Some(RawController::Velocity {
            start: s,
            joints: names,
            velocity,
        }) => {
            if names.is_empty() {
                return Err(fail(f("joints"), "must name at least one joint".into()));
            }
            (
                GaitSpec::Velocity {
                    drives: joints(d, &names, &f("joints"), fail)?,
                    velocity: number(fail, &f("velocity"), velocity, -1e4, 1e4)?,
                },
                start(s)?,
            )
        }
    })
}

impl Robot {
    /// The robot's place in the scene file, e.g. `robots[0]`.
    pub fn field(&self) -> String {
        format!("robots[{}]", self.index)
    }

    /// The granular wrench on each foot at the robot's initial pose (its
    /// joints at zero), for the foot pressed straight down: the yield of the
    /// quasi-static terms (no drag: nothing moves). Per foot: link name, the
    /// wrench (N, N m about the link origin, world frame), facets, submerged
    /// facets.
    pub fn initial_feet(&self, scene: &Scene) -> Result<Vec<FootWrench>, SceneError> {
        let fail = |field: &str, message: String| SceneError {
            file: scene.file.clone(),
            field: format!("{}.{field}", self.field()),
            message,
        };
        let mut world = PhysicsWorld::new();
        let mut sand = GranularForces::new(scene.medium.clone());
        let handles = self
            .description
            .insert(&mut world, &mut sand, &self.world_from_root, true)
            .map_err(|e| fail("urdf", e.to_string()))?;
        let effects = scene
            .medium
            .effects()
            .without(sandsim_law::Effect::InertialDrag);
        let medium = scene
            .medium
            .with_effects(effects)
            .map_err(|e| fail("urdf", e.to_string()))?;
        let mut out = Vec::new();
        for (foot, h) in self.description.feet.iter().zip(&handles.feet) {
            let pose = isometry_from_rapier(world.bodies[h.body].position());
            let mut total = sandsim_law::Wrench::zero(Point3::from(pose.translation.vector));
            let (mut facets, mut submerged) = (0, 0);
            for part in &foot.parts {
                let mesh = FacetMesh::new(part.clone())
                    .map_err(|e| fail("feet", format!("link {:?}: {e}", foot.link)))?;
                let state = sandsim_law::BodyState::translating(pose, -Vector3::z());
                let e = sandsim_law::try_evaluate(&medium, &mesh, &state)
                    .map_err(|e| fail("position", format!("link {:?}: {e}", foot.link)))?;
                total = total + e.wrench;
                facets += mesh.len();
                submerged += e.stats.submerged_facets;
            }
            out.push(FootWrench {
                link: foot.link.clone(),
                wrench: total,
                facets,
                submerged,
            });
        }
        Ok(out)
    }
}

/// The granular wrench on a foot at a robot's initial pose.
#[derive(Clone, Debug)]
pub struct FootWrench {
    /// Link name.
    pub link: String,
    /// Force (N) and torque about the link origin (N m), world frame.
    pub wrench: sandsim_law::Wrench,
    /// Facets of the foot's meshes.
    pub facets: usize,
    /// Of which wholly below the surface.
    pub submerged: usize,
}

/// One recorded instant of a foot.
#[derive(Clone, Copy, Debug)]
pub struct FootSample {
    /// Granular force on the foot over the step that ends here, N, world frame.
    pub force: Vector3<f64>,
    /// Depth of the foot's lowest point below the free surface, m.
    pub depth: f64,
}

/// One recorded instant of a robot.
#[derive(Clone, Debug)]
pub struct RobotSample {
    /// Time, s.
    pub time: f64,
    /// Position of the root link's origin, m, world frame.
    pub base: Vector3<f64>,
    /// Per foot.
    pub feet: Vec<FootSample>,
}

/// What happened to a foot.
#[derive(Clone, Debug)]
pub struct FootRun {
    /// Link name.
    pub link: String,
    /// Final depth of its lowest point, m (negative: above the surface).
    pub final_depth: f64,
    /// Largest depth of its lowest point, m.
    pub max_depth: f64,
    /// Largest magnitude of its granular force, N.
    pub peak_force: f64,
}

/// What happened to a robot.
#[derive(Clone, Debug)]
pub struct RobotRun {
    /// Name.
    pub name: String,
    /// Total mass, kg.
    pub mass: f64,
    /// Position of the root link when the controller started, m.
    pub start_position: Vector3<f64>,
    /// Final position of the root link, m.
    pub final_position: Vector3<f64>,
    /// Horizontal displacement of the root link since the controller
    /// started, m.
    pub distance: f64,
    /// Distance over the time the controller ran (from its start), m/s.
    pub mean_speed: f64,
    /// Mechanical work of the actuators since the controller started, sum
    /// over joints of |effort x velocity| dt, J.
    pub work: f64,
    /// Work per weight and distance, dimensionless (`None` if it did not move).
    pub cost_of_transport: Option<f64>,
    /// Per foot.
    pub feet: Vec<FootRun>,
    /// Samples (at most [`crate::run::MAX_SAMPLES`]).
    pub samples: Vec<RobotSample>,
    /// When the controller started, s.
    pub start: f64,
}

impl RobotRun {
    /// Largest granular force on any foot, N.
    pub fn peak_foot_force(&self) -> f64 {
        self.feet.iter().map(|f| f.peak_force).fold(0.0, f64::max)
    }

    /// The robot's entry of the run summary.
    pub fn summary(&self) -> Value {
        let v3 = |v: &Vector3<f64>| json!([v.x, v.y, v.z]);
        json!({
            "name": self.name,
            "mass": self.mass,
            "start_position": v3(&self.start_position),
            "final_position": v3(&self.final_position),
            "distance": self.distance,
            "mean_speed": self.mean_speed,
            "base_sinkage": self.start_position.z - self.final_position.z,
            "peak_foot_force": self.peak_foot_force(),
            "mechanical_work": self.work,
            "cost_of_transport": self.cost_of_transport,
            "feet": self.feet.iter().map(|f| json!({
                "link": f.link,
                "final_depth": f.final_depth,
                "max_depth": f.max_depth,
                "peak_force": f.peak_force,
            })).collect::<Vec<_>>(),
        })
    }
}

struct LiveFoot {
    body: RigidBodyHandle,
    /// Convex-hull vertices of the foot's parts, link frame, m.
    hull: Vec<Point3<f64>>,
    run: FootRun,
}

/// A robot being simulated.
pub(crate) struct LiveRobot {
    /// Every link's name and body (for /tf).
    links: Vec<(String, RigidBodyHandle)>,
    /// Commands that came over ROS 2, by drive: they override the controller.
    external: std::collections::BTreeMap<usize, Command>,
    /// Joint names already warned about (unknown, or a non-finite target).
    warned: std::collections::BTreeSet<String>,
    actuators: Actuators,
    controller: Controller,
    root: RigidBodyHandle,
    feet: Vec<LiveFoot>,
    run: RobotRun,
    /// Height of the free surface, m.
    surface: f64,
    /// Magnitude of gravity, m/s^2.
    g: f64,
    /// Whether the controller has started (distance and work count from then).
    started: bool,
}

/// Depth below `surface` of the lowest of `points` (link frame) at `pose`, m.
fn lowest_depth(points: &[Point3<f64>], pose: &Isometry3<f64>, surface: f64) -> f64 {
    let down = pose.rotation.inverse() * -Vector3::z();
    let reach = points
        .iter()
        .map(|p| p.coords.dot(&down))
        .fold(f64::NEG_INFINITY, f64::max);
    surface - (pose.translation.vector.z - reach)
}

/// The vertices of `mesh` that lie on its convex hull (the only candidates
/// for its lowest point), exactly as given; all of them if the hull fails.
fn hull_vertices(mesh: &sandsim_law::TriMesh) -> Vec<Point3<f64>> {
    let key = |p: &Point3<f64>| [p.x as f32, p.y as f32, p.z as f32].map(f32::to_bits);
    let points: Vec<_> = mesh
        .vertices
        .iter()
        .map(|p| rapier3d::prelude::Vector::new(p.x as f32, p.y as f32, p.z as f32))
        .collect();
    let Ok((hull, _)) = rapier3d::parry::transformation::try_convex_hull(&points) else {
        return mesh.vertices.clone();
    };
    let on_hull: std::collections::HashSet<[u32; 3]> = hull
        .iter()
        .map(|v| [v.x, v.y, v.z].map(f32::to_bits))
        .collect();
    let kept: Vec<Point3<f64>> = mesh
        .vertices
        .iter()
        .filter(|p| on_hull.contains(&key(p)))
        .copied()
        .collect();
    if kept.is_empty() {
        mesh.vertices.clone()
    } else {
        kept
    }
}

impl LiveRobot {
    /// Inserts `robot` into `world`, its feet tracked by `sand`.
    pub(crate) fn insert(
        robot: &Robot,
        scene: &Scene,
        world: &mut PhysicsWorld,
        sand: &mut GranularForces,
    ) -> Result<LiveRobot, SceneError> {
        let fail = |field: &str, message: String| SceneError {
            file: scene.file.clone(),
            field: format!("{}.{field}", robot.field()),
            message,
        };
        let handles = robot
            .description
            .insert(world, sand, &robot.world_from_root, robot.fixed)
            .map_err(|e| fail("urdf", e.to_string()))?;
        let mut actuators = Actuators::new(&robot.description, &handles, robot.gains);
        actuators.hold_current(world);
        let index = |name: &String| {
            actuators.index(name).ok_or_else(|| {
                fail(
                    "controller",
                    format!("joint {name:?} was merged away by the URDF loader"),
                )
            })
        };
        let gait = robot.gait.map(index)?;
        let mut controller = Controller::new(gait, &actuators, world);
        controller.start = robot.start;
        // The root link: the one that is no joint's child.
        let urdf = &robot.description.robot;
        let root = urdf
            .links
            .iter()
            .position(|l| !urdf.joints.iter().any(|j| j.child.link == l.name))
            .and_then(|i| handles.links[i])
            .or_else(|| handles.links.iter().flatten().next().copied())
            .ok_or_else(|| fail("urdf", "the robot has no links".into()))?;
        let mut feet = Vec::new();
        for (foot, h) in robot.description.feet.iter().zip(&handles.feet) {
            let hull: Vec<Point3<f64>> = foot.parts.iter().flat_map(hull_vertices).collect();
            feet.push(LiveFoot {
                body: h.body,
                hull,
                run: FootRun {
                    link: foot.link.clone(),
                    final_depth: f64::NEG_INFINITY,
                    max_depth: f64::NEG_INFINITY,
                    peak_force: 0.0,
                },
            });
        }
        let start_position = robot.world_from_root.translation.vector;
        let links = robot
            .description
            .robot
            .links
            .iter()
            .zip(&handles.links)
            .filter_map(|(l, h)| h.map(|h| (l.name.clone(), h)))
            .collect();
        Ok(LiveRobot {
            links,
            external: Default::default(),
            warned: Default::default(),
            actuators,
            controller,
            root,
            feet,
            surface: scene.medium.surface(),
            g: scene.simulation.gravity.norm(),
            started: false,
            run: RobotRun {
                name: robot.name.clone(),
                mass: robot.mass,
                start_position,
                final_position: start_position,
                distance: 0.0,
                mean_speed: 0.0,
                work: 0.0,
                cost_of_transport: None,
                feet: Vec::new(),
                samples: Vec::new(),
                start: robot.start,
            },
        })
    }

    /// Sets the joint commands for the step starting at `t` (after the
    /// granular forces are applied, before rapier's step).
    pub(crate) fn command(&mut self, t: f64, world: &mut PhysicsWorld, dt: f64) {
        self.controller.update(t, &mut self.actuators, world);
        for (&i, &c) in &self.external {
            self.actuators.drives[i].command = c;
        }
        self.actuators.apply(world, dt);
    }

    /// Joint commands received over ROS 2 (sensor_msgs/JointState: joints by
    /// name; the position target if given, else the velocity, else the
    /// effort). A commanded joint leaves the built-in controller for good.
    /// Unknown joints and non-finite targets are ignored, each warned once
    /// on stderr.
    pub(crate) fn ros_commands(&mut self, messages: Vec<sandsim_ros2::msg::JointState>) {
        for m in messages {
            for (k, name) in m.name.iter().enumerate() {
                let Some(i) = self.actuators.index(name) else {
                    if self.warned.insert(name.clone()) {
                        eprintln!(
                            "sandsim: ros2: robot {:?} has no actuated joint {name:?}: its commands are ignored",
                            self.run.name
                        );
                    }
                    continue;
                };
                let command = match (m.position.get(k), m.velocity.get(k), m.effort.get(k)) {
                    (Some(&p), v, _) => Command::Position {
                        position: p,
                        velocity: v.copied().unwrap_or(0.0),
                    },
                    (None, Some(&v), _) => Command::Velocity(v),
                    (None, None, Some(&e)) => Command::Effort(e),
                    (None, None, None) => continue,
                };
                if !command.is_finite() {
                    if self.warned.insert(format!("{name} non-finite")) {
                        eprintln!(
                            "sandsim: ros2: robot {:?}, joint {name:?}: non-finite target refused",
                            self.run.name
                        );
                    }
                    continue;
                }
                self.external.insert(i, command);
            }
        }
    }

    /// Its foot links, in order.
    pub(crate) fn foot_links(&self) -> Vec<String> {
        self.feet.iter().map(|f| f.run.link.clone()).collect()
    }

    /// Each foot's granular wrench of the last step, world frame, torque about
    /// the link origin.
    pub(crate) fn foot_wrenches(
        &self,
        world: &PhysicsWorld,
        sand: &GranularForces,
        stamp: sandsim_ros2::msg::Time,
    ) -> Vec<sandsim_ros2::msg::WrenchStamped> {
        self.feet
            .iter()
            .map(|f| {
                let origin = Point3::from(vector_from_rapier(world.bodies[f.body].translation()));
                let w = sand
                    .body_wrench(f.body)
                    .map(|w| sandsim_law::Wrench {
                        force: w.force,
                        torque: w.torque_about(&origin),
                        point: origin,
                    })
                    .unwrap_or_else(|| sandsim_law::Wrench::zero(origin));
                sandsim_ros2::msg::WrenchStamped::from_wrench(
                    stamp,
                    sandsim_ros2::bridge::WORLD_FRAME,
                    &w,
                )
            })
            .collect()
    }

    /// The actuated joints now (rad or m, rad/s or m/s, N m or N).
    pub(crate) fn joint_state(
        &self,
        world: &PhysicsWorld,
        stamp: sandsim_ros2::msg::Time,
        dt: f64,
    ) -> sandsim_ros2::msg::JointState {
        let states: Vec<_> = (0..self.actuators.drives.len())
            .map(|i| self.actuators.state(world, i))
            .collect();
        sandsim_ros2::msg::JointState {
            header: sandsim_ros2::msg::Header {
                stamp,
                frame_id: String::new(),
            },
            name: self
                .actuators
                .drives
                .iter()
                .map(|d| d.name.clone())
                .collect(),
            position: states.iter().map(|s| s.position).collect(),
            velocity: states.iter().map(|s| s.velocity).collect(),
            effort: self.actuators.efforts(world, dt),
        }
    }

    /// Every link's pose in the world frame.
    pub(crate) fn transforms(
        &self,
        world: &PhysicsWorld,
        stamp: sandsim_ros2::msg::Time,
    ) -> Vec<sandsim_ros2::msg::TransformStamped> {
        self.links
            .iter()
            .map(|(name, body)| sandsim_ros2::msg::TransformStamped {
                header: sandsim_ros2::msg::Header {
                    stamp,
                    frame_id: sandsim_ros2::bridge::WORLD_FRAME.into(),
                },
                child_frame_id: name.clone(),
                transform: (&isometry_from_rapier(world.bodies[*body].position())).into(),
            })
            .collect()
    }

    /// The robot's name.
    pub(crate) fn name(&self) -> &str {
        &self.run.name
    }

    /// Records the step that ended at `t`; keeps a sample if `keep`.
    pub(crate) fn record(
        &mut self,
        world: &PhysicsWorld,
        sand: &GranularForces,
        t: f64,
        dt: f64,
        keep: bool,
    ) -> Result<(), String> {
        let surface = self.surface;
        let base = world.bodies[self.root].translation();
        let base = Vector3::new(base.x as f64, base.y as f64, base.z as f64);
        // Distance and work count from when the controller starts (the
        // settling before it is not travel).
        if !self.started && t >= self.run.start - 1e-12 {
            self.started = true;
            self.run.start_position = base;
            self.run.work = 0.0;
        } else if t > 0.0 && self.started {
            let efforts = self.actuators.efforts(world, dt);
            let power: f64 = efforts
                .iter()
                .enumerate()
                .map(|(i, e)| (e * self.actuators.state(world, i).velocity).abs())
                .sum();
            self.run.work += power * dt;
        }
        if !base.iter().all(|x| x.is_finite()) {
            return Err(format!(
                "robot {:?} reached a non-finite state at t = {t} s",
                self.run.name
            ));
        }
        let mut feet = Vec::with_capacity(self.feet.len());
        for f in &mut self.feet {
            let pose = isometry_from_rapier(world.bodies[f.body].position());
            let depth = lowest_depth(&f.hull, &pose, surface);
            let force = sand
                .body_wrench(f.body)
                .map_or_else(Vector3::zeros, |w| w.force);
            f.run.final_depth = depth;
            f.run.max_depth = f.run.max_depth.max(depth);
            f.run.peak_force = f.run.peak_force.max(force.norm());
            feet.push(FootSample { force, depth });
        }
        self.run.final_position = base;
        if keep {
            self.run.samples.push(RobotSample {
                time: t,
                base,
                feet,
            });
        }
        Ok(())
    }

    /// The finished record; `duration` is the simulated time, s.
    pub(crate) fn finish(mut self, duration: f64) -> RobotRun {
        let r = &mut self.run;
        let d = r.final_position - r.start_position;
        r.distance = (d.x * d.x + d.y * d.y).sqrt();
        let moving = (duration - r.start).max(0.0);
        r.mean_speed = if moving > 0.0 {
            r.distance / moving
        } else {
            0.0
        };
        r.cost_of_transport =
            (r.distance > 1e-6 && r.mass > 0.0).then(|| r.work / (r.mass * self.g * r.distance));
        r.feet = self.feet.into_iter().map(|f| f.run).collect();
        self.run
    }
}
