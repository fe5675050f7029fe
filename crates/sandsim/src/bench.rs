//! `sandsim bench`: what each digit of accuracy costs in time.
//!
//! Every error is computed against an exact value (closed forms, or exact
//! integrals on the true surface: [`sandsim_exact::accuracy`]), never typed in.
//! Every time is measured in this run on this machine, on one core unless a
//! row says otherwise; ratios compare figures of the same run.
//!
//! Sections:
//! - **force**: for each case of [`accuracy::cases`] at facet edges `size/n`
//!   (n = 2, 4, ..., 512 up to [`FACETS_MAX`]): facets, the largest relative
//!   force error over the case's states, time per evaluation, facets per
//!   second; the convergence order (least-squares slope of log error against
//!   log edge) per case, and the true-surface quadrature of a tilted cylinder
//!   against facets at equal time;
//! - **dynamics**: the paper's drops (`worlds/paper/impact_*.toml`) at time
//!   steps 4 ms to 0.25 ms and facet edges R/25 and R/50: the worst final-depth
//!   error against the exact solution, and wall time per simulated second;
//! - **effects**: a 10k-facet sphere, turning and moving obliquely, with the
//!   quasi-static term alone, plus drag, plus tangential friction; and the
//!   cost of bodies away from the sand in a rapier world;
//! - **kernel**: facet evaluations per second on a 10k-facet mesh (half
//!   submerged, buried, tilted and spinning; the kernel as used and its lane
//!   loop alone, every facet visited), the same law in NumPy (`bench/numpy_law.py`, run with `--python` or `python3`) and
//!   the ratio, and with the `parallel` feature the speed-up on large meshes.

use std::hint::black_box;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context, Result};
use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::*;
use sandsim_exact::accuracy::{self, Case, ExactShape};
use sandsim_law::{
    evaluate, evaluate_with, BodyState, Effect, Effects, EvalOptions, FacetMesh, Medium,
    MediumParams, TriMesh,
};
use sandsim_rapier::GranularForces;
use serde_json::{json, Value};

use crate::cli::Failure;
use crate::figure::IMPACT_WORLDS;
use crate::plot::{loglog_plot, Series};
use crate::run;

/// Largest mesh of the force section, facets (the quick run: [`FACETS_MAX_QUICK`]).
pub const FACETS_MAX: usize = 300_000;
/// Largest mesh of the force section in a quick run, facets.
pub const FACETS_MAX_QUICK: usize = 20_000;

/// The NumPy reference script, found beside the sources or under `./bench`.
const NUMPY_SCRIPT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../bench/numpy_law.py");

/// Markers of the section `--readme` replaces.
pub const README_BEGIN: &str = "<!-- sandsim bench: begin -->";
/// End marker, see [`README_BEGIN`].
pub const README_END: &str = "<!-- sandsim bench: end -->";

/// How much to measure.
#[derive(Clone, Debug)]
pub struct Options {
    /// A short run (fewer resolutions and time steps, shorter timings): for tests.
    pub quick: bool,
    /// The Python with NumPy for the reference (default `python3`).
    pub python: Option<PathBuf>,
}

/// What the bench produced.
pub struct Report {
    /// bench.json's content.
    pub json: Value,
    /// The text for the terminal.
    pub text: String,
    /// The Markdown section (tables, figures) for the README.
    pub markdown: String,
    /// Files written.
    pub written: Vec<PathBuf>,
}

/// Seconds per call of `f`: the median over 5 rounds of the mean over as
/// many calls as fill `budget / 5` (at least one).
fn seconds_per_call(budget: Duration, mut f: impl FnMut()) -> f64 {
    f(); // warm caches and lazy tables
    let round = budget / 5;
    let mut means: Vec<f64> = (0..5)
        .map(|_| {
            let start = Instant::now();
            let mut calls = 0u32;
            while calls == 0 || start.elapsed() < round {
                f();
                calls += 1;
            }
            start.elapsed().as_secs_f64() / calls as f64
        })
        .collect();
    means.sort_by(f64::total_cmp);
    means[2]
}

/// Least-squares slope of log(y) against log(x) over the finite, positive
/// points with `y > floor` (at least 3); `None` if too few.
fn log_slope(points: &[(f64, f64)], floor: f64) -> Option<f64> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0 && *y > floor)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    Some(sxy / sxx)
}

