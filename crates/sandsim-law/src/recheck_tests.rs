//! [`examine`], eight facets at once, finds for every facet what the
//! one-at-a-time corner test and `clip_moments` find, to the bit.
use super::*;
use crate::clip::clip_moments;
use crate::TriMesh;
use nalgebra::{Rotation3, Vector3};
use proptest::prelude::*;

/// The one-at-a-time test the lane loop used before: kind, not counted as
/// submerged by the radius test, `integral z dA`, `integral z r dA`.
fn one_at_a_time(
    facets: &FacetMesh,
    f: &LaneFrame,
    p: &Pack,
    i: usize,
    j: usize,
) -> (u8, bool, f64, [f64; 3]) {
    let [ux, uy, uz] = f.u;
    let [vx, vy, vz] = f.v;
    let [wx, wy, wz] = f.w;
    let (nx, ny, nz) = (p.n[0][j], p.n[1][j], p.n[2][j]);
    let [a, b, c] = &facets.corners[i];
    let corners = [a.coords, b.coords, c.coords];
    let depth = |q: &Vector3<f64>| f.h0 - (ux * q.x + uy * q.y + uz * q.z);
    let z = [depth(&corners[0]), depth(&corners[1]), depth(&corners[2])];
    if z[0] <= 0.0 && z[1] <= 0.0 && z[2] <= 0.0 {
        return (ABOVE, false, 0.0, [0.0; 3]);
    }
    let ahead = |q: &Vector3<f64>| {
        nx * (vx + wy * q.z - wz * q.y)
            + ny * (vy + wz * q.x - wx * q.z)
            + nz * (vz + wx * q.y - wy * q.x)
            - f.thr
    };
    let s = [ahead(&corners[0]), ahead(&corners[1]), ahead(&corners[2])];
    let leading = s[0] > 0.0 && s[1] > 0.0 && s[2] > 0.0;
    let trailing = s[0] <= 0.0 && s[1] <= 0.0 && s[2] <= 0.0;
    let submerged = z[0] >= 0.0 && z[1] >= 0.0 && z[2] >= 0.0;
    if !(leading || trailing || submerged) {
        return (SLOW, false, 0.0, [0.0; 3]);
    }
    let zc = f.h0 - (ux * p.c[0][j] + uy * p.c[1][j] + uz * p.c[2][j]);
    let band = zc - p.radius[j] < 0.0;
    if trailing {
        return (TRAILING, band, 0.0, [0.0; 3]);
    }
    if !(leading && submerged) {
        let (z_int, zr) = if leading {
            clip_moments::<true>(&corners, &z, &z, p.area[j])
        } else {
            clip_moments::<false>(&corners, &z, &s, p.area[j])
        };
        let kind = if leading { SURFACE_CUT } else { LINE_CUT };
        return (kind, band, z_int, zr.into());
    }
    let wgt = p.area[j] * zc;
    let c = Vector3::new(p.c[0][j], p.c[1][j], p.c[2][j]);
    let [jxx, jyy, jzz, jxy, jxz, jyz] = std::array::from_fn(|k| p.j[k][j]);
    let ju = Vector3::new(
        jxx * ux + jxy * uy + jxz * uz,
        jxy * ux + jyy * uy + jyz * uz,
        jxz * ux + jyz * uy + jzz * uz,
    );
    (WHOLE, band, wgt, (c * wgt - ju).into())
}

fn frame(world_from_body: Rotation3<f64>, h0: f64, v: Vector3<f64>, w: Vector3<f64>) -> LaneFrame {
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

/// Every facet of `facets`, eight at a time (the last pack partly full),
/// against the one-at-a-time test; returns how many facets of each kind.
fn compare(facets: &FacetMesh, f: &LaneFrame) -> [usize; 6] {
    let packs = &facets.hot.packs;
    let mut kinds = [0; 6];
    let indices: Vec<usize> = (0..packs.len() * PACK)
        .filter(|&i| packs[i / PACK].area[i % PACK] > 0.0)
        .collect();
    for chunk in indices.chunks(PACK - 1) {
        let mut pending = Pending::default();
        for &i in chunk {
            pending.push(i, i / PACK, i % PACK);
        }
        let found = examine(facets, f, packs, &pending);
        for (k, &i) in chunk.iter().enumerate() {
            let (kind, band, z, zr) = one_at_a_time(facets, f, &packs[i / PACK], i, i % PACK);
            assert_eq!(found.kind[k], kind, "facet {i}");
            kinds[kind as usize] += 1;
            if kind <= SLOW {
                continue;
            }
            assert_eq!(found.band[k], band, "facet {i}");
            if kind == TRAILING {
                continue;
            }
            assert_eq!(
                found.z[k].to_bits(),
                z.to_bits(),
                "facet {i}: {} {z}",
                found.z[k]
            );
            for a in 0..3 {
                assert_eq!(
                    found.zr[a][k].to_bits(),
                    zr[a].to_bits(),
                    "facet {i}, axis {a}"
                );
            }
            let p = &packs[i / PACK];
            let n = [p.n[0][i % PACK], p.n[1][i % PACK], p.n[2][i % PACK]];
            let moment = Vector3::from(zr).cross(&Vector3::from(n));
            for a in 0..3 {
                assert_eq!(
                    found.moment[a][k].to_bits(),
                    moment[a].to_bits(),
                    "facet {i}"
                );
            }
        }
    }
    kinds
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A sphere and a C-leg's prism at random poses, depths and twists:
    /// every facet, whatever it is cut by, as before.
    #[test]
    fn every_facet_as_the_one_at_a_time_test(
        axis in prop::array::uniform3(-1.0f64..1.0),
        angle in 0.0f64..3.2,
        h0 in -0.06f64..0.06,
        v in prop::array::uniform3(-0.2f64..0.2),
        w in prop::array::uniform3(-4.0f64..4.0),
    ) {
        let rotation = Rotation3::new(Vector3::from(axis).normalize() * angle);
        let f = frame(rotation, h0, Vector3::from(v), Vector3::from(w));
        for mesh in [
            TriMesh::sphere(0.05, 0.01).expect("sphere"),
            TriMesh::prism(100, 0.08, 0.05).expect("prism"),
        ] {
            compare(&FacetMesh::new(mesh).expect("mesh"), &f);
        }
    }
}

/// The cases the comparison meets: a half-submerged turning sphere has
/// facets of every kind, so none of the branches goes untested.
#[test]
fn a_turning_sphere_has_every_kind() {
    let f = frame(
        Rotation3::new(Vector3::new(0.3, 0.2, 0.0)),
        0.0013,
        Vector3::new(0.05, 0.0, -0.1),
        Vector3::new(0.0, 2.0, 1.0),
    );
    let kinds = compare(
        &FacetMesh::new(TriMesh::sphere(0.05, 0.004).expect("sphere")).expect("mesh"),
        &f,
    );
    assert!(kinds.iter().all(|&k| k > 0), "{kinds:?}");
}
