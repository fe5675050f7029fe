//! # sandsim-urdf
//!
//! Robots on sand, from their URDF. [`describe`] reads a robot description
//! and checks everything the upstream loader (rapier3d-urdf) would skip
//! silently, before anything is simulated:
//!
//! - every mesh a link references exists and can be read (`package://`
//!   paths are resolved against the given package folders, e.g. `robots/`,
//!   and the URDF's own folder);
//! - every number is finite;
//! - every `feet` pattern (a regular expression matched against whole link
//!   names) matches at least one link, and every foot link has collision
//!   geometry.
//!
//! Each foot's collision geometry becomes closed triangle meshes in the
//! link frame (m), ready for the granular law: boxes, cylinders (URDF's
//! axis is z, as sandsim's), spheres and capsules are generated at the
//! requested facet edge, meshes (STL, OBJ) loaded and scaled.
//!
//! ```
//! use std::path::Path;
//! let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots");
//! let urdf = robots.join("probes/probe_leg.urdf");
//! let robot = sandsim_urdf::describe(&urdf, &["foot".to_string()], &[robots], None).unwrap();
//! assert_eq!(robot.feet.len(), 1);
//! assert_eq!(robot.feet[0].link, "foot");
//! ```
//!
//! Errors name the URDF file and the link (or pattern) at fault; the robot is
//! never built with missing parts.
#![warn(missing_docs)]

pub mod actuators;
pub mod controllers;

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::{
    ColliderBuilder, ColliderHandle, Group, InteractionGroups, InteractionTestMode,
    MultibodyJointHandle, PhysicsWorld, RigidBodyHandle,
};
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot};
use regex::Regex;
use sandsim_law::{MeshError, TriMesh};
use sandsim_rapier::adapter::{isometry_to_rapier, vector_to_rapier};
use sandsim_rapier::GranularForces;

pub use rapier3d_urdf::urdf_rs;
use urdf_rs::Geometry;

/// Most vertices of the convex hull that stands for a mesh collision shape
/// in rapier's contacts.
pub const HULL_VERTICES_MAX: usize = 96;

/// Collision groups of a robot's collision shapes: they collide with
/// everything but robot links (no self-collision, no robot-robot contact).
pub const ROBOT_GROUPS: InteractionGroups = InteractionGroups::new(
    Group::GROUP_32,
    Group::ALL.difference(Group::GROUP_32),
    InteractionTestMode::And,
);

