//! Validation, welding, degenerate-triangle removal, closure and orientation.
//!
//! The policy for degenerate triangles is documented in the parent module
//! (section *Degenerate triangles and closure*).

use nalgebra::Point3;

use super::checks::{degenerate, validate};
use super::slivers::Repair;
use super::topology::{analyze, outward_reversals, Components};
use super::{
    bounding_box_of, weld, MeshError, MeshReport, TriMesh, COLLAPSE_LENGTH_RATIO,
    DEGENERATE_AREA_RATIO, ZERO_VOLUME_RATIO,
};

impl TriMesh {
    /// Validates and cleans the mesh for integration; returns the prepared
    /// mesh and a [`MeshReport`].
    ///
    /// Steps, in order:
    /// 1. reject a mesh without triangles, non-finite vertices (even unused
    ///    ones) and out-of-range indices;
    /// 2. weld vertices with bit-identical coordinates (`-0.0` equal to `0.0`);
    ///    no tolerance is applied, so nearly coincident vertices stay apart;
    /// 3. remove triangles with a repeated vertex index;
    /// 4. check that every undirected edge is shared by exactly two triangles
    ///    ([`MeshError::NotClosed`] if some edge has one,
    ///    [`MeshError::NonManifold`] if some edge has more); a vertex shared
    ///    by otherwise separate sheets (a "bowtie") is allowed;
    /// 5. make the winding consistent by breadth-first propagation over shared
    ///    edges in each connected component, the majority orientation of the
    ///    component winning ([`MeshError::NonOrientable`] if impossible);
    /// 6. remove zero-area triangles without opening the mesh (edge flip or
    ///    edge collapse; see *Degenerate triangles and closure* in the
    ///    [module documentation](super)), then drop vertices no triangle
    ///    uses;
    /// 7. compute each component's signed volume: a component enclosing
    ///    (almost) nothing is [`MeshError::ZeroVolume`]; a negative total is
    ///    [`MeshError::InwardWound`]; a negative component is accepted only as
    ///    a cavity, i.e. inside the other components (total winding number of
    ///    the others above 1/2 on it), else [`MeshError::InvertedComponent`].
    ///    Inward winding is never repaired silently; see
    ///    [`TriMesh::orient_outward`].
    ///
    /// The result is closed, edge-manifold, outward and (except for
    /// [`MeshReport::kept_degenerate`] facets) free of zero-area triangles, so
    /// preparing it again is a no-op. Vertex indices change (welding,
    /// compaction); triangle order is kept apart from removed triangles.
    ///
    /// # Errors
    /// [`MeshError::NoTriangles`], [`MeshError::TooManyVertices`],
    /// [`MeshError::NonFiniteVertex`], [`MeshError::IndexOutOfRange`],
    /// [`MeshError::NotClosed`], [`MeshError::NonManifold`],
    /// [`MeshError::NonOrientable`], [`MeshError::ZeroVolume`],
    /// [`MeshError::InwardWound`], [`MeshError::InvertedComponent`].
    pub fn prepare(self) -> Result<(TriMesh, MeshReport), MeshError> {
        validate(&self)?;
        let mut report = MeshReport::default();

        // (2) weld.
        let (vertices, remap) = weld(&self.vertices);
        report.merged_vertices = self.vertices.len() - vertices.len();

        // (3) repeated indices.
        let mut tris: Vec<[u32; 3]> = Vec::with_capacity(self.triangles.len());
        let mut repeated = 0usize;
        for t in &self.triangles {
            let w = t.map(|i| remap[i as usize]);
            if w[0] == w[1] || w[1] == w[2] || w[2] == w[0] {
                repeated += 1;
            } else {
                tris.push(w);
            }
        }
        if tris.is_empty() {
            return Err(MeshError::NoTriangles);
        }

        // (4) closure and manifoldness, (5) orientation.
        let mut topo = analyze(&tris)?;
        for (t, f) in tris.iter_mut().zip(&mut topo.flips) {
            if *f {
                t.swap(1, 2);
                report.flipped_triangles += 1;
                *f = false;
            }
        }

        // (6) zero-area triangles.
        let diag = referenced_diagonal(&vertices, &tris);
        let area_threshold = DEGENERATE_AREA_RATIO * diag * diag;
        let mut repair = Repair::new(
            &vertices,
            tris,
            area_threshold,
            COLLAPSE_LENGTH_RATIO * diag,
        );
        let initial_degenerate = repair.degenerate_count();
        if initial_degenerate > 0 {
            repair.run(initial_degenerate);
        }
        let tris = repair.into_triangles();
        if tris.is_empty() {
            return Err(MeshError::NoTriangles);
        }
        let kept = tris
            .iter()
            .filter(|t| degenerate(&vertices, t, area_threshold))
            .count();
        report.kept_degenerate = kept;
        report.dropped_degenerate = repeated + initial_degenerate.saturating_sub(kept);

        let mesh = compact(vertices, tris);
        report.removed_vertices =
            self.vertices.len() - report.merged_vertices - mesh.vertices.len();

        // (7) components and volumes. Compaction keeps the triangle order,
        // so without repairs the components are those found above. Repairs
        // keep the mesh closed and consistently wound, so a new analysis finds
        // nothing to flip; it gives the components of the final mesh and
        // doubles as a check.
        if initial_degenerate > 0 {
            topo = analyze(&mesh.triangles)?;
        }
        let mut triangles = mesh.triangles;
        for (t, &f) in triangles.iter_mut().zip(&topo.flips) {
            if f {
                t.swap(1, 2);
                report.flipped_triangles += 1;
            }
        }
        let mesh = TriMesh {
            vertices: mesh.vertices,
            triangles,
        };
        let comps = Components::new(&mesh.vertices, &mesh.triangles, &topo);
        for (c, (&v, &d)) in comps.volume.iter().zip(&comps.diagonal).enumerate() {
            if !v.is_finite() || v.abs() <= ZERO_VOLUME_RATIO * d * d * d {
                return Err(MeshError::ZeroVolume {
                    component: c,
                    signed_volume: v,
                });
            }
        }
        let total: f64 = comps.volume.iter().sum();
        if !total.is_finite() {
            return Err(MeshError::ZeroVolume {
                component: 0,
                signed_volume: total,
            });
        }
        if total < 0.0 {
            return Err(MeshError::InwardWound {
                signed_volume: total,
            });
        }
        let signs = vec![1.0; comps.count()];
        for (c, &v) in comps.volume.iter().enumerate() {
            if v < 0.0 && comps.winding_of_others(&mesh.vertices, &mesh.triangles, c, &signs) < 0.5
            {
                return Err(MeshError::InvertedComponent {
                    component: c,
                    signed_volume: v,
                });
            }
        }
        report.components = comps.count();
        report.signed_volume = total;
        report.surface_area = mesh.surface_area();
        Ok((mesh, report))
    }

