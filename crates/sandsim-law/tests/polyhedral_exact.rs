//! Polyhedral bodies (boxes, plates, n-gon prisms and pyramids) get their exact
//! granular wrench at any mesh resolution: the kernel integrates flat facets exactly.
mod common;

use common::*;
use nalgebra::{Point3, Vector3};
use sandsim_law::{evaluate, BodyState, FacetMesh, Medium, TriMesh};

/// Float rounding over a few thousand facets stays far below this; any
/// approximation in the integration (e.g. centroid rules on clipped facets) is far above.
const EXACT: f64 = 1e-9;

fn facets(mesh: TriMesh) -> FacetMesh {
    FacetMesh::new(mesh).expect("valid test mesh")
}

#[test]
fn box_bottom_face_is_k_a_z_at_every_subdivision() {
    let medium = Medium::default();
    let k = medium.pressure_gradient();
    let size = Vector3::new(0.05, 0.03, 0.02);
    for edge in [1.0, 0.01, 0.0033, 0.0011] {
        let body = facets(TriMesh::cuboid(size, edge).unwrap());
        for depth in [1e-4, 0.007, 0.02, 0.05] {
            let state = descending(pose([0.3, -0.2, size.z / 2.0 - depth], [0.0; 3]), 0.01);
            let e = evaluate(&medium, &body, &state);
            let exact = k * size.x * size.y * depth;
            assert!(
                rel(e.wrench.force.z, exact) < EXACT,
                "edge {edge} depth {depth}: {} vs {exact}",
                e.wrench.force.z
            );
            assert!(e.wrench.force.xy().norm() < EXACT * exact);
            // Centre of pressure at the face centre, which is on the body axis.
            assert!(e.wrench.torque.norm() < EXACT * exact * size.x);
        }
    }
}

/// A convex body corner-down, submerged less deep than its second-lowest
/// vertex: every submerged facet faces down and leads, so the normal law gives
/// exactly the hydrostatic wrench: K V upward through the centroid of the
/// submerged volume (computed here by an independent convex hull). `coarse`
/// is the same solid with the fewest facets; its vertices set the depth.
fn assert_archimedes(coarse: &TriMesh, fine: &TriMesh, rpy: [f64; 3], label: &str) -> bool {
    let medium = Medium::default();
    let k = medium.pressure_gradient();
    let rotation = pose([0.0; 3], rpy);
    let mut heights: Vec<f64> = coarse.vertices.iter().map(|p| (rotation * p).z).collect();
    heights.sort_by(f64::total_cmp);
    // Surface 60 % of the way from the lowest to the second-lowest corner.
    let lift = -(heights[0] + 0.6 * (heights[1] - heights[0]));
    let world_from_body = pose([0.01, -0.02, lift], rpy);
    let body = facets(fine.clone());
    for i in 0..body.len() {
        let submerged = body.facet(i).iter().any(|p| (world_from_body * p).z < 0.0);
        if submerged && (world_from_body.rotation * body.normal(i)).z >= 0.0 {
            return false; // precondition fails: a submerged facet does not face down
        }
    }
    let world: Vec<Point3<f64>> = fine.vertices.iter().map(|p| world_from_body * p).collect();
    let mut below: Vec<Point3<f64>> = world.iter().filter(|p| p.z < 0.0).copied().collect();
    for (i, j) in edges(fine) {
        let (a, b) = (world[i], world[j]);
        if a.z * b.z < 0.0 {
            below.push(a + (b - a) * (a.z / (a.z - b.z)));
        }
    }
    let (volume, centroid) = hull_volume_centroid(&below);
    let e = evaluate(&medium, &body, &descending(world_from_body, 0.02));
    let force = Vector3::new(0.0, 0.0, k * volume);
    let torque = (centroid - Point3::from(world_from_body.translation.vector)).cross(&force);
    assert!(
        (e.wrench.force - force).norm() < EXACT * force.norm(),
        "{label}: force {:?} vs {force:?}",
        e.wrench.force
    );
    // Torque scale: force times the body size (5 cm).
    assert!(
        (e.wrench.torque - torque).norm() < EXACT * force.norm() * 0.05,
        "{label}: torque {:?} vs {torque:?}",
        e.wrench.torque
    );
    true
}

/// Rotations that put a corner of most test bodies down.
const CORNER_DOWN: [[f64; 3]; 4] = [
    [0.62, 0.79, 0.1],
    [-0.7, 0.6, 2.0],
    [2.4, -0.75, 0.3],
    [0.9, -2.3, -1.0],
];

