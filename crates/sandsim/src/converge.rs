//! `sandsim converge`: a world at a ladder of time steps, as a table
//! (text and Markdown), `convergence.json` and a log-log plot of each kind of
//! figure's error in units of its tolerance.

use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use anyhow::Context;
use sandsim_scene::convergence::{study, Convergence, Figure, Rung};
use sandsim_scene::{Outputs, Scene};

use crate::failure::Failure;
use crate::plot::{loglog_plot, Series};
use crate::run::sim_failure;

/// The default ladder, ms: halving from 2 ms to 1/16 ms.
pub const DEFAULT_LADDER_MS: &str = "2,1,0.5,0.25,0.125,0.0625";

/// What `sandsim converge` prints and writes.
pub struct ConvergeReport {
    /// The study.
    pub study: Convergence,
    /// Its JSON (`convergence.json`).
    pub json: serde_json::Value,
    /// The text table.
    pub text: String,
    /// The Markdown table (`convergence.md`).
    pub markdown: String,
    /// Files written.
    pub written: Vec<PathBuf>,
}

/// Runs `scene` (read from `label`) at each step of `ladder_ms` (ms) and
/// stages the report in `out` (written at its commit).
pub fn run(
    scene: &Scene,
    label: &str,
    ladder_ms: &[f64],
    out: &mut Outputs,
) -> Result<ConvergeReport, Failure> {
    if let Some(bad) = ladder_ms.iter().find(|dt| !(dt.is_finite() && **dt > 0.0)) {
        return Err(Failure::Input(format!(
            "--ladder: every time step must be a positive number of ms, got {bad}"
        )));
    }
    let steps: Vec<f64> = ladder_ms.iter().map(|ms| ms * 1e-3).collect();
    if steps.len() < 2 {
        return Err(Failure::Input(format!(
            "--ladder: give at least two time steps (ms), got {}",
            steps.len()
        )));
    }
    let terminal = std::io::stderr().is_terminal();
    let study = study(scene, &steps, |rung| {
        if terminal {
            eprintln!(
                "  dt = {} ms: {} steps, {:.1} s wall",
                ms(rung.timestep),
                rung.steps,
                rung.wall_seconds
            );
        }
    })
    .map_err(|e| match e {
        // The step is the ladder's, not the scene file's.
        sandsim_scene::SimError::Scene(e) if e.field == "simulation.timestep" => {
            Failure::Input(format!("{}: --ladder: {}", scene.file.display(), e.message))
        }
        e => sim_failure(&scene.file, e),
    })?;
    let default_step = study.rung_at(scene.simulation.timestep);
    let text = text_table(label, &study, default_step);
    let markdown = markdown_table(label, &study, default_step);
    let json = serde_json::to_value(&study).context("json")?;
    let mut written = vec![
        out.stage(
            "convergence.json",
            serde_json::to_string_pretty(&json).context("json")? + "\n",
        )?,
        out.stage("convergence.md", &markdown)?,
    ];
    plot(&out.path_for("convergence.svg")?, label, &study)?;
    written.push(out.dir().join("convergence.svg"));
    Ok(ConvergeReport {
        study,
        json,
        text,
        markdown,
        written,
    })
}

