//! Triangle meshes of robot parts for the granular resistance law.
//!
//! A [`TriMesh`] is an indexed triangle soup in the **body frame**, lengths in
//! metres (m). Every generated primitive is centred on the body origin with its
//! axis along +z; triangles are wound counter-clockwise seen from outside
//! (right-hand rule), so outward normals and a positive signed volume.
//!
//! Where meshes come from:
//! * generated primitives: [`TriMesh::sphere`], [`TriMesh::cylinder`],
//!   [`TriMesh::cone`], [`TriMesh::cuboid`], [`TriMesh::prism`],
//!   [`TriMesh::pyramid`];
//! * files: [`TriMesh::load`] (STL, ASCII or binary, and Wavefront OBJ), or
//!   the in-memory parsers [`TriMesh::from_stl_bytes`] and
//!   [`TriMesh::from_obj_str`].
//!
//! Before a mesh is used for integration it goes through [`TriMesh::prepare`],
//! which validates it, welds coincident vertices, removes degenerate
//! triangles, checks that the surface is closed and edge-manifold, makes the
//! winding consistent and **rejects** (does not repair) inward-wound meshes;
//! [`TriMesh::orient_outward`] is the explicit repair for users who want it.
//!
//! # Resolution of curved primitives
//! Curved directions are subdivided so that every chord is at most
//! `edge_length` (m); vertices lie exactly (to rounding) on the true surface,
//! so the polyhedron is inscribed and its volume converges with order 2 in
//! `edge_length`. Flat regions (cylinder and cone side walls along their
//! generators, caps, box faces of prisms and pyramids) are **not** subdivided:
//! the granular law integrates a depth that is linear over each flat facet
//! exactly, so extra facets there cost time and add no accuracy. The cuboid is
//! the exception: its faces are gridded at about `edge_length` because callers
//! asked for a resolution there (for example to sample surface quantities);
//! its shape is exact at any resolution.
//!
//! # Degenerate triangles and closure
//! [`TriMesh::prepare`] removes degenerate triangles, but must not open a
//! closed surface doing so.
//!
//! A triangle with a repeated vertex index (after welding) is removed
//! outright: it runs along one edge twice in opposite directions, so removing
//! it can never open a closed mesh (keeping it would make that edge
//! non-manifold).
//!
//! A zero-area triangle with three distinct vertices (area at most
//! [`DEGENERATE_AREA_RATIO`] × d², d the bounding-box diagonal) is different:
//! in a watertight file it is typically the sliver that closes a T-junction.
//! Simply deleting it would leave a crack of zero width: harmless for the
//! integral, but the mesh would then fail the closure check the next time it
//! is prepared, and its edges would no longer pair up. So closure,
//! manifoldness and orientation are checked with the slivers still in place
//! (a file is accepted exactly when its surface is closed), and each sliver is
//! then removed by a local operation that keeps the mesh closed, manifold and
//! consistently wound:
//! * if its shortest edge is at most [`COLLAPSE_LENGTH_RATIO`] × d (a needle
//!   or a tiny triangle), that edge is collapsed: one endpoint replaces the
//!   other everywhere, the sliver and its neighbour across that edge vanish,
//!   and the surface moves by at most that length;
//! * otherwise (a cap: its middle vertex lies on its longest edge) the
//!   longest edge is flipped with the neighbour across it, which splits the
//!   neighbour at the middle vertex exactly as the T-junction demands; no
//!   vertex moves and the area is unchanged;
//! * if that flip is impossible (the new edge exists already), another edge of
//!   the sliver is collapsed, but only when every triangle it moves stays in
//!   its own plane (swept volume at most [`DEGENERATE_AREA_RATIO`] × d³), so
//!   the surface itself does not change.
//!
//! Operations are applied only when they keep the mesh manifold (the edge
//! collapse "link condition", no duplicate edge after a flip) and fold no
//! triangle over; a stack of slivers on one line is worked through until it
//! meets a real triangle. A doubled-up pair of triangles on the same three
//! vertices (a zero-volume "pillow") is removed as a whole. A sliver that no
//! valid operation can remove stays, still closing the mesh, and is counted
//! in [`MeshReport::kept_degenerate`]; it adds at most the threshold area to
//! any surface integral, so integrators should weight by the unnormalised
//! cross product rather than normalise a facet normal. (In randomised tests
//! with up to nine stacked T-junctions per mesh this happens about once in
//! 50 000 meshes.) A prepared mesh passes all checks again unchanged.

#![warn(missing_docs)]

