//! `settle`'s bounds are sound (whatever it settles, the facet's corners
//! agree) and tight for a C-leg's strips (what it leaves is what is cut).
use super::*;
use crate::TriMesh;
use nalgebra::{Rotation3, Vector3};
use proptest::prelude::*;

/// What the exact corner tests say of facet `i`: (all corners submerged,
/// all above, all leading, all trailing). Corners within `slack` (m, m/s)
/// of a boundary count for both sides: the lanes form depth and speed from
/// the centroid, the corners from themselves, so the two roundings differ
/// by a few ulp of the body's size and speed.
fn corners_say(facets: &FacetMesh, f: &LaneFrame, i: usize, slack: f64) -> [bool; 4] {
    let n = facets.normal(i);
    let (u, v, w) = (Vector3::from(f.u), Vector3::from(f.v), Vector3::from(f.w));
    let z = facets.corners[i].map(|q| f.h0 - u.dot(&q.coords));
    let s = facets.corners[i].map(|q| n.dot(&(v + w.cross(&q.coords))) - f.thr);
    [
        z.iter().all(|&z| z >= -slack),
        z.iter().all(|&z| z <= slack),
        s.iter().all(|&s| s > -slack),
        s.iter().all(|&s| s <= slack),
    ]
}

/// Runs the lanes' radius test and then `settle` on every pack; returns,
/// per facet, (left by the radius test, left by settle, settled as wholly
/// submerged and leading, counted as newly submerged).
fn classify<const FUSED: bool>(facets: &FacetMesh, f: &LaneFrame) -> Vec<(bool, bool, bool, bool)> {
    let mut out = Vec::new();
    for p in &facets.hot.packs {
        let mut zc = [0.0; PACK];
        let mut ahead = [0.0; PACK];
        let mut ls = [false; PACK];
        let mut one = [0.0; PACK];
        for j in 0..PACK {
            let c = Vector3::new(p.c[0][j], p.c[1][j], p.c[2][j]);
            let n = Vector3::new(p.n[0][j], p.n[1][j], p.n[2][j]);
            zc[j] = f.h0 - Vector3::from(f.u).dot(&c);
            ahead[j] = n.dot(&(Vector3::from(f.v) + Vector3::from(f.w).cross(&c))) - f.thr;
            let (r, spread) = (p.radius[j], f.w_norm * p.radius[j]);
            let full = zc[j] - r >= 0.0;
            let emerged = zc[j] + r <= 0.0;
            let (lead, trail) = (ahead[j] - spread > 0.0, ahead[j] + spread <= 0.0);
            ls[j] = !(emerged | (full & (lead | trail)));
        }
        let before = ls;
        let mut sub = [0.0; PACK];
        settle::<FUSED>(p, f, &zc, &ahead, (&mut ls, &mut one, &mut sub));
        for j in 0..PACK {
            out.push((before[j], ls[j], one[j] != 0.0, sub[j] != 0.0));
        }
    }
    out.truncate(facets.len());
    out
}

/// The lane loop's inputs for a body turned by `world_from_body`, the surface
/// `h0` (m) above its origin, moving at `v` (m/s) and `w` (rad/s, world frame).
pub(crate) fn frame(
    world_from_body: Rotation3<f64>,
    h0: f64,
    v: Vector3<f64>,
    w: Vector3<f64>,
) -> LaneFrame {
    // Body-frame surface normal and velocities, as the evaluation forms them.
    let body_from_world = world_from_body.inverse();
    let (u, v, w) = (
        body_from_world * Vector3::z(),
        body_from_world * v,
        body_from_world * w,
    );
    LaneFrame {
        u: u.into(),
        h0,
        v: v.into(),
        w: w.into(),
        v_norm: v.norm(),
        w_norm: w.norm(),
        thr: 1e-9,
        group_sums: false,
        rft: crate::rft::RftCoefficients::GENERIC,
        rft_mode: crate::rft::RftMode::General,
    }
}

