//! Reading and checking a URDF before anything is simulated: numbers, mesh
//! references, foot patterns, and each foot's collision geometry as closed
//! triangle meshes in the link frame.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use regex::Regex;
use sandsim_law::{MeshError, TriMesh};

use crate::urdf_rs::{self, Geometry};
use crate::UrdfError;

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
    let text = crate::validate::read(urdf)?;
    let mut robot = crate::validate::parse(&text, &file)?;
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
                if !path.exists() {
                    return Err(UrdfError::MeshMissing {
                        file: file.clone(),
                        link: name.clone(),
                        path,
                    });
                }
                if !path.is_file() {
                    return Err(UrdfError::MeshUnreadable {
                        file: file.clone(),
                        link: name.clone(),
                        path,
                        message: "not a regular file".into(),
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
                place: format!("resolution for links {}", crate::shown(pattern)),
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
        message: sandsim_law::input::one_line(&e.to_string()),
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
            return Err(UrdfError::NoMatch {
                file: file.to_path_buf(),
                what,
                pattern: pattern.clone(),
                links: sandsim_law::input::listed(robot.links.iter().map(|l| l.name.as_str())),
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
pub(crate) fn geometry_mesh(
    file: &Path,
    link: &str,
    geometry: &Geometry,
    edge: Option<f64>,
) -> Result<TriMesh, UrdfError> {
    let bad = |e: MeshError| UrdfError::BadValue {
        file: file.to_path_buf(),
        place: format!("link {} collision geometry", crate::shown(link)),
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
                    place: format!("link {} collision capsule", crate::shown(link)),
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