mod checks;
mod io;
mod prepare;
mod primitives;
mod slivers;
mod topology;

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::path::PathBuf;

use nalgebra::{Isometry3, Point3, Vector3};

pub use io::{LoadInfo, MeshFormat};

/// Largest number of triangles a generated primitive may have (20 million).
///
/// A parameter combination that would exceed it is rejected with
/// [`MeshError::TooManyTriangles`] before anything is allocated.
pub const MAX_GENERATED_TRIANGLES: usize = 20_000_000;

/// Relative area below which [`TriMesh::prepare`] treats a triangle as
/// degenerate (dimensionless).
///
/// A triangle is degenerate when its area (m²) is at most
/// `DEGENERATE_AREA_RATIO * d²`, with `d` (m) the diagonal of the mesh's
/// axis-aligned bounding box. For a 1 m part that is 10⁻¹² m², the area of a
/// triangle with edges of about 1.5 µm or of a 1 m long sliver 2 pm wide:
/// far below both the precision of single-precision STL coordinates and
/// anything that carries force in the granular law.
pub const DEGENERATE_AREA_RATIO: f64 = 1e-12;

/// Relative edge length up to which [`TriMesh::prepare`] removes a degenerate
/// triangle by collapsing its shortest edge (dimensionless).
///
/// The edge is collapsed when its length (m) is at most
/// `COLLAPSE_LENGTH_RATIO * d`, with `d` (m) the bounding-box diagonal, so a
/// collapse moves the surface by at most 10⁻⁶ d. Longer degenerate triangles
/// are slivers and are removed by an edge flip, which moves no vertex.
pub const COLLAPSE_LENGTH_RATIO: f64 = 1e-6;

/// Relative volume at or below which a closed component counts as enclosing
/// no volume (dimensionless).
///
/// A component is rejected with [`MeshError::ZeroVolume`] when the magnitude
/// of its signed volume (m³) is at most `ZERO_VOLUME_RATIO * d³`, with `d` (m)
/// the diagonal of that component's bounding box: a flat or doubled-up sheet.
pub const ZERO_VOLUME_RATIO: f64 = 1e-12;

/// An indexed triangle mesh in the body frame.
///
/// Coordinates are in metres (m). Each triangle lists three indices into
/// [`TriMesh::vertices`]; counter-clockwise order seen from outside gives the
/// outward normal (right-hand rule). The fields are public, so a `TriMesh` may
/// hold anything: [`TriMesh::prepare`] is what establishes the invariants
/// (finite, closed, manifold, consistently outward, no degenerate facets).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TriMesh {
    /// Vertex positions in the body frame (m).
    pub vertices: Vec<Point3<f64>>,
    /// Triangles as counter-clockwise (outward) triples of vertex indices.
    pub triangles: Vec<[u32; 3]>,
}

/// What [`TriMesh::prepare`] changed and measured.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeshReport {
    /// Vertices merged into an earlier vertex with bit-identical coordinates
    /// (`-0.0` equal to `0.0`).
    pub merged_vertices: usize,
    /// Degenerate triangles of the input that are absent from the output:
    /// those with a repeated vertex index plus the zero-area ones (see
    /// [`DEGENERATE_AREA_RATIO`]) that were removed, which is the zero-area
    /// count of the input minus [`MeshReport::kept_degenerate`].
    ///
    /// Repeated-index triangles are simply deleted. Zero-area triangles are
    /// removed by a local operation that keeps the surface closed (an edge
    /// flip for a T-junction sliver, an edge collapse for a needle), so the
    /// output triangle count may differ from the input count minus this
    /// number; see the module documentation.
    pub dropped_degenerate: usize,
    /// Zero-area triangles that no closure-preserving operation could remove
    /// and that are therefore still in the output (normally 0). They add at
    /// most the threshold area each to any surface integral.
    pub kept_degenerate: usize,
    /// Triangles whose winding was reversed to agree with their neighbours.
    ///
    /// Within each connected component the majority orientation wins, so a
    /// single flipped triangle counts 1 whichever triangle it is.
    pub flipped_triangles: usize,
    /// Vertices removed because no triangle uses them any more (unused in the
    /// input, or freed by an edge collapse); merged vertices are not counted.
    pub removed_vertices: usize,
    /// Edge-connected components of the prepared surface.
    pub components: usize,
    /// Signed volume of the prepared mesh (m³), positive.
    pub signed_volume: f64,
    /// Total area of the prepared mesh (m²).
    pub surface_area: f64,
}

