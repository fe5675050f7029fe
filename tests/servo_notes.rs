//! A world whose servos settle within half its time step, faster than the
//! step can follow, says so when it is built (`Sim::notes`, printed by
//! `sandsim run`), naming the robot and the joints; the shipped robot worlds
//! say nothing.
use sandsim_acceptance::robot_scene;
use sandsim_scene::Sim;

#[test]
fn servos_that_settle_within_a_step_are_noted() {
    for name in ["hexapod", "quadruped", "burrower", "probes_urdf"] {
        let sim = Sim::build(&robot_scene(name, 1e-3, 0.1)).unwrap();
        assert!(sim.notes().is_empty(), "{name}: {:?}", sim.notes());
    }
    // The quadruped without its motors' armature: each knee's servo (0.5 N m
    // s/rad) drives a shank of 3.9e-4 kg m^2 about the knee, 8.3e-5 kg m^2
    // with the thigh and the base free (measured): 0.17 ms. The hips, with
    // the knees free, take over half a step: not noted.
    let mut scene = robot_scene("quadruped", 1e-3, 0.1);
    scene.robots[0].armature = None;
    let notes: Vec<String> = Sim::build(&scene)
        .unwrap()
        .notes()
        .iter()
        .map(|n| n.to_string())
        .collect();
    assert_eq!(notes.len(), 1, "{notes:?}");
    let note = &notes[0];
    eprintln!("{note}");
    assert!(note.starts_with("robots[0]: "), "{note}");
    for knee in ["knee_lf", "knee_rf", "knee_lh", "knee_rh"] {
        assert!(note.contains(knee), "{knee}: {note}");
    }
    assert!(
        !note.contains("hip_") && note.contains("robots[0].armature"),
        "{note}"
    );
    // At a tenth of the step (0.17 ms is over half of 0.1 ms) the step
    // follows them.
    scene.simulation.timestep = 1e-4;
    assert!(Sim::build(&scene).unwrap().notes().is_empty());
}