/// Errors below this are rounding (the box's facets are exact).
const ROUNDING: f64 = 1e-12;

struct ForceRow {
    case: String,
    divisions: f64,
    edge: f64,
    facets: usize,
    error: f64,
    seconds: f64,
}

/// A convergence order per case (`None`: exact, or too few points).
type Orders = Vec<(String, Option<f64>)>;

fn force_section(quick: bool) -> Result<(Vec<ForceRow>, Orders, Value)> {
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
        .map(|r| json!({"facets": r.facets, "error": r.error, "seconds": r.seconds}));
    let quadrature = json!({
        "case": tilted.label,
        "seconds_per_evaluation": quad_seconds,
        "error": "rounding (the reference itself; checked against independent integrals in sandsim-law/tests/exact_forces.rs)",
        "facets_at_equal_time": at_equal_time,
    });
    Ok((rows, orders, quadrature))
}

fn worst(medium: &Medium, case: &Case, facets: &FacetMesh) -> Result<f64> {
    Ok(accuracy::errors(medium, &case.shape, facets, &case.states)?
        .into_iter()
        .fold(0.0, f64::max))
}

struct DropRow {
    world: String,
    dt: f64,
    divisions: f64,
    error: f64,
    wall_per_simulated: f64,
    /// (final depth, exact final depth) of each body, m.
    depths: Vec<(f64, f64)>,
}

fn dynamics_section(quick: bool) -> Result<(Vec<DropRow>, Orders), Failure> {
    let dts: &[f64] = if quick {
        &[2e-3, 1e-3]
    } else {
        &[4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4]
    };
    let divisions: &[f64] = if quick { &[25.0] } else { &[25.0, 50.0] };
    let mut rows = Vec::new();
    let mut orders = Vec::new();
    for (shape, path, text) in IMPACT_WORLDS {
        let base = crate::scene::parse(text, &PathBuf::from(format!("{path} (built in)")))?;
        for &n in divisions {
            let mut mine = Vec::new();
            for &dt in dts {
                let mut scene = base.clone();
                scene.simulation.timestep = dt;
                // Every drop (50 cm at most) has stopped by 0.5 s.
                scene.simulation.duration = if quick { 0.4 } else { 0.5 };
                for b in &mut scene.bodies {
                    if let Some(size) = b.shape.size() {
                        b.resolution = Some(size / n);
                    }
                }
                let start = Instant::now();
                let result = run::simulate(&scene, false)?;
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

/// A UV sphere of about `target` facets, radius 5 cm.
fn sphere(target: usize) -> Result<FacetMesh> {
    let r = 0.05;
    let e = r * (4.0 * std::f64::consts::PI.powi(2) / target as f64).sqrt();
    Ok(FacetMesh::new(TriMesh::sphere(r, e)?)?)
}

fn effects_section(quick: bool) -> Result<Value> {
    let budget = Duration::from_millis(if quick { 20 } else { 500 });
    let body = sphere(10_000)?;
    let state = BodyState {
        world_from_body: Isometry3::new(Vector3::zeros(), Vector3::new(0.3, 0.2, 0.0)),
        linear_velocity: Vector3::new(0.05, 0.0, -0.1),
        angular_velocity: Vector3::new(0.0, 2.0, 1.0),
    };
    let variants = [
        ("quasi-static", Effects::quasi_static()),
        (
            "+ inertial drag",
            Effects::quasi_static().with(Effect::InertialDrag),
        ),
        (
            "+ drag + tangential friction",
            Effects::quasi_static()
                .with(Effect::InertialDrag)
                .with(Effect::TangentialFriction),
        ),
    ];
    let mut out = Vec::new();
    let mut base = None;
    for (label, effects) in variants {
        let medium = MediumParams {
            drag: 2.0,
            wall_friction: 0.3,
            effects,
            ..MediumParams::default()
        }
        .validate()?;
        let seconds = seconds_per_call(budget, || {
            black_box(evaluate(&medium, &body, black_box(&state)));
        });
        let base = *base.get_or_insert(seconds);
        out.push(json!({"effects": label, "seconds_per_evaluation": seconds, "relative": seconds / base}));
    }
    let away = away_section(quick)?;
    Ok(json!({"facets": body.len(), "per_evaluation": out, "bodies_away": away}))
}

/// Seconds per step of a rapier world: one sphere settling into the sand,
/// plus `extra` spheres falling from 10 m (still 5 m up after 1 s), tracked
/// by the plugin or not.
fn world_step_seconds(extra: usize, tracked: bool, steps: usize) -> Result<f64> {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -9.81);
    world.integration_parameters.dt = 1e-3;
    let mut sand = GranularForces::new(Medium::default());
    let (_, c) = world.insert(
        RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, 0.02)),
        ColliderBuilder::ball(0.0254).mass(0.2),
    );
    sand.track(&world.colliders, c, None)?;
    for i in 0..extra {
        let (x, y) = ((i % 10) as f32 * 0.2, (i / 10) as f32 * 0.2);
        let (_, c) = world.insert(
            RigidBodyBuilder::dynamic().translation(Vector::new(x, y, 10.0)),
            ColliderBuilder::ball(0.0254).mass(0.2),
        );
        if tracked {
            sand.track(&world.colliders, c, None)?;
        }
    }
    let start = Instant::now();
    for _ in 0..steps {
        sand.apply(
            &mut world.bodies,
            &world.colliders,
            &world.integration_parameters,
            world.gravity,
        );
        world.step();
    }
    Ok(start.elapsed().as_secs_f64() / steps as f64)
}

fn away_section(quick: bool) -> Result<Value> {
    let (extra, steps) = if quick { (20, 50) } else { (100, 1000) };
    // Interleaved rounds, medians: the machine's noise hits all three alike.
    let mut t = [Vec::new(), Vec::new(), Vec::new()];
    for _ in 0..if quick { 1 } else { 5 } {
        t[0].push(world_step_seconds(0, true, steps)?);
        t[1].push(world_step_seconds(extra, false, steps)?);
        t[2].push(world_step_seconds(extra, true, steps)?);
    }
    let [alone, untracked, tracked] = t.map(|mut v| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    });
    Ok(json!({
        "bodies": extra,
        "one_body_in_sand_seconds_per_step": alone,
        "plus_bodies_untracked_seconds_per_step": untracked,
        "plus_bodies_tracked_seconds_per_step": tracked,
        "plugin_seconds_per_body_away_per_step": (tracked - untracked) / extra as f64,
        "rapier_seconds_per_body_per_step": (untracked - alone) / extra as f64,
    }))
}

