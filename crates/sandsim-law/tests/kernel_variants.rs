//! The compiled variants of the lane kernel (baseline, AVX2+FMA, and the
//! run-time choice, AVX-512 here) give the same wrench up to rounding.
use nalgebra::{Isometry3, Vector3};
use sandsim_law::{evaluate_with, BodyState, EvalOptions, FacetMesh, Kernel, Medium, TriMesh};

#[test]
fn variants_agree_to_rounding() {
    let medium = Medium::default();
    // A 2501-gon prism: 10 004 facets, not a multiple of 8, so the tail loop runs
    // too.
    let body = FacetMesh::new(TriMesh::prism(2501, 0.03, 0.06).unwrap()).unwrap();
    assert_ne!(body.len() % 8, 0);
    let states = [
        BodyState::translating(
            Isometry3::translation(0.0, 0.0, 0.0013),
            Vector3::new(0.0, 0.0, -0.1),
        ),
        BodyState {
            world_from_body: Isometry3::new(
                Vector3::new(0.0, 0.0, -0.02),
                Vector3::new(0.3, 0.2, 0.1),
            ),
            linear_velocity: Vector3::new(0.05, 0.02, -0.1),
            angular_velocity: Vector3::new(0.5, 2.0, 1.0),
        },
    ];
    for state in states {
        let mut results = Vec::new();
        for kernel in [Kernel::Baseline, Kernel::Avx2, Kernel::Auto] {
            let options = EvalOptions {
                kernel,
                ..EvalOptions::default()
            };
            results.push(evaluate_with(&medium, &body, &state, &options));
        }
        let reference = results[2];
        for r in &results {
            assert_eq!(r.stats, reference.stats);
            let scale = reference.wrench.force.norm();
            // FMA and summation order differ between variants: a few ulps per facet summed.
            assert!((r.wrench.force - reference.wrench.force).norm() < 1e-12 * scale);
            assert!((r.wrench.torque - reference.wrench.torque).norm() < 1e-12 * scale * 0.05);
        }
    }
}
