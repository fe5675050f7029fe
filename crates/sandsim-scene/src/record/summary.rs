//! The run summary (`sandsim run --json`, `summary.json`): per body and per
//! robot the figures of a run, serialised in this field order.

use serde::Serialize;

use super::run::{FootRun, Recording, RobotRun};
use crate::sim::ToleranceChoice;

/// The summary of a run (deterministic: no wall time in it).
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// Time step, s.
    pub timestep: f64,
    /// Simulated time, s.
    pub duration: f64,
    /// Steps taken.
    pub steps: usize,
    /// Per body, in scene order.
    pub bodies: Vec<BodySummary>,
    /// Per robot, in scene order.
    pub robots: Vec<RobotSummary>,
}

/// A body's entry of the summary (SI units, world frame).
#[derive(Clone, Debug, Serialize)]
pub struct BodySummary {
    /// Name.
    pub name: String,
    /// `"dynamic"` or `"kinematic"`.
    pub motion: &'static str,
    /// Facets of its granular mesh.
    pub facets: usize,
    /// The force tolerance its facets were sized for.
    pub tolerance: Option<ToleranceChoice>,
    /// Final position of its origin, m.
    pub final_position: [f64; 3],
    /// Final velocity of its origin, m/s.
    pub final_velocity: [f64; 3],
    /// Final depth of its lowest point below the free surface, m.
    pub final_depth: f64,
    /// Largest depth of its lowest point, m.
    pub max_depth: f64,
    /// From when on it stayed at rest, s.
    pub time_to_rest: Option<f64>,
    /// Largest granular force, N.
    pub max_force: f64,
    /// The exact final depth of its drop, m, where one applies.
    pub exact_final_depth: Option<f64>,
}

/// A robot's entry of the summary (SI units, world frame).
#[derive(Clone, Debug, Serialize)]
pub struct RobotSummary {
    /// Name.
    pub name: String,
    /// Total mass, kg.
    pub mass: f64,
    /// Root link position when the controller started, m.
    pub start_position: [f64; 3],
    /// Final root link position, m.
    pub final_position: [f64; 3],
    /// Horizontal distance travelled since the controller started, m.
    pub distance: f64,
    /// Mean speed since then, m/s.
    pub mean_speed: f64,
    /// How far the root link sank since then, m.
    pub base_sinkage: f64,
    /// Largest granular force on any foot, N.
    pub peak_foot_force: f64,
    /// Mechanical work of the actuators since then, J.
    pub mechanical_work: f64,
    /// Work per weight and distance (none if it did not move).
    pub cost_of_transport: Option<f64>,
    /// Per foot.
    pub feet: Vec<FootRun>,
}

impl From<&RobotRun> for RobotSummary {
    fn from(r: &RobotRun) -> Self {
        RobotSummary {
            name: r.name.clone(),
            mass: r.mass,
            start_position: r.start_position.into(),
            final_position: r.final_position.into(),
            distance: r.distance,
            mean_speed: r.mean_speed,
            base_sinkage: r.start_position.z - r.final_position.z,
            peak_foot_force: r.peak_foot_force(),
            mechanical_work: r.work,
            cost_of_transport: r.cost_of_transport,
            feet: r.feet.clone(),
        }
    }
}

impl Recording {
    /// The run's summary.
    pub fn summary(&self) -> Summary {
        Summary {
            timestep: self.timestep,
            duration: self.duration,
            steps: self.steps,
            bodies: self
                .bodies
                .iter()
                .map(|b| BodySummary {
                    name: b.name.clone(),
                    motion: if b.kinematic { "kinematic" } else { "dynamic" },
                    facets: b.facets,
                    tolerance: b.tolerance,
                    final_position: b.final_position.into(),
                    final_velocity: b.final_velocity.into(),
                    final_depth: b.final_depth,
                    max_depth: b.max_depth,
                    time_to_rest: b.time_to_rest,
                    max_force: b.max_force,
                    exact_final_depth: b.exact_final_depth,
                })
                .collect(),
            robots: self.robots.iter().map(RobotSummary::from).collect(),
        }
    }
}
