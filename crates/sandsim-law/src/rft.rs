//! Resistive force theory: the law of Li, Zhang & Goldman, "A terradynamics
//! of legged locomotion on granular media", Science 339, 1408 (2013).
//!
//! In the paper's two dimensions, a small plate at depth `|z|` whose attack
//! angle is `beta` and whose velocity points `gamma` below the horizontal
//! feels the stresses `sigma_z = alpha_z(beta, gamma) |z|` (up) and
//! `sigma_x = alpha_x(beta, gamma) |z|` (against its horizontal motion), with
//! `alpha = zeta alpha_gen`: a generic Fourier fit `alpha_gen` common to the
//! dry media they tested, scaled by one factor `zeta` per medium.
//!
//! Conventions (SI, z up), per surface element of outward normal `n` moving
//! at `v`:
//! - the element's plane of motion is the vertical plane holding `v`, with
//!   the horizontal unit vector `h` along the horizontal part of `v` (when `v`
//!   is vertical: along the horizontal part of `n`; when both are vertical the
//!   choice does not matter, as `alpha_x` then vanishes);
//! - `gamma` in `[-pi/2, pi/2]` is the angle of `v` below `h`
//!   (`v = |v| (cos gamma h - sin gamma z)`: pi/2 straight down);
//! - `n_p`, the part of `n` in that plane, gives `beta`:
//!   `n_p = |n_p| (sin beta h - cos beta z)`, so a horizontal plate's bottom
//!   face is `beta = 0` and a vertical plate facing its motion `beta = pi/2`;
//! - the element acts as the plate of attack angle `beta` it presents in the
//!   plane of motion: its stress is `zeta |n_p| (alpha_z z - alpha_x h) |z|`.
//!   `|n_p| dA` is the element's area projected onto that plate, so an element
//!   turned away from the plane of motion presents less of itself, and one
//!   moving along its own plane (n . v = 0) nothing;
//! - as in the paper, only leading elements (`n . v > 0`) below the surface
//!   feel a stress. `alpha_gen` depends on `beta` through `2 beta` only, so
//!   either face of a plate gives the plate's stress.
//!
//! Assumptions: the stresses stay in the plane of motion (the 2-D fit has no
//! lateral term, so a yawed plate feels no side force), and a body's elements
//! add up independently (no shadowing), as in the paper. Since `v` lies in the
//! plane of motion, the element's power is that of the 2-D plate, at most
//! `-0.054 |v|` per unit presented area, depth and `zeta` for every leading
//! `(beta, gamma)` of the generic fit (`tests/rft_dissipation.rs`): the law is
//! dissipative element by element.
//!
//! The kernel integrates it exactly for a translating body, whose stress is
//! constant over a facet; for a rotating one it takes each submerged leading
//! region's stress at the velocity of its depth-weighted centroid
//! `integral z r dA / integral z dA`, where the linear part of the stress's
//! variation integrates to zero: an error second order in the facet's size.
//! It runs through the normal law's lane loop; its closed-form sums of
//! whole groups hold only for a body moving straight down or up, where the
//! stress is a polynomial in the normal (`rft_sums`).

use nalgebra::Vector3;

use crate::fma::madd;

/// The coefficients of the Fourier fit of `alpha_z` and `alpha_x`
/// (dimensionless; multiplied by `zeta`, N/m^3, they give stresses per unit
/// depth).
///
/// `alpha_z = A00 + A10 cos 2b + B11 sin(2b + g) + B01 sin g + B-11 sin(-2b + g)`,
/// `alpha_x = C11 cos(2b + g) + C01 cos g + C-11 cos(-2b + g) + D10 sin 2b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RftCoefficients {
    /// A00
    pub a00: f64,
    /// A10
    pub a10: f64,
    /// B11
    pub b11: f64,
    /// B01
    pub b01: f64,
    /// B-11
    pub b1m: f64,
    /// C11
    pub c11: f64,
    /// C01
    pub c01: f64,
    /// C-11
    pub c1m: f64,
    /// D10
    pub d10: f64,
}

