//! Observers see one run in order: `start` with the initial state, then
//! `before_step` and `after_step` around every step, then `finish`; and a run
//! with observers is the same simulation as stepping by hand, to the bit.
use sandsim_scene::{Observer, ObserverError, Sim};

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

fn scene() -> sandsim_scene::Scene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/drop.toml");
    let mut scene = sandsim_scene::load(path).unwrap();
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
