//! `sandsim figure N`: the paper's figures from simulations of the worlds in
//! `worlds/paper/` (built into the program, so it runs from any folder:
//! [`crate::assets`]).
//!
//! - Figure 1: quasi-static lowering of the fifteen intruders at U/Uc = 0,
//!   the force read back from rapier against depth, over the closed forms.
//! - Figure 2: the same at U/Uc in {-0.5, 0, 0.5, 0.8}, the force divided by
//!   `1 - U/Uc`: every airflow falls on one curve per intruder.
//! - Figure 3: impact drops of the 0.07 kg sphere and the 0.2 kg cylinder from
//!   0, 5, 20 and 50 cm across U/Uc from -1 to 0.95: the final penetration
//!   depth against U/Uc over the exact solution.
//!
//! Each writes SVG plots and `figureN.json` (every point with its exact value
//! and relative error) and fails (exit 1) if an error exceeds the figure's
//! tolerance.

use std::path::PathBuf;

use anyhow::Result;
use sandsim_law::Medium;
use serde::Serialize;
use serde_json::Value;

use sandsim_scene::{Outputs, Recording, Scene};

use crate::assets::{built_in, IMPACT_WORLDS, LOWERING_WORLDS};
use crate::failure::Failure;
use crate::plot::{xy_plot, Series};
use crate::run::simulate;

/// The airflows of figure 3, U/Uc.
pub const FIGURE3_AIRFLOWS: [f64; 9] = [-1.0, -0.5, 0.0, 0.3, 0.5, 0.7, 0.8, 0.9, 0.95];

/// Largest relative error of a lowering curve against the closed form: the
/// tessellation error at the default resolution (1/50 of the radius), which
/// `sandsim validate` measures as 6.6e-5 (cylinders, cones) and 3.5e-4
/// (spheres), with room for the f32 poses of rapier.
pub const LOWERING_TOLERANCE: f64 = 1e-3;

/// Largest relative error of a simulated final depth against the exact one:
/// the bound for drops at dt = 1 ms (measured: 5.3e-4 at worst, the
/// impact sphere's facets at R/25 being 1.4e-3 low in force).
pub const IMPACT_TOLERANCE: f64 = 5e-3;

/// What a figure produced.
pub struct FigureReport {
    /// Text table for the terminal.
    pub text: String,
    /// The JSON written to `figureN.json`.
    pub json: Value,
    /// Files written.
    pub written: Vec<PathBuf>,
    /// Whether every point met the tolerance.
    pub passed: bool,
}

/// The scene with its airflow replaced by `airflow` (U/Uc), validated.
pub fn with_airflow(scene: &Scene, airflow: f64) -> Result<Scene, Failure> {
    let mut scene = scene.clone();
    scene.medium.airflow = airflow;
    scene.validate()?;
    Ok(scene)
}

/// `figureN.json` of figures 1 and 2.
#[derive(Serialize)]
struct LoweringFigure {
    figure: u8,
    /// Largest relative error accepted.
    tolerance: f64,
    passed: bool,
    curves: Vec<LoweringCurve>,
}

/// One intruder's lowering curve at one airflow.
#[derive(Serialize)]
struct LoweringCurve {
    intruder: String,
    /// U/Uc.
    airflow: f64,
    max_relative_error: f64,
}

/// `figure3.json`.
#[derive(Serialize)]
struct ImpactFigure {
    figure: u8,
    /// Largest relative error accepted.
    tolerance: f64,
    passed: bool,
    points: Vec<ImpactRow>,
}

/// One drop at one airflow (depths and heights in m).
#[derive(Serialize)]
struct ImpactRow {
    intruder: String,
    body: String,
    height: f64,
    airflow: f64,
    final_depth: f64,
    exact_final_depth: f64,
    relative_error: f64,
}