impl RftCoefficients {
    /// The generic coefficients of Li, Zhang & Goldman (2013), whose
    /// `alpha_z(0, pi/2)` is 1: `zeta` is the stress per unit depth on a
    /// horizontal plate pushed straight down.
    pub const GENERIC: RftCoefficients = RftCoefficients {
        a00: 0.206,
        a10: 0.169,
        b11: 0.212,
        b01: 0.358,
        b1m: 0.055,
        c11: -0.124,
        c01: 0.253,
        c1m: 0.007,
        d10: 0.088,
    };

    /// `alpha_z(beta, gamma)`, angles in radians: the vertical stress per
    /// unit depth and unit `zeta` (positive up).
    ///
    /// ```
    /// use sandsim_law::rft::RftCoefficients;
    /// let c = RftCoefficients::GENERIC;
    /// // a horizontal plate pushed straight down: 1 (zeta itself)
    /// assert!((c.alpha_z(0.0, std::f64::consts::FRAC_PI_2) - 1.0).abs() < 1e-15);
    /// ```
    pub fn alpha_z(&self, beta: f64, gamma: f64) -> f64 {
        self.a00
            + self.a10 * (2.0 * beta).cos()
            + self.b11 * (2.0 * beta + gamma).sin()
            + self.b01 * gamma.sin()
            + self.b1m * (-2.0 * beta + gamma).sin()
    }

    /// `alpha_x(beta, gamma)`, angles in radians: the horizontal stress per
    /// unit depth and unit `zeta` (positive against the horizontal motion).
    pub fn alpha_x(&self, beta: f64, gamma: f64) -> f64 {
        self.c11 * (2.0 * beta + gamma).cos()
            + self.c01 * gamma.cos()
            + self.c1m * (-2.0 * beta + gamma).cos()
            + self.d10 * (2.0 * beta).sin()
    }

    /// `(alpha_z, alpha_x)` from `cos 2b`, `sin 2b`, `cos g`, `sin g`: no
    /// trigonometric call (the kernel's form). With the angle sums expanded,
    /// both are linear in `cos g` and `sin g`:
    /// `alpha_z = A00 + A10 c2b + (B11 - B-11) s2b cg + (B01 + (B11 + B-11) c2b) sg`,
    /// `alpha_x = D10 s2b + (C01 + (C11 + C-11) c2b) cg + (C-11 - C11) s2b sg`.
    #[inline(always)]
    pub(crate) fn alphas<const FUSED: bool>(
        &self,
        c2b: f64,
        s2b: f64,
        cg: f64,
        sg: f64,
    ) -> (f64, f64) {
        let m = madd::<FUSED>;
        let (bp, bm) = (self.b11 + self.b1m, self.b11 - self.b1m);
        let (cp, cm) = (self.c11 + self.c1m, self.c1m - self.c11);
        let az_g = m(bp, c2b, self.b01);
        let az = m(az_g, sg, m(bm * s2b, cg, m(self.a10, c2b, self.a00)));
        let ax_g = m(cp, c2b, self.c01);
        let ax = m(ax_g, cg, m(cm * s2b, sg, self.d10 * s2b));
        (az, ax)
    }
}

/// Relative size below which a velocity's horizontal part counts as none
/// (the plane of motion then follows the normal): far below any physical
/// angle, far above rounding.
const VERTICAL: f64 = 1e-12;

/// The stress of the generic fit on a leading element per unit depth and
/// unit `zeta` (dimensionless, in the frame of `n`, `v` and `up`): outward
/// unit normal `n`, velocity `v` (any scale: the law depends on its
/// direction), unit vector `up` against gravity. Zero for a trailing or
/// neutral element (`n . v <= 0`) or a zero velocity.
///
/// ```
/// use nalgebra::Vector3;
/// use sandsim_law::rft::{stress, RftCoefficients};
/// // a vertical plate facing +x, moving along +x: alpha_x(pi/2, 0) against it
/// let s = stress(&RftCoefficients::GENERIC, &Vector3::x(), &Vector3::x(), &Vector3::z());
/// assert!((s.x + 0.370).abs() < 1e-12 && (s.z - 0.037).abs() < 1e-12);
/// ```
pub fn stress(
    c: &RftCoefficients,
    n: &Vector3<f64>,
    v: &Vector3<f64>,
    up: &Vector3<f64>,
) -> Vector3<f64> {
    if n.dot(v) <= 0.0 {
        return Vector3::zeros();
    }
    stress_leading(c, n, v, up)
}