struct KernelFigures {
    json: Value,
    text: String,
}

fn kernel_section(quick: bool, python: Option<&Path>, out: &Path) -> Result<KernelFigures> {
    let budget = Duration::from_millis(if quick { 20 } else { 1000 });
    let medium = Medium::default();
    let body = sphere(10_000)?;
    let n = body.len();
    let half = BodyState::translating(
        Isometry3::translation(0.0, 0.0, 0.0013),
        Vector3::new(0.0, 0.0, -0.1),
    );
    let buried = BodyState::translating(
        Isometry3::translation(0.0, 0.0, -0.2),
        Vector3::new(0.0, 0.0, -0.1),
    );
    // Tilted, descending obliquely and spinning: the leading line crosses the
    // body and every facet's lead test depends on the rotation.
    let spinning = BodyState {
        world_from_body: Isometry3::new(Vector3::zeros(), Vector3::new(0.3, 0.2, 0.0)),
        linear_velocity: Vector3::new(0.05, 0.0, -0.1),
        angular_velocity: Vector3::new(0.0, 2.0, 1.0),
    };
    let mut text = format!(
        "kernel, {n}-facet sphere, one core (facets per second = {n} / time per evaluation):
"
    );
    let mut cases = serde_json::Map::new();
    let mut t_half = f64::NAN;
    for (name, state) in [
        ("half_submerged", &half),
        ("buried", &buried),
        ("tilted_spinning", &spinning),
    ] {
        let stats = evaluate(&medium, &body, state).stats;
        let time = |group_sums: bool| {
            let options = EvalOptions {
                group_sums,
                ..EvalOptions::default()
            };
            seconds_per_call(budget, || {
                black_box(evaluate_with(&medium, &body, black_box(state), &options));
            })
        };
        let (t_kernel, t_lanes) = (time(true), time(false));
        if name == "half_submerged" {
            t_half = t_kernel;
        }
        text += &format!(
            "  {}: {:.1} us = {:.2e} facets/s ({:.0} % of the facets summed by whole groups, {} clipped); the lane loop alone (every facet visited) {:.1} us = {:.2e} facets/s\n",
            name.replace('_', " "),
            t_kernel * 1e6,
            n as f64 / t_kernel,
            100.0 * stats.grouped_facets as f64 / n as f64,
            stats.clipped_facets,
            t_lanes * 1e6,
            n as f64 / t_lanes
        );
        cases.insert(
            name.to_string(),
            json!({
                "seconds_per_evaluation": t_kernel,
                "facets_per_second": n as f64 / t_kernel,
                "grouped_facets": stats.grouped_facets,
                "clipped_facets": stats.clipped_facets,
                "lane_loop_alone": {"seconds_per_evaluation": t_lanes, "facets_per_second": n as f64 / t_lanes},
            }),
        );
    }
    let numpy = numpy_reference(&medium, &body, &half, python, out, quick);
    let numpy_json = match &numpy {
        Ok(np) => {
            let ours = evaluate(&medium, &body, &half).wrench;
            // Relative force difference, and the torque difference over the
            // torque scale |F| x radius (0.05 m): one figure for both.
            let agree = ((np.force - ours.force).norm() / ours.force.norm())
                .max((np.torque - ours.torque).norm() / ours.force.norm() / 0.05);
            text += &format!(
                "  NumPy {} (bench/numpy_law.py), same mesh and state: {:.0} us per evaluation; sandsim is {:.0}x faster; results agree to {agree:.1e}\n",
                np.version,
                np.seconds * 1e6,
                np.seconds / t_half
            );
            json!({"numpy": np.version, "seconds_per_evaluation": np.seconds,
                   "ratio": np.seconds / t_half, "agreement": agree})
        }
        Err(e) => {
            text += &format!("  NumPy reference not run: {e:#}\n");
            json!({"error": format!("{e:#}")})
        }
    };
    let parallel = parallel_speedup(&medium, quick)?;
    if let Some(p) = &parallel {
        text += &format!("  {p}\n");
    }
    Ok(KernelFigures {
        json: json!({
            "facets": n,
            "cases": cases,
            "numpy_reference": numpy_json,
            "parallel": parallel,
        }),
        text,
    })
}

