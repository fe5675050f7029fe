//! The granular wrench on a facet mesh for a pose and a twist.
//!
//! All work happens in the body frame: the free surface and the twist are
//! transformed once, then the kernel streams through the facets. The depth
//! below the surface is linear over a flat facet, so every integral is exact:
//!
//! * a facet wholly submerged and wholly leading contributes
//!   `integral z dA = A z_c` and `integral z r dA = A z_c c - J u`
//!   (`J` its centroidal second moment, `u` the up direction in the body frame);
//! * a facet that straddles the free surface, or (for a rotating body) the line
//!   where its normal velocity changes sign, is clipped at that plane or line and
//!   the remaining convex polygon is integrated exactly, sub-triangle by
//!   sub-triangle (`integral f g dA = A/12 (sum f_i g_i + 9 f_c g_c)` for linear
//!   f, g). Clipping is continuous, so the force is continuous in pose.
//!
//! Inertial drag `C rho (n . v)^2` is quadratic (its moment cubic) in position;
//! for a translating body `n . v` is constant per facet and the integral is
//! exact with the centroid; for a rotating body `n . v` is linear over a facet,
//! and a whole facet's integrals follow in closed form from its second and
//! third moments (sums over its corners), a clipped region's from a degree-3
//! rule (vertices, edge midpoints and centroid): exact either way.
//!
//! The tangential law and tangential friction act along the unit tangential
//! velocity of the element. For a translating body it is constant per facet
//! (exact); for a rotating body it is taken at the centroid of the submerged,
//! leading part of each facet (error O(h |omega|)).
//!
//! **Neutral elements.** An element is *leading* when its normal velocity
//! `n . v` exceeds `NEUTRAL_TOLERANCE * v_ref`, where
//! `v_ref = |v_c| + |omega| r_c` (`v_c`: the velocity of the mean of the
//! vertices, `r_c`: the largest distance of a vertex from it; both independent
//! of the body frame). Elements within the band are neutral: the normal law and
//! the drag skip them (a plate's edge face moving sideways exerts no lift), the
//! tangential law includes them (it acts on `n . v >= 0`). The band absorbs the
//! rounding of rotation matrices (~1e-16) and nothing physical.

use nalgebra::{Isometry3, Point3, Vector3};

use crate::facets::{FacetMesh, Pack, GROUP};
use crate::kernel::{normal_law_lanes, LaneFrame};
use crate::medium::{Effect, Law, Medium};

/// Relative width of the band of normal velocities treated as neutral (see the module doc).
pub const NEUTRAL_TOLERANCE: f64 = 1e-9;

/// Pose and twist of a rigid body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyState {
    /// Pose of the body frame in the world (m).
    pub world_from_body: Isometry3<f64>,
    /// Velocity of the body origin in the world frame, m/s.
    pub linear_velocity: Vector3<f64>,
    /// Angular velocity in the world frame, rad/s.
    pub angular_velocity: Vector3<f64>,
}

impl BodyState {
    /// A body at `world_from_body` moving with `linear_velocity` (m/s, world frame) without rotating.
    pub fn translating(world_from_body: Isometry3<f64>, linear_velocity: Vector3<f64>) -> Self {
        BodyState {
            world_from_body,
            linear_velocity,
            angular_velocity: Vector3::zeros(),
        }
    }
}

/// A force and a torque about a reference point, world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wrench {
    /// Force, N (world frame).
    pub force: Vector3<f64>,
    /// Torque about `point`, N m (world frame).
    pub torque: Vector3<f64>,
    /// The point the torque is taken about (world frame, m); the body origin for [`evaluate`].
    pub point: Point3<f64>,
}

impl Wrench {
    /// The zero wrench about `point`.
    pub fn zero(point: Point3<f64>) -> Self {
        Wrench {
            force: Vector3::zeros(),
            torque: Vector3::zeros(),
            point,
        }
    }

    /// The torque of this wrench about another world point `p` (N m).
    pub fn torque_about(&self, p: &Point3<f64>) -> Vector3<f64> {
        self.torque + (self.point - p).cross(&self.force)
    }