/// [`stress`] for an element known to lead (`n . v > 0`).
#[inline]
fn stress_leading(
    c: &RftCoefficients,
    n: &Vector3<f64>,
    v: &Vector3<f64>,
    up: &Vector3<f64>,
) -> Vector3<f64> {
    // The law depends on the direction alone; `stress_parts` wants a
    // moderate speed (its reciprocals of squares would overflow below about
    // 1e-154 m/s).
    let speed = v.norm();
    if !(speed > 0.0 && speed < f64::INFINITY) {
        return Vector3::zeros();
    }
    let v = v / speed;
    let s = stress_parts::<false>(c, [n.x, n.y, n.z], [v.x, v.y, v.z], [up.x, up.y, up.z]);
    Vector3::new(s[0], s[1], s[2])
}

/// The stress of the fit per unit depth and unit `zeta` on a leading element
/// (outward unit normal `n`, velocity `v`, unit up `u`), without a branch,
/// so that the lane loop vectorises it; the kernel's rotating bodies and
/// [`stress`] use it (translating ones take `stress_in_plane` or
/// `stress_vertical`). A zero or non-finite velocity gives a zero stress. The
/// speed must be moderate (the kernel's twists are normalised by their
/// scale): below about 1e-154 m/s a horizontal motion is taken as vertical.
#[inline(always)]
pub(crate) fn stress_parts<const FUSED: bool>(
    c: &RftCoefficients,
    n: [f64; 3],
    v: [f64; 3],
    u: [f64; 3],
) -> [f64; 3] {
    let m = madd::<FUSED>;
    let dot = |a: [f64; 3], b: [f64; 3]| m(a[0], b[0], m(a[1], b[1], a[2] * b[2]));
    // x - u (x . u): the part of x across the vertical.
    let across =
        |x: [f64; 3], xz: f64| [m(-u[0], xz, x[0]), m(-u[1], xz, x[1]), m(-u[2], xz, x[2])];
    let vz = dot(v, u);
    let vh = across(v, vz);
    let vh2 = dot(vh, vh);
    let sp2 = m(vz, vz, vh2);
    let nz = dot(n, u);
    let nhv = across(n, nz);
    let nh2 = dot(nhv, nhv);
    // Straight down or up: the plane of motion holds the normal (and when
    // the normal is vertical too, alpha_x vanishes: no direction needed).
    let vertical = vh2 <= VERTICAL * VERTICAL * sp2;
    let (dir, d2) = if vertical { (nhv, nh2) } else { (vh, vh2) };
    // With h = dir / d, n . h = a / d and p^2 = (n . h)^2 + nz^2 = q^2 / d^2:
    // the three roots (d, the speed, q) and the divisions are independent
    // of each other, so their latencies overlap instead of adding up.
    let a = dot(n, dir);
    let zd = nz * nz * d2;
    let q2 = m(a, a, zd);
    let (d, speed, q) = (d2.sqrt(), sp2.sqrt(), q2.sqrt());
    let moving = (speed > 0.0) & (speed < f64::INFINITY);
    let inv_speed = if moving { 1.0 / speed } else { 0.0 };
    // Below f64's smallest normal number a reciprocal would overflow: such
    // a d^2 is taken as zero, such a q^2 (p^2 d^2) as no stress.
    let flat = d2 < f64::MIN_POSITIVE;
    let lateral = q2 < f64::MIN_POSITIVE;
    let inv_d2 = if flat { 0.0 } else { 1.0 / d2 };
    let inv_q2 = if lateral { 0.0 } else { 1.0 / q2 };
    let cg = if vertical { 0.0 } else { d * inv_speed };
    let sg = -vz * inv_speed;
    // Normal and motion both vertical (flat, d = 0): h is not needed,
    // p = |nz| and b = 0 or pi.
    // cos 2b and sin 2b, with sin b = (n . h) / p, cos b = -nz / p
    let (c2b, s2b) = if flat {
        (1.0, 0.0)
    } else {
        (m(-a, a, zd) * inv_q2, (-2.0 * a * nz * d) * inv_q2)
    };
    let (az, ax) = c.alphas::<FUSED>(c2b, s2b, cg, sg);
    // p u alpha_z - p h alpha_x = (q / d) alpha_z u - (q / d^2) alpha_x dir;
    // a still or lateral element (p = 0) feels nothing.
    let qd = q * inv_d2;
    let (pz, pxd) = if flat {
        (nz.abs() * az, 0.0)
    } else {
        (qd * d * az, qd * ax)
    };
    let s = [
        m(u[0], pz, -(dir[0] * pxd)),
        m(u[1], pz, -(dir[1] * pxd)),
        m(u[2], pz, -(dir[2] * pxd)),
    ];
    // Selected away, also where a non-finite velocity left `dir` non-finite.
    let leads = moving & if flat { nz != 0.0 } else { !lateral };
    if leads {
        s
    } else {
        [0.0; 3]
    }
}