#[cfg(feature = "parallel")]
fn parallel_speedup(medium: &Medium, quick: bool) -> Result<Option<String>> {
    let budget = Duration::from_millis(if quick { 20 } else { 1000 });
    let threads = rayon::current_num_threads();
    let mut parts = Vec::new();
    for target in [100_000usize, 1_000_000] {
        if quick && target > 100_000 {
            continue;
        }
        let body = sphere(target)?;
        let half = BodyState::translating(
            Isometry3::translation(0.0, 0.0, 0.0013),
            Vector3::new(0.0, 0.0, -0.1),
        );
        // Interleaved rounds, the median ratio: the second core of a shared
        // machine comes and goes (steal time), and hits both alike.
        let mut rounds = Vec::new();
        for _ in 0..if quick { 1 } else { 7 } {
            let one_thread = EvalOptions {
                parallel: false,
                ..EvalOptions::default()
            };
            let serial = seconds_per_call(budget / 4, || {
                black_box(evaluate_with(medium, &body, black_box(&half), &one_thread));
            });
            let par = seconds_per_call(budget / 4, || {
                black_box(evaluate(medium, &body, black_box(&half)));
            });
            rounds.push((serial / par, serial, par));
        }
        rounds.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (_, serial, par) = rounds[rounds.len() / 2];
        parts.push(format!(
            "{} facets {:.2}x ({:.0} -> {:.0} us)",
            body.len(),
            serial / par,
            serial * 1e6,
            par * 1e6
        ));
    }
    Ok(Some(format!(
        "parallel feature, {threads} threads: {}",
        parts.join(", ")
    )))
}

#[cfg(not(feature = "parallel"))]
fn parallel_speedup(_: &Medium, _: bool) -> Result<Option<String>> {
    Ok(None)
}

