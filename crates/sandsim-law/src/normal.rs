//! The paper's normal law through the lane kernel: the facet groups in
//! chunks (serial, or on rayon's threads with the `parallel` feature, summed
//! in a fixed order), the facets the lanes flag clipped exactly.

use nalgebra::Vector3;

use crate::clip::DepthMoments;
use crate::clip::{clip_region, facet_triangle, polygon_moments, whole_facet_moments, PVtx};
use crate::facets::{FacetMesh, Pack, GROUP};
use crate::frame::Frame;
use crate::frame::LaneFrame;
use crate::kernel::normal_law_lanes;
use crate::options::EvalOptions;
use crate::rft::{add_region, RftCoefficients, RftMode};
use crate::wrench::EvalStats;

/// Facet groups per chunk of the normal law: the chunks' sums are added in
/// order, serial or parallel, so the result never depends on threads.
const CHUNK_GROUPS: usize = 64;

/// Meshes from this many facets are split over rayon's threads (with the
/// `parallel` feature, unless [`EvalOptions::parallel`] is off).
pub const PARALLEL_MIN_FACETS: usize = 4 * CHUNK_GROUPS * GROUP;

/// What the normal law adds up over some facets, body frame (force and
/// torque already times `-K`).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct NormalSums {
    /// Force, N.
    pub force: Vector3<f64>,
    /// Torque about the body origin, N m.
    pub torque: Vector3<f64>,
    /// Facets that contributed.
    pub used: usize,
    /// Facets clipped at the surface or the leading line.
    pub clipped: usize,
    /// Facets with a part below the surface.
    pub submerged: usize,
    /// Facets summed by whole groups in closed form.
    pub grouped: usize,
}

impl NormalSums {
    /// Adds the force and torque to an evaluation's, and sets its counts.
    pub(crate) fn add_to(
        &self,
        force: &mut Vector3<f64>,
        torque: &mut Vector3<f64>,
        stats: &mut EvalStats,
    ) {
        *force += self.force;
        *torque += self.torque;
        stats.quasi_static_facets = self.used;
        stats.clipped_facets += self.clipped;
        stats.submerged_facets = self.submerged;
        stats.grouped_facets = self.grouped;
    }

    /// The sums of two sets of facets.
    fn add(self, other: NormalSums) -> NormalSums {
        NormalSums {
            force: self.force + other.force,
            torque: self.torque + other.torque,
            used: self.used + other.used,
            clipped: self.clipped + other.clipped,
            submerged: self.submerged + other.submerged,
            grouped: self.grouped + other.grouped,
        }
    }
}

/// The normal law through the lane kernel, `k` the pressure gradient (N/m^3);
/// with `RFT`, the RFT law, `k` its `zeta` (N/m^3).
pub(crate) fn normal_law<const RFT: bool>(
    facets: &FacetMesh,
    frame: &Frame,
    k: f64,
    options: &EvalOptions,
) -> NormalSums {
    let groups = facets.hot.groups.len();
    // The lane loop's inputs, the same for every chunk.
    let lane_frame = LaneFrame {
        u: [frame.u.x, frame.u.y, frame.u.z],
        h0: frame.h0,
        v: [frame.v.x, frame.v.y, frame.v.z],
        w: [frame.w.x, frame.w.y, frame.w.z],
        v_norm: frame.v.norm(),
        w_norm: frame.w_norm,
        thr: frame.tol,
        group_sums: options.group_sums,
        rft: RftCoefficients::GENERIC,
        rft_mode: if RFT {
            RftMode::of(
                &RftCoefficients::GENERIC,
                [frame.v.x, frame.v.y, frame.v.z],
                [frame.w.x, frame.w.y, frame.w.z],
                [frame.u.x, frame.u.y, frame.u.z],
            )
        } else {
            RftMode::General
        },
    };
    let chunk = |c: usize| {
        let start = c * CHUNK_GROUPS;
        normal_law_groups::<RFT>(
            facets,
            frame,
            &lane_frame,
            k,
            start..(start + CHUNK_GROUPS).min(groups),
            options,
        )
    };
    let chunks = groups.div_ceil(CHUNK_GROUPS);
    #[cfg(feature = "parallel")]
    if facets.len() >= PARALLEL_MIN_FACETS && options.parallel {
        use rayon::prelude::*;
        // Collected in order and added in order: the serial sum, to the bit.
        let parts: Vec<NormalSums> = (0..chunks).into_par_iter().map(chunk).collect();
        return parts
            .into_iter()
            .fold(NormalSums::default(), NormalSums::add);
    }
    (0..chunks)
        .map(chunk)
        .fold(NormalSums::default(), NormalSums::add)
}

