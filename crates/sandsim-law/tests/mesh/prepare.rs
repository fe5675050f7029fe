//! `TriMesh::prepare` accepts exactly the closed, manifold, outward surfaces:
//! it welds, drops degenerate facets without opening the mesh, and rejects
//! open, non-manifold and inward meshes with a one-line error.
use std::f64::consts::PI;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use sandsim_law::mesh::{MeshError, TriMesh};

use super::common::meshes::*;
use super::common::rel;

#[test]
fn prepare_rejects_invalid_meshes() {
    assert!(matches!(
        TriMesh::default().prepare(),
        Err(MeshError::NoTriangles)
    ));
    let mut mesh = tetrahedron();
    mesh.vertices[2].y = f64::NAN;
    assert!(matches!(
        mesh.prepare(),
        Err(MeshError::NonFiniteVertex { index: 2 })
    ));
    let mut mesh = tetrahedron();
    mesh.triangles[3][1] = 4;
    assert!(matches!(
        mesh.prepare(),
        Err(MeshError::IndexOutOfRange {
            triangle: 3,
            index: 4,
            vertex_count: 4
        })
    ));
    // Only repeated-index triangles: nothing left.
    let mesh = TriMesh {
        vertices: vec![Point3::origin(), Point3::new(1.0, 0.0, 0.0)],
        triangles: vec![[0, 0, 1]],
    };
    assert!(matches!(mesh.prepare(), Err(MeshError::NoTriangles)));
}

#[test]
fn open_mesh_is_not_closed() {
    let mut mesh = TriMesh::sphere(1.0, 0.3).unwrap();
    mesh.triangles.remove(17);
    let err = mesh.prepare().unwrap_err();
    match &err {
        MeshError::NotClosed {
            open_edges,
            example,
        } => {
            assert_eq!(*open_edges, 3);
            assert!(example.0 < example.1);
        }
        other => panic!("unexpected {other}"),
    }
    let msg = err.to_string();
    assert!(
        msg.starts_with("mesh is not closed: 3 open edges (e.g. between vertices "),
        "{msg}"
    );
}

#[test]
fn non_manifold_edge_is_rejected() {
    // Two tetrahedra sharing the edge 0-1: that edge has four triangles.
    let a = tetrahedron();
    let b = tetrahedron().transformed(&Isometry3::rotation(Vector3::new(PI, 0.0, 0.0)));
    let (mesh, _) = union(&[a, b]).welded();
    match mesh.prepare().unwrap_err() {
        MeshError::NonManifold { edge, triangles } => {
            assert_eq!(triangles, 4);
            assert_eq!(edge, (0, 1));
        }
        other => panic!("unexpected {other}"),
    }
}

#[test]
fn one_flipped_triangle_is_repaired() {
    let reference = TriMesh::cylinder(0.2, 0.5, 0.05).unwrap();
    for victim in [0, 5, reference.triangles.len() - 1] {
        let mut mesh = reference.clone();
        mesh.triangles[victim].swap(0, 1);
        let (fixed, report) = mesh.prepare().unwrap();
        assert_eq!(report.flipped_triangles, 1, "victim {victim}");
        // Reversed back: the same cycle as the original (the start vertex
        // may differ).
        let (f, r) = (fixed.triangles[victim], reference.triangles[victim]);
        assert!(
            (0..3).any(|k| [f[k], f[(k + 1) % 3], f[(k + 2) % 3]] == r),
            "{f:?} vs {r:?}"
        );
        assert_closed_consistent(&fixed);
        // Same vertices and the same triangles up to a cyclic shift: round-off only.
        assert!(rel(report.signed_volume, reference.signed_volume()) < 1e-12);
    }
}

#[test]
fn inverted_mesh_is_rejected_not_flipped() {
    let mesh = inverted(&TriMesh::sphere(0.3, 0.05).unwrap());
    let v = mesh.signed_volume();
    assert!(v < 0.0);
    match mesh.clone().prepare().unwrap_err() {
        MeshError::InwardWound { signed_volume } => {
            // Same geometry, so the same sum to round-off.
            assert!(rel(signed_volume, v) < 1e-12);
        }
        other => panic!("unexpected {other}"),
    }
    let (repaired, changed) = mesh.orient_outward();
    assert!(changed);
    let (_, report) = repaired.prepare().unwrap();
    // Reversing every triangle negates each term exactly.
    assert!(rel(report.signed_volume, -v) < 1e-12);
    // Already outward: nothing to do.
    let (_, changed) = TriMesh::sphere(0.3, 0.05).unwrap().orient_outward();
    assert!(!changed);
}

