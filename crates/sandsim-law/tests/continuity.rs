//! The force is continuous in pose: lowering a body by 1e-9 m through the depth
//! at which one of its vertices crosses the free surface changes the force by
//! no more than the depth derivative allows.
mod common;

use common::*;
use sandsim_law::{evaluate, FacetMesh, Medium, TriMesh};

#[test]
fn vertices_crossing_the_surface_cause_no_jump() {
    let medium = Medium::default();
    let k = medium.pressure_gradient();
    let bodies = [
        (
            "box",
            TriMesh::cuboid(nalgebra::Vector3::new(0.04, 0.03, 0.02), 0.01).unwrap(),
        ),
        ("cone", TriMesh::cone(0.02, 0.05, 0.005).unwrap()),
        ("sphere", TriMesh::sphere(0.02, 0.004).unwrap()),
        ("cylinder", TriMesh::cylinder(0.02, 0.05, 0.005).unwrap()),
    ];
    let mut checked = 0;
    for (name, mesh) in bodies {
        let body = FacetMesh::new(mesh.clone()).unwrap();
        // |dF/dz| <= K * (area of the body): the force grows at most that fast with depth.
        let lipschitz = k * body.area();
        for rpy in [[0.3, -0.2, 0.1], [1.2, 0.4, -0.7], [0.0, 0.0, 0.0]] {
            for vertex in mesh.vertices.iter().step_by(7) {
                let rotation = pose([0.0; 3], rpy);
                // Put this vertex exactly on the surface.
                let lift = -(rotation * vertex).z;
                let at = |dz: f64| {
                    let state = descending(pose([0.0, 0.0, lift - dz], rpy), 0.05);
                    evaluate(&medium, &body, &state).wrench
                };
                let (above, on, below) = (at(-1e-9), at(0.0), at(1e-9));
                for (a, b) in [(above, on), (on, below)] {
                    let jump = (a.force - b.force).norm();
                    // Two step sizes of slack for rounding in the depth of the facets.
                    assert!(
                        jump <= 2.0 * lipschitz * 1e-9 + 1e-12 * b.force.norm(),
                        "{name} rpy {rpy:?}: jump {jump:e} N"
                    );
                    let tjump = (a.torque - b.torque).norm();
                    assert!(
                        tjump <= 2.0 * lipschitz * 1e-9 * 0.05 + 1e-12 * b.torque.norm() + 1e-15,
                        "{name}: torque jump {tjump:e}"
                    );
                }
                checked += 1;
            }
        }
    }
    assert!(checked > 50);
}

/// Largest change of the force over a 1e-9 step in `param`, and the change over
/// a 2e-6 bracket around it: a jump J at the crossing shows up whole in the
/// first and only as J * 5e-4 per 1e-9 in the slope of the second.
fn jump_and_slope(f: &dyn Fn(f64) -> nalgebra::Vector3<f64>) -> (f64, f64) {
    let (above, on, below) = (f(-1e-9), f(0.0), f(1e-9));
    let jump = (above - on).norm().max((on - below).norm());
    let slope = (f(1e-6) - f(-1e-6)).norm() / 2e-6;
    (jump, slope)
}

#[test]
fn every_effect_and_law_is_continuous_through_vertex_crossings() {
    use sandsim_law::{Effect, Effects, Law, MediumParams};
    let media = [
        (
            "drag",
            MediumParams {
                drag: 2.0,
                effects: Effects::quasi_static().with(Effect::InertialDrag),
                ..MediumParams::default()
            },
        ),
        (
            "friction",
            MediumParams {
                effects: Effects::quasi_static().with(Effect::TangentialFriction),
                ..MediumParams::default()
            },
        ),
        (
            "tangential law",
            MediumParams {
                law: Law::Tangential,
                ..MediumParams::default()
            },
        ),
    ];
    let mesh = TriMesh::cone(0.02, 0.05, 0.005).unwrap();
    let body = FacetMesh::new(mesh.clone()).unwrap();
    for (name, params) in media {
        let medium = params.validate().unwrap();
        for rpy in [[0.3, -0.2, 0.1], [1.2, 0.4, -0.7]] {
            for vertex in mesh.vertices.iter().step_by(5) {
                let lift = -(pose([0.0; 3], rpy) * vertex).z;
                let at = |dz: f64| {
                    let state = sandsim_law::BodyState::translating(
                        pose([0.0, 0.0, lift - dz], rpy),
                        nalgebra::Vector3::new(0.02, -0.01, -0.05),
                    );
                    evaluate(&medium, &body, &state).wrench.force
                };
                let (jump, slope) = jump_and_slope(&at);
                // A continuous force changes by about slope * 1e-9 over the step; 10x for rounding.
                assert!(
                    jump <= 10.0 * slope * 1e-9 + 1e-12 * at(0.0).norm(),
                    "{name} rpy {rpy:?}: jump {jump:e}, slope {slope:e}"
                );
            }
        }
    }
}

#[test]
fn rotating_bodies_are_continuous_as_facets_cross_the_leading_line() {
    use sandsim_law::{Effect, Effects, MediumParams};
    let medium = MediumParams {
        drag: 2.0,
        effects: Effects::quasi_static().with(Effect::InertialDrag),
        ..MediumParams::default()
    }
    .validate()
    .unwrap();
    let body =
        FacetMesh::new(TriMesh::cuboid(nalgebra::Vector3::new(0.05, 0.03, 0.02), 0.01).unwrap())
            .unwrap();
    for base in [0.1, 0.7, 1.9] {
        // Turning the body about x moves every facet's leading line (omega about y).
        let at = |angle: f64| {
            let state = sandsim_law::BodyState {
                world_from_body: pose([0.0, 0.0, -0.005], [base + angle, 0.2, 0.0]),
                linear_velocity: nalgebra::Vector3::new(0.01, 0.0, -0.01),
                angular_velocity: nalgebra::Vector3::new(0.0, 3.0, 0.5),
            };
            evaluate(&medium, &body, &state).wrench.force
        };
        let (jump, slope) = jump_and_slope(&at);
        assert!(
            jump <= 10.0 * slope * 1e-9 + 1e-12 * at(0.0).norm(),
            "base {base}: jump {jump:e}, slope {slope:e}"
        );
    }
}
