//! `sandsim bench`: what each digit of accuracy costs in time.
//!
//! Every error is computed against an exact value (closed forms, or exact
//! integrals on the true surface: [`sandsim_exact::accuracy`]), never typed in.
//! Every time is measured in this run on this machine, on one core unless a
//! row says otherwise; ratios compare figures of the same run.
//!
//! Sections:
//! - **force**: for each case of [`sandsim_exact::accuracy::cases`] at facet edges `size/n`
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
//!   loop alone, every facet visited), the same law in NumPy (`numpy_law.py` beside this file, run with `--python` or `python3`) and
//!   the ratio, and with the `parallel` feature the speed-up on large meshes.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{anyhow, Context, Result};
use sandsim_scene::Outputs;
use serde_json::Value;

use crate::failure::Failure;
use crate::plot::{loglog_plot, Series};

mod cost;
mod errors;
mod kernel;
mod measure;
mod schema;

use cost::effects_section;
use errors::{dynamics_section, force_section, ROUNDING};
pub use errors::{FACETS_MAX, FACETS_MAX_QUICK};
use kernel::kernel_section;
use schema::{BenchJson, DropJson, ForceJson, OrderJson};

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
    /// The Markdown section (tables, figures) for docs/performance.md.
    pub markdown: String,
    /// Files written.
    pub written: Vec<PathBuf>,
}

pub(super) fn sci(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.2e}")
    } else {
        "inf".into()
    }
}

pub(super) fn order_text(order: Option<f64>) -> String {
    order.map_or("exact (rounding only)".into(), |o| format!("{o:.2}"))
}

/// Runs every section; stages bench.json, the plots and the Markdown in
/// `out` (written at its commit).
pub fn run(out: &mut Outputs, options: &Options) -> Result<Report, Failure> {
    let quick = options.quick;
    let (rows, orders, quadrature) = force_section(quick)?;
    let (drops, drop_orders) = dynamics_section(quick)?;
    let effects = effects_section(quick)?;
    let kernel = kernel_section(quick, options.python.as_deref())?;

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
        q.case,
        q.seconds_per_evaluation * 1e6,
        match &q.facets_at_equal_time {
            Some(f) => format!("{} facets, error {}", f.facets, sci(f.error)),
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
        effects.facets
    );
    md += &format!(
        "\n| effects ({}-facet sphere, turning, oblique) | time per evaluation | relative |\n|---|---:|---:|\n",
        effects.facets
    );
    for e in &effects.per_evaluation {
        let line = format!(
            "{} | {:.1} us | {:.2}",
            e.effects,
            e.seconds_per_evaluation * 1e6,
            e.relative
        );
        text += &format!("  {line}\n");
        md += &format!("| {line} |\n");
    }
    let a = &effects.bodies_away;
    let away_line = format!(
        "bodies away from the sand: one sphere in the sand {:.1} us per step; with {} spheres falling 5 to 10 m up, untracked {:.1} us, tracked by the plugin {:.1} us: {:.3} us per tracked body away (rapier's own cost {:.3} us per body)",
        a.one_body_in_sand_seconds_per_step * 1e6,
        a.bodies,
        a.plus_bodies_untracked_seconds_per_step * 1e6,
        a.plus_bodies_tracked_seconds_per_step * 1e6,
        a.plugin_seconds_per_body_away_per_step * 1e6,
        a.rapier_seconds_per_body_per_step * 1e6,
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
    loglog_plot(
        &out.path_for("pareto.svg")?,
        "Force error against cost (facets)",
        "time per evaluation (us)",
        "largest relative force error",
        &series,
    )?;
    written.push(out.dir().join("pareto.svg"));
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
    loglog_plot(
        &out.path_for("dynamics.svg")?,
        "Final-depth error against cost (time steps 4 ms to 0.25 ms)",
        "wall time per simulated second (s)",
        "worst final-depth error",
        &series,
    )?;
    written.push(out.dir().join("dynamics.svg"));

    let order_json = |orders: &[(String, Option<f64>)]| {
        orders
            .iter()
            .map(|(case, order)| OrderJson {
                case: case.clone(),
                order: *order,
            })
            .collect()
    };
    let json = serde_json::to_value(BenchJson {
        machine,
        quick,
        force: rows
            .iter()
            .map(|r| ForceJson {
                case: r.case.clone(),
                edge_divisions: r.divisions,
                edge_length: r.edge,
                facets: r.facets,
                error: r.error,
                seconds_per_evaluation: r.seconds,
                facets_per_second: r.facets as f64 / r.seconds,
            })
            .collect(),
        convergence_order: order_json(&orders),
        quadrature,
        dynamics: drops
            .iter()
            .map(|d| DropJson {
                world: d.world.clone(),
                facet_edge_divisions: d.divisions,
                timestep: d.dt,
                error: d.error,
                wall_seconds_per_simulated_second: d.wall_per_simulated,
            })
            .collect(),
        dynamics_order: order_json(&drop_orders),
        effects,
        kernel: kernel.json,
    })
    .context("json")?;
    written.push(out.stage(
        "bench.json",
        serde_json::to_string_pretty(&json).context("json")?,
    )?);
    md += "\n![force error against time per evaluation](bench/pareto.svg)\n\
           ![final-depth error against wall time](bench/dynamics.svg)\n";
    written.push(out.stage("accuracy_and_cost.md", &md)?);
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
