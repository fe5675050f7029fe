//! Convergence in the time step: a scene run at a ladder of steps, each
//! figure it reports compared with the finest step's, and the observed order.
//!
//! ```no_run
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let scene = sandsim_scene::load("worlds/hexapod.toml")?;
//! let ladder = [2e-3, 1e-3, 5e-4, 2.5e-4]; // s, coarse to fine
//! let study = sandsim_scene::convergence::study(&scene, &ladder, |_| {})?;
//! for figure in &study.figures {
//!     println!("{}: {:?} {}, order {:?}", figure.name, figure.values, figure.unit, figure.order);
//! }
//! # Ok(())
//! # }
//! ```

mod gauge;

pub use gauge::{AVERAGE_WINDOW, Gauge, GaugedFoot, GaugedRobot};

use serde::Serialize;

use crate::error::SimError;
use crate::model::Scene;
use crate::observer::Observer;
use crate::record::Summary;

/// How close to the finest step's value a figure must be to count as
/// converged: within `relative` of it, or within `absolute` (for figures
/// near zero), whichever is larger.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Tolerance {
    /// Fraction of the finest value.
    pub relative: f64,
    /// In the figure's unit.
    pub absolute: f64,
}

/// Lengths: 2 % or half a millimetre (a sinkage of a few millimetres is
/// judged in millimetres).
const LENGTH: Tolerance = Tolerance {
    relative: 0.02,
    absolute: 5e-4,
};

/// One figure of the scene at every step of the ladder.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Figure {
    /// What it is, e.g. `hexapod leg_lf mean Fz`.
    pub name: String,
    /// Its unit (SI).
    pub unit: &'static str,
    /// How close counts as converged.
    pub tolerance: Tolerance,
    /// Its value at each step of the ladder, coarse to fine.
    pub values: Vec<f64>,
    /// Each value minus the finest one.
    pub errors: Vec<f64>,
    /// Whether each value is within the tolerance of the finest one.
    pub within: Vec<bool>,
    /// The order observed over steps `i`, `i + 1`, `i + 2` of the ladder:
    /// `ln(|f_i - f_i+1| / |f_i+1 - f_i+2|) / ln(dt_i / dt_i+1)` (`None` where
    /// a difference is zero or a step has no two finer ones).
    pub order: Vec<Option<f64>>,
}

impl Figure {
    fn new(
        name: String,
        unit: &'static str,
        tolerance: Tolerance,
        values: Vec<f64>,
        steps: &[f64],
    ) -> Self {
        let finest = values.last().copied().unwrap_or(f64::NAN);
        let errors: Vec<f64> = values.iter().map(|v| v - finest).collect();
        let within = errors
            .iter()
            .map(|e| e.abs() <= (tolerance.relative * finest.abs()).max(tolerance.absolute))
            .collect();
        let order = (0..values.len())
            .map(|i| {
                if i + 2 >= values.len() {
                    return None;
                }
                let coarse = (values[i] - values[i + 1]).abs();
                let fine = (values[i + 1] - values[i + 2]).abs();
                let p = (coarse / fine).ln() / (steps[i] / steps[i + 1]).ln();
                (coarse > 0.0 && fine > 0.0 && p.is_finite()).then_some(p)
            })
            .collect();
        Figure {
            name,
            unit,
            tolerance,
            values,
            errors,
            within,
            order,
        }
    }
}

/// One run of the ladder.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Rung {
    /// Time step, s.
    pub timestep: f64,
    /// Steps taken.
    pub steps: usize,
    /// Wall time of the run (building the world included), s.
    pub wall_seconds: f64,
}

/// A scene at a ladder of time steps.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Convergence {
    /// The runs, coarse to fine.
    pub rungs: Vec<Rung>,
    /// Every figure, in the order: per robot its distance, work and sinkage,
    /// then per foot its peak, mean and jitter of the vertical force, its
    /// impulse per period and (burrowing) its depth after each cycle; per
    /// dynamic body its final and largest depth.
    pub figures: Vec<Figure>,
}

impl Convergence {
    /// The index of the rung at time step `dt` (s), if the ladder has it
    /// (to one part in a million).
    pub fn rung_at(&self, dt: f64) -> Option<usize> {
        self.rungs
            .iter()
            .position(|r| (r.timestep - dt).abs() <= 1e-6 * dt)
    }
}