/// Runs `jobs` on up to two threads (the machines we target have two cores).
fn parallel<T: Send>(
    jobs: Vec<Box<dyn FnOnce() -> Result<T, Failure> + Send + '_>>,
) -> Result<Vec<T>, Failure> {
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
        .clamp(1, 4);
    let mut slots: Vec<Option<Result<T, Failure>>> = (0..jobs.len()).map(|_| None).collect();
    let queue = std::sync::Mutex::new(jobs.into_iter().enumerate().collect::<Vec<_>>());
    let results = std::sync::Mutex::new(&mut slots);
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let job = queue.lock().map(|mut q| q.pop()).ok().flatten();
                let Some((i, job)) = job else { break };
                let r = job();
                if let Ok(mut slots) = results.lock() {
                    slots[i] = Some(r);
                }
            });
        }
    });
    slots
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err(Failure::Runtime(anyhow::anyhow!("a job panicked")))))
        .collect()
}

/// Depth from which a lowering sample is compared: as in `sandsim validate`
/// (shallower, few facets are submerged and the tessellation error grows).
fn compared_from(intruder: &sandsim_exact::analytic::Intruder) -> f64 {
    use sandsim_exact::analytic::Intruder;
    match *intruder {
        Intruder::Cylinder { .. } => 0.005,
        Intruder::Cone { height, .. } => 0.1 * height,
        Intruder::Sphere { radius } => 0.25 * radius,
    }
}

fn family(name: &str) -> &'static str {
    if name.starts_with("cylinder") {
        "cylinders"
    } else if name.starts_with("cone") {
        "cones"
    } else {
        "spheres"
    }
}

/// One lowering curve.
struct Curve {
    /// The body's name.
    name: String,
    /// Its largest relative error against the closed form.
    worst: f64,
    /// The force read back from rapier, (depth m, force N).
    computed: Vec<(f64, f64)>,
    /// The closed form, (depth m, force N).
    analytic: Vec<(f64, f64)>,
}

/// Worst relative error of each body's lowering curve, with the curve's
/// computed and analytic points scaled by `1 / (1 - U/Uc)` if `scaled`.
fn lowering_points(result: &Recording, medium: &Medium, scaled: bool) -> Vec<Curve> {
    let k = medium.pressure_gradient();
    let factor = if scaled { medium.airflow_factor() } else { 1.0 };
    result
        .bodies
        .iter()
        .filter_map(|b| {
            let intruder = b.intruder?;
            let from = compared_from(&intruder);
            let mut worst = 0.0f64;
            let mut computed = Vec::new();
            let every = (b.samples.len() / 25).max(1);
            // A kinematic body's force is evaluated at the start of its step.
            for (i, s) in b.samples.iter().enumerate() {
                if s.force_depth < 0.0 {
                    continue;
                }
                let exact = intruder.force(medium.law(), k, s.force_depth);
                if s.force_depth >= from && exact > 0.0 {
                    worst = worst.max((s.force.z / exact - 1.0).abs());
                }
                if i % every == 0 {
                    computed.push((s.force_depth, s.force.z / factor));
                }
            }
            let max = b.max_depth.max(0.0);
            let analytic = (0..=100)
                .map(|j| {
                    let z = max * j as f64 / 100.0;
                    (z, intruder.force(medium.law(), k, z) / factor)
                })
                .collect();
            Some(Curve {
                name: b.name.clone(),
                worst,
                computed,
                analytic,
            })
        })
        .collect()
}

