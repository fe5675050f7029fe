//! Generated primitives are closed, outward-wound meshes of the documented
//! frames, resolutions and volumes (order 2 for curved shapes).
use std::collections::HashMap;
use std::f64::consts::{PI, TAU};

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use sandsim_law::mesh::{MeshError, TriMesh, MAX_GENERATED_TRIANGLES};

use super::common::meshes::*;
use super::common::rel;

fn all_primitives() -> Vec<(&'static str, TriMesh)> {
    vec![
        ("sphere", TriMesh::sphere(0.5, 0.1).unwrap()),
        ("sphere coarse", TriMesh::sphere(1.0, 100.0).unwrap()),
        ("cylinder", TriMesh::cylinder(0.3, 1.2, 0.05).unwrap()),
        ("cone", TriMesh::cone(0.3, 0.7, 0.05).unwrap()),
        (
            "cuboid",
            TriMesh::cuboid(Vector3::new(0.3, 0.5, 0.7), 0.11).unwrap(),
        ),
        ("prism", TriMesh::prism(6, 0.2, 0.4).unwrap()),
        ("pyramid", TriMesh::pyramid(4, 0.2, 0.4).unwrap()),
    ]
}

#[test]
fn primitives_are_closed_outward_and_clean() {
    for (name, mesh) in all_primitives() {
        assert_closed_consistent(&mesh);
        assert!(mesh.signed_volume() > 0.0, "{name} not outward");
        let n_tri = mesh.triangles.len();
        let n_vert = mesh.vertices.len();
        let (prepared, report) = mesh.clone().prepare().unwrap();
        assert_eq!(report.merged_vertices, 0, "{name}");
        assert_eq!(report.dropped_degenerate, 0, "{name}");
        assert_eq!(report.flipped_triangles, 0, "{name}");
        assert_eq!(report.removed_vertices, 0, "{name}");
        assert_eq!(report.components, 1, "{name}");
        assert_eq!(prepared.triangles.len(), n_tri, "{name}");
        assert_eq!(prepared.vertices.len(), n_vert, "{name}");
        // Prepare keeps all geometry, so volumes agree to round-off
        // (1e-12 relative is ~1e4 ulps of headroom for the summation).
        assert!(
            rel(report.signed_volume, mesh.signed_volume()) < 1e-12,
            "{name}"
        );
    }
}

#[test]
fn exact_polyhedra_volumes() {
    // Exact shapes: only floating-point round-off (~1e-16 per term) differs
    // from the closed-form volume, so 1e-12 relative is a generous bound.
    for n in [3, 4, 5, 8, 17] {
        let (r, h) = (0.37, 1.3);
        let prism = TriMesh::prism(n, r, h).unwrap();
        assert!(rel(prism.signed_volume(), prism_volume(n, r, h)) < 1e-12);
        let pyramid = TriMesh::pyramid(n, r, h).unwrap();
        assert!(rel(pyramid.signed_volume(), prism_volume(n, r, h) / 3.0) < 1e-12);
    }
    for edge in [10.0, 0.11, 0.025] {
        let size = Vector3::new(0.3, 0.5, 0.7);
        let cuboid = TriMesh::cuboid(size, edge).unwrap();
        assert!(rel(cuboid.signed_volume(), 0.3 * 0.5 * 0.7) < 1e-12);
        assert_closed_consistent(&cuboid);
    }
    // Grid resolution: ceil(size / edge) cells per direction.
    let cuboid = TriMesh::cuboid(Vector3::new(0.3, 0.5, 0.7), 0.11).unwrap();
    let (nx, ny, nz) = (3, 5, 7);
    assert_eq!(cuboid.triangles.len(), 4 * (nx * ny + ny * nz + nz * nx));
}

/// Observed convergence order of `volume(n)` towards `exact` from n to 2n.
fn order(coarse: f64, fine: f64, exact: f64) -> f64 {
    ((coarse - exact).abs() / (fine - exact).abs()).log2()
}

#[test]
fn curved_volumes_converge_with_order_two() {
    let (r, h) = (0.4, 0.9);
    // n = 32 -> 64 segments: the inscribed-polygon error is c/n^2 + O(1/n^4),
    // so the measured order is within 0.01 of 2; the band 1.8..2.2 allows for
    // the higher-order terms with plenty of margin.
    let (n1, n2) = (32, 64);
    let (e1, e2) = (edge_for(n1, r), edge_for(n2, r));
    // Both edges carry the same (1 + 1e-9) factor, so they differ by a factor 2 to rounding.
    assert!(rel(e1, 2.0 * e2) < 1e-15);

    let sphere = |e| TriMesh::sphere(r, e).unwrap().signed_volume();
    let p = order(sphere(e1), sphere(e2), 4.0 / 3.0 * PI * r * r * r);
    assert!(1.8 < p && p < 2.2, "sphere order {p}");

    let cyl = |e| TriMesh::cylinder(r, h, e).unwrap().signed_volume();
    let p = order(cyl(e1), cyl(e2), PI * r * r * h);
    assert!(1.8 < p && p < 2.2, "cylinder order {p}");

    let cone = |e| TriMesh::cone(r, h, e).unwrap().signed_volume();
    let p = order(cone(e1), cone(e2), PI * r * r * h / 3.0);
    assert!(1.8 < p && p < 2.2, "cone order {p}");

    // The polyhedra are inscribed, so they always underestimate.
    assert!(sphere(e2) < 4.0 / 3.0 * PI * r * r * r);
}

