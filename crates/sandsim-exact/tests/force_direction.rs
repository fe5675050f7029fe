//! The granular force acts along the inward normal, not against the velocity:
//! an inclined plate moving horizontally has lift/drag = tan(beta), a vertical
//! plate moving sideways feels a purely horizontal force, and a submerged
//! sphere moving sideways feels the lift (2/3) K pi R^3.
mod common;

use common::*;
use nalgebra::Vector3;
use sandsim_exact::analytic;
use sandsim_law::{BodyState, FacetMesh, Medium, TriMesh, evaluate};

#[test]
fn inclined_plate_lift_over_drag_is_tan_beta() {
    let medium = Medium::default();
    // Thin in x: its big faces have normals +-x before the tilt.
    let thickness = 1e-6;
    let plate =
        FacetMesh::new(TriMesh::cuboid(Vector3::new(thickness, 0.05, 0.1), 1.0).unwrap()).unwrap();
    for beta_deg in [5.0f64, 15.0, 30.0, 45.0, 60.0, 75.0] {
        let beta = beta_deg.to_radians();
        // Pitch by beta: the leading face looks forward and down, at beta from the vertical.
        let state = BodyState::translating(
            pose([0.0, 0.0, -0.2], [0.0, beta, 0.0]),
            Vector3::new(0.3, 0.0, 0.0),
        );
        let f = evaluate(&medium, &plate, &state).wrench.force;
        let (lift, drag) = (f.z, -f.x);
        // The leading edge face (thickness t) adds O(t/L) = 1e-5 to either component.
        assert!(
            rel(lift / drag, beta.tan()) < 1e-4,
            "beta {beta_deg}: {} vs {}",
            lift / drag,
            beta.tan()
        );
        assert!(f.y.abs() < 1e-12 * drag);
    }
}

#[test]
fn vertical_plate_moving_sideways_feels_a_horizontal_force() {
    let medium = Medium::default();
    let plate =
        FacetMesh::new(TriMesh::cuboid(Vector3::new(0.004, 0.05, 0.1), 0.01).unwrap()).unwrap();
    for yaw in [0.0f64, 0.3, 1.0, 2.5] {
        for height in [-0.2, -0.03, 0.0] {
            let dir = Vector3::new(yaw.cos(), yaw.sin(), 0.0);
            let state =
                BodyState::translating(pose([0.0, 0.0, height], [0.0, 0.0, yaw]), dir * 0.2);
            let f = evaluate(&medium, &plate, &state).wrench.force;
            assert!(f.dot(&dir) < 0.0);
            // Top, bottom and side faces are neutral (n.v = 0): no lift, no side force.
            assert!(
                f.z.abs() <= 1e-12 * f.norm(),
                "yaw {yaw} height {height}: {f:?}"
            );
            assert!(f.cross(&dir).norm() <= 1e-12 * f.norm());
        }
    }
}

#[test]
fn submerged_sphere_moving_sideways_feels_the_lift() {
    let medium = Medium::default();
    let k = medium.pressure_gradient();
    let r = 0.0254;
    // 400 meridians, so that the leading hemisphere's boundary (the x-z plane) runs along mesh edges.
    let edge = 2.0 * std::f64::consts::PI * r / 400.0 * (1.0 + 1e-9);
    let sphere = FacetMesh::new(TriMesh::sphere(r, edge).unwrap()).unwrap();
    let depth_of_centre = 0.1;
    let state = BodyState::translating(
        pose([0.0, 0.0, -depth_of_centre], [0.0; 3]),
        Vector3::new(0.0, 0.5, 0.0),
    );
    let f = evaluate(&medium, &sphere, &state).wrench.force;
    let lift = analytic::submerged_sphere_lift(k, r);
    let drag = k * depth_of_centre * std::f64::consts::PI * r * r;
    // Inscribed 400 x 200 UV sphere: O(h^2) area error (2 pi/400)^2/6 = 4e-5, plus the same in latitude.
    assert!(rel(f.z, lift) < 2e-4, "lift {} vs {lift}", f.z);
    assert!(rel(-f.y, drag) < 2e-4, "drag {} vs {drag}", -f.y);
    assert!(f.x.abs() < 1e-12 * drag);
}