    /// The same wrench with its torque taken about `p`.
    pub fn about(&self, p: Point3<f64>) -> Wrench {
        Wrench {
            force: self.force,
            torque: self.torque_about(&p),
            point: p,
        }
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.force
            .iter()
            .chain(self.torque.iter())
            .all(|x| x.is_finite())
    }
}

impl std::ops::Add for Wrench {
    type Output = Wrench;
    /// Sum of two wrenches, with the torque about the left operand's point.
    fn add(self, rhs: Wrench) -> Wrench {
        Wrench {
            force: self.force + rhs.force,
            torque: self.torque + rhs.torque_about(&self.point),
            point: self.point,
        }
    }
}

/// Counters of one evaluation: what the kernel actually did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EvalStats {
    /// Facets in the mesh.
    pub facets: usize,
    /// Facets with some part below the free surface (0 when the bounding box is above it).
    pub submerged_facets: usize,
    /// Facets that were clipped (at the surface or at the leading line) and integrated piecewise.
    pub clipped_facets: usize,
    /// Facets of the normal law summed a whole group at a time in closed form
    /// (groups of neighbouring facets wholly submerged and wholly leading or
    /// wholly trailing) instead of one by one; also counted in
    /// `submerged_facets` and, when leading, `quasi_static_facets`.
    pub grouped_facets: usize,
    /// Facets that contributed to the quasi-static term.
    pub quasi_static_facets: usize,
    /// Facets that contributed to the inertial drag (0 unless enabled).
    pub drag_facets: usize,
    /// Facets that contributed to a tangential term: the tangential law or
    /// tangential friction (0 unless one is in use).
    pub tangential_facets: usize,
    /// Whether the whole body was culled by its bounding box (wholly above the surface).
    pub culled: bool,
    /// Whether [`evaluate`] refused a non-finite state or result and returned a
    /// zero wrench (see [`try_evaluate`] for the reason).
    pub rejected: bool,
}

/// A wrench and the counters of the evaluation that produced it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluation {
    /// Granular wrench, torque about the body origin, world frame.
    pub wrench: Wrench,
    /// What the kernel did.
    pub stats: EvalStats,
}

/// Surface and twist in the body frame.
struct Frame {
    /// Up direction (world +z) in the body frame.
    u: Vector3<f64>,
    /// Depth below the free surface of the body origin, m.
    h0: f64,
    /// Velocity of the body origin, body frame, divided by `speed_scale` (m/s over the scale).
    v: Vector3<f64>,
    /// Angular velocity, body frame, divided by `speed_scale`.
    w: Vector3<f64>,
    /// |w| (scaled).
    w_norm: f64,
    /// Width of the neutral band of (scaled) normal velocities.
    tol: f64,
    /// The power of two the twist was divided by, so that the rate-independent
    /// classification neither underflows nor overflows; drag multiplies it back.
    speed_scale: f64,
}

impl Frame {
    fn depth(&self, p: &Vector3<f64>) -> f64 {
        self.h0 - self.u.dot(p)
    }
    fn velocity(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.v + self.w.cross(p)
    }
}

/// Granular wrench on `facets` in `medium` for the body state `state`.
///
/// The force is in N and the torque in N m about the body origin, both in the
/// world frame. Effects the medium does not enable are not computed. A
/// non-finite state (or a result that would overflow) gives the zero wrench
/// with [`EvalStats::rejected`] set: nothing non-finite ever comes out.
///
/// ```
/// use nalgebra::{Isometry3, Vector3};
/// use sandsim_law::{evaluate, BodyState, FacetMesh, Medium, TriMesh};
/// // a 4 cm cube, its bottom face 1 cm deep, moving down at 1 cm/s
/// let cube = FacetMesh::new(TriMesh::cuboid(Vector3::new(0.04, 0.04, 0.04), 0.04).unwrap()).unwrap();
/// let medium = Medium::default();
/// let state = BodyState::translating(Isometry3::translation(0.0, 0.0, 0.01), Vector3::new(0.0, 0.0, -0.01));
/// let f = evaluate(&medium, &cube, &state).wrench.force;
/// // K * A * z for the bottom face
/// let expected = medium.pressure_gradient() * 0.04 * 0.04 * 0.01;
/// assert!((f.z - expected).abs() < 1e-12 * expected);
/// ```
pub fn evaluate(medium: &Medium, facets: &FacetMesh, state: &BodyState) -> Evaluation {
    try_evaluate(medium, facets, state).unwrap_or_else(|_| Evaluation {
        wrench: Wrench::zero(Point3::origin()),
        stats: EvalStats {
            facets: facets.len(),
            rejected: true,
            ..EvalStats::default()
        },
    })
}

