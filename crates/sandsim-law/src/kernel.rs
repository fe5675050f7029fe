//! The hot loop of the normal law, in three tiers:
//!
//! 1. groups of [`GROUP`] neighbouring facets that face one way (the facet
//!    order is made so when the mesh is built): a group wholly above the
//!    surface is skipped; one wholly submerged and, by the bounds on its
//!    normals, wholly leading is summed in closed form from its
//!    [`GroupSums`] (wholly trailing: nothing to add);
//! 2. the lane loop over the other groups' packs of [`PACK`] facets (packs
//!    wholly above the surface skipped): branch-free classification and
//!    per-lane accumulators the compiler keeps in vector registers, compiled
//!    for AVX-512 and AVX2+FMA as well as the baseline and chosen at run time;
//!    in a pack with a thin facet left unsettled, `settle` tries bounds from
//!    each facet's second moment of area (a long strip's sphere is loose);
//! 3. the recheck ([`crate::recheck`]), for the few facets whose bounds
//!    straddle the surface or the leading line, eight at a time: exact tests
//!    at the corners, the clip by one line in closed form, and the general
//!    clipper (the `slow` callback) only for a facet cut by both.
//!
//! For a facet wholly submerged and leading, with weight `w = A z_c`:
//! `F -= K w n` and `T -= K (w (c x n) - (J u) x n)`. The loop forms `c x n`
//! and `(J u) x n` from the centroid, the normal and J rather than reading
//! them: beyond the L2 cache it is bound by the bytes it reads per facet.
//!
//! The compiler's vectorisation of the lane loop is fragile (one extra
//! loop-carried counter once made it scalar, 3x slower): after changing it,
//! check that `lanes_avx512` still uses `zmm` registers (`objdump -d`) and
//! compare `cargo bench -p sandsim-law --bench kernel`.

use std::ops::Range;

use nalgebra::Vector3;

use crate::facets::{FacetMesh, GroupSums, Pack, GROUP, PACK};
use crate::fma::madd;
use crate::frame::LaneFrame;
use crate::recheck::Pending;
use crate::rft::RftMode;
use crate::rft_lanes::{region_sums, rft_pack, Regions};
use crate::rft_sums::RftGroupSums;
use crate::variant::{variant, Kernel, Variant};

/// Sums produced by the lane loop (body frame, before the factor -K).
#[derive(Default)]
pub(crate) struct LaneSums {
    /// sum of w n over fast facets, m^3
    pub force: Vector3<f64>,
    /// sum of w (c x n) - (J u) x n over fast facets, m^4
    pub moment: Vector3<f64>,
    /// Fast facets.
    pub fast: usize,
    /// Fast or trailing facets wholly below the surface.
    pub submerged: usize,
    /// Facets summed by whole groups (counted in `fast` or `submerged` too).
    pub grouped: usize,
    /// Facets clipped at the surface and summed here (not counted in `fast`).
    pub clipped: usize,
}

