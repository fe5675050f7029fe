//! RFT's closed-form sums of a whole group of facets, for a translating body
//! moving straight down or up ([`RftMode::Vertical`](crate::rft::RftMode)).
//!
//! There each facet's plane of motion holds its normal, `|n_p| = |n| = 1`,
//! and the stress per unit depth and `zeta` is a quadratic polynomial in the
//! normal (`rft::stress_vertical` with `p = 1`):
//! `s(n) = u (a + b (n.u)^2) + c (n.u) n`, `a = k0 - k1`, `b = 2 (k1 - k5)`,
//! `c = 2 k5` (`k` the [`PlaneTerms`] at `cos gamma = 0`). A facet wholly
//! submerged and leading adds `A z_c s(n)` to the force and
//! `R x s(n)` to the moment about the body origin, `R = integral z r dA =
//! h0 A c - (A c c^T + J) u`, `z_c = h0 - u . c`: sums of products of
//! `A`, `c`, `J` and up to two normals, contracted with `u` (body frame),
//! whatever the pose. Only the direction of motion and the depth change.

// Small fixed-size tensors read best with indices.
#![allow(clippy::needless_range_loop)]

use crate::rft::PlaneTerms;

/// The moments of one group of facets that [`RftGroupSums::add`] contracts
/// (body frame, SI units). Symmetric pairs of indices are stored once, in
/// the order of [`PAIRS`].
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct RftGroupSums {
    /// sum A, m^2.
    a: f64,
    /// sum A c, m^3.
    ac: [f64; 3],
    /// sum (A c c^T + J), by pair, m^4.
    acc: [f64; 6],
    /// sum A n n^T, by pair, m^2.
    ann: [f64; 6],
    /// sum A c_i n_j n_k, by `i` and pair `jk`, m^3.
    acnn: [[f64; 6]; 3],
    /// sum (A c_i c_l + J_il) n_j n_k, by pair `il` and pair `jk`, m^4.
    accnn: [[f64; 6]; 6],
}

/// The pairs of indices of a symmetric 3x3 matrix, in storage order.
const PAIRS: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];

/// The pair `(i, j)`'s place in [`PAIRS`].
#[inline(always)]
fn pair(i: usize, j: usize) -> usize {
    match (i.min(j), i.max(j)) {
        (0, 0) => 0,
        (1, 1) => 1,
        (2, 2) => 2,
        (0, 1) => 3,
        (0, 2) => 4,
        _ => 5,
    }
}

/// `M x` for a symmetric `M` stored by pair.
#[inline(always)]
fn sym_apply(m: &[f64; 6], x: [f64; 3]) -> [f64; 3] {
    [
        m[0] * x[0] + m[3] * x[1] + m[4] * x[2],
        m[3] * x[0] + m[1] * x[1] + m[5] * x[2],
        m[4] * x[0] + m[5] * x[1] + m[2] * x[2],
    ]
}

impl RftGroupSums {
    /// The moments of `facets`: each its area (m^2), centroid (m), unit
    /// normal and centroidal second moment (m^4, by pair: xx, yy, zz, xy,
    /// xz, yz, as the facet mesh stores it).
    pub(crate) fn of(
        facets: impl Iterator<Item = (f64, [f64; 3], [f64; 3], [f64; 6])>,
    ) -> RftGroupSums {
        let mut s = RftGroupSums::default();
        for (area, c, n, jm) in facets {
            s.a += area;
            for a in 0..3 {
                s.ac[a] += area * c[a];
            }
            for (q, &(j, k)) in PAIRS.iter().enumerate() {
                let nn = n[j] * n[k];
                s.ann[q] += area * nn;
                s.acc[q] += area * c[j] * c[k] + jm[q];
                for a in 0..3 {
                    s.acnn[a][q] += area * c[a] * nn;
                }
                for (r, &(a, l)) in PAIRS.iter().enumerate() {
                    s.accnn[r][q] += (area * c[a] * c[l] + jm[r]) * nn;
                }
            }
        }
        s
    }