#[test]
fn resolution_follows_edge_length() {
    let r = 0.4;
    // n_lat = ceil(pi r / e) = 16 bands, n_lon = 32 meridians.
    let s = TriMesh::sphere(r, edge_for(32, r)).unwrap();
    assert_eq!(s.triangles.len(), 2 * 32 * 15);
    assert_eq!(s.vertices.len(), 32 * 15 + 2);
    // No ring (curved-direction) edge longer than edge_length: chords are
    // shorter than the arcs that the segment counts bound.
    let e = 0.07;
    for mesh in [
        TriMesh::sphere(r, e).unwrap(),
        TriMesh::cylinder(r, 5.0, e).unwrap(),
        TriMesh::cone(r, 5.0, e).unwrap(),
    ] {
        for t in &mesh.triangles {
            for k in 0..3 {
                let (a, b) = (
                    mesh.vertices[t[k] as usize],
                    mesh.vertices[t[(k + 1) % 3] as usize],
                );
                // Ring (latitude / rim) edges are the curved direction that
                // edge_length bounds; the 1e-12 allows for rounding of the
                // ring coordinates.
                let ring_edge =
                    a.z == b.z && a.xy().coords.norm() > 0.0 && b.xy().coords.norm() > 0.0;
                if ring_edge {
                    assert!((a - b).norm() <= e * (1.0 + 1e-12));
                }
            }
        }
    }
    // Minimum resolutions.
    let tiny = TriMesh::sphere(1.0, 1e3).unwrap();
    assert_eq!(tiny.vertices.len(), 3 + 2); // 2 bands -> one equator ring of 3
    assert_eq!(
        TriMesh::cylinder(1.0, 1.0, 1e3).unwrap().triangles.len(),
        12
    );
    assert_eq!(TriMesh::cone(1.0, 1.0, 1e3).unwrap().triangles.len(), 6);
}

#[test]
fn vertices_lie_on_true_surfaces() {
    // Vertices are computed directly from the surface parametrisation, so
    // they are on it to a few ulps; 1e-12 relative leaves a wide margin.
    let tol = 1e-12;
    let (r, h) = (0.45, 0.8);
    let sphere = TriMesh::sphere(r, 0.03).unwrap();
    for p in &sphere.vertices {
        assert!(rel(p.coords.norm(), r) < tol);
    }
    let cyl = TriMesh::cylinder(r, h, 0.03).unwrap();
    for p in &cyl.vertices {
        assert!(rel(p.z.abs(), h / 2.0) < tol);
        let rho = p.xy().coords.norm();
        assert!(rho < tol * r || rel(rho, r) < tol);
    }
    let cone = TriMesh::cone(r, h, 0.03).unwrap();
    for p in &cone.vertices {
        let rho = p.xy().coords.norm();
        let apex = rho < tol * r && rel(p.z, -h / 2.0) < tol;
        let base_centre = rho < tol * r && rel(p.z, h / 2.0) < tol;
        let rim = rel(rho, r) < tol && rel(p.z, h / 2.0) < tol;
        assert!(apex || base_centre || rim, "{p:?}");
    }
    for n in [3, 7] {
        let prism = TriMesh::prism(n, r, h).unwrap();
        for p in &prism.vertices {
            let rho = p.xy().coords.norm();
            assert!(rho < tol * r || rel(rho, r) < tol);
        }
    }
    let size = Vector3::new(0.2, 0.4, 0.6);
    let cuboid = TriMesh::cuboid(size, 0.07).unwrap();
    for p in &cuboid.vertices {
        let on_face = (0..3).any(|k| p[k].abs() == size[k] / 2.0);
        let inside = (0..3).all(|k| p[k].abs() <= size[k] / 2.0);
        assert!(on_face && inside, "{p:?}");
    }
}

