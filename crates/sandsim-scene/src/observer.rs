//! Observers watch a simulation step by step: the recording, the ROS 2 link
//! and a progress bar are observers; so is anything a user writes.

use crate::error::{ObserverError, SimError};
use crate::sim::Sim;

/// Something that watches (and may steer) a run of [`Sim::run`].
///
/// The order of one run: [`start`](Observer::start) with the initial state
/// (time 0); then per step [`before_step`](Observer::before_step) (the place
/// to set commands), the step, [`after_step`](Observer::after_step); and
/// [`finish`](Observer::finish) after the last step. Observers are called in
/// the order given; an error stops the run.
///
/// ```
/// use sandsim_scene::{Observer, ObserverError, Sim};
///
/// /// The deepest any body got, m.
/// struct Deepest(f64);
/// impl Observer for Deepest {
///     fn after_step(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
///         for i in 0..sim.bodies().len() {
///             self.0 = self.0.max(sim.body_reading(i).depth);
///         }
///         Ok(())
///     }
/// }
/// ```
pub trait Observer {
    /// Before the first step, with the initial state.
    fn start(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
        let _ = sim;
        Ok(())
    }

    /// Before each step: commands set now apply to it.
    fn before_step(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
        let _ = sim;
        Ok(())
    }

    /// After each step.
    fn after_step(&mut self, sim: &mut Sim) -> Result<(), ObserverError>;

    /// After the last step.
    fn finish(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
        let _ = sim;
        Ok(())
    }
}

impl Sim {
    /// Runs the scene's duration from where the simulation stands, calling
    /// `observers` in order (see [`Observer`]).
    pub fn run(&mut self, observers: &mut [&mut dyn Observer]) -> Result<(), SimError> {
        for o in observers.iter_mut() {
            o.start(self)?;
        }
        while self.steps_taken() < self.steps_total() {
            for o in observers.iter_mut() {
                o.before_step(self)?;
            }
            self.step()?;
            for o in observers.iter_mut() {
                o.after_step(self)?;
            }
        }
        for o in observers.iter_mut() {
            o.finish(self)?;
        }
        Ok(())
    }
}