#[test]
fn corner_down_boxes_and_plates_feel_the_exact_hydrostatic_wrench() {
    for size in [
        Vector3::new(0.04, 0.04, 0.04),
        Vector3::new(0.08, 0.05, 0.004),
    ] {
        let coarse = TriMesh::cuboid(size, 1.0).unwrap();
        for edge in [1.0, 0.007, 0.0031] {
            let fine = TriMesh::cuboid(size, edge).unwrap();
            let checked = CORNER_DOWN
                .iter()
                .filter(|rpy| {
                    assert_archimedes(
                        &coarse,
                        &fine,
                        **rpy,
                        &format!("box {size:?} edge {edge} rpy {rpy:?}"),
                    )
                })
                .count();
            assert!(
                checked >= 2,
                "box {size:?}: only {checked} orientations had a corner down"
            );
        }
    }
}

#[test]
fn prisms_and_pyramids_match_their_exact_integrals() {
    let medium = Medium::default();
    let k = medium.pressure_gradient();
    for sides in [3usize, 5, 6, 12, 61] {
        let (r, h) = (0.02, 0.06);
        let polygon_area =
            0.5 * sides as f64 * r * r * (2.0 * std::f64::consts::PI / sides as f64).sin();
        let prism = facets(TriMesh::prism(sides, r, h).unwrap());
        let pyramid = facets(TriMesh::pyramid(sides, r, h).unwrap());
        for depth in [0.003, 0.03, 0.059, 0.09] {
            let s = evaluate(
                &medium,
                &prism,
                &descending(pose([0.0, 0.0, h / 2.0 - depth], [0.0, 0.0, 0.4]), 0.01),
            );
            let exact = k * polygon_area * depth;
            assert!(
                rel(s.wrench.force.z, exact) < EXACT,
                "prism {sides} depth {depth}"
            );
            // Pyramid apex down: K times the submerged volume (a similar pyramid),
            // or once the base is buried, K times the column above the lateral faces.
            let p = evaluate(
                &medium,
                &pyramid,
                &descending(pose([0.0, 0.0, h / 2.0 - depth], [0.0, 0.0, 0.4]), 0.01),
            );
            let exact = if depth <= h {
                k * polygon_area * (depth / h).powi(2) * depth / 3.0
            } else {
                k * polygon_area * (depth - 2.0 * h / 3.0)
            };
            assert!(
                rel(p.wrench.force.z, exact) < EXACT,
                "pyramid {sides} depth {depth}: {} vs {exact}",
                p.wrench.force.z
            );
        }
        for mesh in [
            TriMesh::prism(sides, r, h).unwrap(),
            TriMesh::pyramid(sides, r, h).unwrap(),
        ] {
            let checked = CORNER_DOWN
                .iter()
                .filter(|rpy| {
                    assert_archimedes(&mesh, &mesh, **rpy, &format!("{sides}-gon rpy {rpy:?}"))
                })
                .count();
            assert!(
                checked >= 1,
                "{sides}-gon: no orientation had a corner down"
            );
        }
    }
}

/// integral of z r dA over the parallelogram p0 + s e1 + t e2 (s, t in [0, 1]) with
/// depth z = h0 - up . r: the bilinear parameterisation integrated by hand.
fn parallelogram_moment(
    p0: Vector3<f64>,
    e1: Vector3<f64>,
    e2: Vector3<f64>,
    h0: f64,
    up: Vector3<f64>,
) -> (f64, Vector3<f64>) {
    let area = e1.cross(&e2).norm();
    let z0 = h0 - up.dot(&p0);
    let (a, b) = (-up.dot(&e1), -up.dot(&e2));
    let z_int = z0 + a / 2.0 + b / 2.0;
    let zr = p0 * z0
        + (e1 + e2) * (z0 / 2.0)
        + p0 * (a / 2.0)
        + e1 * (a / 3.0)
        + e2 * (a / 4.0)
        + p0 * (b / 2.0)
        + e1 * (b / 4.0)
        + e2 * (b / 3.0);
    (area * z_int, zr * area)
}

