//! Removing zero-area triangles without opening the surface (step 6 of
//! [`TriMesh::prepare`]): edge flips and collapses that keep the mesh closed,
//! manifold and consistently wound (policy in the parent module's doc).

use std::collections::{HashMap, VecDeque};

use nalgebra::{Point3, Vector3};

use super::checks::degenerate;
use super::{area_normal, COLLAPSE_LENGTH_RATIO};

/// Step 6: removes zero-area triangles from a closed, manifold, consistently
/// wound mesh by edge flips and edge collapses that keep it so.
pub(super) struct Repair<'a> {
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
    pub(super) fn new(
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

    pub(super) fn is_degenerate(&self, t: usize) -> bool {
        degenerate(self.vertices, &self.tris[t], self.area_threshold)
    }

    pub(super) fn degenerate_count(&self) -> usize {
        (0..self.tris.len())
            .filter(|&t| self.is_degenerate(t))
            .count()
    }

    pub(super) fn into_triangles(self) -> Vec<[u32; 3]> {
        self.tris
            .into_iter()
            .zip(self.alive)
            .filter_map(|(t, a)| a.then_some(t))
            .collect()
    }

    pub(super) fn run(&mut self, initial: usize) {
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

    pub(super) fn pos(&self, v: u32) -> Point3<f64> {
        self.vertices
            .get(v as usize)
            .copied()
            .unwrap_or_else(Point3::origin)
    }

    pub(super) fn normal(&self, t: &[u32; 3]) -> Vector3<f64> {
        area_normal(&self.pos(t[0]), &self.pos(t[1]), &self.pos(t[2]))
    }

    /// Tries to remove degenerate triangle `t`; returns the triangles changed.
    pub(super) fn fix(&mut self, t: usize) -> Option<Vec<usize>> {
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

    pub(super) fn add_edges(&mut self, t: usize) {
        let tri = self.tris[t];
        for k in 0..3 {
            self.edges.insert((tri[k], tri[(k + 1) % 3]), t);
        }
    }

    pub(super) fn remove_edges(&mut self, t: usize) {
        let tri = self.tris[t];
        for k in 0..3 {
            if self.edges.get(&(tri[k], tri[(k + 1) % 3])) == Some(&t) {
                self.edges.remove(&(tri[k], tri[(k + 1) % 3]));
            }
        }
    }

    pub(super) fn kill(&mut self, t: usize) {
        self.remove_edges(t);
        self.alive[t] = false;
    }

    pub(super) fn has_edge(&self, u: u32, v: u32) -> bool {
        self.edges.contains_key(&(u, v)) || self.edges.contains_key(&(v, u))
    }

    /// Vertices sharing an alive triangle with `v`, sorted, without repeats.
    pub(super) fn ring(&self, v: u32) -> Vec<u32> {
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
    pub(super) fn flip(&mut self, t: usize, slot: usize) -> Option<Vec<usize>> {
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
    pub(super) fn collapse(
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