/// Everything that can go wrong while generating, loading or preparing a
/// mesh. Each variant names the parameter, file, line, vertex, triangle or
/// edge at fault; `Display` is one readable line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {
    /// A length parameter (m) was zero, negative, infinite or NaN.
    #[error("invalid {parameter} = {value} m: must be finite and positive")]
    InvalidParameter {
        /// Name of the parameter, e.g. `"radius"` or `"size.x"`.
        parameter: &'static str,
        /// The rejected value (m).
        value: f64,
    },
    /// A regular polygon was asked for with fewer than three sides.
    #[error("invalid sides = {sides}: a regular polygon needs at least 3 sides")]
    TooFewSides {
        /// The rejected number of sides.
        sides: usize,
    },
    /// The requested resolution would exceed [`MAX_GENERATED_TRIANGLES`].
    #[error(
        "{parameter} = {value} is too fine for this shape: about {triangles:.3e} triangles \
         (limit {limit})"
    )]
    TooManyTriangles {
        /// Name of the parameter that sets the resolution.
        parameter: &'static str,
        /// Its value (m for `edge_length`, a count for `sides`).
        value: f64,
        /// Number of triangles it would have produced (approximate when huge).
        triangles: f64,
        /// The limit, [`MAX_GENERATED_TRIANGLES`].
        limit: usize,
    },
    /// A file could not be read.
    #[error("cannot read mesh file {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A file's extension is neither `.stl` nor `.obj` (case-insensitive).
    #[error("unsupported mesh file {}: expected extension .stl or .obj", path.display())]
    UnsupportedFormat {
        /// The file.
        path: PathBuf,
    },
    /// The input held no data at all (or only white space).
    #[error("{format} input is empty")]
    EmptyInput {
        /// `"STL"` or `"OBJ"`.
        format: &'static str,
    },
    /// Bytes that are neither ASCII STL nor binary STL.
    #[error(
        "not an STL file: {bytes} bytes of data that neither start with `solid` (ASCII STL) \
         nor hold an 84-byte binary header"
    )]
    UnrecognizedStl {
        /// Size of the input in bytes.
        bytes: usize,
    },
    /// A binary STL whose size disagrees with its declared triangle count.
    #[error("{}", stl_size_message(*declared_triangles, *expected_bytes, *actual_bytes))]
    StlSizeMismatch {
        /// Triangle count in the header (bytes 80..84).
        declared_triangles: u32,
        /// Size that count implies: 84 + 50 × count bytes.
        expected_bytes: u64,
        /// Actual size of the input in bytes.
        actual_bytes: u64,
    },
    /// A syntax error in a text format, with its 1-based line number.
    #[error("{format} line {line}: expected {expected}, found {found}")]
    Parse {
        /// `"ASCII STL"` or `"OBJ"`.
        format: &'static str,
        /// 1-based line number.
        line: usize,
        /// What the parser expected there.
        expected: String,
        /// What it found (quoted token, or `end of input`).
        found: String,
    },
    /// The mesh (or input file) has no triangles left.
    #[error("mesh has no triangles")]
    NoTriangles,
    /// A vertex coordinate is infinite or NaN.
    ///
    /// For STL the index is `3 × facet + corner` in file order; for OBJ it is
    /// the 0-based `v` statement; for a [`TriMesh`] the vertex index.
    #[error("vertex {index} has a non-finite coordinate")]
    NonFiniteVertex {
        /// 0-based vertex index.
        index: usize,
    },
    /// A triangle refers to a vertex that does not exist.
    #[error(
        "triangle {triangle} refers to vertex {index}, but the mesh has only {vertex_count} \
         vertices"
    )]
    IndexOutOfRange {
        /// 0-based triangle index.
        triangle: usize,
        /// The offending vertex index.
        index: u32,
        /// Number of vertices in the mesh.
        vertex_count: usize,
    },
    /// More vertices than 32-bit indices can address.
    #[error("mesh has {count} vertices, more than 32-bit indices can address")]
    TooManyVertices {
        /// Number of vertices.
        count: usize,
    },
    /// Some edges are used by only one triangle: the surface has holes.
    #[error(
        "mesh is not closed: {open_edges} open edges (e.g. between vertices {} and {})",
        example.0,
        example.1
    )]
    NotClosed {
        /// Number of edges used by exactly one triangle.
        open_edges: usize,
        /// The open edge with the smallest vertex indices (after welding).
        example: (u32, u32),
    },
    /// An edge is shared by more than two triangles.
    #[error(
        "mesh is not manifold: the edge between vertices {} and {} is shared by {triangles} \
         triangles",
        edge.0,
        edge.1
    )]
    NonManifold {
        /// The edge (smaller vertex index first, after welding).
        edge: (u32, u32),
        /// How many triangles share it.
        triangles: usize,
    },
    /// The closed surface cannot be oriented (a Klein-bottle-like mesh).
    #[error(
        "mesh is not orientable: no consistent winding exists around the edge between vertices \
         {} and {}",
        edge.0,
        edge.1
    )]
    NonOrientable {
        /// An edge where the propagated windings disagree.
        edge: (u32, u32),
    },
    /// The whole mesh is wound inward (normals point into the solid).
    #[error(
        "mesh is inward-wound (signed volume {signed_volume:.6e} m^3): its normals point into \
         the solid; fix the file or call TriMesh::orient_outward"
    )]
    InwardWound {
        /// Signed volume of the consistently wound mesh (m³), negative.
        signed_volume: f64,
    },
    /// One connected component is wound inward while others are outward and it
    /// is not a cavity inside another component.
    #[error(
        "mesh component {component} is inward-wound (signed volume {signed_volume:.6e} m^3) \
         and is not a cavity of another component; fix the file or call \
         TriMesh::orient_outward"
    )]
    InvertedComponent {
        /// 0-based component index (components ordered by their first triangle).
        component: usize,
        /// Its signed volume (m³).
        signed_volume: f64,
    },
    /// A closed component encloses no volume (flat or doubled-up sheet), or
    /// its volume is not finite. See [`ZERO_VOLUME_RATIO`].
    #[error(
        "mesh component {component} encloses zero or non-finite volume (signed volume \
         {signed_volume:.6e} m^3)"
    )]
    ZeroVolume {
        /// 0-based component index (components ordered by their first triangle).
        component: usize,
        /// Its signed volume (m³).
        signed_volume: f64,
    },
}