/// Runs the lane loop over the facet groups `groups` (of [`GROUP`] facets);
/// calls `slow(i, pack, lane)` for every facet `i` (lane `lane` of `pack`)
/// that needs clipping or an exact vertex test (straddling the surface, or
/// partly leading).
pub(crate) fn normal_law_lanes<const RFT: bool>(
    facets: &FacetMesh,
    f: &LaneFrame,
    groups: Range<usize>,
    kernel: Kernel,
    slow: &mut dyn FnMut(usize, &Pack, usize),
) -> LaneSums {
    match variant(kernel) {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: variant() saw the CPU support the features the function is compiled for.
        Variant::Avx512 => unsafe { lanes_avx512::<RFT>(facets, f, groups, slow) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        Variant::Avx2 => unsafe { lanes_avx2::<RFT>(facets, f, groups, slow) },
        _ => lanes::<false, RFT>(facets, f, groups, slow),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
unsafe fn lanes_avx512<const RFT: bool>(
    facets: &FacetMesh,
    f: &LaneFrame,
    groups: Range<usize>,
    slow: &mut dyn FnMut(usize, &Pack, usize),
) -> LaneSums {
    lanes::<true, RFT>(facets, f, groups, slow)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn lanes_avx2<const RFT: bool>(
    facets: &FacetMesh,
    f: &LaneFrame,
    groups: Range<usize>,
    slow: &mut dyn FnMut(usize, &Pack, usize),
) -> LaneSums {
    lanes::<true, RFT>(facets, f, groups, slow)
}

/// Packs per bounding group.
const PACKS_PER_GROUP: usize = GROUP / PACK;

#[inline(always)]
fn lanes<const FUSED: bool, const RFT: bool>(
    facets: &FacetMesh,
    f: &LaneFrame,
    groups: Range<usize>,
    slow: &mut dyn FnMut(usize, &Pack, usize),
) -> LaneSums {
    let h = &facets.hot;
    let [ux, uy, uz] = f.u;
    let [vx, vy, vz] = f.v;
    let [wx, wy, wz] = f.w;
    let (h0, wn, thr) = (f.h0, f.w_norm, f.thr);
    // The group sums are the normal law's (linear in the normals).
    let use_sums = f.group_sums && !RFT;
    // Sums: force (3), moment (3), fast, submerged, grouped, clipped facets.
    let mut total = [0.0f64; 10];
    let first = groups.start;
    let packs = &h.packs[(groups.start * PACKS_PER_GROUP).min(h.packs.len())
        ..(groups.end * PACKS_PER_GROUP).min(h.packs.len())];
    // Per-lane sums over all groups visited (the compiler keeps them in
    // vector registers).
    let mut fx = [0.0; PACK];
    let mut fy = [0.0; PACK];
    let mut fz = [0.0; PACK];
    let mut tx = [0.0; PACK];
    let mut ty = [0.0; PACK];
    let mut tz = [0.0; PACK];
    let mut fast = [0.0; PACK];
    let mut sub = [0.0; PACK];
    // RFT's closed form: the moments of the groups it sums.
    let mut rft_moments = RftGroupSums::default();
    // RFT's regions from `recheck`, their stresses a pack at a time.
    let mut regions = Regions::default();
    for (g, group) in packs.chunks(PACKS_PER_GROUP).enumerate() {
        let g = first + g;
        // A group of facets wholly above the surface adds exactly nothing.
        let [gx, gy, gz, gr] = h.groups[g];
        let depth = h0 - madd::<FUSED>(ux, gx, madd::<FUSED>(uy, gy, uz * gz));
        if depth + gr < 0.0 {
            continue;
        }
        if use_sums && depth - gr >= 0.0 && whole_group::<FUSED>(&h.sums[g], f, &mut total) {
            continue;
        }
        // RFT's stress is a polynomial in the normal only for a body moving
        // straight down or up (`rft_sums`); in any motion a group that
        // wholly trails adds nothing.
        if RFT && f.group_sums && depth - gr >= 0.0 {
            let summed = match f.rft_mode {
                RftMode::Vertical { .. } => {
                    rft_whole_group::<FUSED>(g, h, f, &mut rft_moments, &mut total)
                }
                _ => trailing_group::<FUSED>(&h.sums[g], f, &mut total),
            };
            if summed {
                continue;
            }
        }
        // Bit j of slow_bits[k]: facet j of pack k needs the slow path.
        let mut slow_bits = [0u8; PACKS_PER_GROUP];
        let spheres = &h.pack_spheres[g * PACKS_PER_GROUP..];
        for (k, ((p, bits), sphere)) in group
            .iter()
            .zip(slow_bits.iter_mut())
            .zip(spheres)
            .enumerate()
        {
            // A pack wholly above the surface adds exactly nothing.
            let [px, py, pz, pr] = *sphere;
            if h0 - madd::<FUSED>(ux, px, madd::<FUSED>(uy, py, uz * pz)) + pr < 0.0 {
                continue;
            }
            let mut ls = [false; PACK];
            let (cx, cy, cz) = (&p.c[0], &p.c[1], &p.c[2]);
            let (nx, ny, nz) = (&p.n[0], &p.n[1], &p.n[2]);
            let (area, rad) = (&p.area, &p.radius);
            // First the classification, from the centroids, normals and radii;
            // the second moments are read only for a pack with a fast facet
            // (or, by `settle`, an unsettled thin one).
            let mut zc = [0.0; PACK];
            let mut ahead = [0.0; PACK];
            let mut one = [0.0; PACK];
            let mut m = [[0.0; PACK]; 3];
            for j in 0..PACK {
                let (cx, cy, cz, nx, ny, nz) = (cx[j], cy[j], cz[j], nx[j], ny[j], nz[j]);
                zc[j] = h0 - madd::<FUSED>(ux, cx, madd::<FUSED>(uy, cy, uz * cz));
                let r = rad[j];
                // m = c x n
                let mx = madd::<FUSED>(cy, nz, -(cz * ny));
                let my = madd::<FUSED>(cz, nx, -(cx * nz));
                let mz = madd::<FUSED>(cx, ny, -(cy * nx));
                (m[0][j], m[1][j], m[2][j]) = (mx, my, mz);
                let sc = madd::<FUSED>(
                    nx,
                    vx,
                    madd::<FUSED>(
                        ny,
                        vy,
                        madd::<FUSED>(
                            nz,
                            vz,
                            madd::<FUSED>(mx, wx, madd::<FUSED>(my, wy, mz * wz)),
                        ),
                    ),
                );
                ahead[j] = sc - thr;
                let spread = wn * r;
                let full = zc[j] - r >= 0.0;
                let emerged = zc[j] + r <= 0.0;
                let lead = sc - spread > thr;
                let trail = sc + spread <= thr;
                ls[j] = !(emerged | (full & (lead | trail)));
                one[j] = if full & lead { 1.0 } else { 0.0 };
                // Padding facets have zero area.
                sub[j] += if full & (area[j] > 0.0) { 1.0 } else { 0.0 };
            }
            let to_bits = |ls: &[bool; PACK]| {
                ls.iter()
                    .enumerate()
                    .fold(0u8, |b, (j, &s)| b | (u8::from(s) << j))
            };
            *bits = to_bits(&ls);
            // The tighter bounds, only where they can settle something.
            if *bits & h.pack_thin[g * PACKS_PER_GROUP + k] != 0 {
                settle::<FUSED>(p, f, &zc, &ahead, (&mut ls, &mut one, &mut sub));
                *bits = to_bits(&ls);
            }
            let any_fast = one.iter().any(|&o| o != 0.0);
            if RFT && any_fast {
                rft_pack::<FUSED>(
                    p,
                    f,
                    (&zc, &one),
                    [&mut fx, &mut fy, &mut fz, &mut tx, &mut ty, &mut tz],
                );
                for j in 0..PACK {
                    fast[j] += one[j];
                }
            } else if any_fast {
                let jm = &p.j;
                for j in 0..PACK {
                    let (nx, ny, nz) = (nx[j], ny[j], nz[j]);
                    // The state was checked finite, so 0 * (finite) is an exact 0.
                    let wgt = one[j] * area[j] * zc[j];
                    // (J u) x n, J symmetric (xx, yy, zz, xy, xz, yz)
                    let (jxx, jyy, jzz, jxy, jxz, jyz) =
                        (jm[0][j], jm[1][j], jm[2][j], jm[3][j], jm[4][j], jm[5][j]);
                    let jux = madd::<FUSED>(jxx, ux, madd::<FUSED>(jxy, uy, jxz * uz));
                    let juy = madd::<FUSED>(jxy, ux, madd::<FUSED>(jyy, uy, jyz * uz));
                    let juz = madd::<FUSED>(jxz, ux, madd::<FUSED>(jyz, uy, jzz * uz));
                    let cxn = madd::<FUSED>(juy, nz, -(juz * ny));
                    let cyn = madd::<FUSED>(juz, nx, -(jux * nz));
                    let czn = madd::<FUSED>(jux, ny, -(juy * nx));
                    let is_fast = one[j] != 0.0;
                    fx[j] = madd::<FUSED>(wgt, nx, fx[j]);
                    fy[j] = madd::<FUSED>(wgt, ny, fy[j]);
                    fz[j] = madd::<FUSED>(wgt, nz, fz[j]);
                    let (cxn, cyn, czn) = if is_fast {
                        (cxn, cyn, czn)
                    } else {
                        (0.0, 0.0, 0.0)
                    };
                    tx[j] = madd::<FUSED>(wgt, m[0][j], tx[j] - cxn);
                    ty[j] = madd::<FUSED>(wgt, m[1][j], ty[j] - cyn);
                    tz[j] = madd::<FUSED>(wgt, m[2][j], tz[j] - czn);
                    fast[j] += one[j];
                }
            }
        }
        // The exact test, a pack of facets at a time (and the group's last
        // few), in facet order.
        let mut pending = Pending::default();
        let mut left: u32 = slow_bits.iter().map(|b| b.count_ones()).sum();
        for (k, &bits) in slow_bits.iter().enumerate() {
            let mut bits = bits;
            while bits != 0 {
                let j = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                pending.push((g * PACKS_PER_GROUP + k) * PACK + j, k, j);
                left -= 1;
                if pending.is_full() || left == 0 {
                    pending.settle::<FUSED, RFT>(
                        facets,
                        f,
                        group,
                        (&mut total, &mut regions),
                        [&mut fx, &mut fy, &mut fz, &mut tx, &mut ty, &mut tz],
                        slow,
                    );
                }
            }
        }
    }
    if RFT {
        region_sums::<FUSED>(
            &mut regions,
            f,
            [&mut fx, &mut fy, &mut fz, &mut tx, &mut ty, &mut tz],
        );
    }
    for (t, a) in total
        .iter_mut()
        .zip([&fx, &fy, &fz, &tx, &ty, &tz, &fast, &sub])
    {
        *t += a.iter().sum::<f64>();
    }
    if let (true, RftMode::Vertical { k }) = (RFT, &f.rft_mode) {
        rft_moments.add(k, f.u, f.h0, &mut total);
    }
    LaneSums {
        force: Vector3::new(total[0], total[1], total[2]),
        moment: Vector3::new(total[3], total[4], total[5]),
        fast: total[6] as usize,
        submerged: total[7] as usize,
        grouped: total[8] as usize,
        clipped: total[9] as usize,
    }
}

/// A bound on the rounding of `12 g^T J g` per unit `|g|^2`, in units of
/// `tr J`: twelve times the form's few products and sums, each off by at most
/// 2^-53 of the largest term, |J_ab| <= tr J for J positive semi-definite,
/// with a factor of 8 to spare.
const ROUNDING: f64 = 12.0 * 8.0 * 9.0 * f64::EPSILON;

/// Tighter bounds for the facets of a pack that the radius test left
/// unsettled (`ls`), computed only for such packs: a linear function `g . d`
/// of the offset `d` from the centroid has its extremes at the corners `d_k`,
/// and `max_k (g . d_k)^2` is at most `sum_k (g . d_k)^2 = 12 g^T J g / A`
/// (J = A/12 sum_k d_k d_k^T for a triangle) and at most `r^2 |g_t|^2`, g_t
/// the part of g in the facet's plane. The depth's `g` is the surface's up
/// `u`; the normal speed's is `n x w`. Long thin facets (a C-leg's strips)
/// and, in packs with such a strip, faces turning in their own plane settle
/// here instead of in `recheck`.
/// A facet settled here wholly submerged and leading is marked in `one`, one
/// newly known to be wholly submerged counted in `sub`.
#[inline(always)]
fn settle<const FUSED: bool>(
    p: &Pack,
    f: &LaneFrame,
    zc: &[f64; PACK],
    ahead: &[f64; PACK],
    (ls, one, sub): (&mut [bool; PACK], &mut [f64; PACK], &mut [f64; PACK]),
) {
    let [ux, uy, uz] = f.u;
    let [wx, wy, wz] = f.w;
    let jm = &p.j;
    for j in 0..PACK {
        let (nx, ny, nz) = (p.n[0][j], p.n[1][j], p.n[2][j]);
        let (area, r) = (p.area[j], p.radius[j]);
        let (jxx, jyy, jzz, jxy, jxz, jyz) =
            (jm[0][j], jm[1][j], jm[2][j], jm[3][j], jm[4][j], jm[5][j]);
        // 12 g^T J g, for g = u and g = n x w.
        let quad = |gx: f64, gy: f64, gz: f64| {
            let diag = madd::<FUSED>(jxx * gx, gx, madd::<FUSED>(jyy * gy, gy, jzz * gz * gz));
            let off = madd::<FUSED>(jxy * gx, gy, madd::<FUSED>(jxz * gx, gz, jyz * gy * gz));
            12.0 * madd::<FUSED>(2.0, off, diag)
        };
        // |u x n|^2, u's part in the facet's plane (formed as a cross
        // product: 1 - (u . n)^2 loses it for a facet lying nearly flat).
        let (ax, ay, az) = (
            madd::<FUSED>(uy, nz, -(uz * ny)),
            madd::<FUSED>(uz, nx, -(ux * nz)),
            madd::<FUSED>(ux, ny, -(uy * nx)),
        );
        let in_plane = madd::<FUSED>(ax, ax, madd::<FUSED>(ay, ay, az * az));
        // The quadratic forms' rounding, per |g|^2: J's in-plane entries
        // cancel where g is nearly along the normal.
        let slack = ROUNDING * (jxx + jyy + jzz);
        let (gx, gy, gz) = (
            madd::<FUSED>(ny, wz, -(nz * wy)),
            madd::<FUSED>(nz, wx, -(nx * wz)),
            madd::<FUSED>(nx, wy, -(ny * wx)),
        );
        let gg = madd::<FUSED>(gx, gx, madd::<FUSED>(gy, gy, gz * gz));
        // A times the squared bounds (no division: padding facets have A = 0).
        let r2a = r * r * area;
        let depth_bound = (quad(ux, uy, uz) + slack).min(r2a * in_plane);
        let speed_bound = (quad(gx, gy, gz) + slack * gg).min(r2a * gg);
        let (z, s) = (zc[j], ahead[j]);
        // A flat facet exactly at the surface is above it (as in `recheck`).
        let emerged = (z <= 0.0) & (z * z * area >= depth_bound);
        let full = !emerged & (z >= 0.0) & (z * z * area >= depth_bound);
        let lead = (s > 0.0) & (s * s * area > speed_bound);
        let trail = (s <= 0.0) & (s * s * area >= speed_bound);
        let settled = ls[j] & (emerged | (full & (lead | trail)));
        let was_full = z - r >= 0.0;
        one[j] = if settled & full & lead { 1.0 } else { one[j] };
        sub[j] += if settled & full & !was_full & (area > 0.0) {
            1.0
        } else {
            0.0
        };
        ls[j] &= !settled;
    }
}

/// A group wholly below the surface (every facet's `zc - radius >= 0`): if
/// the bounds on its normals say that every facet is wholly leading (or wholly
/// trailing), adds what the lanes would add (in closed form) and returns true.
///
/// The normal speed of any point of facet i is `n_i . v + m_i . w + d . (n_i x w)`
/// with |d| <= radius_i, so it lies within `|v| n_spread + |w| (m_spread + radius_max)`
/// of the group's `n_mean . v + m_mean . w`: the lanes' own test, bounded.
#[inline(always)]
fn whole_group<const FUSED: bool>(s: &GroupSums, f: &LaneFrame, total: &mut [f64; 10]) -> bool {
    let [ux, uy, uz] = f.u;
    match group_leads::<FUSED>(s, f) {
        Some(false) => {
            count_trailing(s, total);
            return true;
        }
        None => return false,
        Some(true) => {}
    }
    let row = |p: &[f64; 9], a: usize| {
        madd::<FUSED>(
            p[3 * a],
            ux,
            madd::<FUSED>(p[3 * a + 1], uy, p[3 * a + 2] * uz),
        )
    };
    for a in 0..3 {
        total[a] += madd::<FUSED>(f.h0, s.an[a], -row(&s.anc, a));
        total[3 + a] += madd::<FUSED>(f.h0, s.am[a], -row(&s.amc, a));
    }
    total[6] += s.count;
    total[7] += s.count;
    total[8] += s.count;
    true
}

/// Whether every facet of a group leads (`Some(true)`), none does
/// (`Some(false)`), or the bounds cannot tell (`None`): the normal speed's
/// mean over the group and a bound on its spread.
#[inline(always)]
fn group_leads<const FUSED: bool>(s: &GroupSums, f: &LaneFrame) -> Option<bool> {
    let dot = |a: &[f64; 3], b: &[f64; 3]| {
        madd::<FUSED>(a[0], b[0], madd::<FUSED>(a[1], b[1], a[2] * b[2]))
    };
    let mid = dot(&s.n_mean, &f.v) + dot(&s.m_mean, &f.w);
    let slack = madd::<FUSED>(s.n_spread, f.v_norm, (s.m_spread + s.radius_max) * f.w_norm);
    if mid + slack <= f.thr {
        Some(false)
    } else if mid - slack <= f.thr {
        None
    } else {
        Some(true)
    }
}

/// [`whole_group`] for RFT on a body moving straight down or up: group `g`
/// of `h`, wholly submerged, has its moments added to `moments` (summed in
/// closed form at the end) if it wholly leads, and is skipped if it wholly
/// trails. Inlined into the lane loop, so that it is compiled with its
/// target features.
#[inline(always)]
fn rft_whole_group<const FUSED: bool>(
    g: usize,
    h: &crate::facets::Hot,
    f: &LaneFrame,
    moments: &mut RftGroupSums,
    total: &mut [f64; 10],
) -> bool {
    let s = &h.sums[g];
    match group_leads::<FUSED>(s, f) {
        None => return false,
        Some(true) => {
            moments.accumulate(&h.rft_sums[g]);
            total[6] += s.count;
        }
        Some(false) => {}
    }
    total[7] += s.count;
    total[8] += s.count;
    true
}

/// A group wholly below the surface that, by the bounds on its normals,
/// wholly trails: counted as submerged (and summed as a group), and true.
#[inline(always)]
fn trailing_group<const FUSED: bool>(s: &GroupSums, f: &LaneFrame, total: &mut [f64; 10]) -> bool {
    let trails = group_leads::<FUSED>(s, f) == Some(false);
    if trails {
        count_trailing(s, total);
    }
    trails
}

/// A group wholly submerged and wholly trailing: its facets count as
/// submerged and summed as a group; they add no force.
#[inline(always)]
fn count_trailing(s: &GroupSums, total: &mut [f64; 10]) {
    total[7] += s.count;
    total[8] += s.count;
}

#[cfg(test)]
#[path = "kernel_settle_tests.rs"]
pub(crate) mod settle_tests;