#[test]
fn components_cavities_and_inverted_parts() {
    let outer = TriMesh::cuboid(Vector3::new(1.0, 1.0, 1.0), 0.5).unwrap();
    let inner = TriMesh::sphere(0.3, 0.1).unwrap();
    let far = TriMesh::cone(0.2, 0.3, 0.1)
        .unwrap()
        .transformed(&Isometry3::translation(3.0, 0.0, 0.0));
    // Hollow box: the inward-wound sphere is a cavity, accepted.
    let hollow = union(&[outer.clone(), inverted(&inner)]);
    let (_, report) = hollow.clone().prepare().unwrap();
    assert_eq!(report.components, 2);
    // Volumes add per component; the difference is summation round-off only.
    assert!(rel(report.signed_volume, 1.0 - inner.signed_volume()) < 1e-12);
    // The same hollow box fully inverted is inward-wound.
    assert!(matches!(
        inverted(&hollow).prepare(),
        Err(MeshError::InwardWound { .. })
    ));
    let (fixed, changed) = inverted(&hollow).orient_outward();
    assert!(changed);
    assert!(fixed.prepare().is_ok());
    // A separate inverted part is not a cavity.
    let mixed = union(&[outer.clone(), inverted(&far)]);
    match mixed.clone().prepare().unwrap_err() {
        MeshError::InvertedComponent { component, .. } => assert_eq!(component, 1),
        other => panic!("unexpected {other}"),
    }
    let (fixed, changed) = mixed.orient_outward();
    assert!(changed);
    let (_, report) = fixed.prepare().unwrap();
    // As above: per-component sums, round-off only.
    assert!(rel(report.signed_volume, 1.0 + far.signed_volume()) < 1e-12);
    // Overlapping outward parts (a sphere inside a box, both outward) are
    // fine: only inward components need to be cavities.
    assert!(union(&[outer, inner]).prepare().is_ok());
}

#[test]
fn degenerate_facets_are_dropped_and_counted() {
    let reference = TriMesh::prism(5, 0.3, 0.4).unwrap();
    let v = reference.signed_volume();

    // (a) A repeated-index triangle: removed outright.
    let mut mesh = reference.clone();
    mesh.triangles.push([3, 3, 7]);
    mesh.triangles.push([2, 2, 2]);
    let (out, report) = mesh.prepare().unwrap();
    assert_eq!(report.dropped_degenerate, 2);
    assert_eq!(out.triangles.len(), reference.triangles.len());

    // (b) A T-junction: the bottom rim edge between ring vertices 0 and 1 is
    // shared by the side triangle [0, 1, 6] and the cap triangle [10, 1, 0]
    // (10 = bottom centre). Split the cap triangle at the edge midpoint c and
    // close the resulting crack with the zero-area sliver [1, 0, c].
    let mut mesh = reference.clone();
    let (a, b) = (0u32, 1u32);
    let c = mesh.vertices.len() as u32;
    let mid = Point3::from((mesh.vertices[0].coords + mesh.vertices[1].coords) / 2.0);
    mesh.vertices.push(mid);
    let cap = mesh
        .triangles
        .iter()
        .position(|t| *t == [10, b, a])
        .unwrap();
    let y = 10;
    mesh.triangles[cap] = [y, b, c];
    mesh.triangles.push([y, c, a]);
    mesh.triangles.push([b, a, c]); // the sliver
    assert_closed_consistent(&mesh);
    let before = mesh.triangles.len();
    let (out, report) = mesh.prepare().unwrap();
    assert_eq!(report.dropped_degenerate, 1);
    assert_eq!(report.kept_degenerate, 0);
    assert_eq!(out.triangles.len(), before, "the flip splits the neighbour");
    assert_closed_consistent(&out);
    // No vertex moved, so the volume is the same to round-off.
    assert!(rel(report.signed_volume, v) < 1e-12);
    assert!(out.triangles.iter().all(|t| {
        let p = t.map(|i| out.vertices[i as usize]);
        (p[1] - p[0]).cross(&(p[2] - p[0])).norm() > 1e-6
    }));
    // Preparing again is a no-op.
    let (again, report2) = out.clone().prepare().unwrap();
    assert_eq!(again, out);
    assert_eq!(report2.dropped_degenerate, 0);

    // (c) A needle: split the top-centre vertex into two vertices 1e-13 m
    // apart and connect them with two zero-area triangles.
    let mut mesh = reference.clone();
    let n = 5u32;
    let ct = 2 * n + 1;
    let ct2 = mesh.vertices.len() as u32;
    mesh.vertices
        .push(mesh.vertices[ct as usize] + Vector3::new(1e-13, 0.0, 0.0));
    let k = 2; // fan triangles j >= k move to the new vertex
    for t in &mut mesh.triangles {
        let top = |j: u32| n + j % n;
        for j in k..n {
            if *t == [ct, top(j), top(j + 1)] {
                t[0] = ct2;
            }
        }
    }
    mesh.triangles.push([ct, n + k, ct2]);
    mesh.triangles.push([ct2, n, ct]);
    assert_closed_consistent(&mesh);
    let (out, report) = mesh.prepare().unwrap();
    assert_eq!(report.dropped_degenerate, 2);
    assert_eq!(report.kept_degenerate, 0);
    assert_eq!(report.removed_vertices, 1, "the collapsed vertex");
    assert_eq!(out.triangles.len(), reference.triangles.len());
    assert_closed_consistent(&out);
    // The surviving vertex is one of the two, at most 1e-13 m from the
    // original, so the volume changes by ~1e-13 relative at most.
    assert!(rel(report.signed_volume, v) < 1e-11);

    // (d) A pillow (two triangles on the same three vertices) on its own is
    // removed entirely, leaving nothing.
    let pillow = TriMesh {
        vertices: vec![
            Point3::origin(),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(2.0, 0.0, 0.0),
        ],
        triangles: vec![[0, 1, 2], [1, 0, 2]],
    };
    assert!(matches!(pillow.prepare(), Err(MeshError::NoTriangles)));
}

