//! Inertial drag `-C rho (n . v)^2 n dA` on leading submerged elements,
//! exact for translating and rotating bodies.

use nalgebra::Vector3;

use crate::clip::{facet_region, PVtx};
use crate::facets::FacetMesh;
use crate::frame::Frame;

/// Degree-3 rule on a triangle (exact for cubics): weights of vertices,
/// edge midpoints and the centroid.
pub(crate) const W_VERTEX: f64 = 1.0 / 20.0;
pub(crate) const W_MIDPOINT: f64 = 2.0 / 15.0;
pub(crate) const W_CENTROID: f64 = 9.0 / 20.0;

/// Inertial drag `-C rho (n . v)^2 n dA` on leading submerged elements.
/// Returns (force, torque about the origin, facets used, facets clipped), body frame.
pub(crate) fn drag(
    facets: &FacetMesh,
    frame: &Frame,
    c_rho: f64,
) -> (Vector3<f64>, Vector3<f64>, usize, usize) {
    let h = &facets.hot;
    let mut force = Vector3::zeros();
    let mut torque = Vector3::zeros();
    let mut used = 0;
    let mut clipped = 0;
    let mut poly = [PVtx::default(); 8];
    let rotating = frame.w_norm > 0.0;
    if !rotating {
        // Translation: s = n . v is constant over a facet. Whole submerged
        // leading facets in one branch-free pass the compiler vectorises
        // (force -C rho A s^2 n at the centroid), then the few straddling
        // the surface one by one.
        let (u, h0, v, tol) = (frame.u, frame.h0, frame.v, frame.tol);
        let (mut f, mut t) = ([0.0f64; 3], [0.0f64; 3]);
        let mut whole = 0usize;
        for i in 0..h.area.len() {
            let zc = h0 - (u.x * h.cx[i] + u.y * h.cy[i] + u.z * h.cz[i]);
            let sc = h.nx[i] * v.x + h.ny[i] * v.y + h.nz[i] * v.z;
            let inside = (zc - h.radius[i] >= 0.0) & (sc > tol);
            let a = if inside { h.area[i] * sc * sc } else { 0.0 };
            f[0] += h.nx[i] * a;
            f[1] += h.ny[i] * a;
            f[2] += h.nz[i] * a;
            t[0] += h.mx[i] * a;
            t[1] += h.my[i] * a;
            t[2] += h.mz[i] * a;
            whole += inside as usize;
        }
        force -= Vector3::new(f[0], f[1], f[2]) * c_rho;
        torque -= Vector3::new(t[0], t[1], t[2]) * c_rho;
        used += whole;
        for i in 0..h.area.len() {
            let c = Vector3::new(h.cx[i], h.cy[i], h.cz[i]);
            let zc = frame.depth(&c);
            let r = h.radius[i];
            if zc + r <= 0.0 || zc - r >= 0.0 {
                continue; // above the surface, or whole (done above)
            }
            let n = Vector3::new(h.nx[i], h.ny[i], h.nz[i]);
            if n.dot(&v) <= tol {
                continue;
            }
            let count = facet_region(facets, frame, i, &n, tol, &mut poly);
            if count < 3 {
                continue;
            }
            clipped += 1;
            // s is constant: s^2 times the area and first moment of the
            // submerged polygon (fan triangles).
            let s2 = n.dot(&v).powi(2);
            let (mut area, mut moment) = (0.0, Vector3::zeros());
            let p0 = poly[0].p;
            for k in 1..count - 1 {
                let (p1, p2) = (poly[k].p, poly[k + 1].p);
                let a = 0.5 * (p1 - p0).cross(&(p2 - p0)).dot(&n);
                area += a;
                moment += (p0 + p1 + p2) * (a / 3.0);
            }
            force -= n * (c_rho * s2 * area);
            torque -= moment.cross(&n) * (c_rho * s2);
            used += 1;
        }
        return (force, torque, used, clipped);
    }
    for i in 0..h.area.len() {
        let c = Vector3::new(h.cx[i], h.cy[i], h.cz[i]);
        let zc = frame.depth(&c);
        let r = h.radius[i];
        if zc + r <= 0.0 {
            continue;
        }
        let n = Vector3::new(h.nx[i], h.ny[i], h.nz[i]);
        let sc = n.dot(&frame.velocity(&c));
        let spread = frame.w_norm * r;
        if sc + spread <= frame.tol {
            continue;
        }
        // integral of s^2 dA and of s^2 r dA over the region
        let (s2, s2r) = if zc - r >= 0.0 && sc - spread > frame.tol {
            if rotating {
                // s = sc + g . d over the facet (d = r - c, g = n x w):
                // integral s^2 = A sc^2 + g^T J g and integral s^2 d =
                // 2 sc J g + K[g, g], with J = A/12 sum d_k d_k^T and the
                // third moment K = A/30 sum d_k d_k d_k over the corners.
                let g = n.cross(&frame.w);
                let a = h.area[i];
                let (mut t2, mut td, mut t2d) = (0.0, Vector3::zeros(), Vector3::zeros());
                for q in &facets.corners[i] {
                    let d = q.coords - c;
                    let t = g.dot(&d);
                    t2 += t * t;
                    td += d * t;
                    t2d += d * (t * t);
                }
                let s2 = a * (sc * sc + t2 / 12.0);
                (s2, c * s2 + td * (sc * a / 6.0) + t2d * (a / 30.0))
            } else {
                let a = h.area[i] * sc * sc;
                (a, c * a)
            }
        } else {
            let count = facet_region(facets, frame, i, &n, frame.tol, &mut poly);
            if count < 3 {
                continue;
            }
            clipped += 1;
            cubic_moments(&poly[..count], &n)
        };
        force -= n * (c_rho * s2);
        torque -= s2r.cross(&n) * c_rho;
        used += 1;
    }
    (force, torque, used, clipped)
}

/// integral s^2 dA and integral s^2 r dA over a convex polygon (s linear), exact.
pub(crate) fn cubic_moments(poly: &[PVtx], n: &Vector3<f64>) -> (f64, Vector3<f64>) {
    let mut s2 = 0.0;
    let mut s2r = Vector3::zeros();
    let a = &poly[0];
    for k in 1..poly.len() - 1 {
        let b = &poly[k];
        let c = &poly[k + 1];
        let area = 0.5 * (b.p - a.p).cross(&(c.p - a.p)).dot(n);
        let mut add = |w: f64, p: Vector3<f64>, s: f64| {
            s2 += w * area * s * s;
            s2r += p * (w * area * s * s);
        };
        for v in [a, b, c] {
            add(W_VERTEX, v.p, v.s);
        }
        for (x, y) in [(a, b), (b, c), (c, a)] {
            add(W_MIDPOINT, (x.p + y.p) * 0.5, 0.5 * (x.s + y.s));
        }
        add(W_CENTROID, (a.p + b.p + c.p) / 3.0, (a.s + b.s + c.s) / 3.0);
    }
    (s2, s2r)
}
