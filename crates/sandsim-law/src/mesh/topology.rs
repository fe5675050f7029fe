//! Closure, manifoldness and consistent orientation of a welded mesh (steps
//! 4 and 5 of [`TriMesh::prepare`]), its connected components, and which
//! way each component faces (by the solid angle it subtends at an interior point).

use std::collections::VecDeque;
use std::f64::consts::PI;

use nalgebra::Point3;

use super::checks::validate;
use super::{bounding_box_of, corners, tet6, tri_area, weld, MeshError, TriMesh};

/// Consistent orientation and connected components of a closed manifold.
pub(super) struct Topology {
    /// Whether each triangle must be reversed to agree with its component.
    pub(super) flips: Vec<bool>,
    /// Component of each triangle, numbered by first triangle.
    pub(super) component: Vec<usize>,
    /// Number of components.
    pub(super) count: usize,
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
pub(super) fn analyze(tris: &[[u32; 3]]) -> Result<Topology, MeshError> {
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
pub(super) struct Components {
    /// Triangles of each component.
    pub(super) members: Vec<Vec<usize>>,
    /// Bounding box of each component (m).
    pub(super) bbox: Vec<(Point3<f64>, Point3<f64>)>,
    /// Bounding-box diagonal of each component (m).
    pub(super) diagonal: Vec<f64>,
    /// Signed volume of each component (m³).
    pub(super) volume: Vec<f64>,
    /// A point on each component: centroid of its largest triangle (m).
    pub(super) probe: Vec<Point3<f64>>,
}

impl Components {
    pub(super) fn new(vertices: &[Point3<f64>], tris: &[[u32; 3]], topo: &Topology) -> Self {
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

    pub(super) fn count(&self) -> usize {
        self.members.len()
    }

    /// Total winding number, at the probe point of component `skip`, of all
    /// other components, each counted with its `sign` (+1 as wound, -1
    /// reversed). About +1 when the probe is inside an outward component.
    pub(super) fn winding_of_others(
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
pub(super) fn solid_angle(
    p: &Point3<f64>,
    a: &Point3<f64>,
    b: &Point3<f64>,
    c: &Point3<f64>,
) -> f64 {
    let (ra, rb, rc) = (a - p, b - p, c - p);
    let (la, lb, lc) = (ra.norm(), rb.norm(), rc.norm());
    let num = ra.dot(&rb.cross(&rc));
    let den = la * lb * lc + ra.dot(&rb) * lc + ra.dot(&rc) * lb + rb.dot(&rc) * la;
    2.0 * num.atan2(den)
}

/// Which triangles [`TriMesh::orient_outward`] reverses, or `None` when the
/// mesh is not a valid closed manifold after welding.
pub(super) fn outward_reversals(mesh: &TriMesh) -> Option<Vec<bool>> {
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