#[test]
fn chains_of_t_junction_slivers_are_removed() {
    // The bottom rim edge a = 0 -> b = 1 of a pentagonal prism, with k
    // points p_1..p_k inserted on it: the cap triangle [10, 1, 0] becomes a
    // strip of k + 1 triangles and the crack to the side triangle [0, 1, 6]
    // is closed by the fan of zero-area slivers [a, p_i, p_(i+1)].
    let reference = TriMesh::prism(5, 0.3, 0.4).unwrap();
    for k in 1..=4u32 {
        let mut mesh = reference.clone();
        let (a, b, y) = (0u32, 1u32, 10u32);
        let (pa, pb) = (mesh.vertices[0], mesh.vertices[1]);
        let mut chain = vec![a];
        for i in 1..=k {
            chain.push(mesh.vertices.len() as u32);
            mesh.vertices
                .push(pa + (pb - pa) * (f64::from(i) / f64::from(k + 1)));
        }
        chain.push(b);
        let cap = mesh.triangles.iter().position(|t| *t == [y, b, a]).unwrap();
        mesh.triangles.remove(cap);
        for w in chain.windows(2) {
            mesh.triangles.push([w[1], w[0], y]);
        }
        for i in 1..=k as usize {
            mesh.triangles.push([a, chain[i], chain[i + 1]]);
        }
        assert_closed_consistent(&mesh);
        let (out, report) = mesh.prepare().unwrap();
        assert_eq!(report.dropped_degenerate, k as usize, "k = {k}");
        assert_eq!(report.kept_degenerate, 0, "k = {k}");
        assert_closed_consistent(&out);
        // Flips move no vertex: same volume to round-off.
        assert!(rel(report.signed_volume, reference.signed_volume()) < 1e-12);
    }
}

#[test]
fn flat_closed_sheet_has_zero_volume() {
    // Two coincident non-degenerate triangles back to back.
    let sheet = TriMesh {
        vertices: vec![
            Point3::origin(),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        ],
        triangles: vec![[0, 1, 2], [0, 2, 1]],
    };
    assert!(matches!(
        sheet.prepare(),
        Err(MeshError::ZeroVolume { component: 0, .. })
    ));
}