/// Adds the stress of a region with `integral z dA = z_int` (m^3) and
/// `integral z r dA = zr` (m^4), outward normal `n`, taken at its
/// depth-weighted centroid `zr / z_int`, to the lane loop's sums (force 0-2,
/// moment 3-5, per unit `zeta`); `frame` is up, velocity and angular velocity.
#[inline]
pub(crate) fn add_region(
    c: &RftCoefficients,
    mode: &RftMode,
    [u, v, w]: [[f64; 3]; 3],
    n: [f64; 3],
    (z_int, zr): (f64, Vector3<f64>),
    total: &mut [f64; 10],
) {
    if z_int <= 0.0 || z_int.is_nan() {
        return;
    }
    // A translating body's velocity is the same everywhere: its mode's
    // stress needs no centroid (nor, straight down or up, a root).
    let vel = match mode {
        RftMode::General => {
            let x = zr / z_int;
            [
                v[0] + w[1] * x.z - w[2] * x.y,
                v[1] + w[2] * x.x - w[0] * x.z,
                v[2] + w[0] * x.y - w[1] * x.x,
            ]
        }
        _ => v,
    };
    if n[0] * vel[0] + n[1] * vel[1] + n[2] * vel[2] <= 0.0 {
        return; // rounding at the leading line: a sliver
    }
    let s = Vector3::from(match mode {
        RftMode::General => stress_parts::<false>(c, n, vel, u),
        RftMode::Plane { h, k } => stress_in_plane(k, n, *h, u),
        RftMode::Vertical { k } => stress_vertical(k, n, u),
    });
    let t = zr.cross(&s);
    for a in 0..3 {
        total[a] += z_int * s[a];
        total[3 + a] += t[a];
    }
}

/// How the stress varies over one evaluation's facets, and what it shares.
#[derive(Clone, Copy, Debug)]
pub(crate) enum RftMode {
    /// A rotating body: each facet's own velocity.
    General,
    /// A translating body, not vertically: every facet has the same plane
    /// of motion (`h`) and `gamma`; `k` holds [`PlaneTerms`].
    Plane { h: [f64; 3], k: PlaneTerms },
    /// A translating body moving straight down or up: each facet's plane of
    /// motion holds its normal; `k` holds [`PlaneTerms`] at `cos gamma = 0`.
    Vertical { k: PlaneTerms },
}

/// The fit at a fixed `gamma`, as multipliers of `p`, `p cos 2b` and
/// `p sin 2b` (`p = |n_p|`): `p alpha_z = k[0] p + k[1] p cos 2b + k[2] p sin 2b`,
/// `p alpha_x = k[3] p + k[4] p cos 2b + k[5] p sin 2b`.
pub(crate) type PlaneTerms = [f64; 6];