/// A body state or result the kernel refuses: it never returns a non-finite wrench.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum StateError {
    /// The pose has a NaN or infinite component.
    #[error("the pose (position or orientation) is not finite")]
    NonFinitePose,
    /// The linear velocity has a NaN or infinite component.
    #[error("the linear velocity is not finite")]
    NonFiniteVelocity,
    /// The angular velocity has a NaN or infinite component.
    #[error("the angular velocity is not finite")]
    NonFiniteAngularVelocity,
    /// The inputs are finite but so large that the wrench overflows.
    #[error(
        "the granular wrench overflows (sizes, depths or speeds far outside any physical range)"
    )]
    NonFiniteWrench,
}

/// Like [`evaluate`], but reports a non-finite state or result as an error.
/// [`evaluate`] returns a zero wrench with [`EvalStats::rejected`] set instead.
pub fn try_evaluate(
    medium: &Medium,
    facets: &FacetMesh,
    state: &BodyState,
) -> Result<Evaluation, StateError> {
    let iso = &state.world_from_body;
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if !finite(iso.translation.vector.as_slice()) || !finite(iso.rotation.coords.as_slice()) {
        return Err(StateError::NonFinitePose);
    }
    let origin = Point3::from(iso.translation.vector);
    let mut stats = EvalStats {
        facets: facets.len(),
        ..EvalStats::default()
    };
    let rot_inv = iso.rotation.inverse();
    let u = rot_inv * Vector3::z();
    let h0 = medium.surface() - origin.z;
    // Cull: deepest point of the bounding box is above the surface.
    if h0 + facets.aabb_support(&-u) <= 0.0 {
        stats.culled = true;
        return Ok(Evaluation {
            wrench: Wrench::zero(origin),
            stats,
        });
    }
    if !finite(state.linear_velocity.as_slice()) {
        return Err(StateError::NonFiniteVelocity);
    }
    if !finite(state.angular_velocity.as_slice()) {
        return Err(StateError::NonFiniteAngularVelocity);
    }
    let v = rot_inv * state.linear_velocity;
    let w = rot_inv * state.angular_velocity;
    // The normal law depends on the direction of motion only: divide the twist
    // by a power of two (exact) near its largest component.
    let largest = v.amax().max(w.amax());
    let speed_scale = if largest > 0.0 {
        2f64.powi(largest.log2().floor().clamp(-1000.0, 1000.0) as i32)
    } else {
        1.0
    };
    let (v, w) = (v / speed_scale, w / speed_scale);
    let w_norm = w.norm();
    // Speed scale of the body, independent of the choice of body frame.
    let v_ref = (v + w.cross(&facets.center().coords)).norm() + w_norm * facets.center_radius();
    let frame = Frame {
        u,
        h0,
        v,
        w,
        w_norm,
        tol: NEUTRAL_TOLERANCE * v_ref,
        speed_scale,
    };
    let mut force = Vector3::zeros();
    let mut torque = Vector3::zeros();

    let k = medium.pressure_gradient();
    let friction = if medium.has(Effect::TangentialFriction) {
        medium.params().wall_friction
    } else {
        0.0
    };
    let mut counted = false;
    if medium.has(Effect::QuasiStatic) {
        match medium.law() {
            Law::Normal if friction == 0.0 => {
                let (f, t, used, clipped, submerged, grouped) = normal_law(facets, &frame, k);
                force += f;
                torque += t;
                stats.quasi_static_facets = used;
                stats.clipped_facets += clipped;
                stats.submerged_facets = submerged;
                stats.grouped_facets = grouped;
                counted = true;
            }
            Law::Normal => {
                let mut acc = DepthAccumulator {
                    k,
                    tangential_weight: friction,
                    frame: &frame,
                    force: Vector3::zeros(),
                    torque: Vector3::zeros(),
                    normal: true,
                    tangential_count: 0,
                };
                let (used, clipped) = integrate_region(facets, &frame, frame.tol, &mut acc);
                stats.quasi_static_facets = used;
                stats.clipped_facets += clipped;
                stats.tangential_facets += acc.tangential_count;
                force += acc.force;
                torque += acc.torque;
            }
            Law::Tangential => {
                let mut acc = DepthAccumulator {
                    k,
                    tangential_weight: 1.0,
                    frame: &frame,
                    force: Vector3::zeros(),
                    torque: Vector3::zeros(),
                    normal: false,
                    tangential_count: 0,
                };
                let (used, clipped) = integrate_region(facets, &frame, -frame.tol, &mut acc);
                stats.quasi_static_facets = used;
                stats.clipped_facets += clipped;
                stats.tangential_facets += acc.tangential_count;
                force += acc.force;
                torque += acc.torque;
                if friction > 0.0 {
                    let mut acc = DepthAccumulator {
                        k,
                        tangential_weight: friction,
                        frame: &frame,
                        force: Vector3::zeros(),
                        torque: Vector3::zeros(),
                        normal: false,
                        tangential_count: 0,
                    };
                    let (_, clipped) = integrate_region(facets, &frame, frame.tol, &mut acc);
                    stats.clipped_facets += clipped;
                    stats.tangential_facets += acc.tangential_count;
                    force += acc.force;
                    torque += acc.torque;
                }
            }
        }
    }
    if !counted {
        stats.submerged_facets = count_submerged(facets, &frame);
    }
    if medium.has(Effect::InertialDrag) && medium.drag_density() > 0.0 {
        let c_rho = medium.drag_density() * frame.speed_scale * frame.speed_scale;
        let (f, t, used, clipped) = drag(facets, &frame, c_rho);
        force += f;
        torque += t;
        stats.drag_facets = used;
        stats.clipped_facets += clipped;
    }
    let wrench = Wrench {
        force: iso.rotation * force,
        torque: iso.rotation * torque,
        point: origin,
    };
    if !wrench.is_finite() {
        return Err(StateError::NonFiniteWrench);
    }
    Ok(Evaluation { wrench, stats })
}

