//! The final depth of a drop converges in the time step at the order the crate
//! documents (2 without drag, at least 1 with it), measured against the exact solution
//! for the facet mesh itself (the polygon's true area), so that no
//! tessellation error hides it.
mod common;

use common::*;
use rapier3d::prelude::Vector;
use sandsim_exact::impact::LinearImpact;
use sandsim_law::Medium;
use sandsim_rapier::{staggered_velocity, GranularForces};

/// Final depth of the shared cylinder dropped from `h` at `dt` into `medium`,
/// and the exact depth for its mesh.
fn drop(medium: &Medium, h: f64, dt: f32, staggered: bool) -> (f64, f64) {
    // Bottom face at the surface, entering at v0 = sqrt(2 g h); `staggered`
    // hands rapier the velocity half a substep behind (see the crate doc).
    let (mut world, body, _) = cylinder_world(0.0, dt);
    let v0 = (2.0 * G as f64 * h).sqrt();
    let start = Vector::new(0.0, 0.0, -v0 as f32);
    let start = if staggered {
        staggered_velocity(start, world.gravity, &world.integration_parameters)
    } else {
        start
    };
    world.bodies[body].set_linvel(start, true);
    let mut sand = GranularForces::new(medium.clone());
    let collider = world.colliders.iter().next().unwrap().0;
    sand.track(&world.colliders, collider, Some(RADIUS as f64 / 50.0))
        .unwrap();
    let area = bottom_area(sand.facets(collider).unwrap());
    let exact = LinearImpact::new(
        MASS as f64,
        G as f64,
        medium.pressure_gradient() * area,
        medium.drag_density() * area,
        v0,
    )
    .unwrap()
    .depth()
    .unwrap();
    for _ in 0..((2.0 / dt) as usize) {
        step(&mut world, &mut sand);
        if world.bodies[body].linvel().length() < 1e-9 {
            break;
        }
    }
    (depth(&world, body), exact)
}

/// Least-squares slope of log(error) against log(dt).
fn order(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x.ln(), b + y.ln()));
    let (mx, my) = (sx / n, sy / n);
    let (num, den) = points.iter().fold((0.0, 0.0), |(a, b), (x, y)| {
        (a + (x.ln() - mx) * (y.ln() - my), b + (x.ln() - mx).powi(2))
    });
    num / den
}

/// Errors of the final depth at each `dt`, printed, and their observed order.
fn convergence(medium: &Medium, h: f64, staggered: bool, dts: &[f32]) -> (Vec<f64>, f64) {
    let mut points = Vec::new();
    for &dt in dts {
        let (d, exact) = drop(medium, h, dt, staggered);
        let err = (d / exact - 1.0).abs();
        eprintln!(
            "C = {}, h = {h} m, staggered {staggered}, dt = {dt:.2e} s: depth {d:.7} m, exact {exact:.7} m, error {err:.2e}",
            medium.params().drag
        );
        points.push((dt as f64, err));
    }
    let p = order(&points);
    if points.len() > 1 {
        eprintln!("  observed order {p:.2}");
    }
    (points.iter().map(|p| p.1).collect(), p)
}

#[test]
fn without_drag_the_final_depth_is_second_order_in_dt() {
    let m = beads(0.0, 0.0);
    for h in [0.05, 0.2] {
        let (staggered, p) = convergence(&m, h, true, &[8e-3, 4e-3, 2e-3, 1e-3]);
        // A clean O(dt^2) error has slope 2; the stopping step scatters single
        // points (by up to a factor 2), hence 1.7.
        assert!(p > 1.7, "h={h}: order {p}");
        // Handing rapier the velocity as given (not half a substep behind)
        // costs the first-order error the crate doc predicts,
        // m v0 g h/2 / (k d - m g): 7.5e-4 of the depth at 1 ms for h = 5 cm.
        let (plain, _) = convergence(&m, h, false, &[1e-3]);
        assert!(
            plain[0] > 10.0 * staggered[3],
            "h={h}: {plain:?} vs {staggered:?}"
        );
    }
}

#[test]
fn with_drag_the_final_depth_converges() {
    // The drag impulse is integrated over the step panel by panel with the
    // half-substep lag (crate doc): observed order 1.5 to 2.1 down to the
    // f32 floor.
    let m = beads(0.0, 2.0);
    for h in [0.05, 0.2] {
        let (errors, p) = convergence(&m, h, true, &[1e-3, 5e-4, 2.5e-4, 1.25e-4]);
        // At least first order; the finest points reach rapier's f32
        // resolution of the depth (~1e-6), which flattens the slope.
        assert!(p > 1.0, "h={h}: order {p}");
        // Measured 2.4e-5 and 2.0e-5 at 1 ms.
        assert!(errors[0] < 1e-4, "h={h}: {errors:?}");
    }
}
