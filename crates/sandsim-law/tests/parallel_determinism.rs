//! With the `parallel` feature, a large mesh's wrench is the same to the bit
//! on rayon's threads as on one (chunks are summed in a fixed order).
#![cfg(feature = "parallel")]
use nalgebra::{Isometry3, Vector3};
use sandsim_law::{
    evaluate, evaluate_with, BodyState, EvalOptions, FacetMesh, Medium, TriMesh,
    PARALLEL_MIN_FACETS,
};

#[test]
fn threads_do_not_change_the_wrench() {
    let body = FacetMesh::new(TriMesh::sphere(0.05, 0.0006).unwrap()).unwrap();
    assert!(body.len() >= 4 * PARALLEL_MIN_FACETS, "{}", body.len());
    let medium = Medium::default();
    let state = BodyState {
        world_from_body: Isometry3::new(Vector3::new(0.0, 0.0, 0.001), Vector3::new(0.3, 0.2, 0.1)),
        linear_velocity: Vector3::new(0.05, 0.02, -0.1),
        angular_velocity: Vector3::new(0.5, 2.0, 1.0),
    };
    let one_thread = EvalOptions {
        parallel: false,
        ..EvalOptions::default()
    };
    let serial = evaluate_with(&medium, &body, &state, &one_thread);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap();
    let parallel = pool.install(|| evaluate(&medium, &body, &state));
    assert!(serial.wrench.force.norm() > 0.0 && !serial.stats.rejected);
    assert_eq!(serial, parallel);
}