/// Facet groups per chunk of the normal law: the chunks' sums are added in
/// order, serial or parallel, so the result never depends on threads.
const CHUNK_GROUPS: usize = 64;

/// Meshes from this many facets are split over rayon's threads (with the
/// `parallel` feature, unless [`set_parallel`]`(false)`).
pub const PARALLEL_MIN_FACETS: usize = 4 * CHUNK_GROUPS * GROUP;

static PARALLEL: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(true);

/// Turns the `parallel` feature's thread pool on or off for the whole
/// process (on by default; results are the same either way, to the bit).
/// Without the feature it does nothing.
pub fn set_parallel(on: bool) {
    PARALLEL.store(on, std::sync::atomic::Ordering::Relaxed);
}

type Partial = (Vector3<f64>, Vector3<f64>, usize, usize, usize, usize);

/// The normal law through the lane kernel. Returns (force, torque about the
/// origin, facets used, facets clipped, facets submerged, facets grouped), body frame.
fn normal_law(facets: &FacetMesh, frame: &Frame, k: f64) -> Partial {
    let groups = facets.hot.groups.len();
    let chunk = |c: usize| {
        let start = c * CHUNK_GROUPS;
        normal_law_groups(facets, frame, k, start..(start + CHUNK_GROUPS).min(groups))
    };
    let chunks = groups.div_ceil(CHUNK_GROUPS);
    let add = |a: Partial, p: Partial| {
        (
            a.0 + p.0,
            a.1 + p.1,
            a.2 + p.2,
            a.3 + p.3,
            a.4 + p.4,
            a.5 + p.5,
        )
    };
    let zero = (Vector3::zeros(), Vector3::zeros(), 0, 0, 0, 0);
    #[cfg(feature = "parallel")]
    if facets.len() >= PARALLEL_MIN_FACETS && PARALLEL.load(std::sync::atomic::Ordering::Relaxed) {
        use rayon::prelude::*;
        // Collected in order and added in order: the serial sum, to the bit.
        let parts: Vec<Partial> = (0..chunks).into_par_iter().map(chunk).collect();
        return parts.into_iter().fold(zero, add);
    }
    (0..chunks).map(chunk).fold(zero, add)
}

