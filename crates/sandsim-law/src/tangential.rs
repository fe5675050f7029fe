//! Facet-by-facet integration for the laws the lane kernel does not cover:
//! the tangential law (the paper's rejected alternative) and the normal law
//! with tangential friction.

use nalgebra::Vector3;

use crate::clip::{facet_region, polygon_moments, whole_facet_moments, DepthMoments, PVtx};
use crate::facets::FacetMesh;
use crate::frame::Frame;

pub(crate) trait RegionSink {
    /// Facet `i` (outward normal `n`) contributes the moments `m` over its submerged leading region.
    fn add(&mut self, n: &Vector3<f64>, m: &DepthMoments);
}

/// Accumulates the quasi-static term (normal or tangential) and tangential friction.
pub(crate) struct DepthAccumulator<'a> {
    pub(crate) k: f64,
    /// Multiplier of the tangential term: 1 for the tangential law, mu_w for friction, 0 for none.
    pub(crate) tangential_weight: f64,
    pub(crate) frame: &'a Frame,
    pub(crate) force: Vector3<f64>,
    pub(crate) torque: Vector3<f64>,
    /// Whether to add the normal term.
    pub(crate) normal: bool,
    pub(crate) tangential_count: usize,
}

impl RegionSink for DepthAccumulator<'_> {
    #[inline]
    fn add(&mut self, n: &Vector3<f64>, m: &DepthMoments) {
        if self.normal {
            self.force -= n * (self.k * m.z);
            self.torque -= m.zr.cross(n) * self.k;
        }
        if self.tangential_weight > 0.0 {
            // Unit tangential velocity at the centroid of the region.
            let c = m.ar / m.area;
            let vel = self.frame.velocity(&c);
            let vt = vel - n * n.dot(&vel);
            let speed = vt.norm();
            if speed > self.frame.tol && speed.is_finite() {
                let t = vt / speed;
                let kf = self.k * self.tangential_weight;
                self.force -= t * (kf * m.z);
                self.torque -= m.zr.cross(&t) * kf;
                self.tangential_count += 1;
            }
        }
    }
}

/// Integrates the depth moments over the submerged part of every facet where
/// `n . v > thr`, feeding them to `sink`. Returns (facets used, facets clipped).
pub(crate) fn integrate_region<S: RegionSink>(
    facets: &FacetMesh,
    frame: &Frame,
    thr: f64,
    sink: &mut S,
) -> (usize, usize) {
    let h = &facets.hot;
    let (ux, uy, uz) = (frame.u.x, frame.u.y, frame.u.z);
    let mut used = 0;
    let mut clipped = 0;
    let mut poly = [PVtx::default(); 8];
    for i in 0..h.area.len() {
        let c = Vector3::new(h.cx[i], h.cy[i], h.cz[i]);
        let zc = frame.h0 - (ux * c.x + uy * c.y + uz * c.z);
        let r = h.radius[i];
        if zc + r <= 0.0 {
            continue; // wholly above the surface
        }
        let n = Vector3::new(h.nx[i], h.ny[i], h.nz[i]);
        let sc = n.dot(&frame.velocity(&c));
        let spread = frame.w_norm * r;
        if sc + spread <= thr {
            continue; // wholly trailing
        }
        if zc - r >= 0.0 && sc - spread > thr {
            // Wholly submerged and leading: exact moments from the precomputed data.
            sink.add(&n, &whole_facet_moments(facets, frame, i, &c, zc));
            used += 1;
            continue;
        }
        let count = facet_region(facets, frame, i, &n, thr, &mut poly);
        if count >= 3 {
            let m = polygon_moments(&poly[..count], &n);
            if m.area > 0.0 {
                sink.add(&n, &m);
                used += 1;
                clipped += 1;
            }
        }
    }
    (used, clipped)
}
