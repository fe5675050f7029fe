//! The checks every step of [`TriMesh::prepare`](super::TriMesh::prepare)
//! relies on: finite vertices and valid indices, and which triangles are degenerate.

use nalgebra::Point3;

use super::{corners, tri_area, MeshError, TriMesh};

/// Step 1 of [`TriMesh::prepare`].
pub(super) fn validate(mesh: &TriMesh) -> Result<(), MeshError> {
    if mesh.triangles.is_empty() {
        return Err(MeshError::NoTriangles);
    }
    if mesh.vertices.len() > u32::MAX as usize {
        return Err(MeshError::TooManyVertices {
            count: mesh.vertices.len(),
        });
    }
    if let Some(index) = mesh
        .vertices
        .iter()
        .position(|p| !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()))
    {
        return Err(MeshError::NonFiniteVertex { index });
    }
    for (triangle, t) in mesh.triangles.iter().enumerate() {
        if let Some(&index) = t.iter().find(|&&i| i as usize >= mesh.vertices.len()) {
            return Err(MeshError::IndexOutOfRange {
                triangle,
                index,
                vertex_count: mesh.vertices.len(),
            });
        }
    }
    Ok(())
}

pub(super) fn area_of(vertices: &[Point3<f64>], t: &[u32; 3]) -> f64 {
    corners(vertices, t).map_or(0.0, |[a, b, c]| tri_area(&a, &b, &c))
}

pub(super) fn degenerate(vertices: &[Point3<f64>], t: &[u32; 3], threshold: f64) -> bool {
    area_of(vertices, t) <= threshold
}