/// A C-leg's shape: a 100-sided prism, r = 8 cm, 5 cm wide (its axis z).
fn strip_ring() -> FacetMesh {
    FacetMesh::new(TriMesh::prism(100, 0.08, 0.05).expect("prism")).expect("mesh")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Whatever settle decides, every corner of the facet agrees.
    #[test]
    fn settled_facets_agree_with_their_corners(
        shape in 0usize..3,
        rpy in prop::array::uniform3(-3.2f64..3.2),
        h0 in -0.1f64..0.1,
        v in prop::array::uniform3(-1.0f64..1.0),
        w in prop::array::uniform3(-10.0f64..10.0),
    ) {
        let facets = match shape {
            0 => strip_ring(),
            1 => FacetMesh::new(TriMesh::sphere(0.05, 0.02).expect("sphere")).expect("mesh"),
            _ => FacetMesh::new(TriMesh::cuboid(Vector3::new(0.1, 0.02, 0.05), 0.01).expect("cuboid"))
                .expect("mesh"),
        };
        let f = frame(
            Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
            h0,
            Vector3::from(v),
            Vector3::from(w),
        );
        // A few ulp of 0.1 m and of 10 rad/s x 0.1 m (see corners_say).
        let slack = 1e-14;
        prop_assert_eq!(agree::<false>(&facets, &f, slack), None);
        prop_assert_eq!(agree::<true>(&facets, &f, slack), None);
    }
}

/// The first facet that `settle` (its `FUSED` variant) settles against its
/// corners' word, if any.
fn agree<const FUSED: bool>(facets: &FacetMesh, f: &LaneFrame, slack: f64) -> Option<String> {
    for (i, &(radius_left, left, lead, newly_sub)) in
        classify::<FUSED>(facets, f).iter().enumerate()
    {
        let [sub, above, leading, trailing] = corners_say(facets, f, i, slack);
        // Corners within `slack` of a boundary allow either side; a facet
        // plainly submerged and leading must be summed.
        let wrong = if radius_left && !left {
            !(above || (sub && (leading || trailing)))
                || (lead && !(sub && leading))
                || (!lead && sub && leading && !above && !trailing)
                || (newly_sub && !sub)
        } else {
            lead || newly_sub
        };
        if wrong {
            return Some(format!(
                "facet {i}: settle {lead} {newly_sub}, corners {sub} {above} {leading} {trailing}"
            ));
        }
    }
    None
}

/// Facets lying all but flat at the surface: a cap of the strip ring (thin
/// fan triangles) and a cuboid's face, tilted by 0 to 1e-6 rad, their plane
/// within a nanometre of the surface. The in-plane part of the surface's up
/// and the second-moment form both vanish there; settle's bounds must still
/// hold (they once missed by 1e-9 m, from `1 - (u . n)^2`).
#[test]
fn flat_facets_at_the_surface_agree_with_their_corners() {
    let ring = strip_ring();
    let cuboid =
        FacetMesh::new(TriMesh::cuboid(Vector3::new(0.1, 0.02, 0.05), 0.01).expect("cuboid"))
            .expect("mesh");
    // The ring's cap at z = -0.025 and the cuboid's bottom face at z = -0.025.
    for facets in [&ring, &cuboid] {
        for tilt in [0.0, 1e-12, 1e-10, 1e-8, 1e-6] {
            for offset in [-1e-9, -1e-12, 0.0, 1e-12, 1e-9] {
                let rotation = Rotation3::from_euler_angles(tilt, 0.5 * tilt, 0.0);
                let u = rotation.inverse() * Vector3::z();
                // The plane's depth `offset` (m) at the face's centre.
                let h0 = u.dot(&Vector3::new(0.0, 0.0, -0.025)) + offset;
                let f = frame(
                    rotation,
                    h0,
                    Vector3::new(0.0, 0.0, -0.1),
                    Vector3::new(0.3, 0.0, 0.0),
                );
                // A few ulp of the bodies' 5 cm (see corners_say).
                for found in [
                    agree::<false>(facets, &f, 1e-16),
                    agree::<true>(facets, &f, 1e-16),
                ] {
                    assert_eq!(found, None, "tilt {tilt}, offset {offset}");
                }
            }
        }
    }
}

