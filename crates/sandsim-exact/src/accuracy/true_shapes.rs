//! Exact integrals of the normal law over the true surfaces of cylinders and
//! cuboids at any pose (see the module doc of [`super`]).

use std::f64::consts::PI;
use std::sync::OnceLock;

use nalgebra::{Isometry3, Point3, Vector3};

/// `integral over s in [-h, h] of max(0, a - c s) ds`.
fn positive_part_integral(a: f64, c: f64, h: f64) -> f64 {
    let (p, q) = (a + c * h, a - c * h); // values at s = -h and s = +h
    if p >= 0.0 && q >= 0.0 {
        (p + q) * h
    } else if p <= 0.0 && q <= 0.0 {
        0.0
    } else {
        let (pos, neg) = if p > 0.0 { (p, q) } else { (q, p) };
        // triangle: base 2h pos/(pos - neg), height pos
        pos * pos * h / (pos - neg)
    }
}

/// `integral over the disc of radius r of max(0, d0 - sigma x) dA`, `sigma >= 0`.
fn disc_integral(d0: f64, sigma: f64, r: f64) -> f64 {
    if sigma == 0.0 {
        return PI * r * r * d0.max(0.0);
    }
    let x = (d0 / sigma).clamp(-r, r);
    let root = (r * r - x * x).max(0.0).sqrt();
    let area = r * r * (PI / 2.0 + (x / r).asin()) + x * root;
    let first_moment = -2.0 / 3.0 * root.powi(3);
    d0 * area - sigma * first_moment
}

/// Nodes and weights of the 24-point Gauss-Legendre rule on [-1, 1].
fn gauss24() -> &'static [(f64, f64); 24] {
    static RULE: OnceLock<[(f64, f64); 24]> = OnceLock::new();
    RULE.get_or_init(|| {
        const N: usize = 24;
        let mut rule = [(0.0, 0.0); N];
        for (i, node) in rule.iter_mut().enumerate() {
            // Newton on P_N from Chebyshev's guess.
            let mut x = (PI * (i as f64 + 0.75) / (N as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for n in 2..=N {
                    let p2 = ((2 * n - 1) as f64 * x * p1 - (n - 1) as f64 * p0) / n as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = N as f64 * (x * p1 - p0) / (x * x - 1.0);
                let step = p1 / dp;
                x -= step;
                if step.abs() < 1e-16 {
                    break;
                }
            }
            *node = (x, 2.0 / ((1.0 - x * x) * dp * dp));
        }
        rule
    })
}

/// Exact force on a cylinder of `radius`, `height` (axis along body z) at
/// `pose`, translating with `v` (see the module doc).
pub(super) fn cylinder_force(
    k: f64,
    surface: f64,
    pose: &Isometry3<f64>,
    radius: f64,
    height: f64,
    v: &Vector3<f64>,
) -> Vector3<f64> {
    let a = pose.rotation * Vector3::z();
    let c = pose.translation.vector;
    let h = height / 2.0;
    let t = Vector3::z() - a * a.z;
    let sin_t = t.norm();
    // e1: the in-plane direction up the slope (any normal of a if upright).
    let e1 = if sin_t > 1e-12 {
        t / sin_t
    } else {
        a.cross(&Vector3::x())
            .try_normalize(0.5)
            .unwrap_or_else(|| a.cross(&Vector3::y()).normalize())
    };
    let sin_t = if sin_t > 1e-12 { sin_t } else { 0.0 };
    let e2 = a.cross(&e1);
    let cos_t = a.z;
    let dc = surface - c.z;
    let mut force = Vector3::zeros();
    // Caps: the whole cap leads or trails.
    for sign in [-1.0, 1.0] {
        let n = a * sign;
        if n.dot(v) > 0.0 {
            let d0 = dc - sign * h * cos_t;
            force -= n * (k * disc_integral(d0, sin_t, radius));
        }
    }
    // Lateral surface: n(phi) = cos phi e1 + sin phi e2, leading on
    // (psi - pi/2, psi + pi/2).
    let (vx, vy) = (e1.dot(v), e2.dot(v));
    if vx == 0.0 && vy == 0.0 {
        return force;
    }
    let psi = vy.atan2(vx);
    let (lo, hi) = (psi - PI / 2.0, psi + PI / 2.0);
    let mut cuts = vec![lo, hi];
    if sin_t > 0.0 {
        for level in [dc - h * cos_t, dc + h * cos_t] {
            let x = level / (radius * sin_t);
            if x.abs() < 1.0 {
                let base = x.acos();
                for phi in [base, -base] {
                    for turn in [-2.0, 0.0, 2.0] {
                        let p = phi + turn * PI;
                        if p > lo && p < hi {
                            cuts.push(p);
                        }
                    }
                }
            }
        }
    }
    cuts.sort_by(f64::total_cmp);
    let mut lateral = Vector3::zeros();
    for w in cuts.windows(2) {
        let (p0, p1) = (w[0], w[1]);
        let (mid, half) = ((p0 + p1) / 2.0, (p1 - p0) / 2.0);
        for &(x, wt) in gauss24() {
            let phi = mid + half * x;
            let (s, co) = phi.sin_cos();
            let g = positive_part_integral(dc - radius * sin_t * co, cos_t, h);
            lateral += (e1 * co + e2 * s) * (wt * half * g);
        }
    }
    force - lateral * (k * radius)
}

/// Exact force on a box of full edges `size` at `pose`, translating with `v`.
pub(super) fn cuboid_force(
    k: f64,
    surface: f64,
    pose: &Isometry3<f64>,
    size: Vector3<f64>,
    v: &Vector3<f64>,
) -> Vector3<f64> {
    let half = size / 2.0;
    let mut force = Vector3::zeros();
    for axis in 0..3 {
        let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
        for sign in [-1.0, 1.0] {
            let mut n_body = Vector3::zeros();
            n_body[axis] = sign;
            let n = pose.rotation * n_body;
            if n.dot(v) <= 0.0 {
                continue;
            }
            let corners: Vec<Point3<f64>> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                .iter()
                .map(|&(a, b)| {
                    let mut p = Vector3::zeros();
                    p[axis] = sign * half[axis];
                    p[i] = a * half[i];
                    p[j] = b * half[j];
                    pose * Point3::from(p)
                })
                .collect();
            force -= n * (k * clipped_depth_integral(&corners, surface));
        }
    }
    force
}

/// `integral of max(0, surface - z) dA` over a planar convex polygon.
fn clipped_depth_integral(polygon: &[Point3<f64>], surface: f64) -> f64 {
    let depth = |p: &Point3<f64>| surface - p.z;
    let mut kept = Vec::with_capacity(polygon.len() + 1);
    for (idx, p) in polygon.iter().enumerate() {
        let q = &polygon[(idx + 1) % polygon.len()];
        let (dp, dq) = (depth(p), depth(q));
        if dp >= 0.0 {
            kept.push(*p);
        }
        if (dp >= 0.0) != (dq >= 0.0) {
            let t = dp / (dp - dq);
            kept.push(p + (q - p) * t);
        }
    }
    let mut total = 0.0;
    for idx in 1..kept.len().saturating_sub(1) {
        let (a, b, c) = (&kept[0], &kept[idx], &kept[idx + 1]);
        let area = (b - a).cross(&(c - a)).norm() / 2.0;
        total += area * (depth(a) + depth(b) + depth(c)) / 3.0;
    }
    total
}