/// [`normal_law`] on the facet groups `groups`.
fn normal_law_groups<const RFT: bool>(
    facets: &FacetMesh,
    frame: &Frame,
    lane_frame: &LaneFrame,
    k: f64,
    groups: std::ops::Range<usize>,
    options: &EvalOptions,
) -> NormalSums {
    let mut force = Vector3::zeros();
    let mut torque = Vector3::zeros();
    let mut clipped = 0;
    let mut band_submerged = 0;
    let mut exact_slow = 0;
    let mut poly = [PVtx::default(); 8];
    // A region's contribution (outward normal n, depth moments m).
    let mut add = |n: &Vector3<f64>, m: &DepthMoments| {
        if RFT {
            let mut sums = [0.0; 10];
            let f = lane_frame;
            add_region(
                &f.rft,
                &f.rft_mode,
                [f.u, f.v, f.w],
                [n.x, n.y, n.z],
                (m.z, m.zr),
                &mut sums,
            );
            force += Vector3::new(sums[0], sums[1], sums[2]) * k;
            torque += Vector3::new(sums[3], sums[4], sums[5]) * k;
        } else {
            force -= n * (k * m.z);
            torque -= m.zr.cross(n) * k;
        }
    };
    // Facet i, lane j of pack p (read from the pack, which is in cache).
    let mut slow = |i: usize, p: &Pack, j: usize| {
        let n = Vector3::new(p.n[0][j], p.n[1][j], p.n[2][j]);
        let tri = facet_triangle(facets, frame, i, &n);
        if tri.iter().all(|t| t.z <= 0.0) {
            return; // wholly above the surface after all
        }
        let c = Vector3::new(p.c[0][j], p.c[1][j], p.c[2][j]);
        let zc = frame.depth(&c);
        if zc - p.radius[j] < 0.0 {
            band_submerged += 1; // not counted by the lanes as wholly submerged
        }
        if tri.iter().all(|t| t.s <= frame.tol) {
            return; // wholly trailing
        }
        if tri.iter().all(|t| t.z >= 0.0 && t.s > frame.tol) {
            // Wholly submerged and leading after all: the closed form.
            let m = whole_facet_moments(facets, frame, i, &c, zc);
            add(&n, &m);
            exact_slow += 1;
            return;
        }
        // Cut by the surface and the leading line (the kernel's recheck clips
        // a facet cut by one of them in closed form): the general clipper.
        let count = clip_region(&tri, frame.tol, &mut poly);
        if count < 3 {
            return;
        }
        let m = polygon_moments(&poly[..count], &n);
        if m.area > 0.0 {
            add(&n, &m);
            clipped += 1;
        }
    };
    let sums = normal_law_lanes::<RFT>(facets, lane_frame, groups, options.kernel, &mut slow);
    // The lanes sum w n (the normal law: times -K) or w s (RFT: times zeta).
    let sign = if RFT { k } else { -k };
    force += sums.force * sign;
    torque += sums.moment * sign;
    NormalSums {
        force,
        torque,
        used: sums.fast + exact_slow + clipped + sums.clipped,
        clipped: clipped + sums.clipped,
        submerged: sums.submerged + band_submerged,
        grouped: sums.grouped,
    }
}

/// Facets with a part below the surface (when the normal law did not count them).
pub(crate) fn count_submerged(facets: &FacetMesh, frame: &Frame) -> usize {
    let h = &facets.hot;
    let mut count = 0;
    for i in 0..h.area.len() {
        let zc = frame.h0 - (frame.u.x * h.cx[i] + frame.u.y * h.cy[i] + frame.u.z * h.cz[i]);
        let r = h.radius[i];
        if zc - r > 0.0 {
            count += 1;
        } else if zc + r > 0.0 {
            let p = &facets.corners[i];
            if p.iter().any(|q| frame.depth(&q.coords) > 0.0) {
                count += 1;
            }
        }
    }
    count
}
