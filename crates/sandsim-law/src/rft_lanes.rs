//! The RFT law's part of the lane loop: the stress and its sums over the
//! facets of one pack that are wholly submerged and leading, and over the
//! clipped regions `recheck` finds, a pack of them at a time, in the three
//! modes of [`RftMode`] (each a branch-free loop the compiler vectorises).

use crate::facets::{Pack, PACK};
use crate::fma::madd;
use crate::frame::LaneFrame;
use crate::rft::{stress_in_plane, stress_parts, stress_vertical, PlaneTerms, RftMode};

/// Up to [`PACK`] regions (a clipped facet's submerged, leading part, or a
/// facet `recheck` found wholly submerged and leading) waiting for their
/// stress: each with outward normal `n`, `integral z dA` (m^3) and
/// `integral z r dA` (m^4). Their stresses are computed a pack at a time in
/// the lane loop ([`region_sums`]), where the loop's target features apply:
/// one at a time (scalar code, without the loop's vector width and fused
/// multiply-adds), they took 29 % of a robot's time walking on RFT.
#[derive(Default)]
pub(crate) struct Regions {
    len: usize,
    z: [f64; PACK],
    zr: [[f64; PACK]; 3],
    n: [[f64; PACK]; 3],
}

impl Regions {
    /// Adds a region; the caller flushes a full pack ([`Regions::is_full`])
    /// before the next.
    #[inline(always)]
    pub fn push(&mut self, n: [f64; 3], z_int: f64, zr: [f64; 3]) {
        let j = self.len;
        self.z[j] = z_int;
        for a in 0..3 {
            self.zr[a][j] = zr[a];
            self.n[a][j] = n[a];
        }
        self.len += 1;
    }

    /// Whether a pack of regions waits.
    #[inline(always)]
    pub fn is_full(&self) -> bool {
        self.len == PACK
    }
}

/// Adds the regions' stresses, each taken at its depth-weighted centroid
/// `zr / z` (`add_region`, but a pack at a time), to the lanes' sums, and
/// empties `regions`. A region with no submerged depth, or whose centroid
/// does not lead (rounding at the leading line: a sliver), adds nothing.
#[inline(always)]
pub(crate) fn region_sums<const FUSED: bool>(
    regions: &mut Regions,
    f: &LaneFrame,
    sums: [&mut [f64; PACK]; 6],
) {
    match f.rft_mode {
        RftMode::General => regions_in_mode::<FUSED, GENERAL>(regions, f, sums, [0.0; 3], [0.0; 6]),
        RftMode::Plane { h, k } => regions_in_mode::<FUSED, PLANE>(regions, f, sums, h, k),
        RftMode::Vertical { k } => {
            regions_in_mode::<FUSED, VERTICAL>(regions, f, sums, [0.0; 3], k)
        }
    }
    regions.len = 0;
}

/// [`region_sums`] in mode `MODE` (`h` and `k` those of [`RftMode`]).
#[inline(always)]
fn regions_in_mode<const FUSED: bool, const MODE: u8>(
    r: &Regions,
    f: &LaneFrame,
    mut sums: [&mut [f64; PACK]; 6],
    h: [f64; 3],
    k: PlaneTerms,
) {
    let [vx, vy, vz] = f.v;
    let [wx, wy, wz] = f.w;
    for j in 0..PACK {
        let z = r.z[j];
        let n = [r.n[0][j], r.n[1][j], r.n[2][j]];
        // Lanes past the pack's regions are empty: no depth.
        let some = (j < r.len) & (z > 0.0);
        let (rx, ry, rz) = if some {
            (r.zr[0][j], r.zr[1][j], r.zr[2][j])
        } else {
            (0.0, 0.0, 0.0)
        };
        let inv = if some { 1.0 / z } else { 0.0 };
        // A translating body's velocity is the same everywhere.
        let vel = if MODE == GENERAL {
            let (px, py, pz) = (rx * inv, ry * inv, rz * inv);
            [
                madd::<FUSED>(wy, pz, vx - wz * py),
                madd::<FUSED>(wz, px, vy - wx * pz),
                madd::<FUSED>(wx, py, vz - wy * px),
            ]
        } else {
            f.v
        };
        let ahead = madd::<FUSED>(n[0], vel[0], madd::<FUSED>(n[1], vel[1], n[2] * vel[2]));
        let s = match MODE {
            GENERAL => stress_parts::<FUSED>(&f.rft, n, vel, f.u),
            PLANE => stress_in_plane(&k, n, h, f.u),
            _ => stress_vertical(&k, n, f.u),
        };
        let [sx, sy, sz] = if some & (ahead > 0.0) { s } else { [0.0; 3] };
        let z = if some { z } else { 0.0 };
        add_to_lane::<FUSED>(&mut sums, j, z, [sx, sy, sz], [rx, ry, rz]);
    }
}