    /// Adds another group's moments to these: [`add`](Self::add) is linear
    /// in them, so the lane loop sums the moments of every group it can
    /// close and contracts the sum once.
    #[inline(always)]
    pub(crate) fn accumulate(&mut self, other: &RftGroupSums) {
        self.a += other.a;
        for q in 0..3 {
            self.ac[q] += other.ac[q];
        }
        for q in 0..6 {
            self.acc[q] += other.acc[q];
            self.ann[q] += other.ann[q];
            for i in 0..3 {
                self.acnn[i][q] += other.acnn[i][q];
            }
            for r in 0..6 {
                self.accnn[r][q] += other.accnn[r][q];
            }
        }
    }

    /// Adds the group's force and moment (per unit `zeta`) to `total` (force
    /// 0-2, moment about the body origin 3-5), for the surface `(u, h0)`
    /// (up, unit; the origin's depth, m) and the fit's terms `k` at
    /// `cos gamma = 0`. The caller has checked that every facet is wholly
    /// submerged and leading. Inlined into the lane loop, so that it is
    /// compiled with its target features.
    #[inline(always)]
    pub(crate) fn add(&self, k: &PlaneTerms, u: [f64; 3], h0: f64, total: &mut [f64; 10]) {
        let (a, b, c) = (k[0] - k[1], 2.0 * (k[1] - k[5]), 2.0 * k[5]);
        let dot = |x: [f64; 3], y: [f64; 3]| x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
        let cross = |x: [f64; 3], y: [f64; 3]| {
            [
                x[1] * y[2] - x[2] * y[1],
                x[2] * y[0] - x[0] * y[2],
                x[0] * y[1] - x[1] * y[0],
            ]
        };
        // sum A n (n . u) and sum A (n . u)^2
        let nu = sym_apply(&self.ann, u);
        let unu = dot(u, nu);
        // T[i] = sum A c_i (n . u) n (a row per i).
        let t: [[f64; 3]; 3] = std::array::from_fn(|i| sym_apply(&self.acnn[i], u));
        // sum A (u . c)(n . u) n and sum A c (n . u)^2
        let t_uu: [f64; 3] =
            std::array::from_fn(|q| u[0] * t[0][q] + u[1] * t[1][q] + u[2] * t[2][q]);
        let t_iuu: [f64; 3] = std::array::from_fn(|i| dot(t[i], u));
        // K[i] = sum (A c_i c_l + J_il) u_l (n . u) n, from Y[il] = sum (..) (n . u) n.
        let y: [[f64; 3]; 6] = std::array::from_fn(|r| sym_apply(&self.accnn[r], u));
        let kt: [[f64; 3]; 3] = std::array::from_fn(|i| {
            std::array::from_fn(|q| {
                u[0] * y[pair(i, 0)][q] + u[1] * y[pair(i, 1)][q] + u[2] * y[pair(i, 2)][q]
            })
        });
        let k_iuu: [f64; 3] = std::array::from_fn(|i| dot(kt[i], u));
        // The depth-weighted sums.
        let s0 = h0 * self.a - dot(u, self.ac);
        let s2 = h0 * unu - dot(t_uu, u);
        let up = a * s0 + b * s2;
        for q in 0..3 {
            total[q] += up * u[q] + c * (h0 * nu[q] - t_uu[q]);
        }
        // sum R, sum (n . u)^2 R and sum (n . u) R x n.
        let acc_u = sym_apply(&self.acc, u);
        let r: [f64; 3] = std::array::from_fn(|i| h0 * self.ac[i] - acc_u[i]);
        let r2: [f64; 3] = std::array::from_fn(|i| h0 * t_iuu[i] - k_iuu[i]);
        let v = |i: usize, q: usize| h0 * t[i][q] - kt[i][q];
        let w = [v(1, 2) - v(2, 1), v(2, 0) - v(0, 2), v(0, 1) - v(1, 0)];
        let (ru, r2u) = (cross(r, u), cross(r2, u));
        for q in 0..3 {
            total[3 + q] += a * ru[q] + b * r2u[q] + c * w[q];
        }
    }
}