#[test]
fn frames_follow_conventions() {
    let (r, h) = (0.25, 0.6);
    for mesh in [
        TriMesh::cone(r, h, 0.02).unwrap(),
        TriMesh::pyramid(5, r, h).unwrap(),
    ] {
        let (lo, hi) = mesh.bounding_box().unwrap();
        assert_eq!(lo.z, -h / 2.0);
        assert_eq!(hi.z, h / 2.0);
        let bottom: Vec<_> = mesh.vertices.iter().filter(|p| p.z == -h / 2.0).collect();
        assert_eq!(
            bottom,
            vec![&Point3::new(0.0, 0.0, -h / 2.0)],
            "apex at -h/2"
        );
        // Everything else is the base disc at +h/2.
        assert_eq!(
            mesh.vertices.iter().filter(|p| p.z == h / 2.0).count(),
            mesh.vertices.len() - 1
        );
    }
    let sphere = TriMesh::sphere(r, 0.05).unwrap();
    assert!(sphere.vertices.contains(&Point3::new(0.0, 0.0, r)));
    assert!(sphere.vertices.contains(&Point3::new(0.0, 0.0, -r)));
    // Latitude rings are horizontal: every non-polar z occurs n_lon times.
    let n_lon = (TAU * r / 0.05).ceil() as usize;
    let mut by_z: HashMap<u64, usize> = HashMap::new();
    for p in &sphere.vertices {
        *by_z.entry(p.z.to_bits()).or_default() += 1;
    }
    for (&z, &n) in &by_z {
        assert!(n == n_lon || (n == 1 && f64::from_bits(z).abs() == r));
    }
    let cyl = TriMesh::cylinder(r, h, 0.05).unwrap();
    let (lo, hi) = cyl.bounding_box().unwrap();
    assert_eq!((lo.z, hi.z), (-h / 2.0, h / 2.0));
    // First ring vertex on +x.
    assert!(cyl.vertices.contains(&Point3::new(r, 0.0, -h / 2.0)));
}

#[test]
fn invalid_parameters_are_named() {
    let param = |e: MeshError| match e {
        MeshError::InvalidParameter { parameter, .. } => parameter,
        other => panic!("unexpected {other}"),
    };
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(param(TriMesh::sphere(bad, 0.1).unwrap_err()), "radius");
        assert_eq!(param(TriMesh::sphere(1.0, bad).unwrap_err()), "edge_length");
        assert_eq!(
            param(TriMesh::cylinder(1.0, bad, 0.1).unwrap_err()),
            "height"
        );
        assert_eq!(param(TriMesh::cone(bad, 1.0, 0.1).unwrap_err()), "radius");
        assert_eq!(
            param(TriMesh::cuboid(Vector3::new(1.0, bad, 1.0), 0.1).unwrap_err()),
            "size.y"
        );
        assert_eq!(param(TriMesh::prism(4, 1.0, bad).unwrap_err()), "height");
        assert_eq!(param(TriMesh::pyramid(4, bad, 1.0).unwrap_err()), "radius");
    }
    assert!(matches!(
        TriMesh::prism(2, 1.0, 1.0),
        Err(MeshError::TooFewSides { sides: 2 })
    ));
    assert!(matches!(
        TriMesh::pyramid(0, 1.0, 1.0),
        Err(MeshError::TooFewSides { sides: 0 })
    ));
    // Absurd resolutions fail fast, before allocating.
    for e in [
        TriMesh::sphere(1.0, 1e-4).unwrap_err(),
        TriMesh::sphere(1e300, 1e-300).unwrap_err(),
        TriMesh::cylinder(1.0, 1.0, 1e-7).unwrap_err(),
        TriMesh::cone(1.0, 1.0, 1e-7).unwrap_err(),
        TriMesh::cuboid(Vector3::new(1.0, 1.0, 1.0), 1e-4).unwrap_err(),
    ] {
        match e {
            MeshError::TooManyTriangles {
                parameter, limit, ..
            } => {
                assert_eq!(parameter, "edge_length");
                assert_eq!(limit, MAX_GENERATED_TRIANGLES);
            }
            other => panic!("unexpected {other}"),
        }
    }
    assert!(matches!(
        TriMesh::prism(10_000_000, 1.0, 1.0),
        Err(MeshError::TooManyTriangles {
            parameter: "sides",
            ..
        })
    ));
}

#[test]
fn transforms_preserve_or_scale_volume() {
    let mesh = TriMesh::cone(0.3, 0.5, 0.04).unwrap();
    let v = mesh.signed_volume();
    let iso = Isometry3::from_parts(
        Translation3::new(10.0, -3.0, 2.5),
        UnitQuaternion::from_euler_angles(0.3, -1.1, 2.0),
    );
    // Rigid motion: volume unchanged up to round-off of rotating
    // coordinates ~10 m from the origin (1e-12 relative is ample).
    assert!(rel(mesh.transformed(&iso).signed_volume(), v) < 1e-12);
    // Scaling multiplies every coordinate exactly by 2 (a power of two): only the summation order could differ.
    assert!(rel(mesh.scaled(2.0).signed_volume(), 8.0 * v) < 1e-12);
    // A negative factor mirrors; the winding is reversed to stay outward.
    let mirrored = mesh.scaled(-0.5);
    // Scaling by 0.5 is exact as well; the reversal only negates each term.
    assert!(rel(mirrored.signed_volume(), v / 8.0) < 1e-12);
    assert!(mirrored.prepare().is_ok());
    assert!(mesh.scaled(0.0).prepare().is_err());
}