/// Figure 1 (`number` 1) or 2: the lowering curves, staged in `out`.
pub fn lowering(number: u8, out: &mut Outputs) -> Result<FigureReport, Failure> {
    let worlds: Vec<(f64, &str, &str)> = if number == 1 {
        LOWERING_WORLDS
            .iter()
            .copied()
            .filter(|w| w.0 == 0.0)
            .collect()
    } else {
        LOWERING_WORLDS.to_vec()
    };
    let scenes = worlds
        .iter()
        .map(|(_, path, text)| built_in(path, text))
        .collect::<Result<Vec<_>, _>>()?;
    let jobs = scenes
        .iter()
        .map(|s| Box::new(move || simulate(s)) as Box<dyn FnOnce() -> _ + Send>)
        .collect();
    let results: Vec<Recording> = parallel(jobs)?;
    let mut text = format!(
        "Figure {number}: quasi-static lowering of the fifteen intruders{}\n",
        if number == 2 {
            ", force / (1 - U/Uc)"
        } else {
            " at U/Uc = 0"
        }
    );
    text.push_str(&format!(
        "  {:<20} {:>7} {:>12}\n",
        "intruder", "U/Uc", "max error"
    ));
    let mut rows = Vec::new();
    let mut passed = true;
    let mut plots: std::collections::BTreeMap<&str, Vec<Series>> = Default::default();
    for (((airflow, _, _), scene), result) in worlds.iter().zip(&scenes).zip(&results) {
        let medium = scene.law_medium()?;
        for (
            index,
            Curve {
                name,
                worst,
                computed,
                analytic,
            },
        ) in lowering_points(result, &medium, number == 2)
            .into_iter()
            .enumerate()
        {
            let ok = worst < LOWERING_TOLERANCE;
            passed &= ok;
            text.push_str(&format!(
                "  {name:<20} {airflow:>7} {worst:>12.2e}{}\n",
                if ok { "" } else { "  MISS" }
            ));
            rows.push(LoweringCurve {
                intruder: name.clone(),
                airflow: *airflow,
                max_relative_error: worst,
            });
            let series = plots.entry(family(&name)).or_default();
            let first = *airflow == worlds[0].0;
            series.push(Series {
                label: if number == 1 || first {
                    name.clone()
                } else {
                    String::new()
                },
                points: computed,
                markers: true,
                color: index,
            });
            if first {
                series.push(Series {
                    label: String::new(),
                    points: analytic,
                    markers: false,
                    color: index,
                });
            }
        }
    }
    let mut written = Vec::new();
    for (family, series) in &plots {
        let name = format!("figure{number}_{family}.svg");
        let title = if number == 1 {
            format!("{family}: granular force against depth (points: rapier, lines: closed form)")
        } else {
            format!("{family}: force / (1 - U/Uc), U/Uc = -0.5, 0, 0.5, 0.8 (lines: closed form)")
        };
        let y = if number == 1 {
            "granular force (N)"
        } else {
            "granular force / (1 - U/Uc) (N)"
        };
        xy_plot(
            &out.path_for(&name)?,
            &title,
            "depth of the lowest point (m)",
            y,
            series,
        )?;
        written.push(out.dir().join(name));
    }
    let json = serde_json::to_value(LoweringFigure {
        figure: number,
        tolerance: LOWERING_TOLERANCE,
        passed,
        curves: rows,
    })
    .map_err(anyhow::Error::from)?;
    written.push(write_json(out, number, &json)?);
    Ok(FigureReport {
        text,
        json,
        written,
        passed,
    })
}

fn write_json(out: &mut Outputs, number: u8, json: &Value) -> Result<PathBuf> {
    let text = serde_json::to_string_pretty(json)? + "\n";
    Ok(out.stage(&format!("figure{number}.json"), text)?)
}

/// One point of figure 3.
#[derive(Clone, Debug)]
pub struct ImpactPoint {
    /// `sphere` or `cylinder`.
    pub shape: String,
    /// Body name (carries the drop height).
    pub body: String,
    /// Drop height of the lowest point, m.
    pub height: f64,
    /// U/Uc.
    pub airflow: f64,
    /// Simulated final depth, m.
    pub simulated: f64,
    /// Exact final depth, m.
    pub exact: f64,
}

/// The simulated and exact final depths of every impact body at each airflow.
pub fn impact_points(airflows: &[f64]) -> Result<Vec<ImpactPoint>, Failure> {
    let mut scenes = Vec::new();
    for (shape, path, text) in IMPACT_WORLDS {
        let base = built_in(path, text)?;
        for &u in airflows {
            scenes.push((shape, u, with_airflow(&base, u)?));
        }
    }
    let jobs = scenes
        .iter()
        .map(|(_, _, s)| Box::new(move || simulate(s)) as Box<dyn FnOnce() -> _ + Send>)
        .collect();
    let results: Vec<Recording> = parallel(jobs)?;
    let mut points = Vec::new();
    for ((shape, u, scene), result) in scenes.iter().zip(results) {
        for (index, (body, b)) in scene.bodies.iter().zip(result.bodies).enumerate() {
            let exact = b.exact_final_depth.ok_or_else(|| {
                Failure::Runtime(anyhow::anyhow!(
                    "{}: {}: no exact solution for this body",
                    scene.file.display(),
                    body.name
                ))
            })?;
            let facets = sandsim_scene::body_facets(scene, index)?;
            let lowest = sandsim_scene::lowest_point(&facets, &body.world_from_body());
            points.push(ImpactPoint {
                shape: shape.to_string(),
                body: body.name.clone(),
                height: lowest - scene.medium.surface,
                airflow: *u,
                simulated: b.final_depth,
                exact,
            });
        }
    }
    Ok(points)
}