/// What is wrong with a robot description.
#[derive(Debug, thiserror::Error)]
pub enum UrdfError {
    /// The URDF file cannot be read.
    #[error("{file}: cannot read: {message}")]
    Read {
        /// The URDF file.
        file: PathBuf,
        /// Why.
        message: String,
    },
    /// The URDF file is not valid URDF.
    #[error("{file}: not a valid URDF: {message}")]
    Parse {
        /// The URDF file.
        file: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// A number of the description is not finite, or a size is not positive.
    #[error("{file}: {place}: {message}")]
    BadValue {
        /// The URDF file.
        file: PathBuf,
        /// Where, e.g. `link "foot" collision[0] origin`.
        place: String,
        /// What is wrong.
        message: String,
    },
    /// A `package://` mesh whose package is in none of the package folders.
    #[error("{file}: link {link:?}: mesh {uri:?}: not found (looked for {tried})")]
    PackageNotFound {
        /// The URDF file.
        file: PathBuf,
        /// The link that references it.
        link: String,
        /// The reference as written.
        uri: String,
        /// The paths tried, comma-separated.
        tried: String,
    },
    /// A mesh file that does not exist.
    #[error("{file}: link {link:?}: mesh file {path} does not exist")]
    MeshMissing {
        /// The URDF file.
        file: PathBuf,
        /// The link that references it.
        link: String,
        /// The resolved path.
        path: PathBuf,
    },
    /// A mesh file that cannot be read or used.
    #[error("{file}: link {link:?}: mesh file {path}: {message}")]
    MeshUnreadable {
        /// The URDF file.
        file: PathBuf,
        /// The link that references it.
        link: String,
        /// The resolved path.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// A `feet` or `resolution` pattern that is not a valid regular expression.
    #[error("link pattern {pattern:?}: {message}")]
    BadPattern {
        /// The pattern.
        pattern: String,
        /// The regex compiler's message.
        message: String,
    },
    /// A `feet` (or `resolution`) pattern that matches no link.
    #[error("{file}: {what} pattern {pattern:?} matches no link (links: {links})")]
    NoMatch {
        /// The URDF file.
        file: PathBuf,
        /// Which list the pattern is from: `feet` or `resolution`.
        what: &'static str,
        /// The pattern.
        pattern: String,
        /// The robot's link names, comma-separated.
        links: String,
    },
    /// A foot link without collision geometry.
    #[error("{file}: foot link {link:?} has no <collision> geometry: the sand would not feel it")]
    FootWithoutCollision {
        /// The URDF file.
        file: PathBuf,
        /// The link.
        link: String,
    },
}

/// Facet edge lengths for the feet's collision primitives, m.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Resolution {
    /// Edge for the links no pattern below matches; `None`: 1/50 of each
    /// primitive's size.
    pub default: Option<f64>,
    /// `(pattern, edge)`: links whose whole name matches `pattern` (a regular
    /// expression) use `edge`; the first matching pattern wins. Every pattern
    /// must match a link.
    pub links: Vec<(String, f64)>,
}

impl From<Option<f64>> for Resolution {
    fn from(default: Option<f64>) -> Self {
        Resolution {
            default,
            links: Vec::new(),
        }
    }
}

/// A foot: a link that interacts with the sand.
#[derive(Clone, Debug)]
pub struct Foot {
    /// Link name.
    pub link: String,
    /// Index of the link in [`RobotDescription::robot`]'s links.
    pub link_index: usize,
    /// One closed mesh per collision element, in the link frame, m.
    pub parts: Vec<TriMesh>,
}

/// A checked robot description.
#[derive(Clone, Debug)]
pub struct RobotDescription {
    /// The URDF file.
    pub urdf: PathBuf,
    /// The parsed description, with every mesh filename replaced by the
    /// resolved path of the file.
    pub robot: urdf_rs::Robot,
    /// The links that touch the sand, in link order.
    pub feet: Vec<Foot>,
}

/// Reads and checks the URDF file `urdf`; `feet` are regular expressions
/// matched against whole link names; `package://NAME/...` meshes are looked
/// for in each of `packages` (as `DIR/NAME/...`), then beside the URDF's
/// folder. Foot primitives are faceted at the edge lengths of `resolution`
/// (m; an `Option<f64>` sets one edge for all, `None` gives 1/50 of each
/// primitive's size); mesh feet are used as their files tessellate them.
pub fn describe(
    urdf: &Path,
    feet: &[String],
    packages: &[PathBuf],
    resolution: impl Into<Resolution>,
) -> Result<RobotDescription, UrdfError> {
    let file = urdf.to_path_buf();
    let text = std::fs::read_to_string(urdf).map_err(|e| UrdfError::Read {
        file: file.clone(),
        message: e.to_string(),
    })?;
    let mut robot = urdf_rs::read_from_string(&text).map_err(|e| UrdfError::Parse {
        file: file.clone(),
        message: e.to_string(),
    })?;
    check_values(&file, &robot)?;
    let folder = urdf.parent().unwrap_or(Path::new(".")).to_path_buf();
    // Resolve and check every mesh reference, visual and collision.
    for link in &mut robot.links {
        let name = link.name.clone();
        let geometries = link
            .visual
            .iter_mut()
            .map(|v| &mut v.geometry)
            .chain(link.collision.iter_mut().map(|c| &mut c.geometry));
        for geometry in geometries {
            if let Geometry::Mesh { filename, .. } = geometry {
                let path = resolve(&file, &name, filename, &folder, packages)?;
                if !path.is_file() {
                    return Err(UrdfError::MeshMissing {
                        file: file.clone(),
                        link: name.clone(),
                        path,
                    });
                }
                *filename = path.to_string_lossy().into_owned();
            }
        }
    }
    let foot_links = match_links(&file, &robot, feet, "feet")?;
    let resolution: Resolution = resolution.into();
    let mut edges = Vec::new();
    for (pattern, edge) in &resolution.links {
        if !(edge.is_finite() && *edge > 0.0) {
            return Err(UrdfError::BadValue {
                file: file.clone(),
                place: format!("resolution for links {pattern:?}"),
                message: format!("facet edge must be a positive length in m, got {edge}"),
            });
        }
        match_links(&file, &robot, std::slice::from_ref(pattern), "resolution")?;
        edges.push((link_pattern(pattern)?, *edge));
    }
    if let Some(edge) = resolution.default {
        if !(edge.is_finite() && edge > 0.0) {
            return Err(UrdfError::BadValue {
                file: file.clone(),
                place: "resolution".into(),
                message: format!("facet edge must be a positive length in m, got {edge}"),
            });
        }
    }
    let mut out = Vec::new();
    for index in foot_links {
        let link = &robot.links[index];
        if link.collision.is_empty() {
            return Err(UrdfError::FootWithoutCollision {
                file: file.clone(),
                link: link.name.clone(),
            });
        }
        let edge = edges
            .iter()
            .find(|(re, _)| re.is_match(&link.name))
            .map(|&(_, e)| e)
            .or(resolution.default);
        let mut parts = Vec::new();
        for collision in &link.collision {
            let mesh = geometry_mesh(&file, &link.name, &collision.geometry, edge)?;
            parts.push(mesh.transformed(&pose(&collision.origin)));
        }
        out.push(Foot {
            link: link.name.clone(),
            link_index: index,
            parts,
        });
    }
    Ok(RobotDescription {
        urdf: file,
        robot,
        feet: out,
    })
}

/// A foot in the rapier world.
#[derive(Clone, Debug)]
pub struct FootHandles {
    /// Link name.
    pub link: String,
    /// The link's rigid body.
    pub body: RigidBodyHandle,
    /// The colliders the plugin tracks, one per part of [`Foot::parts`]
    /// (sensors in the link frame: they carry the granular force, contacts
    /// go through the link's collision shapes).
    pub colliders: Vec<ColliderHandle>,
}

/// A robot inserted into a rapier world.
#[derive(Clone, Debug)]
pub struct RobotHandles {
    /// The rigid body of each URDF link, in link order (`None` for a link the
    /// loader merged into its parent: an empty link on a fixed joint).
    pub links: Vec<Option<RigidBodyHandle>>,
    /// The multibody joint of each URDF joint, in joint order (`None` for a
    /// joint merged away).
    pub joints: Vec<Option<MultibodyJointHandle>>,
    /// The feet, as in [`RobotDescription::feet`].
    pub feet: Vec<FootHandles>,
}

impl RobotDescription {
    /// Inserts the robot into `world` with its root link at `world_from_root`
    /// (m, world frame), its joints as one rapier multibody, its masses from
    /// the URDF's inertials, and every foot tracked by `sand`. rapier3d-urdf
    /// builds the links and the primitive collision shapes; each mesh
    /// collision shape is added here as the convex hull of the mesh (rapier's
    /// loader would skip it), without mass.
    pub fn insert(
        &self,
        world: &mut PhysicsWorld,
        sand: &mut GranularForces,
        world_from_root: &Isometry3<f64>,
        fixed_root: bool,
    ) -> Result<RobotHandles, UrdfError> {
        let options = UrdfLoaderOptions {
            shift: isometry_to_rapier(world_from_root),
            make_roots_fixed: fixed_root,
            ..UrdfLoaderOptions::default()
        };
        let folder = self.urdf.parent().unwrap_or(Path::new("."));
        let loaded = UrdfRobot::from_robot(&self.robot, options, folder);
        let link_of: Vec<usize> = loaded.links.iter().map(|l| l.urdf_link_index).collect();
        let joint_of: Vec<usize> = loaded
            .joints
            .iter()
            .map(|j| j.source_urdf_joint_index())
            .collect();
        let handles = loaded.insert_using_multibody_joints(
            &mut world.bodies,
            &mut world.colliders,
            &mut world.multibody_joints,
            UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
        );
        let mut links = vec![None; self.robot.links.len()];
        for (k, link) in handles.links.iter().enumerate() {
            links[link_of[k]] = Some(link.body);
        }
        let mut joints = vec![None; self.robot.joints.len()];
        for (k, joint) in handles.joints.iter().enumerate() {
            joints[joint_of[k]] = joint.joint;
        }
        // Mesh collision shapes, which rapier's loader skips.
        for (index, link) in self.robot.links.iter().enumerate() {
            let Some(body) = links[index] else { continue };
            for collision in &link.collision {
                if !matches!(collision.geometry, Geometry::Mesh { .. }) {
                    continue;
                }
                let mesh = geometry_mesh(&self.urdf, &link.name, &collision.geometry, None)?
                    .transformed(&pose(&collision.origin));
                let points: Vec<_> = mesh
                    .vertices
                    .iter()
                    .map(|p| vector_to_rapier(&p.coords))
                    .collect();
                let degenerate = || UrdfError::MeshUnreadable {
                    file: self.urdf.clone(),
                    link: link.name.clone(),
                    path: PathBuf::new(),
                    message: "its convex hull is degenerate (flat or too few points)".into(),
                };
                let mut hull = ColliderBuilder::convex_hull(&points).ok_or_else(degenerate)?;
                // Rapier bounds a hull by scanning all its vertices every step:
                // a fine mesh's hull is replaced by the hull of an even subset
                // of its vertices (a slightly smaller contact shape).
                let corners: Vec<_> = hull
                    .shape
                    .as_convex_polyhedron()
                    .map(|c| c.points().to_vec())
                    .unwrap_or_default();
                if corners.len() > HULL_VERTICES_MAX {
                    let stride = corners.len().div_ceil(HULL_VERTICES_MAX);
                    let subset: Vec<_> = corners.iter().step_by(stride).copied().collect();
                    if let Some(coarse) = ColliderBuilder::convex_hull(&subset) {
                        hull = coarse;
                    }
                }
                world.colliders.insert_with_parent(
                    hull.density(0.0).collision_groups(ROBOT_GROUPS),
                    body,
                    &mut world.bodies,
                );
            }
        }
        // No self-collision: the loader's primitives join the group too.
        for body in links.iter().flatten() {
            let own: Vec<ColliderHandle> = world.bodies[*body].colliders().to_vec();
            for c in own {
                if let Some(c) = world.colliders.get_mut(c) {
                    c.set_collision_groups(ROBOT_GROUPS);
                }
            }
        }
        let mut feet = Vec::new();
        for foot in &self.feet {
            let body = links[foot.link_index].ok_or_else(|| UrdfError::FootWithoutCollision {
                file: self.urdf.clone(),
                link: foot.link.clone(),
            })?;
            let mut colliders = Vec::new();
            for part in &foot.parts {
                // A carrier for the granular force: it takes part in no
                // contact or intersection test.
                let handle = world.colliders.insert_with_parent(
                    ColliderBuilder::ball(1e-3)
                        .sensor(true)
                        .density(0.0)
                        .collision_groups(InteractionGroups::none()),
                    body,
                    &mut world.bodies,
                );
                sand.track_mesh(&world.colliders, handle, part.clone())
                    .map_err(|e| UrdfError::BadValue {
                        file: self.urdf.clone(),
                        place: format!("foot link {:?}", foot.link),
                        message: e.to_string(),
                    })?;
                colliders.push(handle);
            }
            // The robot's weight reaches the foot through its joints.
            sand.follow_constraints(body);
            feet.push(FootHandles {
                link: foot.link.clone(),
                body,
                colliders,
            });
        }
        Ok(RobotHandles {
            links,
            joints,
            feet,
        })
    }
}

/// The pose of a URDF origin: translation `xyz`, then roll, pitch, yaw about
/// the fixed x, y, z axes.
pub fn pose(origin: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = origin.xyz.0;
    let [r, p, w] = origin.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, p, w),
    )
}