struct NumpyResult {
    force: Vector3<f64>,
    torque: Vector3<f64>,
    seconds: f64,
    version: String,
}

fn numpy_reference(
    medium: &Medium,
    body: &FacetMesh,
    state: &BodyState,
    python: Option<&Path>,
    out: &Path,
    quick: bool,
) -> Result<NumpyResult> {
    let script = [
        PathBuf::from(NUMPY_SCRIPT),
        PathBuf::from("bench/numpy_law.py"),
    ]
    .into_iter()
    .find(|p| p.is_file())
    .ok_or_else(|| anyhow!("bench/numpy_law.py not found"))?;
    let mesh_path = out.join("numpy_mesh.bin");
    let mut bytes = Vec::with_capacity(body.len() * 72);
    for t in (0..body.len()).map(|i| body.facet(i)) {
        for p in t {
            for c in p.coords.iter() {
                bytes.extend_from_slice(&c.to_le_bytes());
            }
        }
    }
    std::fs::write(&mesh_path, bytes)
        .with_context(|| format!("cannot write {}", mesh_path.display()))?;
    let rotation = state.world_from_body.rotation.to_rotation_matrix();
    let case = json!({
        "triangles": mesh_path,
        "rotation": rotation.matrix().transpose().as_slice(), // row-major
        "translation": state.world_from_body.translation.vector.as_slice(),
        "velocity": state.linear_velocity.as_slice(),
        "surface": medium.surface(),
        "k": medium.pressure_gradient(),
        "seconds": if quick { 0.2 } else { 3.0 },
    });
    let case_path = out.join("numpy_case.json");
    std::fs::write(&case_path, case.to_string())?;
    let python = python.map_or_else(|| PathBuf::from("python3"), Path::to_path_buf);
    let output = std::process::Command::new(&python)
        .arg(&script)
        .arg(&case_path)
        .output()
        .with_context(|| format!("cannot start {}", python.display()))?;
    let _ = std::fs::remove_file(&mesh_path);
    let _ = std::fs::remove_file(&case_path);
    if !output.status.success() {
        let err = String::from_utf8_lossy(&output.stderr);
        return Err(anyhow!(
            "{} {} failed (needs NumPy: pip install numpy, or --python PATH): {}",
            python.display(),
            script.display(),
            err.lines().last().unwrap_or("")
        ));
    }
    let v: Value = serde_json::from_slice(&output.stdout).context("NumPy reference output")?;
    let vec3 = |key: &str| -> Result<Vector3<f64>> {
        let a = v[key]
            .as_array()
            .filter(|a| a.len() == 3)
            .ok_or_else(|| anyhow!("NumPy reference: no {key}"))?;
        Ok(Vector3::from_iterator(
            a.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)),
        ))
    };
    Ok(NumpyResult {
        force: vec3("force")?,
        torque: vec3("torque")?,
        seconds: v["seconds_per_evaluation"]
            .as_f64()
            .ok_or_else(|| anyhow!("NumPy reference: no time"))?,
        version: v["numpy"].as_str().unwrap_or("?").to_string(),
    })
}

fn sci(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.2e}")
    } else {
        "inf".into()
    }
}

fn order_text(order: Option<f64>) -> String {
    order.map_or("exact (rounding only)".into(), |o| format!("{o:.2}"))
}

