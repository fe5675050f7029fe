//! Facet meshes from rapier collider shapes, in the collider's local frame.
//!
//! parry's cylinders and cones have their axis along y (a cone's apex at
//! +y); the law crate's primitives have theirs along z (a cone's apex at -z),
//! so the generated meshes are rotated into parry's convention.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use rapier3d::geometry::{Shape, TypedShape};
use sandsim_law::{MeshError, TriMesh};

use crate::adapter::{isometry_from_rapier, vector_from_rapier};

/// A shape the plugin cannot turn into facets.
#[derive(Debug, thiserror::Error)]
pub enum ShapeError {
    /// The shape kind has no granular model (half-spaces, heightfields, polylines, ...).
    #[error("shape {0} has no facet model (supported: ball, cuboid, cylinder, cone, capsule, convex polyhedron, triangle mesh, compound)")]
    Unsupported(&'static str),
    /// The mesh generator or the mesh checks refused it.
    #[error("{0}")]
    Mesh(#[from] MeshError),
}

/// The closed triangle mesh of `shape` in its local frame, curved parts at
/// facet edge length `edge` (m).
pub fn shape_mesh(shape: &dyn Shape, edge: f64) -> Result<TriMesh, ShapeError> {
    let y_axis_from_z = |apex_up: bool| {
        // z -> y for cylinders; -z -> +y for cones (apex up).
        let angle = if apex_up { FRAC_PI_2 } else { -FRAC_PI_2 };
        Isometry3::from_parts(
            Default::default(),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), angle),
        )
    };
    Ok(match shape.as_typed_shape() {
        TypedShape::Ball(b) => TriMesh::sphere(b.radius as f64, edge)?,
        TypedShape::Cuboid(c) => TriMesh::cuboid(vector_from_rapier(c.half_extents) * 2.0, edge)?,
        TypedShape::Cylinder(c) => {
            TriMesh::cylinder(c.radius as f64, 2.0 * c.half_height as f64, edge)?
                .transformed(&y_axis_from_z(false))
        }
        TypedShape::Cone(c) => TriMesh::cone(c.radius as f64, 2.0 * c.half_height as f64, edge)?
            .transformed(&y_axis_from_z(true)),
        TypedShape::Capsule(c) => {
            let a = vector_from_rapier(c.segment.a);
            let b = vector_from_rapier(c.segment.b);
            capsule(&a, &b, c.radius as f64, edge)?
        }
        TypedShape::ConvexPolyhedron(p) => {
            let (vertices, triangles) = p.to_trimesh();
            TriMesh {
                vertices: vertices
                    .iter()
                    .map(|v| Point3::from(vector_from_rapier(*v)))
                    .collect(),
                triangles,
            }
        }
        TypedShape::TriMesh(m) => TriMesh {
            vertices: m
                .vertices()
                .iter()
                .map(|v| Point3::from(vector_from_rapier(*v)))
                .collect(),
            triangles: m.indices().to_vec(),
        },
        TypedShape::Compound(c) => {
            let mut out = TriMesh::default();
            for (pose, part) in c.shapes() {
                let part =
                    shape_mesh(part.as_ref(), edge)?.transformed(&isometry_from_rapier(pose));
                let offset = out.vertices.len() as u32;
                out.vertices.extend(part.vertices);
                out.triangles
                    .extend(part.triangles.iter().map(|t| t.map(|i| i + offset)));
            }
            out
        }
        TypedShape::Segment(_) => return Err(ShapeError::Unsupported("segment")),
        TypedShape::Triangle(_) => return Err(ShapeError::Unsupported("triangle")),
        TypedShape::HalfSpace(_) => return Err(ShapeError::Unsupported("half-space")),
        TypedShape::HeightField(_) => return Err(ShapeError::Unsupported("heightfield")),
        TypedShape::Polyline(_) => return Err(ShapeError::Unsupported("polyline")),
        TypedShape::Voxels(_) => return Err(ShapeError::Unsupported("voxels")),
        _ => return Err(ShapeError::Unsupported("round or custom shape")),
    })
}

/// A capsule around the segment `a`-`b` (m) with `radius` (m): a UV sphere with
/// an even number of bands, split at its equator and stretched along the segment.
fn capsule(
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    radius: f64,
    edge: f64,
) -> Result<TriMesh, ShapeError> {
    let axis = b - a;
    let half = axis.norm() / 2.0;
    // An even band count (n = ceil(pi r / edge), at least 2) puts a ring exactly
    // on the equator: round an odd count up by asking for n + 1/2 bands.
    let bands = (std::f64::consts::PI * radius / edge).ceil().max(2.0);
    let edge = if bands % 2.0 == 1.0 {
        std::f64::consts::PI * radius / (bands + 0.5)
    } else {
        edge
    };
    let sphere = TriMesh::sphere(radius, edge)?;
    // Duplicate the equator ring: the lower copy moves down, the upper copy up,
    // and a band of quads joins them.
    let mut vertices = sphere.vertices.clone();
    let mut upper = vec![u32::MAX; vertices.len()];
    for (i, p) in sphere.vertices.iter().enumerate() {
        if p.z == 0.0 {
            upper[i] = vertices.len() as u32;
            vertices.push(*p);
        }
    }
    let mut triangles = Vec::with_capacity(sphere.triangles.len() + 2 * upper.len());
    for t in &sphere.triangles {
        let above = t.iter().any(|&i| sphere.vertices[i as usize].z > 0.0);
        let t = if above {
            t.map(|i| {
                if upper[i as usize] != u32::MAX {
                    upper[i as usize]
                } else {
                    i
                }
            })
        } else {
            *t
        };
        triangles.push(t);
    }
    // Band: for each triangle edge on the equator of the lower half, in its winding order.
    for t in &sphere.triangles {
        let below = t.iter().any(|&i| sphere.vertices[i as usize].z < 0.0);
        if !below {
            continue;
        }
        for k in 0..3 {
            let (i, j) = (t[k], t[(k + 1) % 3]);
            if upper[i as usize] != u32::MAX && upper[j as usize] != u32::MAX {
                // The lower triangle has edge i -> j; the band continues it upward.
                let (ui, uj) = (upper[i as usize], upper[j as usize]);
                triangles.push([j, i, ui]);
                triangles.push([j, ui, uj]);
            }
        }
    }
    for p in vertices.iter_mut().take(sphere.vertices.len()) {
        if p.z < 0.0 {
            p.z -= half;
        }
    }
    for (i, p) in vertices.iter_mut().enumerate() {
        let moved_up = i >= sphere.vertices.len() || p.z > 0.0;
        if moved_up {
            p.z += half;
        }
    }
    // Equator vertices of the lower copy (z == 0, index below the originals) move down.
    for (i, p) in vertices.iter_mut().enumerate().take(sphere.vertices.len()) {
        if upper[i] != u32::MAX {
            p.z -= half;
        }
    }
    let mesh = TriMesh {
        vertices,
        triangles,
    };
    // Along z, centred; then onto the segment.
    let centre = (a + b) / 2.0;
    let rotation = if half > 0.0 {
        UnitQuaternion::rotation_between(&Vector3::z(), &axis).unwrap_or_else(|| {
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
        })
    } else {
        UnitQuaternion::identity()
    };
    Ok(mesh.transformed(&Isometry3::from_parts(centre.into(), rotation)))
}