/// Runs `scene` at every time step of `timesteps` (s; sorted coarse to fine,
/// duplicates dropped) and compares its figures; `progress` is told of each
/// run as it ends. At least two steps are needed; for an observed order,
/// three in a geometric ladder (e.g. halving).
///
/// # Errors
/// The scene's error if a step is out of its bounds (checked before any
/// run) or the scene is bad, a
/// [`SimError::Observer`] if fewer than two steps are given, or the first
/// run's failure.
pub fn study(
    scene: &Scene,
    timesteps: &[f64],
    mut progress: impl FnMut(&Rung),
) -> Result<Convergence, SimError> {
    let mut steps: Vec<f64> = timesteps.to_vec();
    steps.sort_by(|a, b| b.total_cmp(a));
    steps.dedup();
    if steps.len() < 2 {
        return Err(crate::error::ObserverError(format!(
            "a convergence study needs at least two time steps, got {}",
            steps.len()
        ))
        .into());
    }
    // Every step checked before the first run.
    let scenes = steps
        .iter()
        .map(|&dt| {
            let mut at = scene.clone();
            at.simulation.timestep = dt;
            at.validate().map(|()| at)
        })
        .collect::<Result<Vec<Scene>, _>>()?;
    let mut rungs = Vec::with_capacity(steps.len());
    let mut runs = Vec::with_capacity(steps.len());
    for (scene, &dt) in scenes.iter().zip(&steps) {
        let started = std::time::Instant::now();
        let mut gauge = Gauge::default();
        let recording = crate::simulate(scene, &mut [&mut gauge as &mut dyn Observer])?;
        let rung = Rung {
            timestep: dt,
            steps: recording.steps,
            wall_seconds: started.elapsed().as_secs_f64(),
        };
        progress(&rung);
        rungs.push(rung);
        runs.push((recording.summary(), gauge));
    }
    let named = runs
        .iter()
        .map(|(summary, gauge)| figures(summary, gauge))
        .collect::<Vec<_>>();
    let figures = (0..named[0].len())
        .map(|i| {
            let (name, unit, tolerance, _) = &named[0][i];
            // By name: a figure a run lacks (it should not) reads as NaN.
            let values = named
                .iter()
                .map(|run| run.iter().find(|f| f.0 == *name).map_or(f64::NAN, |f| f.3))
                .collect();
            Figure::new(name.clone(), unit, *tolerance, values, &steps)
        })
        .collect();
    Ok(Convergence { rungs, figures })
}