/// Indices of the links matched by any of `patterns` (whole names); every
/// pattern must match at least one link.
/// A link-name pattern, anchored to the whole name.
fn link_pattern(pattern: &str) -> Result<Regex, UrdfError> {
    Regex::new(&format!("^(?:{pattern})$")).map_err(|e| UrdfError::BadPattern {
        pattern: pattern.to_string(),
        message: e.to_string(),
    })
}

/// The links (indices) any of `patterns` matches; every pattern must match one.
fn match_links(
    file: &Path,
    robot: &urdf_rs::Robot,
    patterns: &[String],
    what: &'static str,
) -> Result<Vec<usize>, UrdfError> {
    let mut found = vec![false; robot.links.len()];
    for pattern in patterns {
        let re = link_pattern(pattern)?;
        let mut any = false;
        for (i, link) in robot.links.iter().enumerate() {
            if re.is_match(&link.name) {
                found[i] = true;
                any = true;
            }
        }
        if !any {
            let links: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
            return Err(UrdfError::NoMatch {
                file: file.to_path_buf(),
                what,
                pattern: pattern.clone(),
                links: links.join(", "),
            });
        }
    }
    Ok((0..robot.links.len()).filter(|&i| found[i]).collect())
}

/// The file a mesh reference points to.
fn resolve(
    file: &Path,
    link: &str,
    uri: &str,
    folder: &Path,
    packages: &[PathBuf],
) -> Result<PathBuf, UrdfError> {
    if let Some(rest) = uri.strip_prefix("package://") {
        let (package, inner) = rest.split_once('/').unwrap_or((rest, ""));
        let mut tried = Vec::new();
        for dir in packages {
            tried.push(dir.join(package).join(inner));
        }
        // The URDF's folder, when it is the package itself or one of its folders.
        if let Some(parent) = folder.parent() {
            tried.push(parent.join(package).join(inner));
        }
        tried.push(folder.join(inner));
        return tried.iter().find(|p| p.is_file()).cloned().ok_or_else(|| {
            UrdfError::PackageNotFound {
                file: file.to_path_buf(),
                link: link.to_string(),
                uri: uri.to_string(),
                tried: tried
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
            }
        });
    }
    let path = Path::new(uri.strip_prefix("file://").unwrap_or(uri));
    Ok(if path.is_absolute() {
        path.to_path_buf()
    } else {
        folder.join(path)
    })
}