/// The hexapod's case: a C-leg turning about its hip (its axis horizontal)
/// half in the sand while the robot moves forward. Its side strips are 5 cm
/// long and 5 mm wide, so their bounding spheres straddle the surface and the
/// leading line far more often than the strips are cut; settle leaves little
/// more than the facets whose corners really straddle one of them.
#[test]
fn turning_strips_leave_little_more_than_the_cut_ones() {
    let facets = strip_ring();
    // Axis along y, turning at 2 pi rad/s about it, moving at 0.25 m/s.
    let f = frame(
        Rotation3::from_euler_angles(std::f64::consts::FRAC_PI_2, 0.0, 0.0),
        0.03,
        Vector3::new(0.25, 0.0, -0.05),
        Vector3::new(0.0, std::f64::consts::TAU, 0.0),
    );
    let classes = classify::<false>(&facets, &f);
    let radius_left = classes.iter().filter(|c| c.0).count();
    let left = classes.iter().filter(|c| c.1).count();
    let is_cut = |i: usize| {
        let [sub, above, leading, trailing] = corners_say(&facets, &f, i, 0.0);
        !(above || (sub && (leading || trailing)))
    };
    let cut = (0..facets.len()).filter(|&i| is_cut(i)).count();
    for (i, c) in classes.iter().enumerate() {
        assert!(c.1 || !is_cut(i), "facet {i} is cut but was settled");
    }
    // Measured: 324 left by the radius test, 98 by settle, 84 cut, of 400.
    // The case is a leg half in the sand: fewer than 50 cut facets would
    // mean the frame no longer puts it there.
    assert!(cut > 50, "the case cuts {cut} facets");
    // The bound sums the three corners' squares where the largest alone
    // decides: for a strip's triangle the other two add up to a fifth more.
    assert!(4 * left <= 5 * cut, "settle leaves {left} for {cut} cut");
    // What settle is for: the spheres leave 3.9 times the cut facets here.
    assert!(
        radius_left >= 3 * cut,
        "the radius test alone leaves {radius_left}"
    );
}

/// Which facets `settle` is tried on: a C-leg's strips are thin, a cube's
/// right-isosceles halves of squares are not (their smallest in-plane
/// spread is 0.6 of the radius squared, the threshold 0.5).
#[test]
fn thin_facets_are_the_strips() {
    let thin = |facets: &FacetMesh| {
        let bits: u32 = facets.hot.pack_thin.iter().map(|b| b.count_ones()).sum();
        bits as usize
    };
    let ring = strip_ring();
    // The 200 side strips (two triangles per segment of 100), and the caps'
    // fan triangles (2 x 100, thin too: 3.6 degrees wide).
    assert_eq!(thin(&ring), ring.len(), "{} of {}", thin(&ring), ring.len());
    let cube = FacetMesh::new(TriMesh::cuboid(Vector3::new(0.1, 0.1, 0.1), 0.01).expect("cube"))
        .expect("mesh");
    assert_eq!(thin(&cube), 0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// In the lane loop, settle changes where a facet is summed, never what:
    /// the wrench and every counter equal those with no facet marked thin.
    #[test]
    fn the_lane_loop_gives_the_same_wrench_with_and_without_settle(
        rpy in prop::array::uniform3(-3.2f64..3.2),
        depth in -0.1f64..0.1,
        v in prop::array::uniform3(-1.0f64..1.0),
        w in prop::array::uniform3(-10.0f64..10.0),
    ) {
        let facets = strip_ring();
        let mut plain = facets.clone();
        plain.hot.pack_thin.iter_mut().for_each(|b| *b = 0);
        let state = crate::BodyState {
            world_from_body: nalgebra::Isometry3::new(Vector3::new(0.0, 0.0, depth), Vector3::from(rpy)),
            linear_velocity: Vector3::from(v),
            angular_velocity: Vector3::from(w),
        };
        let medium = crate::Medium::default();
        let (with, without) = (crate::evaluate(&medium, &facets, &state), crate::evaluate(&medium, &plain, &state));
        prop_assert_eq!(with.stats, without.stats);
        // The same facets summed, some in the lanes (fused multiply-adds)
        // instead of recheck: rounding, 1e-12 of the largest term.
        let scale = 1e-12 * (1.0 + with.wrench.force.norm());
        prop_assert!((with.wrench.force - without.wrench.force).norm() <= scale);
        prop_assert!((with.wrench.torque - without.wrench.torque).norm() <= scale);
    }
}