/// Runs every section, writes bench.json, the plots and the Markdown to `out`.
pub fn run(out: &Path, options: &Options) -> Result<Report, Failure> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let quick = options.quick;
    let (rows, orders, quadrature) = force_section(quick)?;
    let (drops, drop_orders) = dynamics_section(quick)?;
    let effects = effects_section(quick)?;
    let kernel = kernel_section(quick, options.python.as_deref(), out)?;

    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|c| {
            c.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let machine = format!(
        "machine: {cpu}, {cores} cores; kernel variant {}",
        sandsim_law::Kernel::Auto.variant()
    );
    let mut text = format!(
        "{machine}\nforce accuracy against cost (one core; errors against exact values):\n"
    );
    let mut md = format!(
        "Measured by `sandsim bench` on one core ({machine}); errors against exact values \
         (closed forms, or exact integrals on the true surface), never typed in.\n\n\
         | case | facets | edge | largest force error | time per evaluation | facets/s |\n\
         |---|---:|---:|---:|---:|---:|\n"
    );
    for r in &rows {
        let line = format!(
            "{} | {} | size/{} | {} | {:.2} us | {:.2e}",
            r.case,
            r.facets,
            r.divisions,
            sci(r.error),
            r.seconds * 1e6,
            r.facets as f64 / r.seconds
        );
        text += &format!("  {line}\n");
        md += &format!("| {line} |\n");
    }
    md += "\nConvergence order of the force error in the facet edge (least-squares slope):\n\n";
    text += "convergence order (force error against facet edge):\n";
    for (label, order) in &orders {
        text += &format!("  {label}: {}\n", order_text(*order));
        md += &format!("- {label}: {}\n", order_text(*order));
    }
    let q = &quadrature;
    let quad_line = format!(
        "true-surface quadrature, {}: {:.2} us per evaluation, exact to rounding; facets at about that time: {}",
        q["case"].as_str().unwrap_or(""),
        q["seconds_per_evaluation"].as_f64().unwrap_or(f64::NAN) * 1e6,
        match q["facets_at_equal_time"].as_object() {
            Some(f) => format!(
                "{} facets, error {}",
                f["facets"],
                sci(f["error"].as_f64().unwrap_or(f64::NAN))
            ),
            None => "none".into(),
        }
    );
    text += &format!("{quad_line}\n");
    md += &format!("\n{quad_line}.\n");

    text += "dynamics (the paper's drops: worst final-depth error against the exact solution):\n";
    md += "\n| drops | facets | dt | worst final-depth error | wall time per simulated second |\n|---|---:|---:|---:|---:|\n";
    for d in &drops {
        let line = format!(
            "{} | R/{} | {} ms | {} | {:.3} s",
            d.world,
            d.divisions,
            d.dt * 1e3,
            sci(d.error),
            d.wall_per_simulated
        );
        text += &format!("  {line}\n");
        md += &format!("| {line} |\n");
    }
    md += "\nConvergence order in the time step of the final depth (its change against the finest step; the error against the exact depth levels off at the mesh's own error):\n\n";
    for (label, order) in &drop_orders {
        let o = order.map_or("n/a".into(), |o| format!("{o:.2}"));
        text += &format!("  order in dt (against the finest step), {label}: {o}\n");
        md += &format!("- {label}: {o}\n");
    }

    text += &format!(
        "effects, {}-facet sphere turning and moving obliquely:\n",
        effects["facets"]
    );
    md += &format!(
        "\n| effects ({}-facet sphere, turning, oblique) | time per evaluation | relative |\n|---|---:|---:|\n",
        effects["facets"]
    );
    for e in effects["per_evaluation"].as_array().into_iter().flatten() {
        let line = format!(
            "{} | {:.1} us | {:.2}",
            e["effects"].as_str().unwrap_or(""),
            e["seconds_per_evaluation"].as_f64().unwrap_or(f64::NAN) * 1e6,
            e["relative"].as_f64().unwrap_or(f64::NAN)
        );
        text += &format!("  {line}\n");
        md += &format!("| {line} |\n");
    }
    let a = &effects["bodies_away"];
    let us = |k: &str| a[k].as_f64().unwrap_or(f64::NAN) * 1e6;
    let away_line = format!(
        "bodies away from the sand: one sphere in the sand {:.1} us per step; with {} spheres falling 5 to 10 m up, untracked {:.1} us, tracked by the plugin {:.1} us: {:.3} us per tracked body away (rapier's own cost {:.3} us per body)",
        us("one_body_in_sand_seconds_per_step"),
        a["bodies"],
        us("plus_bodies_untracked_seconds_per_step"),
        us("plus_bodies_tracked_seconds_per_step"),
        us("plugin_seconds_per_body_away_per_step"),
        us("rapier_seconds_per_body_per_step"),
    );
    text += &format!("{away_line}\n");
    md += &format!("\n{away_line}.\n");
    text += &kernel.text;
    md += &format!("\n- {}\n", kernel.text.trim_end().replace("\n  ", "\n  - "));

    let mut written = Vec::new();
    // Pareto plot: error against time per evaluation, one series per case.
    let series = marked_lines(orders.iter().map(|(label, _)| {
        let points = rows
            .iter()
            .filter(|r| &r.case == label && r.error > ROUNDING)
            .map(|r| (r.seconds * 1e6, r.error))
            .collect();
        (label.clone(), points)
    }));
    let pareto = out.join("pareto.svg");
    loglog_plot(
        &pareto,
        "Force error against cost (facets)",
        "time per evaluation (us)",
        "largest relative force error",
        &series,
    )?;
    written.push(pareto);
    let series = marked_lines(drop_orders.iter().map(|(label, _)| {
        let points = drops
            .iter()
            .filter(|d| {
                label.starts_with(&d.world) && label.ends_with(&format!("R/{}", d.divisions))
            })
            .map(|d| (d.wall_per_simulated, d.error))
            .collect();
        (label.clone(), points)
    }));
    let dyn_plot = out.join("dynamics.svg");
    loglog_plot(
        &dyn_plot,
        "Final-depth error against cost (time steps 4 ms to 0.25 ms)",
        "wall time per simulated second (s)",
        "worst final-depth error",
        &series,
    )?;
    written.push(dyn_plot);

    let json = json!({
        "machine": machine,
        "quick": quick,
        "force": rows.iter().map(|r| json!({
            "case": r.case, "edge_divisions": r.divisions, "edge_length": r.edge, "facets": r.facets,
            "error": r.error, "seconds_per_evaluation": r.seconds,
            "facets_per_second": r.facets as f64 / r.seconds,
        })).collect::<Vec<_>>(),
        "convergence_order": orders.iter().map(|(l, o)| json!({"case": l, "order": o})).collect::<Vec<_>>(),
        "quadrature": quadrature,
        "dynamics": drops.iter().map(|d| json!({
            "world": d.world, "facet_edge_divisions": d.divisions, "timestep": d.dt,
            "error": d.error, "wall_seconds_per_simulated_second": d.wall_per_simulated,
        })).collect::<Vec<_>>(),
        "dynamics_order": drop_orders.iter().map(|(l, o)| json!({"case": l, "order": o})).collect::<Vec<_>>(),
        "effects": effects,
        "kernel": kernel.json,
    });
    let json_path = out.join("bench.json");
    std::fs::write(
        &json_path,
        serde_json::to_string_pretty(&json).context("json")?,
    )
    .with_context(|| format!("cannot write {}", json_path.display()))?;
    written.push(json_path);
    md += "\n![force error against time per evaluation](docs/bench/pareto.svg)\n\
           ![final-depth error against wall time](docs/bench/dynamics.svg)\n";
    let md_path = out.join("accuracy_and_cost.md");
    std::fs::write(&md_path, &md).with_context(|| format!("cannot write {}", md_path.display()))?;
    written.push(md_path);
    Ok(Report {
        json,
        text,
        markdown: md,
        written,
    })
}