fn stl_size_message(declared: u32, expected: u64, actual: u64) -> String {
    if actual < expected {
        format!(
            "binary STL is truncated: the header declares {declared} triangles ({expected} bytes) \
             but the data has only {actual} bytes"
        )
    } else {
        format!(
            "binary STL size mismatch: the header declares {declared} triangles ({expected} \
             bytes) but the data has {actual} bytes"
        )
    }
}

impl TriMesh {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// Axis-aligned bounding box `(min, max)` of all vertices (m), or `None`
    /// for a mesh without vertices.
    pub fn bounding_box(&self) -> Option<(Point3<f64>, Point3<f64>)> {
        bounding_box(&self.vertices)
    }

    /// Signed volume enclosed by the surface (m³): positive for outward
    /// winding, negative for inward winding.
    ///
    /// Computed as the sum of signed tetrahedra from the bounding-box centre
    /// (to limit round-off far from the origin); for a closed mesh this is the
    /// enclosed volume whatever the reference point, for an open mesh the
    /// value is not meaningful. Returns NaN when a triangle index is out of
    /// range, 0 for a mesh without triangles.
    pub fn signed_volume(&self) -> f64 {
        let Some((lo, hi)) = self.bounding_box() else {
            return if self.triangles.is_empty() {
                0.0
            } else {
                f64::NAN
            };
        };
        let origin = nalgebra::center(&lo, &hi);
        let mut six_v = 0.0;
        for t in &self.triangles {
            let Some([a, b, c]) = corners(&self.vertices, t) else {
                return f64::NAN;
            };
            six_v += tet6(&origin, &a, &b, &c);
        }
        six_v / 6.0
    }

    /// Total surface area (m²). Returns NaN when a triangle index is out of
    /// range.
    pub fn surface_area(&self) -> f64 {
        let mut area = 0.0;
        for t in &self.triangles {
            let Some([a, b, c]) = corners(&self.vertices, t) else {
                return f64::NAN;
            };
            area += tri_area(&a, &b, &c);
        }
        area
    }

    /// The mesh moved rigidly by `iso` (rotation, then translation in m).
    pub fn transformed(&self, iso: &Isometry3<f64>) -> TriMesh {
        TriMesh {
            vertices: self
                .vertices
                .iter()
                .map(|p| iso.transform_point(p))
                .collect(),
            triangles: self.triangles.clone(),
        }
    }

    /// The mesh scaled uniformly by the dimensionless factor `s` about the
    /// body origin.
    ///
    /// A negative factor is a point reflection, which would turn normals
    /// inward, so the winding of every triangle is reversed to keep them
    /// outward. A zero or non-finite factor gives a degenerate mesh that
    /// [`TriMesh::prepare`] rejects.
    pub fn scaled(&self, s: f64) -> TriMesh {
        let vertices = self
            .vertices
            .iter()
            .map(|p| Point3::from(p.coords * s))
            .collect();
        let triangles = if s < 0.0 {
            self.triangles.iter().map(|&[a, b, c]| [a, c, b]).collect()
        } else {
            self.triangles.clone()
        };
        TriMesh {
            vertices,
            triangles,
        }
    }