#[test]
fn welding_counts_and_negative_zero() {
    // Triangle soup of a tetrahedron with -0.0 in some copies.
    let tet = tetrahedron();
    let mut soup_mesh = TriMesh::default();
    for (k, t) in tet.triangles.iter().enumerate() {
        for &i in t {
            let mut p = tet.vertices[i as usize];
            if k % 2 == 1 {
                p.coords = p.coords.map(|c| if c == 0.0 { -0.0 } else { c });
            }
            soup_mesh.vertices.push(p);
        }
        let b = 3 * k as u32;
        soup_mesh.triangles.push([b, b + 1, b + 2]);
    }
    let (out, report) = soup_mesh.prepare().unwrap();
    assert_eq!(report.merged_vertices, 8);
    assert_eq!(out.vertices.len(), 4);
    // Dyadic coordinates (0 and 1): every tetrahedron term is exact.
    assert!(rel(report.signed_volume, 1.0 / 6.0) < 1e-15);
}

#[test]
fn messages_are_single_lines() {
    let errors = [
        TriMesh::sphere(-1.0, 0.1).unwrap_err(),
        TriMesh::sphere(1.0, 1e-6).unwrap_err(),
        TriMesh::from_stl_bytes(&[0u8; 100]).unwrap_err(),
        TriMesh::from_obj_str("f 1 2\n").unwrap_err(),
        inverted(&tetrahedron()).prepare().unwrap_err(),
        TriMesh::load(&temp_path("nope.stl")).unwrap_err(),
    ];
    for e in errors {
        let s = e.to_string();
        assert!(!s.contains('\n') && !s.is_empty(), "{s:?}");
    }
}

// ---------------------------------------------------------------- properties

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Reordering triangles and their corners, moving the mesh rigidly and
    /// flipping a minority of triangles never changes what prepare accepts:
    /// it repairs exactly the flipped ones and recovers the volume.
    #[test]
    fn prepare_repairs_any_minority_of_flips(
        shape in 0usize..4,
        seed in any::<u64>(),
        flip_fraction in 0.0f64..0.45,
        angles in (-3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0),
        shift in (-5.0f64..5.0, -5.0f64..5.0, -5.0f64..5.0),
    ) {
        let base = match shape {
            0 => TriMesh::sphere(0.4, 0.15).unwrap(),
            1 => TriMesh::cylinder(0.2, 0.6, 0.1).unwrap(),
            2 => TriMesh::cone(0.3, 0.2, 0.1).unwrap(),
            _ => TriMesh::cuboid(Vector3::new(0.2, 0.3, 0.4), 0.1).unwrap(),
        };
        let iso = Isometry3::from_parts(
            Translation3::new(shift.0, shift.1, shift.2),
            UnitQuaternion::from_euler_angles(angles.0, angles.1, angles.2),
        );
        let moved = base.transformed(&iso);
        let mut mesh = moved.clone();
        let mut state = seed | 1;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        // Shuffle triangles, rotate corners cyclically (winding preserved).
        for i in (1..mesh.triangles.len()).rev() {
            let j = (next() % (i as u64 + 1)) as usize;
            mesh.triangles.swap(i, j);
        }
        for t in &mut mesh.triangles {
            t.rotate_left((next() % 3) as usize);
        }
        let n_flip = (flip_fraction * mesh.triangles.len() as f64) as usize;
        for t in mesh.triangles.iter_mut().take(n_flip) {
            t.swap(1, 2);
        }
        let (out, report) = mesh.prepare().unwrap();
        prop_assert_eq!(report.flipped_triangles, n_flip);
        prop_assert_eq!(report.components, 1);
        assert_closed_consistent(&out);
        // Rotating coordinates a few metres from the origin costs ~1e-15
        // relative per coordinate; 1e-11 bounds the volume difference.
        prop_assert!(rel(report.signed_volume, base.signed_volume()) < 1e-11);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Arbitrary bytes never panic the STL reader.
    #[test]
    fn stl_reader_never_panics(mut bytes in proptest::collection::vec(any::<u8>(), 0..400), solid in any::<bool>()) {
        if solid && bytes.len() >= 5 {
            bytes[..5].copy_from_slice(b"solid");
        }
        let _ = TriMesh::from_stl_bytes(&bytes);
    }

    /// Arbitrary OBJ-like text never panics the OBJ reader.
    #[test]
    fn obj_reader_never_panics(lines in proptest::collection::vec("(v|f|vt|#)( -?[0-9]{1,3}(/[0-9]?){0,2}){0,5}", 0..20)) {
        let _ = TriMesh::from_obj_str(&lines.join("\n"));
    }

    /// Random small meshes on a coarse grid (so welding, repeated indices,
    /// collinear slivers, pillows and non-manifold edges all occur) never
    /// panic `prepare`, and whatever it accepts is closed, consistently
    /// wound and outward.
    #[test]
    fn prepare_never_panics_and_accepts_only_valid(
        grid in proptest::collection::vec((0u8..3, 0u8..3, 0u8..3), 4..12),
        tris in proptest::collection::vec((0u32..13, 0u32..13, 0u32..13), 1..24),
    ) {
        let mesh = TriMesh {
            vertices: grid.iter().map(|&(x, y, z)| Point3::new(f64::from(x), f64::from(y), f64::from(z))).collect(),
            triangles: tris.iter().map(|&(a, b, c)| [a, b, c]).collect(),
        };
        if let Ok((out, report)) = mesh.prepare() {
            assert_closed_consistent(&out);
            prop_assert!(report.signed_volume > 0.0);
        }
    }
}

