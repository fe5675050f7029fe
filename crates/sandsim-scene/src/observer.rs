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
/// the order given. An error (an observer's, or a body reaching a
/// non-finite state) stops the run at once: no later observer is called for
/// that step and no `finish` is (an observer that holds a file closes it when
/// dropped, or leaves it incomplete).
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

#[cfg(test)]
mod tests {
    // Observers see one run in order: `start` with the initial state, then
    // `before_step` and `after_step` around every step, then `finish`; and a run
    // with observers is the same simulation as stepping by hand, to the bit.
    use crate::{Observer, ObserverError, Sim};

    /// Writes down what it is called for, with the simulation's step count.
    #[derive(Default)]
    struct Log(Vec<(&'static str, usize)>);

    impl Observer for Log {
        fn start(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
            self.0.push(("start", sim.steps_taken()));
            Ok(())
        }
        fn before_step(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
            self.0.push(("before", sim.steps_taken()));
            Ok(())
        }
        fn after_step(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
            self.0.push(("after", sim.steps_taken()));
            Ok(())
        }
        fn finish(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
            self.0.push(("finish", sim.steps_taken()));
            Ok(())
        }
    }

    /// Stops the run after `at` steps.
    struct StopAt(usize);

    impl Observer for StopAt {
        fn after_step(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
            if sim.steps_taken() == self.0 {
                return Err(ObserverError("enough".into()));
            }
            Ok(())
        }
    }

    fn scene() -> crate::Scene {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/drop.toml");
        let mut scene = crate::load(path).unwrap();
        scene.simulation.duration = 0.005;
        scene
    }

    #[test]
    fn observers_are_called_in_order_and_stepping_by_hand_is_the_same() {
        let scene = scene();
        let mut sim = Sim::build(&scene).unwrap();
        let mut log = Log::default();
        sim.run(&mut [&mut log]).unwrap();
        let steps = scene.simulation.steps();
        assert_eq!(steps, 5);
        let mut expected = vec![("start", 0)];
        for k in 0..steps {
            expected.extend([("before", k), ("after", k + 1)]);
        }
        expected.push(("finish", steps));
        assert_eq!(log.0, expected);
        let mut by_hand = Sim::build(&scene).unwrap();
        for _ in 0..steps {
            by_hand.step().unwrap();
        }
        for i in 0..sim.bodies().len() {
            assert_eq!(sim.body_reading(i), by_hand.body_reading(i));
        }
        assert_eq!(sim.stats(), by_hand.stats());
    }

    #[test]
    fn an_observer_error_stops_the_run_there() {
        let mut sim = Sim::build(&scene()).unwrap();
        let mut log = Log::default();
        let e = sim.run(&mut [&mut log, &mut StopAt(2)]).unwrap_err();
        assert_eq!(e.to_string(), "enough");
        assert_eq!(sim.steps_taken(), 2);
        assert_eq!(log.0.last(), Some(&("after", 2)));
    }
}