/// [`normal_law`] on the facet groups `groups`.
fn normal_law_groups(
    facets: &FacetMesh,
    frame: &Frame,
    k: f64,
    groups: std::ops::Range<usize>,
) -> Partial {
    let mut force = Vector3::zeros();
    let mut torque = Vector3::zeros();
    let mut clipped = 0;
    let mut band_submerged = 0;
    let mut exact_slow = 0;
    let mut poly = [PVtx::default(); 8];
    let lane_frame = LaneFrame {
        u: [frame.u.x, frame.u.y, frame.u.z],
        h0: frame.h0,
        v: [frame.v.x, frame.v.y, frame.v.z],
        w: [frame.w.x, frame.w.y, frame.w.z],
        v_norm: frame.v.norm(),
        w_norm: frame.w_norm,
        thr: frame.tol,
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
            force -= n * (k * m.z);
            torque -= m.zr.cross(&n) * k;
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
            force -= n * (k * m.z);
            torque -= m.zr.cross(&n) * k;
            clipped += 1;
        }
    };
    let sums = normal_law_lanes(facets, &lane_frame, groups, &mut slow);
    force -= sums.force * k;
    torque -= sums.moment * k;
    (
        force,
        torque,
        sums.fast + exact_slow + clipped + sums.clipped,
        clipped + sums.clipped,
        sums.submerged + band_submerged,
        sums.grouped,
    )
}