/// Adds `w s` to the force sums and `(c w - J u) x s` to the moment sums for
/// the facets of `p` marked in `one` (`w = A z_c`, `z_c` their centroid
/// depths, `s` the stress per unit depth and `zeta`).
#[inline(always)]
pub(crate) fn rft_pack<const FUSED: bool>(
    p: &Pack,
    f: &LaneFrame,
    lanes: (&[f64; PACK], &[f64; PACK]),
    sums: [&mut [f64; PACK]; 6],
) {
    // Not closures: a closure is compiled apart, without the lane loop's
    // target features (its fused multiply-adds became library calls).
    match f.rft_mode {
        RftMode::General => pack_sums::<FUSED, GENERAL>(p, f, lanes, sums, [0.0; 3], [0.0; 6]),
        RftMode::Plane { h, k } => pack_sums::<FUSED, PLANE>(p, f, lanes, sums, h, k),
        RftMode::Vertical { k } => pack_sums::<FUSED, VERTICAL>(p, f, lanes, sums, [0.0; 3], k),
    }
}

const GENERAL: u8 = 0;
const PLANE: u8 = 1;
const VERTICAL: u8 = 2;

/// [`rft_pack`] in mode `MODE` (`h` and `k` those of [`RftMode`]).
#[inline(always)]
fn pack_sums<const FUSED: bool, const MODE: u8>(
    p: &Pack,
    f: &LaneFrame,
    (zc, one): (&[f64; PACK], &[f64; PACK]),
    mut sums: [&mut [f64; PACK]; 6],
    h: [f64; 3],
    k: PlaneTerms,
) {
    let [ux, uy, uz] = f.u;
    let [vx, vy, vz] = f.v;
    let [wx, wy, wz] = f.w;
    let jm = &p.j;
    for j in 0..PACK {
        let n = [p.n[0][j], p.n[1][j], p.n[2][j]];
        let (cx, cy, cz) = (p.c[0][j], p.c[1][j], p.c[2][j]);
        // The state was checked finite, so 0 * (finite) is an exact 0.
        let wgt = one[j] * p.area[j] * zc[j];
        let (jxx, jyy, jzz, jxy, jxz, jyz) =
            (jm[0][j], jm[1][j], jm[2][j], jm[3][j], jm[4][j], jm[5][j]);
        let jux = madd::<FUSED>(jxx, ux, madd::<FUSED>(jxy, uy, jxz * uz));
        let juy = madd::<FUSED>(jxy, ux, madd::<FUSED>(jyy, uy, jyz * uz));
        let juz = madd::<FUSED>(jxz, ux, madd::<FUSED>(jyz, uy, jzz * uz));
        let s = match MODE {
            GENERAL => {
                // At the depth-weighted centroid x = c - J u / (A z_c).
                let inv = if wgt != 0.0 { 1.0 / wgt } else { 0.0 };
                let (px, py, pz) = (cx - jux * inv, cy - juy * inv, cz - juz * inv);
                let vel = [
                    madd::<FUSED>(wy, pz, vx - wz * py),
                    madd::<FUSED>(wz, px, vy - wx * pz),
                    madd::<FUSED>(wx, py, vz - wy * px),
                ];
                stress_parts::<FUSED>(&f.rft, n, vel, f.u)
            }
            PLANE => stress_in_plane(&k, n, h, f.u),
            _ => stress_vertical(&k, n, f.u),
        };
        let [sx, sy, sz] = if one[j] != 0.0 { s } else { [0.0; 3] };
        // integral z r dA = c w - J u
        let (rx, ry, rz) = (
            madd::<FUSED>(cx, wgt, -(jux * one[j])),
            madd::<FUSED>(cy, wgt, -(juy * one[j])),
            madd::<FUSED>(cz, wgt, -(juz * one[j])),
        );
        add_to_lane::<FUSED>(&mut sums, j, wgt, [sx, sy, sz], [rx, ry, rz]);
    }
}

/// Adds the force `w s` and the moment `r x s` (`r = integral z r dA`) of
/// one facet or region to lane `j` of the lane loop's sums (force, then
/// moment).
#[inline(always)]
fn add_to_lane<const FUSED: bool>(
    sums: &mut [&mut [f64; PACK]; 6],
    j: usize,
    w: f64,
    [sx, sy, sz]: [f64; 3],
    [rx, ry, rz]: [f64; 3],
) {
    let [fx, fy, fz, tx, ty, tz] = sums;
    fx[j] = madd::<FUSED>(w, sx, fx[j]);
    fy[j] = madd::<FUSED>(w, sy, fy[j]);
    fz[j] = madd::<FUSED>(w, sz, fz[j]);
    tx[j] += madd::<FUSED>(ry, sz, -(rz * sy));
    ty[j] += madd::<FUSED>(rz, sx, -(rx * sz));
    tz[j] += madd::<FUSED>(rx, sy, -(ry * sx));
}
