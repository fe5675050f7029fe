//! For rotating, translating bodies (facets cut by the surface and by the line
//! where n.v changes sign) the kernel's quasi-static and drag wrench matches an
//! independent brute-force quadrature: every facet cut into N^2 small triangles,
//! each evaluated at its centroid.
mod common;

use common::*;
use nalgebra::{Point3, Vector3};
use sandsim_law::{evaluate, BodyState, Effect, Effects, FacetMesh, MediumParams, TriMesh, Wrench};

/// Brute-force wrench (force, torque about the body origin), world frame.
fn brute_force(
    mesh: &TriMesh,
    state: &BodyState,
    k: f64,
    c_rho: f64,
    n: usize,
) -> (Vector3<f64>, Vector3<f64>) {
    let iso = state.world_from_body;
    let origin = Point3::from(iso.translation.vector);
    let mut force = Vector3::zeros();
    let mut torque = Vector3::zeros();
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| iso * mesh.vertices[i as usize]);
        let normal = (b - a).cross(&(c - a));
        let area = normal.norm() / 2.0;
        let normal = normal.normalize();
        let sub_area = area / (n * n) as f64;
        // Barycentric grid: n^2 triangles, upward and downward ones.
        let point = |i: f64, j: f64| a + (b - a) * (i / n as f64) + (c - a) * (j / n as f64);
        for i in 0..n {
            for j in 0..n - i {
                let (fi, fj) = (i as f64, j as f64);
                let mut centroids = vec![
                    (point(fi, fj).coords
                        + point(fi + 1.0, fj).coords
                        + point(fi, fj + 1.0).coords)
                        / 3.0,
                ];
                if i + j + 1 < n {
                    centroids.push(
                        (point(fi + 1.0, fj).coords
                            + point(fi + 1.0, fj + 1.0).coords
                            + point(fi, fj + 1.0).coords)
                            / 3.0,
                    );
                }
                for p in centroids {
                    let depth = -p.z; // surface at z = 0
                    let vel =
                        state.linear_velocity + state.angular_velocity.cross(&(p - origin.coords));
                    let s = normal.dot(&vel);
                    if depth > 0.0 && s > 0.0 {
                        let df = -normal * (k * depth * sub_area + c_rho * s * s * sub_area);
                        force += df;
                        torque += (p - origin.coords).cross(&df);
                    }
                }
            }
        }
    }
    (force, torque)
}

/// The kernel's wrench `got` against the quadrature's `force` and `torque`.
fn assert_matches(got: &Wrench, force: &Vector3<f64>, torque: &Vector3<f64>) {
    // Midpoint rule on 600^2 sub-triangles per facet: the sub-triangles cut by the
    // surface or the leading line dominate its error, measured at most 2.4e-5
    // here (1.3e-4 at N = 300); 1e-4 leaves room for that and nothing else.
    // The torque's bound is the force's times 5 cm, the bodies' size.
    let scale = force.norm();
    assert!(
        (got.force - force).norm() < 1e-4 * scale,
        "{:?} vs {force:?}",
        got.force
    );
    assert!(
        (got.torque - torque).norm() < 1e-4 * scale * 0.05,
        "{:?} vs {torque:?}",
        got.torque
    );
}

#[test]
fn rotating_bodies_match_brute_force_quadrature() {
    let medium = MediumParams {
        drag: 2.0,
        effects: Effects::quasi_static().with(Effect::InertialDrag),
        ..MediumParams::default()
    }
    .validate()
    .unwrap();
    let (k, c_rho) = (medium.pressure_gradient(), medium.drag_density());
    let bodies = [
        TriMesh::cuboid(Vector3::new(0.05, 0.03, 0.02), 1.0).unwrap(),
        TriMesh::pyramid(7, 0.03, 0.05).unwrap(),
    ];
    for mesh in &bodies {
        let facets = FacetMesh::new(mesh.clone()).unwrap();
        for (height, rpy, v, w) in [
            (
                0.004,
                [0.2, 0.1, -0.3],
                [0.05, -0.02, -0.04],
                [1.5, -2.0, 3.0],
            ),
            (
                -0.01,
                [0.9, -0.4, 0.2],
                [0.0, 0.03, -0.02],
                [-4.0, 1.0, 0.5],
            ),
        ] {
            let state = BodyState {
                world_from_body: pose([0.01, 0.0, height], rpy),
                linear_velocity: Vector3::from(v),
                angular_velocity: Vector3::from(w),
            };
            let e = evaluate(&medium, &facets, &state);
            assert!(e.stats.clipped_facets > 0);
            let (force, torque) = brute_force(mesh, &state, k, c_rho, 600);
            assert_matches(&e.wrench, &force, &torque);
        }
    }
}

#[test]
fn faces_turning_in_their_own_plane_match_brute_force_quadrature() {
    // A cuboid turning about its own y axis, as a C-leg about its hip: its
    // +-y faces turn in their plane, so their normal speed is the same all
    // over them (here +-1 mm/s, just either side of the leading line), which
    // the kernel's bound |n x w| r sees; the other faces sweep through the
    // sand and are cut by the leading line.
    let medium = MediumParams::default().validate().unwrap();
    let k = medium.pressure_gradient();
    let mesh = TriMesh::cuboid(Vector3::new(0.05, 0.03, 0.02), 1.0).unwrap();
    let facets = FacetMesh::new(mesh.clone()).unwrap();
    for (height, vy, wy) in [(0.004, 1e-3, 3.0), (-0.005, -1e-3, -2.0), (0.002, 0.0, 4.0)] {
        let state = BodyState {
            world_from_body: pose([0.0, 0.0, height], [0.0, 0.0, 0.0]),
            linear_velocity: Vector3::new(0.05, vy, -0.04),
            angular_velocity: Vector3::new(0.0, wy, 0.0),
        };
        let e = evaluate(&medium, &facets, &state);
        let (force, torque) = brute_force(&mesh, &state, k, 0.0, 600);
        assert!(force.norm() > 0.0);
        assert_matches(&e.wrench, &force, &torque);
    }
}