fn count_submerged(facets: &FacetMesh, frame: &Frame) -> usize {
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

/// Depth moments of a (part of a) facet: `integral z dA` (m^3) and
/// `integral z r dA` (m^4, body frame), plus its area-weighted centroid.
struct DepthMoments {
    /// integral of the depth over the region, m^3
    z: f64,
    /// integral of depth times position, m^4
    zr: Vector3<f64>,
    /// area of the region, m^2
    area: f64,
    /// area times centroid of the region, m^3
    ar: Vector3<f64>,
}

trait RegionSink {
    /// Facet `i` (outward normal `n`) contributes the moments `m` over its submerged leading region.
    fn add(&mut self, n: &Vector3<f64>, m: &DepthMoments);
}

/// Accumulates the quasi-static term (normal or tangential) and tangential friction.
struct DepthAccumulator<'a> {
    k: f64,
    /// Multiplier of the tangential term: 1 for the tangential law, mu_w for friction, 0 for none.
    tangential_weight: f64,
    frame: &'a Frame,
    force: Vector3<f64>,
    torque: Vector3<f64>,
    /// Whether to add the normal term.
    normal: bool,
    tangential_count: usize,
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

/// A vertex of a clipped polygon: position (body frame), depth and normal speed.
#[derive(Clone, Copy, Default)]
struct PVtx {
    p: Vector3<f64>,
    z: f64,
    s: f64,
}

/// Keeps the part of `poly` where `key > thr` (Sutherland-Hodgman on one half-plane).
fn clip(poly: &[PVtx], out: &mut [PVtx; 8], key: fn(&PVtx) -> f64, thr: f64) -> usize {
    let mut m = 0;
    let count = poly.len();
    for i in 0..count {
        let a = poly[i];
        let b = poly[(i + 1) % count];
        let fa = key(&a) - thr;
        let fb = key(&b) - thr;
        if fa > 0.0 {
            out[m] = a;
            m += 1;
        }
        if (fa > 0.0) != (fb > 0.0) {
            // fa != fb here, and the weight lies in [0, 1].
            let t = fa / (fa - fb);
            out[m] = PVtx {
                p: a.p + (b.p - a.p) * t,
                z: a.z + (b.z - a.z) * t,
                s: a.s + (b.s - a.s) * t,
            };
            m += 1;
        }
    }
    m
}

/// The submerged part of facet `i` where the normal speed exceeds `thr`
/// (clipping only against the planes that cut it). Returns the vertex count.
/// Corners of facet `i` with their depths and normal speeds.
fn facet_triangle(facets: &FacetMesh, frame: &Frame, i: usize, n: &Vector3<f64>) -> [PVtx; 3] {
    let translating = frame.w == Vector3::zeros();
    let s0 = n.dot(&frame.v);
    let vertex = |q: &Point3<f64>| PVtx {
        p: q.coords,
        z: frame.depth(&q.coords),
        s: if translating {
            s0
        } else {
            n.dot(&frame.velocity(&q.coords))
        },
    };
    let [a, b, c] = &facets.corners[i];
    [vertex(a), vertex(b), vertex(c)]
}

/// The submerged part of facet `i` where the normal speed exceeds `thr`
/// (clipping only against the planes that cut it). Returns the vertex count.
fn facet_region(
    facets: &FacetMesh,
    frame: &Frame,
    i: usize,
    n: &Vector3<f64>,
    thr: f64,
    out: &mut [PVtx; 8],
) -> usize {
    clip_region(&facet_triangle(facets, frame, i, n), thr, out)
}

/// The part of triangle `tri` below the surface where the normal speed exceeds `thr`.
fn clip_region(tri: &[PVtx; 3], thr: f64, out: &mut [PVtx; 8]) -> usize {
    let mut tmp = [PVtx::default(); 8];
    let mut m;
    if tri.iter().all(|t| t.z > 0.0) {
        tmp[..3].copy_from_slice(tri);
        m = 3;
    } else {
        m = clip(tri, &mut tmp, |t| t.z, 0.0);
    }
    if m < 3 {
        return 0;
    }
    if tmp[..m].iter().all(|t| t.s > thr) {
        out[..m].copy_from_slice(&tmp[..m]);
    } else {
        m = clip(&tmp[..m], out, |t| t.s, thr);
    }
    if m < 3 {
        0
    } else {
        m
    }
}

/// Depth moments of the whole facet `i` (centroid `c`, centroid depth `zc`):
/// `A z_c` and `A z_c c - J u`, exact because the depth is linear over it.
fn whole_facet_moments(
    facets: &FacetMesh,
    frame: &Frame,
    i: usize,
    c: &Vector3<f64>,
    zc: f64,
) -> DepthMoments {
    let h = &facets.hot;
    let u = &frame.u;
    let a = h.area[i];
    let [jxx, jyy, jzz, jxy, jxz, jyz] = h.j[i];
    let ju = Vector3::new(
        jxx * u.x + jxy * u.y + jxz * u.z,
        jxy * u.x + jyy * u.y + jyz * u.z,
        jxz * u.x + jyz * u.y + jzz * u.z,
    );
    DepthMoments {
        z: a * zc,
        zr: c * (a * zc) - ju,
        area: a,
        ar: c * a,
    }
}

/// Depth moments `(integral z dA, integral z r dA)` (m^3, m^4) over the part
/// of a triangle where a linear `key` is positive: corners `p` (m), depths `z`
/// (m) and keys at the corners, area `area` (m^2). With `key = z` it is the
/// submerged part (the free surface cuts it); with the normal speed as the key,
/// the leading part (the leading line cuts it). One corner on the positive side
/// gives a small triangle; two give the whole triangle minus the other tip.
/// `SURFACE` says that the key is the depth (`key == z`), which is then zero
/// where the edges cross.
#[inline]
pub(crate) fn clip_moments<const SURFACE: bool>(
    p: &[Vector3<f64>; 3],
    z: &[f64; 3],
    key: &[f64; 3],
    area: f64,
) -> (f64, Vector3<f64>) {
    const NEXT: [usize; 3] = [1, 2, 0];
    const LAST: [usize; 3] = [2, 0, 1];
    // integral of z and z r over a triangle with corners q, depths zq, area a:
    // a z_c and a/12 (sum z_i q_i + 9 z_c r_c), 9 z_c r_c = (sum z)(sum q).
    let moments = |q: [Vector3<f64>; 3], zq: [f64; 3], a: f64| {
        let z_sum = zq[0] + zq[1] + zq[2];
        let zr = q[0] * zq[0] + q[1] * zq[1] + q[2] * zq[2] + (q[0] + q[1] + q[2]) * z_sum;
        (a * z_sum / 3.0, zr * (a / 12.0))
    };
    // Triangle (a, q_b, q_c), q where the edges from corner k (alone on its
    // side of key = 0) cross it.
    let corner = |k: usize| {
        let (a, b, c) = (k, NEXT[k], LAST[k]);
        let tb = key[a] / (key[a] - key[b]);
        let tc = key[a] / (key[a] - key[c]);
        let (qb, qc) = (p[a] + (p[b] - p[a]) * tb, p[a] + (p[c] - p[a]) * tc);
        if SURFACE {
            // Depths (z_a, 0, 0): A' z_a / 3 and A' z_a / 12 (2 a + q_b + q_c).
            let z_area = area * tb * tc * z[a];
            (z_area / 3.0, (p[a] * 2.0 + qb + qc) * (z_area / 12.0))
        } else {
            let zq = [z[a], z[a] + (z[b] - z[a]) * tb, z[a] + (z[c] - z[a]) * tc];
            moments([p[a], qb, qc], zq, area * tb * tc)
        }
    };
    let inside = [key[0] > 0.0, key[1] > 0.0, key[2] > 0.0];
    match inside {
        [true, true, true] => moments(*p, *z, area),
        [false, false, false] => (0.0, Vector3::zeros()),
        _ => {
            let count = inside.iter().filter(|&&b| b).count();
            // The corner alone on its side.
            let k = (0..3).find(|&k| inside[k] == (count == 1)).unwrap_or(0);
            if count == 1 {
                corner(k)
            } else {
                let (z_int, zr) = moments(*p, *z, area);
                let (tip_z, tip_zr) = corner(k);
                (z_int - tip_z, zr - tip_zr)
            }
        }
    }
}

/// Depth moments of a convex polygon lying in a plane with unit normal `n`.
fn polygon_moments(poly: &[PVtx], n: &Vector3<f64>) -> DepthMoments {
    let mut out = DepthMoments {
        z: 0.0,
        zr: Vector3::zeros(),
        area: 0.0,
        ar: Vector3::zeros(),
    };
    let a = &poly[0];
    for k in 1..poly.len() - 1 {
        let b = &poly[k];
        let c = &poly[k + 1];
        let area = 0.5 * (b.p - a.p).cross(&(c.p - a.p)).dot(n);
        let zc = (a.z + b.z + c.z) / 3.0;
        let rc = (a.p + b.p + c.p) / 3.0;
        out.z += area * zc;
        out.zr += (a.p * a.z + b.p * b.z + c.p * c.z + rc * (9.0 * zc)) * (area / 12.0);
        out.area += area;
        out.ar += rc * area;
    }
    out
}

/// Integrates the depth moments over the submerged part of every facet where
/// `n . v > thr`, feeding them to `sink`. Returns (facets used, facets clipped).
fn integrate_region<S: RegionSink>(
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

/// Degree-3 rule on a triangle (exact for cubics): weights of vertices,
/// edge midpoints and the centroid.
const W_VERTEX: f64 = 1.0 / 20.0;
const W_MIDPOINT: f64 = 2.0 / 15.0;
const W_CENTROID: f64 = 9.0 / 20.0;

/// Inertial drag `-C rho (n . v)^2 n dA` on leading submerged elements.
/// Returns (force, torque about the origin, facets used, facets clipped), body frame.
fn drag(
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
fn cubic_moments(poly: &[PVtx], n: &Vector3<f64>) -> (f64, Vector3<f64>) {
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
