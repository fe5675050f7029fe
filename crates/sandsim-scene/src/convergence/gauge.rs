//! The figures of a robot's gait that a convergence study compares across
//! time steps, taken from every step (not from the recording's samples, which
//! thin out on long runs).

use sandsim_urdf::gait::Gait;
use serde::Serialize;

use crate::error::ObserverError;
use crate::observer::Observer;
use crate::sim::Sim;

/// Width of the moving average that [`GaugedFoot::vertical_force_rms`] is
/// taken about, s: long against a numerical oscillation (tens of Hz), short
/// against the gait (a stride is 0.5-1 s).
pub const AVERAGE_WINDOW: f64 = 0.02;

/// A foot's figures over the gait (from the controller's start to the end).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GaugedFoot {
    /// Link name.
    pub link: String,
    /// Largest vertical granular force of a step, N.
    pub peak_vertical_force: f64,
    /// Mean vertical granular force (vertical impulse over time), N.
    pub mean_vertical_force: f64,
    /// Root mean square of the vertical force about its centred moving
    /// average over [`AVERAGE_WINDOW`], N: how much it jitters step to step.
    pub vertical_force_rms: f64,
    /// The vertical impulse of each complete period of the gait, N s.
    pub stride_impulses: Vec<f64>,
    /// For a burrowing gait, the depth of the foot's lowest point at the end
    /// of each complete cycle, m (empty for other gaits).
    pub depth_after_cycle: Vec<f64>,
}

/// A robot's gait figures.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GaugedRobot {
    /// Name.
    pub name: String,
    /// Weight, N.
    pub weight: f64,
    /// The gait's period, s (`None`: a gait that does not repeat).
    pub period: Option<f64>,
    /// Per foot.
    pub feet: Vec<GaugedFoot>,
}

/// An [`Observer`] that gauges every robot's feet step by step; read the
/// figures with [`Gauge::robots`] after the run.
///
/// ```
/// # let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/burrower.toml");
/// let mut scene = sandsim_scene::load(&path)?;
/// scene.simulation.duration = 2.0; // s: two cycles of the ram
/// let mut sim = sandsim_scene::Sim::build(&scene)?;
/// let mut gauge = sandsim_scene::Gauge::default();
/// sim.run(&mut [&mut gauge])?;
/// let probe = &gauge.robots()[0].feet[1];
/// assert_eq!(probe.depth_after_cycle.len(), 2);
/// assert!(probe.depth_after_cycle[1] > probe.depth_after_cycle[0]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Default)]
pub struct Gauge {
    robots: Vec<Track>,
}

struct Track {
    start: f64,
    burrow: bool,
    gauged: GaugedRobot,
    /// Per foot, the vertical force of every step since the start, N.
    forces: Vec<Vec<f64>>,
    /// Per foot, the vertical impulse since the start, N s.
    impulses: Vec<f64>,
}

impl Gauge {
    /// The robots' figures (complete after the run's `finish`).
    pub fn robots(&self) -> Vec<&GaugedRobot> {
        self.robots.iter().map(|t| &t.gauged).collect()
    }
}

impl Observer for Gauge {
    fn start(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
        let g = sim.gravity().norm();
        self.robots = sim
            .robots()
            .iter()
            .map(|r| Track {
                start: r.start(),
                burrow: matches!(r.gait(), Gait::Burrow { .. }),
                gauged: GaugedRobot {
                    name: r.name().to_string(),
                    weight: r.mass() * g,
                    period: r.gait().period(),
                    feet: r
                        .feet()
                        .iter()
                        .map(|f| GaugedFoot {
                            link: f.link.clone(),
                            peak_vertical_force: f64::NEG_INFINITY,
                            mean_vertical_force: 0.0,
                            vertical_force_rms: 0.0,
                            stride_impulses: Vec::new(),
                            depth_after_cycle: Vec::new(),
                        })
                        .collect(),
                },
                forces: vec![Vec::new(); r.feet().len()],
                impulses: vec![0.0; r.feet().len()],
            })
            .collect();
        Ok(())
    }

