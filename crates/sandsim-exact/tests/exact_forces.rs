//! The exact forces of `accuracy` are right: equal to the closed forms where
//! those exist, to an independent integral of a lying cylinder, and the
//! faceted kernel converges to them at second order in the facet edge.
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use sandsim_exact::accuracy::ExactShape;
use sandsim_exact::analytic;
use sandsim_law::{BodyState, FacetMesh, Medium, evaluate};

fn state(
    shape: &ExactShape,
    rotation: UnitQuaternion<f64>,
    depth: f64,
    v: Vector3<f64>,
) -> BodyState {
    let mut pose = Isometry3::from_parts(Default::default(), rotation);
    pose.translation.vector.z = shape.lowest_depth(0.0, &pose) - depth;
    BodyState::translating(pose, v)
}

const DOWN: Vector3<f64> = Vector3::new(0.0, 0.0, -0.01);

#[test]
fn upright_cylinder_is_k_area_depth() {
    let k = Medium::default().pressure_gradient();
    let (r, h) = (0.0127, 0.1);
    let shape = ExactShape::Cylinder {
        radius: r,
        height: h,
    };
    for depth in [0.004, 0.03, 0.09, 0.15] {
        let f = shape
            .exact_force(
                k,
                0.0,
                &state(&shape, UnitQuaternion::identity(), depth, DOWN),
            )
            .unwrap();
        // Below full immersion the top cap trails: only the bottom pushes.
        let expected = analytic::cylinder_force(k, r, depth);
        // Rounding of the disc integral: a few ulps.
        assert!(
            (f.z / expected - 1.0).abs() < 1e-13,
            "{depth}: {f:?} vs {expected}"
        );
        assert!(f.xy().norm() < 1e-14 * expected);
    }
}

#[test]
fn lying_cylinder_matches_an_independent_integral() {
    // Axis along x, descending: the lower half of the side leads. Per unit
    // length, F_z = K R int_{-pi/2}^{pi/2} max(0, d - R + R cos t) cos t dt;
    // integrated here by a 200 000-point midpoint rule (error ~1e-10).
    let k = Medium::default().pressure_gradient();
    let (r, h) = (0.02, 0.08);
    let shape = ExactShape::Cylinder {
        radius: r,
        height: h,
    };
    let lying = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2);
    for depth in [0.005, 0.02, 0.035] {
        let f = shape
            .exact_force(k, 0.0, &state(&shape, lying, depth, DOWN))
            .unwrap();
        let n = 200_000;
        let dt = std::f64::consts::PI / n as f64;
        let per_length: f64 = (0..n)
            .map(|i| {
                let t = -std::f64::consts::FRAC_PI_2 + (i as f64 + 0.5) * dt;
                (depth - r + r * t.cos()).max(0.0) * t.cos() * dt
            })
            .sum();
        let expected = k * r * per_length * h;
        // The midpoint rule on a kinked integrand: ~1e-9 relative.
        assert!(
            (f.z / expected - 1.0).abs() < 1e-8,
            "{depth}: {} vs {expected}",
            f.z
        );
    }
}

#[test]
fn cuboid_bottom_face_is_k_area_depth() {
    let k = Medium::default().pressure_gradient();
    let size = Vector3::new(0.06, 0.04, 0.02);
    let shape = ExactShape::Cuboid { size };
    let f = shape
        .exact_force(
            k,
            0.0,
            &state(&shape, UnitQuaternion::identity(), 0.01, DOWN),
        )
        .unwrap();
    let expected = k * 0.06 * 0.04 * 0.01;
    assert!((f - Vector3::z() * expected).norm() < 1e-13 * expected);
}

/// Largest vertical and horizontal force errors (relative to |F|) over a few
/// tilted, obliquely moving states at edge `e`.
fn worst(shape: &ExactShape, e: f64, states: &[BodyState]) -> (f64, f64) {
    let facets = FacetMesh::new(shape.mesh(e).unwrap()).unwrap();
    let medium = Medium::default();
    let k = medium.pressure_gradient();
    states.iter().fold((0.0, 0.0), |(v, h), s| {
        let exact = shape.exact_force(k, 0.0, s).unwrap();
        let d = evaluate(&medium, &facets, s).wrench.force - exact;
        (
            v.max(d.z.abs() / exact.norm()),
            h.max(d.xy().norm() / exact.norm()),
        )
    })
}

#[test]
fn facets_converge_to_the_exact_tilted_cylinder() {
    let (r, h) = (0.0127, 0.1);
    let shape = ExactShape::Cylinder {
        radius: r,
        height: h,
    };
    let tilt = UnitQuaternion::from_scaled_axis(Vector3::new(0.5, 0.2, 0.0));
    let oblique = Vector3::new(0.004, 0.002, -0.01);
    let states: Vec<_> = [0.006, 0.02, 0.05, 0.12]
        .iter()
        .flat_map(|&d| {
            [
                state(&shape, tilt, d, DOWN),
                state(&shape, tilt, d, oblique),
            ]
        })
        .collect();
    let descending: Vec<_> = states.iter().step_by(2).copied().collect();
    let mut vertical = Vec::new();
    for n in [25.0, 50.0, 100.0, 200.0, 400.0] {
        let (v, hz) = worst(&shape, r / n, &states);
        let (v_down, _) = worst(&shape, r / n, &descending);
        eprintln!(
            "tilted cylinder at R/{n}: vertical error {v:.3e} ({v_down:.3e} descending vertically), horizontal {hz:.3e}"
        );
        // The leading line cuts the side along a generator: the facet it
        // falls in is wholly leading or trailing, a strip up to one facet
        // (e = 2 pi R / n) wide of full pressure: first order in e,
        // |dF|/|F| <= e/R (observed 0.1-0.6 e/R).
        assert!(v.hypot(hz) < 1.0 / n, "R/{n}: {v} {hz}");
        vertical.push(v_down);
    }
    // Descending vertically that strip weighs nothing upwards (n_z = 0 on the
    // leading line): the polygon's area error, second order; within 0.3 of 2
    // for the rounding of n = ceil(2 pi R/e) sides.
    let order = (vertical[1] / vertical[4]).ln() / 8f64.ln();
    eprintln!("vertical order, descending vertically: {order:.2}");
    assert!((order - 2.0).abs() < 0.3, "order {order}");
}

#[test]
fn facets_converge_to_the_exact_box_at_every_resolution() {
    let shape = ExactShape::Cuboid {
        size: Vector3::new(0.06, 0.04, 0.02),
    };
    let tilt = UnitQuaternion::from_euler_angles(0.1, 0.17, 0.35);
    let oblique = Vector3::new(0.05, 0.02, -0.03);
    let states: Vec<_> = [0.004, 0.012, 0.03]
        .iter()
        .map(|&d| state(&shape, tilt, d, oblique))
        .collect();
    for e in [0.06, 0.01, 0.002] {
        // Flat faces: the kernel's clipping is exact; rounding only.
        let (v, hz) = worst(&shape, e, &states);
        let w = v.max(hz);
        assert!(w < 1e-12, "edge {e}: {w}");
    }
}