/// A time step in ms, as short as it reads exactly.
fn ms(dt: f64) -> String {
    let v = dt * 1e3;
    let s = format!("{v:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// `v` to six significant digits (plain decimals from 1e-4 to 1e6).
fn significant(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let magnitude = v.abs().log10().floor() as i32;
    if (-4..6).contains(&magnitude) {
        format!("{v:.*}", (5 - magnitude).max(0) as usize)
    } else {
        format!("{v:.5e}")
    }
}

/// A figure's error at rung `i` relative to the finest value, %, or "-" at the finest.
fn relative_error(f: &Figure, i: usize) -> String {
    let finest = f.values.last().copied().unwrap_or(f64::NAN);
    if i + 1 == f.values.len() {
        "-".into()
    } else if finest != 0.0 {
        format!("{:+.1}%", 100.0 * f.errors[i] / finest.abs())
    } else {
        format!("{:+.2e}", f.errors[i])
    }
}

/// The order over the rungs from `at` on, as text: in parentheses where
/// the three steps it uses are all within the figure's tolerance of the
/// finest, whose differences are then too small to say how the error falls.
fn order(f: &Figure, at: usize) -> String {
    let resolved = f
        .within
        .get(at..at + 3)
        .is_some_and(|w| w.iter().any(|&w| !w));
    match f.order.get(at).copied().flatten() {
        Some(p) if resolved => format!("{p:.2}"),
        Some(p) => format!("({p:.2})"),
        None => "-".into(),
    }
}

/// The rung whose order is reported: the scene's own step if the ladder has
/// two finer ones, else the coarsest.
fn order_rung(study: &Convergence, default_step: Option<usize>) -> usize {
    default_step
        .filter(|&i| i + 2 < study.rungs.len())
        .unwrap_or(0)
}

/// The figures that miss their tolerance at the scene's own step.
fn misses(study: &Convergence, default_step: Option<usize>) -> Option<usize> {
    default_step.map(|i| study.figures.iter().filter(|f| !f.within[i]).count())
}

fn text_table(label: &str, study: &Convergence, default_step: Option<usize>) -> String {
    let mut s = String::new();
    let rungs: Vec<String> = study.rungs.iter().map(|r| ms(r.timestep)).collect();
    let at = order_rung(study, default_step);
    let _ = writeln!(s, "{label} at time steps (ms) {}", rungs.join(", "));
    for r in &study.rungs {
        let _ = writeln!(
            s,
            "  dt = {} ms: {} steps, {:.2} s wall, {:.1}x real time",
            ms(r.timestep),
            r.steps,
            r.wall_seconds,
            real_time(r)
        );
    }
    let name_width = study
        .figures
        .iter()
        .map(|f| f.name.len())
        .max()
        .unwrap_or(6)
        .max(6);
    let _ = write!(s, "{:name_width$}  {:4}", "figure", "unit");
    for r in &rungs {
        let _ = write!(s, " {:>11}", format!("{r} ms"));
    }
    for r in rungs.iter().take(rungs.len() - 1) {
        let _ = write!(s, " {:>8}", format!("err {r}"));
    }
    let _ = writeln!(s, " {:>7}", format!("order@{}", rungs[at]));
    for f in &study.figures {
        let _ = write!(s, "{:name_width$}  {:4}", f.name, f.unit);
        for v in &f.values {
            let _ = write!(s, " {:>11}", significant(*v));
        }
        for i in 0..f.values.len() - 1 {
            let mark = if f.within[i] { " " } else { "*" };
            let _ = write!(s, " {:>7}{mark}", relative_error(f, i));
        }
        let _ = writeln!(s, " {:>7}", order(f, at));
    }
    let _ = writeln!(
        s,
        "err: against the finest step; * outside the tolerance (2 %, or 0.5 mm for lengths and 1 % of the weight for forces; the jitter 25 %); order in (): its three steps all within the tolerance"
    );
    if let (Some(i), Some(n)) = (default_step, misses(study, default_step)) {
        let _ = writeln!(
            s,
            "at the world's step ({} ms): {} of {} figures within tolerance",
            rungs[i],
            study.figures.len() - n,
            study.figures.len()
        );
    }
    s
}

fn real_time(r: &Rung) -> f64 {
    r.steps as f64 * r.timestep / r.wall_seconds.max(1e-9)
}

fn markdown_table(label: &str, study: &Convergence, default_step: Option<usize>) -> String {
    let mut s = String::new();
    let rungs: Vec<String> = study.rungs.iter().map(|r| ms(r.timestep)).collect();
    let at = order_rung(study, default_step);
    let _ = writeln!(s, "`{label}` at time steps of {} ms.\n", rungs.join(", "));
    let _ = write!(s, "| figure | unit |");
    for r in &rungs {
        let _ = write!(s, " {r} ms |");
    }
    for r in rungs.iter().take(rungs.len() - 1) {
        let _ = write!(s, " error at {r} |");
    }
    let _ = writeln!(s, " order at {} |", rungs[at]);
    let _ = writeln!(s, "|{}", "---|".repeat(2 + 2 * rungs.len()));
    for f in &study.figures {
        let _ = write!(s, "| {} | {} |", f.name, f.unit);
        for v in &f.values {
            let _ = write!(s, " {} |", significant(*v));
        }
        for i in 0..f.values.len() - 1 {
            let e = relative_error(f, i);
            if f.within[i] {
                let _ = write!(s, " {e} |");
            } else {
                let _ = write!(s, " **{e}** |");
            }
        }
        let _ = writeln!(s, " {} |", order(f, at));
    }
    let _ = writeln!(
        s,
        "\nErrors against the finest step; **bold**: outside the tolerance (2 %, or 0.5 mm for lengths and 1 % of the robot's weight for forces and impulses; the jitter, the RMS of a foot's vertical force about its 20 ms moving average, 25 %). The order in parentheses: the three steps it is taken over are all within the tolerance of the finest, too close to say how the error falls."
    );
    let _ = write!(
        s,
        "\n| dt (ms) | steps | wall (s) | real time |\n|---|---|---|---|\n"
    );
    for r in &study.rungs {
        let _ = writeln!(
            s,
            "| {} | {} | {:.2} | {:.1}x |",
            ms(r.timestep),
            r.steps,
            r.wall_seconds,
            real_time(r)
        );
    }
    s
}

/// The kind of a figure, for the plot: its name without robot, foot and period.
fn kind(f: &Figure) -> String {
    for k in [
        "peak Fz",
        "mean Fz",
        "Fz jitter",
        "impulse",
        "depth after cycle",
    ] {
        if f.name.contains(k) {
            return k.to_string();
        }
    }
    // `robot distance`, `body final depth`: the words after the first.
    f.name
        .split_once(' ')
        .map_or(f.name.clone(), |(_, k)| k.to_string())
}

/// Per kind of figure the worst error in units of its tolerance at each step
/// coarser than the finest, with lines of slope 1 and 2 through the first.
fn plot(path: &Path, label: &str, study: &Convergence) -> Result<(), Failure> {
    let mut kinds: Vec<String> = Vec::new();
    for f in &study.figures {
        let k = kind(f);
        if !kinds.contains(&k) {
            kinds.push(k);
        }
    }
    let n = study.rungs.len();
    let mut series = Vec::new();
    for (c, k) in kinds.iter().enumerate() {
        let points: Vec<(f64, f64)> = (0..n - 1)
            .map(|i| {
                let worst = study
                    .figures
                    .iter()
                    .filter(|f| kind(f) == *k)
                    .map(|f| {
                        let finest = f.values[n - 1].abs();
                        let tol = (f.tolerance.relative * finest).max(f.tolerance.absolute);
                        f.errors[i].abs() / tol
                    })
                    .fold(0.0, f64::max);
                (study.rungs[i].timestep * 1e3, worst)
            })
            .collect();
        series.push(Series {
            label: k.clone(),
            points: points.clone(),
            markers: true,
            color: c,
        });
        series.push(Series {
            label: String::new(),
            points,
            markers: false,
            color: c,
        });
    }
    let x: Vec<f64> = study.rungs[..n - 1]
        .iter()
        .map(|r| r.timestep * 1e3)
        .collect();
    if let (Some(&x0), Some(&x1)) = (x.first(), x.last()) {
        for (order, c) in [(1.0, kinds.len()), (2.0, kinds.len() + 1)] {
            series.push(Series {
                label: format!("order {order}"),
                points: vec![(x0, 1.0), (x1, (x1 / x0).powf(order))],
                markers: false,
                color: c,
            });
        }
        series.push(Series {
            label: "tolerance".into(),
            points: vec![(x0, 1.0), (x1, 1.0)],
            markers: false,
            color: kinds.len() + 2,
        });
    }
    loglog_plot(
        path,
        &format!("{label}: error against the finest step"),
        "time step (ms)",
        "worst error / tolerance",
        &series,
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn six_significant_digits() {
        assert_eq!(significant(1.2131645), "1.21316");
        assert_eq!(significant(0.0475912), "0.0475912");
        assert_eq!(significant(-0.00589), "-0.00589000");
        assert_eq!(significant(257.83620), "257.836");
        assert_eq!(significant(123456.7), "123457");
        assert_eq!(significant(2.5e-6), "2.50000e-6");
        assert_eq!(significant(0.0), "0");
        assert_eq!(ms(6.25e-5), "0.0625");
        assert_eq!(ms(2e-3), "2");
    }

    #[test]
    fn an_order_over_steps_all_within_tolerance_is_shown_in_parentheses() {
        let figure = |within: Vec<bool>| Figure {
            name: "x".into(),
            unit: "m",
            tolerance: sandsim_scene::convergence::Tolerance {
                relative: 0.02,
                absolute: 0.0,
            },
            values: vec![1.0; 4],
            errors: vec![0.0; 4],
            within,
            order: vec![Some(-2.094), Some(1.5), None, None],
        };
        // Resolved: a step of the three misses the tolerance.
        assert_eq!(order(&figure(vec![false, true, true, true]), 0), "-2.09");
        // All three within: the ratio of their differences is noise.
        assert_eq!(order(&figure(vec![true; 4]), 0), "(-2.09)");
        assert_eq!(order(&figure(vec![false, true, true, true]), 1), "(1.50)");
        assert_eq!(order(&figure(vec![true; 4]), 2), "-");
    }
}