/// Each (label, points) as markers joined by a line of one colour; empty ones left out.
fn marked_lines(curves: impl Iterator<Item = (String, Vec<(f64, f64)>)>) -> Vec<Series> {
    let mut series = Vec::new();
    for (color, (label, points)) in curves.enumerate() {
        if points.is_empty() {
            continue;
        }
        series.push(Series {
            label,
            points: points.clone(),
            markers: true,
            color,
        });
        series.push(Series {
            label: String::new(),
            points,
            markers: false,
            color,
        });
    }
    series
}

/// Replaces the text between [`README_BEGIN`] and [`README_END`] in `readme`
/// with `markdown`.
pub fn update_readme(readme: &Path, markdown: &str) -> Result<()> {
    let text = std::fs::read_to_string(readme)
        .with_context(|| format!("cannot read {}", readme.display()))?;
    let (Some(b), Some(e)) = (text.find(README_BEGIN), text.find(README_END)) else {
        return Err(anyhow!(
            "{}: no section marked {README_BEGIN} ... {README_END}",
            readme.display()
        ));
    };
    if e < b {
        return Err(anyhow!(
            "{}: {README_END} comes before {README_BEGIN}",
            readme.display()
        ));
    }
    let new = format!("{}{README_BEGIN}\n{markdown}{}", &text[..b], &text[e..]);
    let mut f = std::fs::File::create(readme)
        .with_context(|| format!("cannot write {}", readme.display()))?;
    f.write_all(new.as_bytes())?;
    Ok(())
}
