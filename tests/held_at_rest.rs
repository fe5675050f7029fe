//! A body placed at rest in the sand, where the medium can hold its weight,
//! never moves: at every time step the scene accepts, with rapier's 1 or 4
//! substeps, its pose stays exactly where it was placed (issue 17, item 7:
//! it used to rise 11 um at 5 ms and 46 um at 10 ms).
use sandsim_scene::Sim;

/// A flat cylinder (0.2 kg) and a sphere (0.07 kg), both of radius 1.27 cm,
/// placed at rest with their lowest points 3 cm deep in the paper's glass
/// beads: the medium's yield there (3.09 N and 2.65 N) exceeds their weight
/// (1.96 N and 0.69 N).
fn scene(dt: f64, substeps: u32) -> sandsim_scene::Scene {
    let text = format!(
        "[simulation]\ntimestep = {dt}\nsubsteps = {substeps}\nduration = {}\n\
         [medium]\neffects = [\"quasi_static\", \"inertial_drag\"]\ndrag = 2.0\n\
         [[bodies]]\nname = \"cylinder\"\nshape = \"cylinder\"\nradius = 0.0127\nheight = 0.1\nmass = 0.2\nposition = [0.0, 0.0, 0.02]\n\
         [[bodies]]\nname = \"sphere\"\nshape = \"sphere\"\nradius = 0.0127\nmass = 0.07\nposition = [0.1, 0.0, -0.0173]\n",
        100.0 * dt
    );
    sandsim_scene::parse(&text, "held_at_rest.toml").unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_body_the_medium_holds_never_moves_at_any_accepted_step() {
    // From 0.1 ms to just under the refusal limit of the cylinder, whose
    // time scale on its side is the shorter: sqrt(m/(K 2 R H)) = 19.7 ms
    // (the check refuses longer steps).
    for dt in [1e-4, 1e-3, 5e-3, 1e-2, 1.9e-2] {
        for substeps in [1, 4] {
            let mut sim = Sim::build(&scene(dt, substeps)).unwrap_or_else(|e| panic!("{e}"));
            let start: Vec<_> = (0..2).map(|i| sim.body_reading(i).position).collect();
            for _ in 0..100 {
                sim.step().unwrap();
            }
            for (i, start) in start.iter().enumerate() {
                let now = sim.body_reading(i);
                // Exactly: held, the body is not moved at all (no tolerance).
                assert_eq!(
                    now.position,
                    *start,
                    "dt {dt}, {substeps} substeps, body {i}: moved by {:e} m",
                    (now.position - start).norm()
                );
                assert_eq!(now.velocity.norm(), 0.0, "dt {dt}, body {i}");
            }
        }
    }
}