    /// Reverses triangle windings so that the mesh faces outward, for users
    /// who want to repair inward-wound files instead of rejecting them (as
    /// [`TriMesh::prepare`] does). Returns the mesh and whether any triangle
    /// was reversed. Vertices and triangle order are unchanged.
    ///
    /// For a mesh that is closed and edge-manifold after exact welding, each
    /// connected component is first made consistent (majority wins); then if
    /// the total signed volume is negative every component is reversed;
    /// finally, largest first, every component that is still inward-wound and
    /// not a cavity inside the others is reversed. For any other mesh (open,
    /// non-manifold, invalid) the whole winding is reversed when the signed
    /// volume ([`TriMesh::signed_volume`]) is negative. Meant to be followed by
    /// [`TriMesh::prepare`].
    pub fn orient_outward(self) -> (TriMesh, bool) {
        let mut mesh = self;
        let reverse = match outward_reversals(&mesh) {
            Some(r) => r,
            None => vec![mesh.signed_volume() < 0.0; mesh.triangles.len()],
        };
        let mut changed = false;
        for (t, &r) in mesh.triangles.iter_mut().zip(&reverse) {
            if r {
                t.swap(1, 2);
                changed = true;
            }
        }
        (mesh, changed)
    }
}

/// Bounding-box diagonal (m) of the vertices the triangles use.
fn referenced_diagonal(vertices: &[Point3<f64>], tris: &[[u32; 3]]) -> f64 {
    let used = tris
        .iter()
        .flat_map(|t| t.iter().filter_map(|&i| vertices.get(i as usize).copied()));
    bounding_box_of(used).map_or(0.0, |(lo, hi)| (hi - lo).norm())
}

/// Removes unused vertices and renumbers the rest in order of first use by
/// the vertex list.
fn compact(vertices: Vec<Point3<f64>>, tris: Vec<[u32; 3]>) -> TriMesh {
    let mut used = vec![false; vertices.len()];
    for t in &tris {
        for &i in t {
            if let Some(u) = used.get_mut(i as usize) {
                *u = true;
            }
        }
    }
    let mut new_index = vec![u32::MAX; vertices.len()];
    let mut kept = Vec::with_capacity(vertices.len());
    for (i, p) in vertices.into_iter().enumerate() {
        if used[i] {
            new_index[i] = kept.len() as u32;
            kept.push(p);
        }
    }
    let triangles = tris
        .into_iter()
        .map(|t| t.map(|i| new_index.get(i as usize).copied().unwrap_or(i)))
        .collect();
    TriMesh {
        vertices: kept,
        triangles,
    }
}
