//! A restored snapshot steps on to the bit as the simulation did from the
//! moment it was taken (the walking hexapod with its coupled feet, servos
//! and gait; the drop world with drag and bodies at rest), taking one
//! changes nothing, and a snapshot of another world is refused.
use sandsim_acceptance::robot_scene;
use sandsim_scene::Sim;

/// Every body's and robot's state after each of `steps` steps, as bits.
fn trace(sim: &mut Sim, steps: usize) -> Vec<u64> {
    let mut bits = Vec::new();
    for _ in 0..steps {
        sim.step().unwrap();
        for i in 0..sim.bodies().len() {
            let r = sim.body_reading(i);
            let values = r.position.iter().chain(&r.velocity).chain(&r.force);
            bits.extend(values.map(|x| x.to_bits()));
        }
        for r in 0..sim.robots().len() {
            bits.extend(sim.base_position(r).iter().map(|x| x.to_bits()));
            for j in sim.joint_states(r) {
                bits.extend([j.position.to_bits(), j.velocity.to_bits()]);
            }
            for k in 0..sim.robots()[r].feet().len() {
                bits.extend(sim.foot_wrench(r, k).force.iter().map(|x| x.to_bits()));
            }
        }
    }
    bits
}

fn check(scene: &sandsim_scene::Scene, before: usize, after: usize) {
    let mut sim = Sim::build(scene).unwrap();
    trace(&mut sim, before);
    let snapshot = sim.snapshot();
    let first = trace(&mut sim, after);
    // Without a snapshot: the same steps.
    let mut untouched = Sim::build(scene).unwrap();
    trace(&mut untouched, before);
    assert!(
        trace(&mut untouched, after) == first,
        "taking a snapshot changed the run"
    );
    assert!(sim.restore(&snapshot));
    assert_eq!(sim.steps_taken(), before);
    let again = trace(&mut sim, after);
    let differs = first.iter().zip(&again).position(|(a, b)| a != b);
    assert_eq!(
        differs,
        None,
        "{}: restored run differs",
        scene.file.display()
    );
    assert_eq!(first.len(), again.len());
}

#[test]
fn a_restored_walk_steps_on_to_the_bit() {
    // 0.7 s: into the tripod gait (it starts at 0.5 s); then 1000 steps.
    check(&robot_scene("hexapod", 1e-3, 2.0), 700, 1000);
}

#[test]
fn a_restored_drop_steps_on_to_the_bit() {
    // Snapshot mid-fall; the bodies hit the sand (drag on) and come to rest.
    check(&robot_scene("drop", 1e-3, 1.0), 100, 500);
}

#[test]
fn a_snapshot_of_another_world_is_refused() {
    let drop = Sim::build(&robot_scene("drop", 1e-3, 0.1)).unwrap();
    let mut hexapod = Sim::build(&robot_scene("hexapod", 1e-3, 0.1)).unwrap();
    hexapod.step().unwrap();
    assert!(!hexapod.restore(&drop.snapshot()));
    assert_eq!(hexapod.steps_taken(), 1);
    // The same scene file with another medium is another world too.
    let mut stiffer = robot_scene("hexapod", 1e-3, 0.1);
    stiffer.medium.alpha = 70.0;
    let stiffer = Sim::build(&stiffer).unwrap();
    assert!(!hexapod.restore(&stiffer.snapshot()));
    // A sibling built from the same scene is the same world.
    let sibling = Sim::build(&robot_scene("hexapod", 1e-3, 0.1)).unwrap();
    assert!(hexapod.restore(&sibling.snapshot()));
    assert_eq!(hexapod.steps_taken(), 0);
}

#[test]
fn a_restored_world_with_contacts_steps_on_to_the_bit() {
    // The fluidised bed: bodies sink to its rigid floor and rest on it
    // (rapier's contacts, warm-started from the last step's impulses).
    let scene = robot_scene("fluidised", 1e-3, 2.0);
    check(&scene, 600, 1000);
}
