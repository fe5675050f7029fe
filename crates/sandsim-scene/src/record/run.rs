//! What a recorded run holds: each body's and robot's samples and figures.

use nalgebra::Vector3;
use sandsim_exact::analytic::Intruder;

use crate::sim::ToleranceChoice;

/// One recorded instant of a body (SI units, world frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub time: f64,
    /// Position of the body origin, m.
    pub position: Vector3<f64>,
    /// Velocity of the body origin, m/s.
    pub velocity: Vector3<f64>,
    /// Angular velocity, rad/s.
    pub angular_velocity: Vector3<f64>,
    /// Depth of the lowest point below the free surface, m (negative above it).
    pub depth: f64,
    /// Granular force applied over the step that ends here, N.
    pub force: Vector3<f64>,
    /// Depth of the lowest point at the start of that step, m: where the
    /// force on a kinematic body was evaluated (the force plots pair them).
    pub force_depth: f64,
    /// Its torque about the centre of mass, N m.
    pub torque: Vector3<f64>,
}

/// What happened to one body.
#[derive(Clone, Debug)]
pub struct BodyRun {
    /// The body's name.
    pub name: String,
    /// Facets of its granular mesh.
    pub facets: usize,
    /// The force tolerance its resolution was chosen for, if any.
    pub tolerance: Option<ToleranceChoice>,
    /// Whether it was kinematic.
    pub kinematic: bool,
    /// Samples (every step, or every few steps for long runs: at most
    /// [`MAX_SAMPLES`](crate::MAX_SAMPLES)).
    pub samples: Vec<Sample>,
    /// Final position of the body origin, m.
    pub final_position: Vector3<f64>,
    /// Final velocity of the body origin, m/s.
    pub final_velocity: Vector3<f64>,
    /// Final depth of the lowest point, m.
    pub final_depth: f64,
    /// Largest depth of the lowest point, m.
    pub max_depth: f64,
    /// From when on the body stayed at rest to the end, s.
    pub time_to_rest: Option<f64>,
    /// Largest magnitude of the granular force, N.
    pub max_force: f64,
    /// The exact final depth of the drop, m, where one applies.
    pub exact_final_depth: Option<f64>,
    /// The closed form of the quasi-static force of an upright sphere,
    /// cylinder or cone (for the force plot).
    pub intruder: Option<Intruder>,
}

/// One recorded instant of a foot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootSample {
    /// Granular force on the foot, N, world frame: the mean over the steps
    /// since the last sample (the impulse over that time divided by it; one
    /// step unless the run's samples are thinned).
    pub force: Vector3<f64>,
    /// Depth of the foot's lowest point below the free surface, m.
    pub depth: f64,
}

/// One recorded instant of a robot.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSample {
    /// Time, s.
    pub time: f64,
    /// Position of the root link's origin, m, world frame.
    pub base: Vector3<f64>,
    /// Per foot.
    pub feet: Vec<FootSample>,
}

/// What happened to a foot.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FootRun {
    /// Link name.
    pub link: String,
    /// Final depth of its lowest point, m (negative: above the surface).
    pub final_depth: f64,
    /// Largest depth of its lowest point, m.
    pub max_depth: f64,
    /// Largest magnitude of its granular force, N.
    pub peak_force: f64,
}

/// What happened to a robot.
#[derive(Clone, Debug)]
pub struct RobotRun {
    /// Name.
    pub name: String,
    /// Total mass, kg.
    pub mass: f64,
    /// Position of the root link when the controller started, m.
    pub start_position: Vector3<f64>,
    /// Final position of the root link, m.
    pub final_position: Vector3<f64>,
    /// Horizontal displacement of the root link since the controller started, m.
    pub distance: f64,
    /// Distance over the time the controller ran (from its start), m/s.
    pub mean_speed: f64,
    /// Mechanical work of the actuators since the controller started, sum
    /// over joints of |effort x velocity| dt, J.
    pub work: f64,
    /// Work per weight and distance, dimensionless (`None` if it did not move).
    pub cost_of_transport: Option<f64>,
    /// Per foot.
    pub feet: Vec<FootRun>,
    /// Samples (at most [`MAX_SAMPLES`](crate::MAX_SAMPLES)).
    pub samples: Vec<RobotSample>,
    /// When the controller started, s.
    pub start: f64,
}

impl RobotRun {
    /// Largest granular force on any foot, N.
    pub fn peak_foot_force(&self) -> f64 {
        self.feet.iter().map(|f| f.peak_force).fold(0.0, f64::max)
    }
}

/// A finished (or stopped) run.
#[derive(Clone, Debug)]
pub struct Recording {
    /// Steps taken.
    pub steps: usize,
    /// Time step, s.
    pub timestep: f64,
    /// Simulated time, s.
    pub duration: f64,
    /// Per body, in scene order.
    pub bodies: Vec<BodyRun>,
    /// Per robot, in scene order.
    pub robots: Vec<RobotRun>,
}