    /// Merges vertices with bit-identical coordinates (`-0.0` equal to
    /// `0.0`), keeping the first occurrence, and returns the welded mesh and
    /// the number of vertices merged away. Triangles keep their order; out of
    /// range indices are left as they are (for [`TriMesh::prepare`] to report).
    pub fn welded(self) -> (TriMesh, usize) {
        let (vertices, remap) = weld(&self.vertices);
        let merged = self.vertices.len() - vertices.len();
        let triangles = self
            .triangles
            .iter()
            .map(|t| t.map(|i| remap.get(i as usize).copied().unwrap_or(i)))
            .collect();
        (
            TriMesh {
                vertices,
                triangles,
            },
            merged,
        )
    }
}

/// Bounding box of a point set, `None` when empty.
pub(crate) fn bounding_box(points: &[Point3<f64>]) -> Option<(Point3<f64>, Point3<f64>)> {
    bounding_box_of(points.iter().copied())
}

/// Bounding box of the points an iterator yields, `None` when empty.
pub(crate) fn bounding_box_of(
    mut points: impl Iterator<Item = Point3<f64>>,
) -> Option<(Point3<f64>, Point3<f64>)> {
    let first = points.next()?;
    let (mut lo, mut hi) = (first, first);
    for p in points {
        lo = lo.inf(&p);
        hi = hi.sup(&p);
    }
    Some((lo, hi))
}

/// The three corner positions of a triangle, `None` if an index is out of range.
pub(crate) fn corners(vertices: &[Point3<f64>], t: &[u32; 3]) -> Option<[Point3<f64>; 3]> {
    Some([
        *vertices.get(t[0] as usize)?,
        *vertices.get(t[1] as usize)?,
        *vertices.get(t[2] as usize)?,
    ])
}

/// Six times the signed volume of the tetrahedron (o, a, b, c) (m³).
pub(crate) fn tet6(o: &Point3<f64>, a: &Point3<f64>, b: &Point3<f64>, c: &Point3<f64>) -> f64 {
    (a - o).dot(&(b - o).cross(&(c - o)))
}

/// Twice-area normal (m²) of triangle (a, b, c).
pub(crate) fn area_normal(a: &Point3<f64>, b: &Point3<f64>, c: &Point3<f64>) -> Vector3<f64> {
    (b - a).cross(&(c - a))
}

/// Area (m²) of triangle (a, b, c).
pub(crate) fn tri_area(a: &Point3<f64>, b: &Point3<f64>, c: &Point3<f64>) -> f64 {
    0.5 * area_normal(a, b, c).norm()
}

/// Welds bit-identical positions (treating -0.0 as 0.0). Returns the unique
/// positions in first-occurrence order and the old-to-new index map.
pub(crate) fn weld(points: &[Point3<f64>]) -> (Vec<Point3<f64>>, Vec<u32>) {
    fn key(x: f64) -> u64 {
        // -0.0 == 0.0 compares equal, so normalise it; NaN never reaches here
        // through prepare, and elsewhere simply never merges.
        if x == 0.0 {
            0
        } else {
            x.to_bits()
        }
    }
    let mut map: HashMap<[u64; 3], u32, BuildHasherDefault<MixHasher>> =
        HashMap::with_capacity_and_hasher(points.len(), BuildHasherDefault::default());
    let mut unique = Vec::new();
    let mut remap = Vec::with_capacity(points.len());
    for p in points {
        let k = [key(p.x), key(p.y), key(p.z)];
        let next = unique.len() as u32;
        let idx = *map.entry(k).or_insert(next);
        if idx == next {
            unique.push(*p);
        }
        remap.push(idx);
    }
    (unique, remap)
}

/// A small multiplicative hasher for welding keys (coordinate bit patterns).
/// The keys come from files, but a collision flood only slows welding down,
/// it cannot make it wrong, and the standard SipHash costs a third of
/// `prepare` on large meshes.
#[derive(Default)]
pub(crate) struct MixHasher(u64);

impl Hasher for MixHasher {
    fn finish(&self) -> u64 {
        // Final avalanche (splitmix64) so that the table's low bits depend on
        // every input bit.
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut buf = [0u8; 8];
            buf[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(buf));
        }
    }

    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(26) ^ x).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
}