/// One run's figures, in [`Convergence::figures`]' order: name, unit,
/// tolerance, value. Runs of one scene give the same names in the same
/// order (periods complete at one step are complete at all, to half a step).
fn figures(summary: &Summary, gauge: &Gauge) -> Vec<(String, &'static str, Tolerance, f64)> {
    let mut out = Vec::new();
    for (robot, gauged) in summary.robots.iter().zip(gauge.robots()) {
        let name = &robot.name;
        // Forces: 2 % or 1 % of the robot's weight; impulses the same over a period.
        let force = Tolerance {
            relative: 0.02,
            absolute: 0.01 * gauged.weight,
        };
        let impulse = Tolerance {
            relative: 0.02,
            absolute: 0.01 * gauged.weight * gauged.period.unwrap_or(1.0),
        };
        // The jitter is judged against the finest step's within 25 %; below
        // 1 % of the weight it is no oscillation worth the name.
        let jitter = Tolerance {
            relative: 0.25,
            absolute: 0.01 * gauged.weight,
        };
        let work = Tolerance {
            relative: 0.02,
            absolute: 0.0,
        };
        out.push((format!("{name} distance"), "m", LENGTH, robot.distance));
        out.push((format!("{name} work"), "J", work, robot.mechanical_work));
        out.push((
            format!("{name} base sinkage"),
            "m",
            LENGTH,
            robot.base_sinkage,
        ));
        for foot in &gauged.feet {
            let link = &foot.link;
            out.push((
                format!("{name} {link} peak Fz"),
                "N",
                force,
                foot.peak_vertical_force,
            ));
            out.push((
                format!("{name} {link} mean Fz"),
                "N",
                force,
                foot.mean_vertical_force,
            ));
            out.push((
                format!("{name} {link} Fz jitter"),
                "N",
                jitter,
                foot.vertical_force_rms,
            ));
            for (k, j) in foot.stride_impulses.iter().enumerate() {
                out.push((
                    format!("{name} {link} impulse {}", k + 1),
                    "N s",
                    impulse,
                    *j,
                ));
            }
            for (k, d) in foot.depth_after_cycle.iter().enumerate() {
                out.push((
                    format!("{name} {link} depth after cycle {}", k + 1),
                    "m",
                    LENGTH,
                    *d,
                ));
            }
        }
    }
    for body in summary.bodies.iter().filter(|b| b.motion == "dynamic") {
        let name = &body.name;
        out.push((format!("{name} final depth"), "m", LENGTH, body.final_depth));
        out.push((format!("{name} largest depth"), "m", LENGTH, body.max_depth));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_order_figure_shows_order_two_and_its_errors() {
        // f(h) = 1 + 3 h^2 on a halving ladder: the differences fall by 4
        // exactly, so the order is 2 to rounding (1e-9: a few ulps of the
        // logarithms of ratios near 4).
        let steps = [4e-3, 2e-3, 1e-3, 5e-4];
        let values: Vec<f64> = steps.iter().map(|h| 1.0 + 3.0 * h * h).collect();
        let f = Figure::new("x".into(), "m", LENGTH, values.clone(), &steps);
        assert!((f.order[0].unwrap() - 2.0).abs() < 1e-9, "{:?}", f.order);
        assert!((f.order[1].unwrap() - 2.0).abs() < 1e-9, "{:?}", f.order);
        assert_eq!(f.order[2..], [None, None]);
        assert_eq!(f.errors[3], 0.0);
        assert_eq!(f.errors[0], values[0] - values[3]);
        // Errors of 4.7e-5 m and less: within the 0.5 mm floor.
        assert!(f.within.iter().all(|&w| w));
        let tight = Tolerance {
            relative: 1e-5,
            absolute: 0.0,
        };
        let f = Figure::new("x".into(), "m", tight, values, &steps);
        // 1e-5 of 1.00000075 is 1.0e-5: the errors 3 (h^2 - h_finest^2) at 4
        // and 2 ms (4.7e-5, 1.1e-5) miss it, the 1 ms one (2.25e-6) holds.
        assert_eq!(f.within, [false, false, true, true]);
    }

    #[test]
    fn a_constant_figure_has_no_order_and_fewer_than_two_steps_are_refused() {
        let steps = [2e-3, 1e-3, 5e-4];
        let f = Figure::new("x".into(), "m", LENGTH, vec![1.0; 3], &steps);
        assert_eq!(f.order, [None, None, None]);
        let scene = crate::parse("", "s.toml").unwrap();
        let e = study(&scene, &[1e-3, 1e-3], |_| {}).unwrap_err();
        assert_eq!(
            e.to_string(),
            "a convergence study needs at least two time steps, got 1"
        );
    }

    #[test]
    fn each_rung_is_the_run_of_the_scene_at_its_step() {
        // The study's figures are the summary of a plain run at that step.
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/drop.toml");
        let mut scene = crate::load(path).unwrap();
        scene.simulation.duration = 0.3;
        let ladder = [2e-3, 1e-3];
        let mut told = Vec::new();
        let study = study(&scene, &ladder, |r| told.push(r.steps)).unwrap();
        assert_eq!(told, [150, 300]);
        let names: Vec<&str> = study.figures.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "sphere final depth",
                "sphere largest depth",
                "cylinder final depth",
                "cylinder largest depth"
            ]
        );
        for (i, &dt) in ladder.iter().enumerate() {
            let mut at = scene.clone();
            at.simulation.timestep = dt;
            let summary = crate::simulate(&at, &mut []).unwrap().summary();
            assert_eq!(study.figures[0].values[i], summary.bodies[0].final_depth);
            assert_eq!(study.figures[3].values[i], summary.bodies[1].max_depth);
        }
        assert_eq!(study.rung_at(1e-3), Some(1));
        assert_eq!(study.rung_at(5e-4), None);
    }
}
