//! Validation, welding, degenerate-triangle removal, closure and orientation.
//!
//! The policy for degenerate triangles is documented in the parent module
//! (section *Degenerate triangles and closure*).

use std::collections::{HashMap, VecDeque};
use std::f64::consts::PI;

use nalgebra::{Point3, Vector3};

use super::{
    area_normal, bounding_box_of, corners, tet6, tri_area, weld, MeshError, MeshReport, TriMesh,
    COLLAPSE_LENGTH_RATIO, DEGENERATE_AREA_RATIO, ZERO_VOLUME_RATIO,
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

/// Step 1 of [`TriMesh::prepare`].
fn validate(mesh: &TriMesh) -> Result<(), MeshError> {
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

/// Bounding-box diagonal (m) of the vertices the triangles use.
fn referenced_diagonal(vertices: &[Point3<f64>], tris: &[[u32; 3]]) -> f64 {
    let used = tris
        .iter()
        .flat_map(|t| t.iter().filter_map(|&i| vertices.get(i as usize).copied()));
    bounding_box_of(used).map_or(0.0, |(lo, hi)| (hi - lo).norm())
}

fn area_of(vertices: &[Point3<f64>], t: &[u32; 3]) -> f64 {
    corners(vertices, t).map_or(0.0, |[a, b, c]| tri_area(&a, &b, &c))
}

fn degenerate(vertices: &[Point3<f64>], t: &[u32; 3], threshold: f64) -> bool {
    area_of(vertices, t) <= threshold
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

/// Consistent orientation and connected components of a closed manifold.
struct Topology {
    /// Whether each triangle must be reversed to agree with its component.
    flips: Vec<bool>,
    /// Component of each triangle, numbered by first triangle.
    component: Vec<usize>,
    /// Number of components.
    count: usize,
}

fn sorted_edge(u: u32, v: u32) -> (u32, u32) {
    if u < v {
        (u, v)
    } else {
        (v, u)
    }
}

fn has_directed(t: &[u32; 3], u: u32, v: u32) -> bool {
    (0..3).any(|k| t[k] == u && t[(k + 1) % 3] == v)
}

/// Steps 4 and 5: closure, manifoldness, consistent orientation (majority
/// per component). Triangles must have distinct indices.
fn analyze(tris: &[[u32; 3]]) -> Result<Topology, MeshError> {
    let n = tris.len();
    let vertex_count = tris
        .iter()
        .flat_map(|t| t.iter())
        .map(|&v| v as usize + 1)
        .max()
        .unwrap_or(0);
    // Bucket the 3n edge uses by their smaller vertex (counting sort), then
    // sort each small bucket by the larger vertex: linear apart from the
    // tiny per-vertex sorts, and the buckets come out in edge order.
    let mut start = vec![0usize; vertex_count + 1];
    for tri in tris {
        for k in 0..3 {
            start[tri[k].min(tri[(k + 1) % 3]) as usize + 1] += 1;
        }
    }
    for v in 0..vertex_count {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    // (larger vertex, 3 * triangle + slot)
    let mut uses = vec![(0u32, 0usize); 3 * n];
    for (t, tri) in tris.iter().enumerate() {
        for k in 0..3 {
            let (u, v) = (tri[k], tri[(k + 1) % 3]);
            let lo = u.min(v) as usize;
            uses[fill[lo]] = (u.max(v), 3 * t + k);
            fill[lo] += 1;
        }
    }

    let mut neighbour = vec![[usize::MAX; 3]; n];
    let mut open_edges = 0usize;
    let mut open_example = None;
    let mut non_manifold = None;
    for lo in 0..vertex_count {
        let bucket = &mut uses[start[lo]..start[lo + 1]];
        bucket.sort_unstable();
        let mut i = 0;
        while i < bucket.len() {
            let hi = bucket[i].0;
            let mut j = i + 1;
            while j < bucket.len() && bucket[j].0 == hi {
                j += 1;
            }
            let edge = (lo as u32, hi);
            match j - i {
                1 => {
                    open_edges += 1;
                    open_example.get_or_insert(edge);
                }
                2 => {
                    let (a, b) = (bucket[i].1, bucket[i + 1].1);
                    neighbour[a / 3][a % 3] = b / 3;
                    neighbour[b / 3][b % 3] = a / 3;
                }
                count => {
                    non_manifold.get_or_insert((edge, count));
                }
            }
            i = j;
        }
    }
    if let Some(example) = open_example {
        return Err(MeshError::NotClosed {
            open_edges,
            example,
        });
    }
    if let Some((edge, triangles)) = non_manifold {
        return Err(MeshError::NonManifold { edge, triangles });
    }

    let mut flips = vec![false; n];
    let mut component = vec![usize::MAX; n];
    let mut count = 0;
    let mut queue = VecDeque::new();
    let mut members = Vec::new();
    for seed in 0..n {
        if component[seed] != usize::MAX {
            continue;
        }
        component[seed] = count;
        queue.push_back(seed);
        members.clear();
        while let Some(t) = queue.pop_front() {
            members.push(t);
            for k in 0..3 {
                let (u, v) = (tris[t][k], tris[t][(k + 1) % 3]);
                let s = neighbour[t][k];
                let Some(other) = tris.get(s) else {
                    // Unreachable for a closed mesh; treat as open.
                    return Err(MeshError::NotClosed {
                        open_edges: 1,
                        example: sorted_edge(u, v),
                    });
                };
                // t, as reoriented, runs u -> v; s must run v -> u.
                let want = has_directed(other, u, v) ^ flips[t];
                if component[s] == usize::MAX {
                    component[s] = count;
                    flips[s] = want;
                    queue.push_back(s);
                } else if flips[s] != want {
                    return Err(MeshError::NonOrientable {
                        edge: sorted_edge(u, v),
                    });
                }
            }
        }
        let flipped = members.iter().filter(|&&t| flips[t]).count();
        if 2 * flipped > members.len() {
            for &t in &members {
                flips[t] = !flips[t];
            }
        }
        count += 1;
    }
    Ok(Topology {
        flips,
        component,
        count,
    })
}

/// Per-component geometry of a consistently wound closed mesh.
struct Components {
    /// Triangles of each component.
    members: Vec<Vec<usize>>,
    /// Bounding box of each component (m).
    bbox: Vec<(Point3<f64>, Point3<f64>)>,
    /// Bounding-box diagonal of each component (m).
    diagonal: Vec<f64>,
    /// Signed volume of each component (m³).
    volume: Vec<f64>,
    /// A point on each component: centroid of its largest triangle (m).
    probe: Vec<Point3<f64>>,
}

impl Components {
    fn new(vertices: &[Point3<f64>], tris: &[[u32; 3]], topo: &Topology) -> Self {
        let mut members = vec![Vec::new(); topo.count];
        for (t, &c) in topo.component.iter().enumerate() {
            if let Some(m) = members.get_mut(c) {
                m.push(t);
            }
        }
        let mut bbox = Vec::with_capacity(topo.count);
        let mut diagonal = Vec::with_capacity(topo.count);
        let mut volume = Vec::with_capacity(topo.count);
        let mut probe = Vec::with_capacity(topo.count);
        for m in &members {
            let pts = m
                .iter()
                .filter_map(|&t| corners(vertices, &tris[t]))
                .flatten();
            let (lo, hi) = bounding_box_of(pts).unwrap_or((Point3::origin(), Point3::origin()));
            let centre = nalgebra::center(&lo, &hi);
            let mut six_v = 0.0;
            let mut best = (-1.0, centre);
            for &t in m {
                if let Some([a, b, c]) = corners(vertices, &tris[t]) {
                    six_v += tet6(&centre, &a, &b, &c);
                    let area = tri_area(&a, &b, &c);
                    if area > best.0 {
                        best = (area, Point3::from((a.coords + b.coords + c.coords) / 3.0));
                    }
                }
            }
            bbox.push((lo, hi));
            diagonal.push((hi - lo).norm());
            volume.push(six_v / 6.0);
            probe.push(best.1);
        }
        Components {
            members,
            bbox,
            diagonal,
            volume,
            probe,
        }
    }

    fn count(&self) -> usize {
        self.members.len()
    }

    /// Total winding number, at the probe point of component `skip`, of all
    /// other components, each counted with its `sign` (+1 as wound, -1
    /// reversed). About +1 when the probe is inside an outward component.
    fn winding_of_others(
        &self,
        vertices: &[Point3<f64>],
        tris: &[[u32; 3]],
        skip: usize,
        sign: &[f64],
    ) -> f64 {
        let Some(&p) = self.probe.get(skip) else {
            return 0.0;
        };
        let mut total = 0.0;
        for (j, m) in self.members.iter().enumerate() {
            let (lo, hi) = self.bbox[j];
            let inside = (0..3).all(|k| p[k] >= lo[k] && p[k] <= hi[k]);
            if j == skip || !inside {
                // A closed surface has winding number 0 outside its box.
                continue;
            }
            let mut omega = 0.0;
            for &t in m {
                if let Some([a, b, c]) = corners(vertices, &tris[t]) {
                    omega += solid_angle(&p, &a, &b, &c);
                }
            }
            total += sign.get(j).copied().unwrap_or(1.0) * omega / (4.0 * PI);
        }
        total
    }
}

/// Signed solid angle (sr) of triangle (a, b, c) seen from p
/// (Van Oosterom and Strackee).
fn solid_angle(p: &Point3<f64>, a: &Point3<f64>, b: &Point3<f64>, c: &Point3<f64>) -> f64 {
    let (ra, rb, rc) = (a - p, b - p, c - p);
    let (la, lb, lc) = (ra.norm(), rb.norm(), rc.norm());
    let num = ra.dot(&rb.cross(&rc));
    let den = la * lb * lc + ra.dot(&rb) * lc + ra.dot(&rc) * lb + rb.dot(&rc) * la;
    2.0 * num.atan2(den)
}

/// Which triangles [`TriMesh::orient_outward`] reverses, or `None` when the
/// mesh is not a valid closed manifold after welding.
fn outward_reversals(mesh: &TriMesh) -> Option<Vec<bool>> {
    validate(mesh).ok()?;
    let (vertices, remap) = weld(&mesh.vertices);
    let mut kept = Vec::with_capacity(mesh.triangles.len());
    let mut tris = Vec::with_capacity(mesh.triangles.len());
    for (i, t) in mesh.triangles.iter().enumerate() {
        let w = t.map(|v| remap[v as usize]);
        if w[0] != w[1] && w[1] != w[2] && w[2] != w[0] {
            kept.push(i);
            tris.push(w);
        }
    }
    if tris.is_empty() {
        return None;
    }
    let topo = analyze(&tris).ok()?;
    for (t, &f) in tris.iter_mut().zip(&topo.flips) {
        if f {
            t.swap(1, 2);
        }
    }
    let comps = Components::new(&vertices, &tris, &topo);
    let total: f64 = comps.volume.iter().sum();
    let mut sign = vec![if total < 0.0 { -1.0 } else { 1.0 }; comps.count()];
    let mut order: Vec<usize> = (0..comps.count()).collect();
    order.sort_by(|&a, &b| comps.volume[b].abs().total_cmp(&comps.volume[a].abs()));
    for c in order {
        if sign[c] * comps.volume[c] < 0.0
            && comps.winding_of_others(&vertices, &tris, c, &sign) < 0.5
        {
            sign[c] = -sign[c];
        }
    }
    let mut reverse = vec![false; mesh.triangles.len()];
    for (k, &i) in kept.iter().enumerate() {
        reverse[i] = topo.flips[k] ^ (sign[topo.component[k]] < 0.0);
    }
    Some(reverse)
}

/// Step 6: removes zero-area triangles from a closed, manifold, consistently
/// wound mesh by edge flips and edge collapses that keep it so.
struct Repair<'a> {
    vertices: &'a [Point3<f64>],
    tris: Vec<[u32; 3]>,
    alive: Vec<bool>,
    /// Directed edge -> the triangle that runs along it.
    edges: HashMap<(u32, u32), usize>,
    /// Triangles around each vertex (may hold stale entries: always check
    /// that the triangle is alive and still uses the vertex).
    incident: Vec<Vec<usize>>,
    area_threshold: f64,
    collapse_length: f64,
    /// Largest volume (m³) the triangles moved by an `exact` collapse may
    /// sweep: [`DEGENERATE_AREA_RATIO`] × d³.
    volume_tolerance: f64,
}

impl<'a> Repair<'a> {
    fn new(
        vertices: &'a [Point3<f64>],
        tris: Vec<[u32; 3]>,
        area_threshold: f64,
        collapse_length: f64,
    ) -> Self {
        let alive = vec![true; tris.len()];
        Repair {
            vertices,
            tris,
            alive,
            edges: HashMap::new(),
            incident: Vec::new(),
            area_threshold,
            collapse_length,
            volume_tolerance: area_threshold * collapse_length / COLLAPSE_LENGTH_RATIO,
        }
    }

    fn is_degenerate(&self, t: usize) -> bool {
        degenerate(self.vertices, &self.tris[t], self.area_threshold)
    }

    fn degenerate_count(&self) -> usize {
        (0..self.tris.len())
            .filter(|&t| self.is_degenerate(t))
            .count()
    }

    fn into_triangles(self) -> Vec<[u32; 3]> {
        self.tris
            .into_iter()
            .zip(self.alive)
            .filter_map(|(t, a)| a.then_some(t))
            .collect()
    }

    fn run(&mut self, initial: usize) {
        self.incident = vec![Vec::new(); self.vertices.len()];
        for (t, tri) in self.tris.iter().enumerate() {
            for k in 0..3 {
                self.edges.insert((tri[k], tri[(k + 1) % 3]), t);
                if let Some(list) = self.incident.get_mut(tri[k] as usize) {
                    list.push(t);
                }
            }
        }
        // Each operation removes a degenerate triangle or splits one; the
        // budget and the pass limit bound pathological chains (each pass
        // scans all triangles once).
        let mut budget = 8 * initial + 64;
        let mut passes = 0;
        let mut work: VecDeque<usize> = (0..self.tris.len())
            .filter(|&t| self.is_degenerate(t))
            .collect();
        loop {
            let mut progress = false;
            while let Some(t) = work.pop_front() {
                if budget == 0 {
                    return;
                }
                if !self.alive[t] || !self.is_degenerate(t) {
                    continue;
                }
                if let Some(changed) = self.fix(t) {
                    budget -= 1;
                    progress = true;
                    work.extend(changed);
                }
            }
            passes += 1;
            if !progress || passes >= 32 {
                return;
            }
            // Retry triangles that were stuck before: their surroundings
            // may have changed.
            work = (0..self.tris.len())
                .filter(|&t| self.alive[t] && self.is_degenerate(t))
                .collect();
            if work.is_empty() {
                return;
            }
        }
    }

    fn pos(&self, v: u32) -> Point3<f64> {
        self.vertices
            .get(v as usize)
            .copied()
            .unwrap_or_else(Point3::origin)
    }

    fn normal(&self, t: &[u32; 3]) -> Vector3<f64> {
        area_normal(&self.pos(t[0]), &self.pos(t[1]), &self.pos(t[2]))
    }

    /// Tries to remove degenerate triangle `t`; returns the triangles changed.
    fn fix(&mut self, t: usize) -> Option<Vec<usize>> {
        let tri = self.tris[t];
        let len: [f64; 3] =
            std::array::from_fn(|k| (self.pos(tri[(k + 1) % 3]) - self.pos(tri[k])).norm());
        let longest = (0..3)
            .max_by(|&a, &b| len[a].total_cmp(&len[b]))
            .unwrap_or(0);
        // Short edges, shortest first, each collapsed either way; then the
        // flip of the longest edge; then, if that is blocked, a collapse of
        // any other edge that keeps every moved triangle in its own plane,
        // so the surface does not change (e.g. a vertex of valence 3 on the
        // sliver's line, whose star exactly tiles one triangle).
        let mut slots = [0, 1, 2];
        slots.sort_by(|&a, &b| len[a].total_cmp(&len[b]));
        for slot in slots {
            if len[slot] > self.collapse_length {
                break;
            }
            for keep_first in [true, false] {
                if let Some(changed) = self.collapse(t, slot, keep_first, false) {
                    return Some(changed);
                }
            }
        }
        if let Some(changed) = self.flip(t, longest) {
            return Some(changed);
        }
        for slot in slots {
            if slot != longest && len[slot] > self.collapse_length {
                for keep_first in [true, false] {
                    if let Some(changed) = self.collapse(t, slot, keep_first, true) {
                        return Some(changed);
                    }
                }
            }
        }
        None
    }

    fn add_edges(&mut self, t: usize) {
        let tri = self.tris[t];
        for k in 0..3 {
            self.edges.insert((tri[k], tri[(k + 1) % 3]), t);
        }
    }

    fn remove_edges(&mut self, t: usize) {
        let tri = self.tris[t];
        for k in 0..3 {
            if self.edges.get(&(tri[k], tri[(k + 1) % 3])) == Some(&t) {
                self.edges.remove(&(tri[k], tri[(k + 1) % 3]));
            }
        }
    }

    fn kill(&mut self, t: usize) {
        self.remove_edges(t);
        self.alive[t] = false;
    }

    fn has_edge(&self, u: u32, v: u32) -> bool {
        self.edges.contains_key(&(u, v)) || self.edges.contains_key(&(v, u))
    }

    /// Vertices sharing an alive triangle with `v`, sorted, without repeats.
    fn ring(&self, v: u32) -> Vec<u32> {
        let mut ring = Vec::new();
        for &t in self
            .incident
            .get(v as usize)
            .map_or(&[][..], |l| l.as_slice())
        {
            let tri = self.tris[t];
            if self.alive[t] && tri.contains(&v) {
                ring.extend(tri.iter().filter(|&&w| w != v));
            }
        }
        ring.sort_unstable();
        ring.dedup();
        ring
    }

    /// Flips the edge at `slot` of `t` (its longest) with the neighbour across it.
    fn flip(&mut self, t: usize, slot: usize) -> Option<Vec<usize>> {
        let tri = self.tris[t];
        let (a, b, c) = (tri[slot], tri[(slot + 1) % 3], tri[(slot + 2) % 3]);
        let u = *self.edges.get(&(b, a))?;
        if u == t || !self.alive[u] {
            return None;
        }
        let x = *self.tris[u].iter().find(|&&w| w != a && w != b)?;
        if x == c {
            // Two triangles on the same three vertices: an isolated,
            // zero-volume pillow. Remove both.
            self.kill(t);
            self.kill(u);
            return Some(Vec::new());
        }
        if self.has_edge(c, x) {
            return None;
        }
        let (p, q) = ([c, a, x], [b, c, x]);
        // The new triangles must not fold over the neighbour they replace.
        // A degenerate neighbour has no meaningful normal: then all five
        // triangles are (nearly) collinear slivers and the flip only
        // shortens their longest edges, which is what drives the repair of a
        // stack of slivers to a real triangle.
        if !self.is_degenerate(u) {
            let nu = self.normal(&self.tris[u]);
            if self.normal(&p).dot(&nu) < 0.0 || self.normal(&q).dot(&nu) < 0.0 {
                return None;
            }
        }
        self.remove_edges(t);
        self.remove_edges(u);
        self.tris[t] = p;
        self.tris[u] = q;
        self.add_edges(t);
        self.add_edges(u);
        if let Some(l) = self.incident.get_mut(c as usize) {
            l.push(u);
        }
        if let Some(l) = self.incident.get_mut(x as usize) {
            l.push(t);
        }
        Some(vec![t, u])
    }

    /// Collapses the edge at `slot` of `t`, moving its second vertex onto the
    /// first (`keep_first`) or the first onto the second. With `exact` (for
    /// long edges), only if the moved triangles sweep no more than
    /// `volume_tolerance`, i.e. each stays in its own plane; otherwise the
    /// edge is short and the change is bounded by its length.
    fn collapse(
        &mut self,
        t: usize,
        slot: usize,
        keep_first: bool,
        exact: bool,
    ) -> Option<Vec<usize>> {
        let tri = self.tris[t];
        let (a, c, o1) = (tri[slot], tri[(slot + 1) % 3], tri[(slot + 2) % 3]);
        let t2 = *self.edges.get(&(c, a))?;
        if t2 == t || !self.alive[t2] {
            return None;
        }
        let o2 = *self.tris[t2].iter().find(|&&w| w != a && w != c)?;
        if o1 == o2 {
            self.kill(t);
            self.kill(t2);
            return Some(Vec::new());
        }
        // Link condition: a and c may only share the two opposite vertices.
        let (ring_a, ring_c) = (self.ring(a), self.ring(c));
        let common: Vec<u32> = ring_a
            .iter()
            .copied()
            .filter(|v| ring_c.binary_search(v).is_ok())
            .collect();
        let expected = if o1 < o2 { [o1, o2] } else { [o2, o1] };
        let link_ok = common == expected;
        if !link_ok {
            return None;
        }
        let (keep, gone) = if keep_first { (a, c) } else { (c, a) };
        let mut moved: Vec<usize> = self
            .incident
            .get(gone as usize)
            .map_or(&[][..], |l| l.as_slice())
            .iter()
            .copied()
            .filter(|&m| m != t && m != t2 && self.alive[m] && self.tris[m].contains(&gone))
            .collect();
        moved.sort_unstable();
        moved.dedup();
        let area_threshold = self.area_threshold;
        // Volume swept by the moved triangles (x6): |d . n| for the motion d
        // of the removed vertex and each triangle's area normal n (x2). Zero
        // exactly when every moved triangle stays in its own plane.
        let motion = self.pos(keep) - self.pos(gone);
        let mut swept6 = 0.0;
        for &m in &moved {
            let old = self.tris[m];
            let new = old.map(|w| if w == gone { keep } else { w });
            swept6 += motion.dot(&self.normal(&old)).abs();
            for k in 0..3 {
                let e = (new[k], new[(k + 1) % 3]);
                if let Some(&owner) = self.edges.get(&e) {
                    if owner != t && owner != t2 && owner != m {
                        return None;
                    }
                }
            }
            let (n_old, n_new) = (self.normal(&old), self.normal(&new));
            let folds = n_old.dot(&n_new) < 0.0
                && n_old.norm() > 2.0 * area_threshold
                && n_new.norm() > 2.0 * area_threshold;
            if folds {
                return None;
            }
        }
        if exact && swept6 > 6.0 * self.volume_tolerance {
            return None;
        }
        self.kill(t);
        self.kill(t2);
        for &m in &moved {
            self.remove_edges(m);
            self.tris[m] = self.tris[m].map(|w| if w == gone { keep } else { w });
        }
        for &m in &moved {
            self.add_edges(m);
        }
        if let Some(l) = self.incident.get_mut(keep as usize) {
            l.extend_from_slice(&moved);
        }
        Some(moved)
    }
}