impl RftCoefficients {
    /// [`PlaneTerms`] at `cos gamma = cg`, `sin gamma = sg`.
    fn plane_terms(&self, cg: f64, sg: f64) -> PlaneTerms {
        // alphas() with c2b and s2b kept apart.
        [
            self.a00 + self.b01 * sg,
            self.a10 + (self.b11 + self.b1m) * sg,
            (self.b11 - self.b1m) * cg,
            self.c01 * cg,
            (self.c11 + self.c1m) * cg,
            self.d10 + (self.c1m - self.c11) * sg,
        ]
    }
}

impl RftMode {
    /// The mode of a body moving at `v` and turning at `w`, `u` up (body frame).
    pub(crate) fn of(c: &RftCoefficients, v: [f64; 3], w: [f64; 3], u: [f64; 3]) -> RftMode {
        if w != [0.0; 3] {
            return RftMode::General;
        }
        let vz = v[0] * u[0] + v[1] * u[1] + v[2] * u[2];
        let vh = [v[0] - u[0] * vz, v[1] - u[1] * vz, v[2] - u[2] * vz];
        let vh2 = vh[0] * vh[0] + vh[1] * vh[1] + vh[2] * vh[2];
        let sp2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        let speed = sp2.sqrt();
        if !(speed > 0.0 && speed < f64::INFINITY) {
            return RftMode::General; // nothing leads
        }
        let sg = -vz / speed;
        if vh2 <= VERTICAL * VERTICAL * sp2 {
            return RftMode::Vertical {
                k: c.plane_terms(0.0, sg),
            };
        }
        let d = vh2.sqrt();
        RftMode::Plane {
            h: [vh[0] / d, vh[1] / d, vh[2] / d],
            k: c.plane_terms(d / speed, sg),
        }
    }
}

/// The stress per unit depth and `zeta` of a leading element of normal `n`
/// in a plane of motion along `h` (unit, horizontal), `u` up.
#[inline(always)]
pub(crate) fn stress_in_plane(k: &PlaneTerms, n: [f64; 3], h: [f64; 3], u: [f64; 3]) -> [f64; 3] {
    let nh = n[0] * h[0] + n[1] * h[1] + n[2] * h[2];
    let nz = n[0] * u[0] + n[1] * u[1] + n[2] * u[2];
    let p2 = nh * nh + nz * nz;
    let inv_p = if p2 > 0.0 { 1.0 / p2.sqrt() } else { 0.0 };
    // p, p cos 2b and p sin 2b (sin b = nh / p, cos b = -nz / p)
    let (p, pc, ps) = (
        p2 * inv_p,
        (nz * nz - nh * nh) * inv_p,
        -2.0 * nh * nz * inv_p,
    );
    let pz = k[0] * p + k[1] * pc + k[2] * ps;
    let px = k[3] * p + k[4] * pc + k[5] * ps;
    [
        u[0] * pz - h[0] * px,
        u[1] * pz - h[1] * px,
        u[2] * pz - h[2] * px,
    ]
}

/// [`stress_in_plane`] for a vertical motion, whose plane of motion holds
/// `n`: `h = n_h / |n_h|`, so `h p sin 2b = -2 nz n_h / p` needs no root of
/// `|n_h|` (and `k[3] = k[4] = 0` at `cos gamma = 0`); `n` unit, so `p = 1`
/// and there is no root at all.
#[inline(always)]
pub(crate) fn stress_vertical(k: &PlaneTerms, n: [f64; 3], u: [f64; 3]) -> [f64; 3] {
    let nz = n[0] * u[0] + n[1] * u[1] + n[2] * u[2];
    let nhv = [n[0] - u[0] * nz, n[1] - u[1] * nz, n[2] - u[2] * nz];
    let nh2 = nhv[0] * nhv[0] + nhv[1] * nhv[1] + nhv[2] * nhv[2];
    // The plane of motion holds the whole normal: p = |n| = 1 (the facets'
    // normals are unit), and the stress is a polynomial in the normal.
    let pz = k[0] + k[1] * (nz * nz - nh2);
    // h p alpha_x = h (k[5] p sin 2b) = n_h (-2 nz k[5] / p)
    let hx = -2.0 * nz * k[5];
    [
        u[0] * pz - nhv[0] * hx,
        u[1] * pz - nhv[1] * hx,
        u[2] * pz - nhv[2] * hx,
    ]
}
