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
