//! Each optional effect has its exact closed form, scales as documented (airflow
//! on the quasi-static term only), and costs nothing when it is not enabled.
mod common;

use common::*;
use nalgebra::Vector3;
use sandsim_exact::analytic::{self, Intruder};
use sandsim_exact::validation::intruder_mesh;
use sandsim_law::{Effect, Effects, Law, Medium, MediumParams, evaluate};

fn medium(effects: Effects, airflow: f64) -> Medium {
    MediumParams {
        drag: 2.0,
        airflow,
        effects,
        wall_friction: 0.3,
        ..MediumParams::default()
    }
    .validate()
    .unwrap()
}

/// Tessellation error of the inscribed meshes at edge = size/150 (see analytic_agreement).
const MESH: f64 = 1e-4;

#[test]
fn drag_matches_b_v_squared_per_shape() {
    let only_drag = medium(Effects::none().with(Effect::InertialDrag), 0.0);
    let c_rho = only_drag.drag_density();
    let speed = 3.0;
    for intruder in [
        Intruder::Cylinder {
            radius: 0.0127,
            height: 0.05,
        },
        Intruder::Sphere { radius: 0.0127 },
        Intruder::Cone {
            half_angle: 30f64.to_radians(),
            height: 0.04,
        },
    ] {
        let body = intruder_mesh(&intruder, intruder.size() / 150.0).unwrap();
        for depth in [0.004, 0.01, 0.02, 0.035, 0.06] {
            let state = descending(
                pose([0.0, 0.0, intruder.lowest_offset() - depth], [0.0; 3]),
                speed,
            );
            let e = evaluate(&only_drag, &body, &state);
            let exact = intruder.drag_coefficient(c_rho, depth) * speed * speed;
            assert!(
                rel(e.wrench.force.z, exact) < MESH,
                "{intruder:?} depth {depth}: {} vs {exact}",
                e.wrench.force.z
            );
            assert_eq!(e.stats.quasi_static_facets, 0);
        }
    }
}

#[test]
fn airflow_scales_the_quasi_static_term_only() {
    let body = intruder_mesh(&Intruder::Sphere { radius: 0.02 }, 0.001).unwrap();
    let state = descending(pose([0.0, 0.0, 0.0], [0.0; 3]), 2.0);
    let qs = |u: f64| {
        evaluate(&medium(Effects::quasi_static(), u), &body, &state)
            .wrench
            .force
            .z
    };
    let drag = |u: f64| {
        evaluate(
            &medium(Effects::none().with(Effect::InertialDrag), u),
            &body,
            &state,
        )
        .wrench
        .force
        .z
    };
    let still = qs(0.0);
    for u in [-1.0, -0.5, 0.5, 0.8, 0.95, 0.999] {
        // Same facets, one scalar factor: rounding only.
        assert!(rel(qs(u), still * (1.0 - u)) < 1e-13, "U/Uc = {u}");
        assert!(rel(drag(u), drag(0.0)) < 1e-15);
        assert_eq!(analytic::airflow_factor(u), Some(1.0 - u));
    }
    assert_eq!(analytic::airflow_factor(1.0), None);
}

#[test]
fn tangential_friction_on_a_cone_is_mu_w_times_the_tangential_law() {
    // A descending cone's lateral surface leads and slides along its generators:
    // Coulomb friction mu_w K z along them integrates to mu_w times the tangential law.
    let friction_only = medium(
        Effects::quasi_static().with(Effect::TangentialFriction),
        0.0,
    );
    let plain = medium(Effects::quasi_static(), 0.0);
    let cone = Intruder::Cone {
        half_angle: 30f64.to_radians(),
        height: 0.05,
    };
    let body = intruder_mesh(&cone, cone.size() / 150.0).unwrap();
    let k = plain.pressure_gradient();
    for depth in [0.01, 0.03, 0.05] {
        let state = descending(
            pose([0.0, 0.0, cone.lowest_offset() - depth], [0.0; 3]),
            0.1,
        );
        let with = evaluate(&friction_only, &body, &state);
        let without = evaluate(&plain, &body, &state);
        let friction = with.wrench.force.z - without.wrench.force.z;
        let exact = 0.3 * cone.force(Law::Tangential, k, depth);
        assert!(
            rel(friction, exact) < MESH,
            "depth {depth}: {friction} vs {exact}"
        );
        assert!(with.stats.tangential_facets > 0 && without.stats.tangential_facets == 0);
    }
}

#[test]
fn effects_that_are_off_are_not_computed() {
    let body = intruder_mesh(&Intruder::Sphere { radius: 0.02 }, 0.002).unwrap();
    let state = sandsim_law::BodyState {
        world_from_body: pose([0.0, 0.0, 0.0], [0.2, 0.1, 0.0]),
        linear_velocity: Vector3::new(0.3, 0.1, -1.0),
        angular_velocity: Vector3::new(0.0, 2.0, 1.0),
    };
    let e = evaluate(&medium(Effects::quasi_static(), 0.0), &body, &state);
    assert!(e.stats.quasi_static_facets > 0);
    assert_eq!((e.stats.drag_facets, e.stats.tangential_facets), (0, 0));
    let e = evaluate(&medium(Effects::none(), 0.0), &body, &state);
    assert_eq!(
        e.stats.quasi_static_facets + e.stats.drag_facets + e.stats.tangential_facets,
        0
    );
    assert_eq!(e.wrench.force, Vector3::zeros());
    let all = Effects::quasi_static()
        .with(Effect::InertialDrag)
        .with(Effect::TangentialFriction);
    let e = evaluate(&medium(all, 0.0), &body, &state);
    assert!(e.stats.drag_facets > 0 && e.stats.tangential_facets > 0);
}

#[test]
fn a_body_above_the_surface_is_culled() {
    let body = intruder_mesh(&Intruder::Sphere { radius: 0.02 }, 0.002).unwrap();
    let e = evaluate(
        &Medium::default(),
        &body,
        &descending(pose([0.0, 0.0, 0.0201], [0.0; 3]), 1.0),
    );
    assert!(e.stats.culled);
    assert_eq!(e.stats.submerged_facets, 0);
    assert_eq!(e.wrench.force, Vector3::zeros());
    // Just touching, lowest point 0.1 mm deep: not culled, and the force is the
    // tiny cap force (the inscribed pole fan covers less than the true cap).
    let e = evaluate(
        &Medium::default(),
        &body,
        &descending(pose([0.0, 0.0, 0.0199], [0.0; 3]), 1.0),
    );
    let cap = analytic::sphere_force(Medium::default().pressure_gradient(), 0.02, 1e-4);
    assert!(
        !e.stats.culled && e.wrench.force.z > 0.0 && e.wrench.force.z < cap,
        "{} vs {cap}",
        e.wrench.force.z
    );
}
