//! Final depths against the exact ones at steps measured in the medium's
//! time scales (`tau = sqrt(m/(K A))` of its stiffness, `m/(b v)` of the
//! drag at entry): within 0.5 % up to a quarter of the stiffness's `tau` and
//! up to one `tau` of the drag, with 1 or 4 substeps, the sensible steps of
//! the scene's time-step check. An ignored test prints the table of
//! docs/numerics.md, beyond those steps too.
mod common;

use common::*;
use rapier3d::prelude::*;
use sandsim_exact::impact::{LinearImpact, SphereDrag, SphereImpact};
use sandsim_law::Medium;
use sandsim_rapier::GranularForces;

/// One of the reference drops.
struct Case {
    what: &'static str,
    /// The body's collider (its lowest point `lowest` above its origin).
    collider: fn() -> ColliderBuilder,
    lowest: f32,
    /// Entry speed, m/s.
    v0: f64,
    drag: f64,
    /// The time scale, s.
    tau: f64,
    /// The exact final depth, m.
    exact: f64,
}

fn cases() -> Vec<Case> {
    let k = Medium::default().pressure_gradient();
    let area = std::f64::consts::PI * (RADIUS as f64).powi(2);
    let c_rho = beads(0.0, 2.0).drag_density();
    let g = G as f64;
    let cylinder = || {
        ColliderBuilder::cylinder(HALF_HEIGHT, RADIUS)
            .rotation(Vector::new(std::f32::consts::FRAC_PI_2, 0.0, 0.0))
            .mass(MASS)
    };
    let ball = || ColliderBuilder::ball(RADIUS).mass(0.07);
    let sphere = |v0: f64| {
        SphereImpact::new(0.07, g, RADIUS as f64, k, SphereDrag::Element { c_rho }, v0)
            .unwrap()
            .depth()
            .unwrap()
    };
    let v20 = (2.0 * g * 0.2).sqrt();
    vec![
        Case {
            what: "flat cylinder (0.2 kg) released at the surface, no drag: tau = sqrt(m/(K A))",
            collider: cylinder,
            lowest: HALF_HEIGHT,
            v0: 0.0,
            drag: 0.0,
            tau: (MASS as f64 / (k * area)).sqrt(),
            exact: LinearImpact::new(MASS as f64, g, k * area, 0.0, 0.0)
                .unwrap()
                .depth()
                .unwrap(),
        },
        Case {
            what:
                "sphere (0.07 kg) entering at 1.98 m/s (a 20 cm fall), C = 2: tau = sqrt(m/(K A))",
            collider: ball,
            lowest: RADIUS,
            v0: v20,
            drag: 2.0,
            tau: (0.07 / (k * area)).sqrt(),
            exact: sphere(v20),
        },
        Case {
            what: "sphere (0.07 kg) entering at 100 m/s, C = 2: tau = m/(b v), b = C rho pi R^2",
            collider: ball,
            lowest: RADIUS,
            v0: 100.0,
            drag: 2.0,
            tau: 0.07 / (c_rho * area * 100.0),
            exact: sphere(100.0),
        },
    ]
}

/// The final depth of `case` at step `dt` with `substeps`, relative to the
/// exact one, minus 1.
fn error(case: &Case, dt: f64, substeps: usize) -> f64 {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -G);
    world.integration_parameters.dt = dt as f32;
    world.integration_parameters.num_solver_iterations = substeps;
    let (body, collider) = world.insert(
        RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, case.lowest)),
        (case.collider)(),
    );
    let mut sand = GranularForces::new(beads(0.0, case.drag));
    sand.track(&world.colliders, collider, Some(RADIUS as f64 / 50.0))
        .unwrap();
    let params = world.integration_parameters;
    let start = Vector::new(0.0, 0.0, -case.v0 as f32);
    let v = sand.start_velocity(
        &world.bodies,
        &world.colliders,
        body,
        start,
        &params,
        world.gravity,
    );
    world.bodies[body].set_linvel(v, true);
    // Until it stops (held: it then never moves again; a residual velocity
    // of f32 rounding, ~2e-9 m/s, moves no f32 position), for at most 2 s
    // or 400 steps.
    for _ in 0..((2.0 / dt) as usize).max(400) {
        step(&mut world, &mut sand);
        if world.bodies[body].linvel().length() < 1e-9 {
            break;
        }
    }
    assert!(
        world.bodies[body].linvel().length() < 1e-6,
        "{}: still moving",
        case.what
    );
    let depth = case.lowest as f64 - world.bodies[body].translation().z as f64;
    depth / case.exact - 1.0
}

#[test]
fn within_half_a_percent_at_the_sensible_steps() {
    // The sensible steps of sandsim_scene::timestep: a quarter of the
    // stiffness's tau (the first two cases), one tau of the drag (the third).
    for (case, sensible) in cases().iter().zip([0.25, 0.25, 1.0]) {
        for substeps in [1, 4] {
            for fraction in [0.1, 0.5, 1.0] {
                let dt = fraction * sensible * case.tau;
                let e = error(case, dt, substeps);
                // 0.5 %: the time integration at these steps measured at up to
                // 0.35 %, plus the R/50 mesh's ~1e-4 in depth.
                assert!(
                    e.abs() < 5e-3,
                    "{}: dt {dt} s, {substeps} substeps: {e:+e}",
                    case.what
                );
            }
        }
    }
}

/// The table of docs/numerics.md ("The time step"):
/// `cargo test --release -p sandsim-rapier --test time_scales -- --ignored --nocapture`
#[test]
#[ignore = "prints the table of docs/numerics.md"]
fn table_of_errors_against_the_time_scales() {
    let ratios: [&[f64]; 3] = [
        &[0.1, 0.25, 0.5, 1.0, 1.5, 2.0],
        &[0.1, 0.25, 0.5, 1.0, 1.5, 2.0],
        &[0.25, 0.5, 1.0, 2.0, 5.0, 10.0],
    ];
    for (case, ratios) in cases().iter().zip(ratios) {
        println!("\n{} = {:.3} ms\n", case.what, case.tau * 1e3);
        println!("| dt / tau | dt (ms) | error, 1 substep | error, 4 substeps |");
        println!("|---|---|---|---|");
        for &r in ratios {
            let dt = r * case.tau;
            let (one, four) = (error(case, dt, 1), error(case, dt, 4));
            println!(
                "| {r} | {:.3} | {:+.2} % | {:+.2} % |",
                dt * 1e3,
                100.0 * one,
                100.0 * four
            );
        }
    }
}
