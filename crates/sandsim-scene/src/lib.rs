//! # sandsim-scene
//!
//! From a scene file to a running world: the scene format as a serde model
//! with its validation ([`load`], [`Scene`]), the rapier world built from it
//! ([`Sim::build`]: meshes, URDF robots, tolerance ladders), the simulation
//! that steps it ([`Sim`]), and [`Observer`]s that watch each step, such as
//! the [`Recorder`] of trajectories and figures. SI units (m, kg, s, N), z up.
//!
//! ```
//! # let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/hexapod.toml");
//! let scene = sandsim_scene::load(&path)?; // worlds/hexapod.toml: parse and validate
//! let mut sim = sandsim_scene::Sim::build(&scene)?; // meshes, URDF, rapier world
//! for _ in 0..100 {
//!     sim.step()?;
//! }
//! let hexapod = 0;
//! let feet = sim.robots()[hexapod].feet().len();
//! let standing: f64 = (0..feet).map(|k| sim.foot_force(hexapod, k).z).sum();
//! println!("t = {} s: the sand carries {standing:.1} N of the robot", sim.time());
//! assert_eq!(sim.steps_taken(), 100);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Errors name the scene file and the field at fault in one line
//! ([`SceneError`]); nothing non-finite reaches the engine, and a body that
//! reaches a non-finite state stops the run ([`SimError`]).
#![warn(missing_docs)]

mod build;
mod check;
pub mod convergence;
mod error;
mod exact;
mod force;
mod load;
pub mod model;
mod observer;
mod record;
mod sim;
pub mod timestep;

pub use build::body::{body_facets, exact_final_depth};
pub use check::{
    ANGULAR_SPEED_MAX, COORDINATE_MAX, DEFAULT_EDGE_FRACTION, LENGTH_MAX, LENGTH_MIN, SPEED_MAX,
    STEPS_MAX, Shape, TIMESTEP_MAX, TIMESTEP_MIN,
};
pub use convergence::Gauge;
pub use error::{ObserverError, SceneError, SimError};
pub use exact::{FallingBody, exact_depth, lowest_point, upright_intruder};
pub use force::{BodyWrench, FootWrench, InitialWrenches, RobotWrenches, initial_wrenches};
pub use load::{load, parse};
pub use model::Scene;
pub use observer::Observer;
pub use record::{
    BodyRun, BodySummary, FootRun, FootSample, MANIFEST, MAX_SAMPLES, Outputs, REST_SPEED,
    Recorder, Recording, RobotRun, RobotSample, RobotSummary, STEM_MAX, Sample, Summary,
    WriteError, file_stem,
};
/// The plugin's counters, as [`Sim::stats`] returns them.
pub use sandsim_rapier::PluginStats;
pub use sim::{BodyReading, Sim, SimBody, SimFoot, SimRobot, Snapshot, ToleranceChoice};
pub use timestep::{TimeScale, TimeScaleKind, time_scales};

/// Builds `scene` and runs it to its duration with a [`Recorder`] (and any
/// further `observers`, called after it); returns the recording.
pub fn simulate(scene: &Scene, observers: &mut [&mut dyn Observer]) -> Result<Recording, SimError> {
    let mut sim = Sim::build(scene)?;
    let mut recorder = Recorder::new(&sim);
    {
        let mut all: Vec<&mut dyn Observer> = Vec::with_capacity(observers.len() + 1);
        all.push(&mut recorder);
        for o in observers.iter_mut() {
            all.push(&mut **o);
        }
        sim.run(&mut all)?;
    }
    Ok(recorder.finish(&sim))
}