/// The closed mesh of a collision geometry in its own frame, m.
fn geometry_mesh(
    file: &Path,
    link: &str,
    geometry: &Geometry,
    edge: Option<f64>,
) -> Result<TriMesh, UrdfError> {
    let bad = |e: MeshError| UrdfError::BadValue {
        file: file.to_path_buf(),
        place: format!("link {link:?} collision geometry"),
        message: e.to_string(),
    };
    let at = |size: f64| edge.unwrap_or(size / 50.0);
    match geometry {
        Geometry::Box { size } => {
            let s = Vector3::from(size.0);
            TriMesh::cuboid(s, at(s.max())).map_err(bad)
        }
        Geometry::Cylinder { radius, length } => {
            TriMesh::cylinder(*radius, *length, at(*radius)).map_err(bad)
        }
        Geometry::Sphere { radius } => TriMesh::sphere(*radius, at(*radius)).map_err(bad),
        Geometry::Capsule { radius, length } => {
            let capsule = rapier3d::geometry::Capsule::new_z((length / 2.0) as f32, *radius as f32);
            sandsim_rapier::shapes::shape_mesh(&capsule, at(*radius)).map_err(|e| {
                UrdfError::BadValue {
                    file: file.to_path_buf(),
                    place: format!("link {link:?} collision capsule"),
                    message: e.to_string(),
                }
            })
        }
        Geometry::Mesh { filename, scale } => {
            let path = PathBuf::from(filename);
            let unreadable = |message: String| UrdfError::MeshUnreadable {
                file: file.to_path_buf(),
                link: link.to_string(),
                path: path.clone(),
                message,
            };
            let ext = path
                .extension()
                .map(|e| e.to_string_lossy().to_lowercase())
                .unwrap_or_default();
            if ext == "dae" {
                return Err(unreadable(
                    "COLLADA (.dae) is not supported for the feet; export the collision mesh as STL or OBJ".into(),
                ));
            }
            let mesh = TriMesh::load(&path).map_err(|e| unreadable(e.to_string()))?;
            Ok(match scale {
                Some(s) => scaled(&mesh, Vector3::from(s.0)),
                None => mesh,
            })
        }
    }
}