    fn after_step(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
        let dt = sim.timestep();
        let end = sim.time();
        // A step belongs to the period its midpoint falls in (step boundaries
        // need not meet the period's exactly).
        let middle = end - dt / 2.0;
        for (r, track) in self.robots.iter_mut().enumerate() {
            if middle < track.start {
                continue;
            }
            let stride = track
                .gauged
                .period
                .map(|p| ((middle - track.start) / p).floor() as usize);
            // The step whose end is nearest a cycle's end (within dt/2) reads
            // the depth there.
            let cycle_ended = match track.gauged.period {
                Some(p) if track.burrow => {
                    let done = track
                        .gauged
                        .feet
                        .first()
                        .map_or(0, |f| f.depth_after_cycle.len());
                    end >= track.start + (done + 1) as f64 * p - dt / 2.0
                }
                _ => false,
            };
            for (k, foot) in track.gauged.feet.iter_mut().enumerate() {
                let fz = sim.foot_force(r, k).z;
                foot.peak_vertical_force = foot.peak_vertical_force.max(fz);
                track.forces[k].push(fz);
                track.impulses[k] += fz * dt;
                if let Some(s) = stride {
                    if foot.stride_impulses.len() <= s {
                        foot.stride_impulses.resize(s + 1, 0.0);
                    }
                    foot.stride_impulses[s] += fz * dt;
                }
                if cycle_ended {
                    foot.depth_after_cycle.push(sim.foot_depth(r, k));
                }
            }
        }
        Ok(())
    }

    fn finish(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
        let dt = sim.timestep();
        let end = sim.time();
        let window = window_steps(dt);
        for track in &mut self.robots {
            let elapsed = end - track.start;
            // Complete periods only (to within half a step).
            let complete = track
                .gauged
                .period
                .map_or(0, |p| ((elapsed + dt / 2.0) / p).floor().max(0.0) as usize);
            for (k, foot) in track.gauged.feet.iter_mut().enumerate() {
                if elapsed > 0.0 {
                    foot.mean_vertical_force = track.impulses[k] / elapsed;
                }
                if !foot.peak_vertical_force.is_finite() {
                    foot.peak_vertical_force = 0.0;
                }
                foot.vertical_force_rms = rms_about_moving_average(&track.forces[k], window);
                foot.stride_impulses.truncate(complete);
                foot.depth_after_cycle.truncate(complete);
            }
        }
        Ok(())
    }
}

/// The odd number of steps nearest [`AVERAGE_WINDOW`] at step `dt` (s).
fn window_steps(dt: f64) -> usize {
    let n = (AVERAGE_WINDOW / dt).round().max(1.0) as usize;
    n | 1
}

/// Root mean square of `x` about its centred moving average of `window`
/// (odd) samples, over the samples whose window lies wholly inside `x`
/// (0 if there are none).
fn rms_about_moving_average(x: &[f64], window: usize) -> f64 {
    let half = window / 2;
    if x.len() < window {
        return 0.0;
    }
    let mut prefix = Vec::with_capacity(x.len() + 1);
    prefix.push(0.0);
    for v in x {
        prefix.push(prefix.last().copied().unwrap_or(0.0) + v);
    }
    let mut sum = 0.0;
    let mut n = 0usize;
    for i in half..x.len() - half {
        let mean = (prefix[i + half + 1] - prefix[i - half]) / window as f64;
        let d = x[i] - mean;
        sum += d * d;
        n += 1;
    }
    (sum / n as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_smooth_signal_has_no_jitter_and_an_alternating_one_its_amplitude() {
        // A straight line is its own centred average: 0 (up to rounding of
        // the prefix sums, 1e-12 of values near 1).
        let line: Vec<f64> = (0..200).map(|i| 0.5 + 1e-3 * i as f64).collect();
        assert!(rms_about_moving_average(&line, 21) < 1e-12);
        // +-1 alternating about 3: a window of 21 averages to 3 +- 1/21, so
        // the deviation is 1 -+ 1/21 and its RMS (1 - 1/21) exactly.
        let zigzag: Vec<f64> = (0..200)
            .map(|i| 3.0 + if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let rms = rms_about_moving_average(&zigzag, 21);
        assert!((rms - (1.0 - 1.0 / 21.0)).abs() < 1e-12, "{rms}");
    }

    #[test]
    fn the_window_is_odd_and_near_20_ms() {
        assert_eq!(window_steps(1e-3), 21);
        assert_eq!(window_steps(1e-3 / 16.0), 321);
        assert_eq!(window_steps(2e-3), 11);
        assert_eq!(window_steps(0.1), 1);
        // Too short a signal: no sample has its whole window.
        assert_eq!(rms_about_moving_average(&[1.0, 2.0], 3), 0.0);
    }
}