#[test]
fn buried_box_moving_obliquely_matches_the_face_by_face_integral() {
    let medium = Medium::default();
    let k = medium.pressure_gradient();
    let size = Vector3::new(0.05, 0.03, 0.02);
    let h = size / 2.0;
    for rpy in [[0.3, -0.4, 0.9], [1.1, 0.2, -2.0]] {
        let world_from_body = pose([0.02, -0.01, -0.15], rpy);
        let dir = Vector3::new(0.6, -0.3, -0.74).normalize();
        let up = world_from_body.rotation.inverse() * Vector3::z();
        let dir_body = world_from_body.rotation.inverse() * dir;
        let h0 = -world_from_body.translation.vector.z;
        // Six faces as (outward normal, corner, edge 1, edge 2) in the body frame.
        let faces = [
            (
                Vector3::x(),
                Vector3::new(h.x, -h.y, -h.z),
                Vector3::new(0.0, size.y, 0.0),
                Vector3::new(0.0, 0.0, size.z),
            ),
            (
                -Vector3::x(),
                Vector3::new(-h.x, -h.y, -h.z),
                Vector3::new(0.0, size.y, 0.0),
                Vector3::new(0.0, 0.0, size.z),
            ),
            (
                Vector3::y(),
                Vector3::new(-h.x, h.y, -h.z),
                Vector3::new(size.x, 0.0, 0.0),
                Vector3::new(0.0, 0.0, size.z),
            ),
            (
                -Vector3::y(),
                Vector3::new(-h.x, -h.y, -h.z),
                Vector3::new(size.x, 0.0, 0.0),
                Vector3::new(0.0, 0.0, size.z),
            ),
            (
                Vector3::z(),
                Vector3::new(-h.x, -h.y, h.z),
                Vector3::new(size.x, 0.0, 0.0),
                Vector3::new(0.0, size.y, 0.0),
            ),
            (
                -Vector3::z(),
                Vector3::new(-h.x, -h.y, -h.z),
                Vector3::new(size.x, 0.0, 0.0),
                Vector3::new(0.0, size.y, 0.0),
            ),
        ];
        let mut force = Vector3::zeros();
        let mut torque = Vector3::zeros();
        for (n, p0, e1, e2) in faces {
            if n.dot(&dir_body) > 0.0 {
                let (z, zr) = parallelogram_moment(p0, e1, e2, h0, up);
                force -= n * (k * z);
                torque -= zr.cross(&n) * k;
            }
        }
        let (force, torque) = (
            world_from_body.rotation * force,
            world_from_body.rotation * torque,
        );
        for edge in [1.0, 0.0071, 0.0023] {
            let body = facets(TriMesh::cuboid(size, edge).unwrap());
            let e = evaluate(
                &medium,
                &body,
                &BodyState::translating(world_from_body, dir * 0.1),
            );
            assert!(
                (e.wrench.force - force).norm() < EXACT * force.norm(),
                "edge {edge}: {:?} vs {force:?}",
                e.wrench.force
            );
            assert!(
                (e.wrench.torque - torque).norm() < EXACT * force.norm() * 0.05,
                "edge {edge}: {:?} vs {torque:?}",
                e.wrench.torque
            );
        }
    }
}

#[test]
fn rotating_box_wrench_is_the_same_at_every_subdivision() {
    // Rotation makes n.v vary linearly over each face: the kernel clips faces at
    // the line n.v = 0 and integrates the drag (quadratic, cubic moment) exactly,
    // so subdividing the faces must not change the wrench.
    let medium = sandsim_law::MediumParams {
        drag: 2.0,
        effects: sandsim_law::Effects::quasi_static().with(sandsim_law::Effect::InertialDrag),
        ..sandsim_law::MediumParams::default()
    }
    .validate()
    .unwrap();
    let size = Vector3::new(0.05, 0.03, 0.02);
    for (height, rpy) in [(-0.15, [0.3, -0.4, 0.9]), (0.004, [0.2, 0.1, -0.3])] {
        let state = BodyState {
            world_from_body: pose([0.0, 0.0, height], rpy),
            linear_velocity: Vector3::new(0.05, -0.02, -0.04),
            angular_velocity: Vector3::new(1.5, -2.0, 3.0),
        };
        let reference = evaluate(
            &medium,
            &facets(TriMesh::cuboid(size, 1.0).unwrap()),
            &state,
        );
        assert!(
            reference.stats.clipped_facets > 0,
            "the leading line must cut some faces"
        );
        for edge in [0.0071, 0.0023] {
            let e = evaluate(
                &medium,
                &facets(TriMesh::cuboid(size, edge).unwrap()),
                &state,
            );
            let f = reference.wrench.force.norm();
            assert!(
                (e.wrench.force - reference.wrench.force).norm() < EXACT * f,
                "edge {edge}: {:?} vs {:?}",
                e.wrench.force,
                reference.wrench.force
            );
            assert!((e.wrench.torque - reference.wrench.torque).norm() < EXACT * f * 0.05);
        }
    }
}
