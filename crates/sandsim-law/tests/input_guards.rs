//! Nothing non-finite ever comes out of the kernel: a non-finite state is
//! refused, and the quasi-static force does not depend on the speed's scale
//! (the law is rate-independent), from 1e-200 to 1e150 m/s.
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use sandsim_law::{evaluate, try_evaluate, BodyState, FacetMesh, Medium, StateError, TriMesh};

fn sphere() -> FacetMesh {
    FacetMesh::new(TriMesh::sphere(0.02, 0.002).unwrap()).unwrap()
}

fn spinning(scale: f64) -> BodyState {
    BodyState {
        world_from_body: Isometry3::from_parts(
            Translation3::new(0.0, 0.0, 0.0),
            UnitQuaternion::from_euler_angles(0.2, 0.1, 0.0),
        ),
        linear_velocity: Vector3::new(0.3, 0.1, -1.0) * scale,
        angular_velocity: Vector3::new(0.0, 20.0, 10.0) * scale,
    }
}

#[test]
fn non_finite_states_are_refused() {
    let medium = Medium::default();
    let body = sphere();
    let good = spinning(1.0);
    let mut bad_pose = good;
    bad_pose.world_from_body.translation.vector.z = f64::NAN;
    let mut bad_v = good;
    bad_v.linear_velocity.x = f64::INFINITY;
    let mut bad_w = good;
    bad_w.angular_velocity.y = f64::NAN;
    for (state, err) in [
        (bad_pose, StateError::NonFinitePose),
        (bad_v, StateError::NonFiniteVelocity),
        (bad_w, StateError::NonFiniteAngularVelocity),
    ] {
        assert_eq!(try_evaluate(&medium, &body, &state).unwrap_err(), err);
        let e = evaluate(&medium, &body, &state);
        assert!(e.stats.rejected && e.wrench.is_finite());
        assert_eq!(e.wrench.force, Vector3::zeros());
    }
    assert!(!evaluate(&medium, &body, &good).stats.rejected);
}

#[test]
fn the_quasi_static_force_is_independent_of_the_speed_scale() {
    let medium = Medium::default();
    let body = sphere();
    let reference = evaluate(&medium, &body, &spinning(1.0)).wrench;
    assert!(reference.force.norm() > 0.0);
    for scale in [1e-200, 1e-160, 1e-20, 1e-3, 7.0, 1e20, 1e150] {
        let e = evaluate(&medium, &body, &spinning(scale));
        assert!(!e.stats.rejected, "scale {scale}");
        // Scaling by a power of two is exact; other scales round the twist by an ulp.
        assert!(
            (e.wrench.force - reference.force).norm() <= 1e-12 * reference.force.norm(),
            "scale {scale}: {:?}",
            e.wrench.force
        );
    }
}