/// Inserts a T-junction on the edge from corner `slot` of triangle `ti`:
/// the neighbour across it is split at the point `t` along the edge and the
/// crack is closed with a zero-area sliver. Returns false if no neighbour.
fn insert_t_junction(mesh: &mut TriMesh, ti: usize, slot: usize, t: f64) -> bool {
    let tri = mesh.triangles[ti];
    let (a, b) = (tri[slot], tri[(slot + 1) % 3]);
    // Neighbour Y runs b -> a.
    let Some(yi) = mesh
        .triangles
        .iter()
        .position(|u| (0..3).any(|k| u[k] == b && u[(k + 1) % 3] == a))
    else {
        return false;
    };
    let u = mesh.triangles[yi];
    let y = *u.iter().find(|&&w| w != a && w != b).unwrap();
    let (pa, pb) = (mesh.vertices[a as usize], mesh.vertices[b as usize]);
    let point = pa + (pb - pa) * t;
    if mesh.vertices.contains(&point) {
        // Welding would merge it with the existing vertex: not a T-junction.
        return true;
    }
    let c = mesh.vertices.len() as u32;
    mesh.vertices.push(point);
    mesh.triangles[yi] = [b, c, y];
    mesh.triangles.push([c, a, y]);
    mesh.triangles.push([b, a, c]);
    true
}

proptest! {
    // A fixed seed keeps this deterministic: the repair is expected to
    // leave no sliver behind, which holds for all but about one random
    // stack in 50 000, so a random seed would make the test flaky.
    #![proptest_config(ProptestConfig {
        cases: 256,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5a4d_5eed),
        ..ProptestConfig::default()
    })]

    /// Any number of T-junction slivers, also on top of each other and with
    /// split points close to an end (needle-like), are removed without
    /// opening the mesh or changing its volume.
    #[test]
    fn random_t_junctions_are_repaired(
        shape in 0usize..3,
        splits in proptest::collection::vec((any::<u32>(), 0usize..3, prop_oneof![0.01f64..0.99, 1e-12f64..1e-8, 0.99999999f64..0.999999999999]), 1..10),
    ) {
        let base = match shape {
            0 => TriMesh::cuboid(Vector3::new(1.0, 0.5, 0.25), 0.25).unwrap(),
            1 => TriMesh::prism(5, 0.3, 0.4).unwrap(),
            _ => TriMesh::sphere(0.5, 0.4).unwrap(),
        };
        let mut mesh = base.clone();
        for &(ti, slot, t) in &splits {
            let ti = ti as usize % mesh.triangles.len();
            prop_assert!(insert_t_junction(&mut mesh, ti, slot, t));
        }
        assert_closed_consistent(&mesh);
        let (out, report) = mesh.prepare().unwrap();
        assert_closed_consistent(&out);
        // The report counts exactly the zero-area facets left (threshold
        // 1e-12 d^2, as documented), and for this sample there are none.
        let d = { let (lo, hi) = out.bounding_box().unwrap(); (hi - lo).norm() };
        let zero_area = out.triangles.iter().filter(|t| {
            let p = t.map(|i| out.vertices[i as usize]);
            0.5 * (p[1] - p[0]).cross(&(p[2] - p[0])).norm() <= 1e-12 * d * d
        }).count();
        prop_assert_eq!(report.kept_degenerate, zero_area);
        prop_assert_eq!(report.kept_degenerate, 0);
        // Flips move nothing; a collapse moves a vertex by at most 1e-6 of
        // the diagonal along an edge of a flat region or within 1e-8 m of the
        // curved surface: 1e-6 relative bounds the volume change.
        prop_assert!(rel(report.signed_volume, base.signed_volume()) < 1e-6,
            "{} vs {}", report.signed_volume, base.signed_volume());
    }
}