/// `mesh` scaled by `s` along x, y, z (a mirroring scale keeps the mesh
/// outward-wound).
fn scaled(mesh: &TriMesh, s: Vector3<f64>) -> TriMesh {
    let mirror = s.x * s.y * s.z < 0.0;
    TriMesh {
        vertices: mesh
            .vertices
            .iter()
            .map(|p| nalgebra::Point3::new(p.x * s.x, p.y * s.y, p.z * s.z))
            .collect(),
        triangles: mesh
            .triangles
            .iter()
            .map(|&[a, b, c]| if mirror { [a, c, b] } else { [a, b, c] })
            .collect(),
    }
}

/// Every number finite, every size and mass positive.
fn check_values(file: &Path, robot: &urdf_rs::Robot) -> Result<(), UrdfError> {
    let fail = |place: String, message: String| UrdfError::BadValue {
        file: file.to_path_buf(),
        place,
        message,
    };
    let finite = |place: String, values: &[f64]| -> Result<(), UrdfError> {
        match values.iter().find(|v| !v.is_finite()) {
            Some(v) => Err(fail(place, format!("{v} is not a finite number"))),
            None => Ok(()),
        }
    };
    let origin = |place: String, o: &urdf_rs::Pose| -> Result<(), UrdfError> {
        finite(place.clone() + " origin xyz", &o.xyz.0)?;
        finite(place + " origin rpy", &o.rpy.0)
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
                    finite(place.clone() + " mesh scale", &s.0)?;
                    if s.0.contains(&0.0) {
                        return Err(fail(place + " mesh scale", "has a zero component".into()));
                    }
                }
                vec![]
            }
        };
        match sizes.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
            Some(v) => Err(fail(place, format!("size {v} must be a positive number"))),
            None => Ok(()),
        }
    };
    for link in &robot.links {
        let l = format!("link {:?}", link.name);
        let i = &link.inertial;
        origin(format!("{l} inertial"), &i.origin)?;
        finite(format!("{l} inertial mass"), &[i.mass.value])?;
        if i.mass.value < 0.0 {
            return Err(fail(
                format!("{l} inertial mass"),
                format!("{} must not be negative", i.mass.value),
            ));
        }
        let t = &i.inertia;
        finite(
            format!("{l} inertia"),
            &[t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz],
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
        let j = format!("joint {:?}", joint.name);
        origin(j.clone(), &joint.origin)?;
        finite(j.clone() + " axis", &joint.axis.xyz.0)?;
        let lim = &joint.limit;
        finite(
            j.clone() + " limit",
            &[lim.lower, lim.upper, lim.effort, lim.velocity],
        )?;
    }
    Ok(())
}
