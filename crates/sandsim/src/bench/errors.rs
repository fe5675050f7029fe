//! The bench's error sections: force error against facets and time,
//! and the drops' final-depth error against the time step.

use std::hint::black_box;
use std::time::{Duration, Instant};

use anyhow::{anyhow, Result};
use sandsim_exact::accuracy::{self, Case, ExactShape};
use sandsim_law::{evaluate, FacetMesh, Medium};

use super::measure::{log_slope, seconds_per_call};
use super::schema::{AtEqualTime, Quadrature};
use crate::assets::IMPACT_WORLDS;
use crate::failure::Failure;

/// Largest mesh of the force section, facets (the quick run: [`FACETS_MAX_QUICK`]).
pub const FACETS_MAX: usize = 300_000;
/// Largest mesh of the force section in a quick run, facets.
pub const FACETS_MAX_QUICK: usize = 20_000;

/// Errors below this are rounding (the box's facets are exact).
pub(super) const ROUNDING: f64 = 1e-12;

pub(super) struct ForceRow {
    pub(super) case: String,
    pub(super) divisions: f64,
    pub(super) edge: f64,
    pub(super) facets: usize,
    pub(super) error: f64,
    pub(super) seconds: f64,
}

/// A convergence order per case (`None`: exact, or too few points).
pub(super) type Orders = Vec<(String, Option<f64>)>;

pub(super) fn force_section(quick: bool) -> Result<(Vec<ForceRow>, Orders, Quadrature)> {
    let medium = Medium::default();
    let budget = Duration::from_millis(if quick { 20 } else { 400 });
    let max_facets = if quick { FACETS_MAX_QUICK } else { FACETS_MAX };
    let mut rows = Vec::new();
    let mut orders = Vec::new();
    let cases = accuracy::cases();
    for case in &cases {
        let mut mine = Vec::new();
        let mut last_facets = 0;
        for n in [2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0, 256.0, 512.0] {
            let edge = case.shape.size() / n;
            let mesh = case.shape.mesh(edge)?;
            let facets = mesh.triangle_count();
            if facets > max_facets {
                break;
            }
            if facets == last_facets {
                continue;
            }
            last_facets = facets;
            let facet_mesh = FacetMesh::new(mesh)?;
            let error = worst(&medium, case, &facet_mesh)?;
            let seconds = seconds_per_call(budget, || {
                for s in &case.states {
                    black_box(evaluate(&medium, &facet_mesh, black_box(s)));
                }
            }) / case.states.len() as f64;
            mine.push(ForceRow {
                case: case.label.clone(),
                divisions: n,
                edge,
                facets,
                error,
                seconds,
            });
        }
        let order = log_slope(
            &mine.iter().map(|r| (r.edge, r.error)).collect::<Vec<_>>(),
            ROUNDING,
        );
        orders.push((case.label.clone(), order));
        rows.extend(mine);
    }
    // True-surface quadrature of the tilted cylinder (exact to rounding:
    // tests/exact_forces.rs) against its facets at about the same time.
    let tilted = cases
        .iter()
        .find(|c| matches!(c.shape, ExactShape::Cylinder { .. }) && c.label.contains("tilted"))
        .ok_or_else(|| anyhow!("no tilted cylinder case"))?;
    let k = medium.pressure_gradient();
    let quad_seconds = seconds_per_call(budget, || {
        for s in &tilted.states {
            black_box(tilted.shape.exact_force(k, 0.0, black_box(s)).ok());
        }
    }) / tilted.states.len() as f64;
    let at_equal_time = rows
        .iter()
        .filter(|r| r.case == tilted.label)
        .min_by(|a, b| {
            (a.seconds / quad_seconds)
                .ln()
                .abs()
                .total_cmp(&(b.seconds / quad_seconds).ln().abs())
        })
        .map(|r| AtEqualTime {
            facets: r.facets,
            error: r.error,
            seconds: r.seconds,
        });
    let quadrature = Quadrature {
        case: tilted.label.clone(),
        seconds_per_evaluation: quad_seconds,
        error: "rounding (the reference itself; checked against independent integrals in sandsim-exact/tests/exact_forces.rs)",
        facets_at_equal_time: at_equal_time,
    };
    Ok((rows, orders, quadrature))
}

pub(super) fn worst(medium: &Medium, case: &Case, facets: &FacetMesh) -> Result<f64> {
    Ok(accuracy::errors(medium, &case.shape, facets, &case.states)?
        .into_iter()
        .fold(0.0, f64::max))
}

pub(super) struct DropRow {
    pub(super) world: String,
    pub(super) dt: f64,
    pub(super) divisions: f64,
    pub(super) error: f64,
    pub(super) wall_per_simulated: f64,
    /// (final depth, exact final depth) of each body, m.
    pub(super) depths: Vec<(f64, f64)>,
}

pub(super) fn dynamics_section(quick: bool) -> Result<(Vec<DropRow>, Orders), Failure> {
    let dts: &[f64] = if quick {
        &[2e-3, 1e-3]
    } else {
        &[4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4]
    };
    let divisions: &[f64] = if quick { &[25.0] } else { &[25.0, 50.0] };
    let mut rows = Vec::new();
    let mut orders = Vec::new();
    for (shape, path, text) in IMPACT_WORLDS {
        let base = crate::assets::built_in(path, text)?;
        for &n in divisions {
            let mut mine = Vec::new();
            for &dt in dts {
                let mut scene = base.clone();
                scene.simulation.timestep = dt;
                // Every drop (50 cm at most) has stopped by 0.5 s.
                scene.simulation.duration = if quick { 0.4 } else { 0.5 };
                for b in &mut scene.bodies {
                    if let Some(radius) = b.radius {
                        b.resolution = Some(radius / n);
                    }
                }
                let start = Instant::now();
                let result = crate::run::simulate(&scene)?;
                let wall = start.elapsed().as_secs_f64();
                let depths: Vec<(f64, f64)> = result
                    .bodies
                    .iter()
                    .map(|b| (b.final_depth, b.exact_final_depth.unwrap_or(f64::NAN)))
                    .collect();
                let error = depths
                    .iter()
                    .map(|(d, exact)| {
                        let e = (d / exact - 1.0).abs();
                        if e.is_finite() {
                            e
                        } else {
                            f64::INFINITY
                        }
                    })
                    .fold(0.0, f64::max);
                mine.push(DropRow {
                    world: format!("{shape} drops"),
                    dt,
                    divisions: n,
                    error,
                    wall_per_simulated: wall / (result.steps as f64 * dt),
                    depths,
                });
            }
            // The error against the exact depth levels off at the mesh's own
            // error; the time step's share is the change against the finest step.
            let finest = mine.last().map(|r| r.depths.clone()).unwrap_or_default();
            let time_error: Vec<(f64, f64)> = mine[..mine.len().saturating_sub(1)]
                .iter()
                .map(|r| {
                    let e = r
                        .depths
                        .iter()
                        .zip(&finest)
                        .map(|((d, exact), (f, _))| ((d - f) / exact).abs())
                        .fold(0.0, f64::max);
                    (r.dt, e)
                })
                .collect();
            let order = log_slope(&time_error, 0.0);
            orders.push((format!("{shape} drops, facets at R/{n}"), order));
            rows.extend(mine);
        }
    }
    Ok((rows, orders))
}