/// Figure 3: penetration depth against U/Uc, staged in `out`.
pub fn impact(out: &mut Outputs, airflows: &[f64]) -> Result<FigureReport, Failure> {
    let points = impact_points(airflows)?;
    let mut text = String::from(
        "Figure 3: final penetration depth against U/Uc (rapier, dt = 1 ms) and the exact solution\n",
    );
    text.push_str(&format!(
        "  {:<10} {:>6} {:>7} {:>12} {:>12} {:>10}\n",
        "intruder", "h (m)", "U/Uc", "depth (m)", "exact (m)", "error"
    ));
    let mut passed = true;
    let mut rows = Vec::new();
    for p in &points {
        let err = p.simulated / p.exact - 1.0;
        let ok = err.abs() < IMPACT_TOLERANCE;
        passed &= ok;
        text.push_str(&format!(
            "  {:<10} {:>6.2} {:>7} {:>12.6} {:>12.6} {:>10.2e}{}\n",
            p.shape,
            p.height,
            p.airflow,
            p.simulated,
            p.exact,
            err,
            if ok { "" } else { "  MISS" }
        ));
        rows.push(ImpactRow {
            intruder: p.shape.clone(),
            body: p.body.clone(),
            height: p.height,
            airflow: p.airflow,
            final_depth: p.simulated,
            exact_final_depth: p.exact,
            relative_error: err,
        });
    }
    let mut written = Vec::new();
    for (shape, path, source) in IMPACT_WORLDS {
        let base = built_in(path, source)?;
        let mut series = Vec::new();
        let bodies: Vec<&str> = base.bodies.iter().map(|b| b.name.as_str()).collect();
        for (color, name) in bodies.iter().enumerate() {
            let mine: Vec<&ImpactPoint> = points.iter().filter(|p| p.body == *name).collect();
            let Some(first) = mine.first() else { continue };
            series.push(Series {
                label: format!("h = {:.0} cm", first.height * 100.0),
                points: mine.iter().map(|p| (p.airflow, p.simulated)).collect(),
                markers: true,
                color,
            });
            // The exact curve on a fine grid of U/Uc.
            let body_index = bodies.iter().position(|b| b == name).unwrap_or(0);
            let facets = sandsim_scene::body_facets(&base, body_index)?;
            let mut exact = Vec::new();
            for j in 0..=78 {
                let u = -1.0 + 1.95 * j as f64 / 78.0;
                let scene = with_airflow(&base, u)?;
                if let Some(d) = sandsim_scene::exact_final_depth(&scene, body_index, &facets)? {
                    exact.push((u, d));
                }
            }
            series.push(Series {
                label: String::new(),
                points: exact,
                markers: false,
                color,
            });
        }
        let name = format!("figure3_{shape}.svg");
        xy_plot(
            &out.path_for(&name)?,
            &format!("{shape}: final depth against U/Uc (points: rapier, lines: exact)"),
            "U/Uc",
            "final depth of the lowest point (m)",
            &series,
        )?;
        written.push(out.dir().join(name));
    }
    let json = serde_json::to_value(ImpactFigure {
        figure: 3,
        tolerance: IMPACT_TOLERANCE,
        passed,
        points: rows,
    })
    .map_err(anyhow::Error::from)?;
    written.push(write_json(out, 3, &json)?);
    Ok(FigureReport {
        text,
        json,
        written,
        passed,
    })
}
