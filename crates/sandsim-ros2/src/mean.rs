//! The foot wrenches a message reports: the mean over the steps since the
//! last message (the impulse over the reporting period divided by it), not
//! the last step's sample, which a stance's step-to-step variation makes a
//! poor reading at 100 Hz.

use nalgebra::{Point3, Vector3};
use sandsim_law::Wrench;
use sandsim_scene::Sim;

/// Per robot and foot, the sums since the last message.
pub(crate) struct FootMeans {
    /// Force (N) and moment about the world origin (N m), summed per step.
    sums: Vec<Vec<(Vector3<f64>, Vector3<f64>)>>,
    steps: usize,
}

impl FootMeans {
    /// Empty sums for `sim`'s robots and feet.
    pub fn new(sim: &Sim) -> FootMeans {
        FootMeans {
            sums: sim
                .robots()
                .iter()
                .map(|r| vec![(Vector3::zeros(), Vector3::zeros()); r.feet().len()])
                .collect(),
            steps: 0,
        }
    }

    /// Adds the wrenches of the step just taken.
    pub fn add(&mut self, sim: &Sim) {
        let origin = Point3::origin();
        for (i, feet) in self.sums.iter_mut().enumerate() {
            for (k, (force, moment)) in feet.iter_mut().enumerate() {
                let w = sim.foot_wrench(i, k);
                *force += w.force;
                *moment += w.torque_about(&origin);
            }
        }
        self.steps += 1;
    }

    /// Robot `i`'s foot wrenches, the mean over the steps added since the
    /// last [`FootMeans::reset`], torque about each foot's origin now (with
    /// no step added, as at the initial state, the current wrenches).
    pub fn mean(&self, sim: &Sim, i: usize) -> Vec<Wrench> {
        (0..self.sums[i].len())
            .map(|k| {
                let now = sim.foot_wrench(i, k);
                if self.steps == 0 {
                    return now;
                }
                let n = self.steps as f64;
                let (force, moment) = self.sums[i][k];
                Wrench {
                    force: force / n,
                    torque: moment / n,
                    point: Point3::origin(),
                }
                .about(now.point)
            })
            .collect()
    }

    /// Starts a new reporting period.
    pub fn reset(&mut self) {
        for feet in &mut self.sums {
            feet.fill((Vector3::zeros(), Vector3::zeros()));
        }
        self.steps = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_message_reports_the_mean_of_the_steps_since_the_last() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/burrower.toml");
        let mut scene = sandsim_scene::load(path).unwrap();
        scene.simulation.duration = 0.05;
        let mut sim = Sim::build(&scene).unwrap();
        let mut means = FootMeans::new(&sim);
        // Before any step: the current wrenches.
        assert_eq!(
            means.mean(&sim, 0),
            vec![sim.foot_wrench(0, 0), sim.foot_wrench(0, 1)]
        );
        for _ in 0..20 {
            sim.step().unwrap();
        }
        means.reset();
        let mut force = [Vector3::zeros(); 2];
        let mut moment = [Vector3::zeros(); 2];
        for _ in 0..10 {
            sim.step().unwrap();
            means.add(&sim);
            for k in 0..2 {
                let w = sim.foot_wrench(0, k);
                force[k] += w.force / 10.0;
                moment[k] += w.torque_about(&Point3::origin()) / 10.0;
            }
        }
        let reported = means.mean(&sim, 0);
        for k in 0..2 {
            let now = sim.foot_wrench(0, k);
            assert_eq!(reported[k].point, now.point);
            // The mean impulse over the period, to rounding (1e-12 of forces
            // of tens of newtons summed ten times).
            assert!((reported[k].force - force[k]).norm() <= 1e-12 * (1.0 + force[k].norm()));
            let torque = moment[k] - now.point.coords.cross(&force[k]);
            assert!((reported[k].torque - torque).norm() <= 1e-12 * (1.0 + torque.norm()));
        }
        // The pad rests in the sand: its mean is its weight's share, which the
        // last step alone also gives; the probe's force is what varies.
        assert!(reported[0].force.z > 0.0);
    }
}
