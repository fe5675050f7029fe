//! The hexapod of worlds/hexapod.toml (six C-legs of 2004 facets each) walking
//! on sand at dt = 1 ms: steps per second and real-time factor on one core,
//! against the same robot floating in the air with its legs turning (5 m up,
//! gravity 1e-3 m/s^2: the same free 12-degree-of-freedom multibody and
//! controller, every leg culled by the plugin), measured in the same run.
//!
//! `cargo bench -p sandsim-scene --bench hexapod`
//!
//! Each round simulates 1 s and 3 s of tripod gait (from t = 0) in both
//! worlds, interleaved; the cost of a step is the difference of the two
//! runs' times over the difference of their steps, so that building the
//! world (convex hulls, facet meshes) is not counted. The whole of `sandsim
//! run`'s stepping is timed (granular forces, controller, rapier, recording).
//! The figures are medians over the rounds. Both worlds are also run at one
//! rapier substep (scene `substeps = 1`, rapier's default being 4), as
//! ratios to the 4-substep walking rate of the same round.
use std::time::Instant;

use sandsim_scene::model::Vec3;
use sandsim_scene::{Scene, simulate};

fn world(in_air: bool, seconds: f64, substeps: u32) -> Scene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/hexapod.toml");
    let mut scene = sandsim_scene::load(&path).unwrap();
    scene.simulation.duration = seconds;
    scene.simulation.substeps = substeps;
    scene.robots[0].controller.start = 0.0;
    if in_air {
        scene.robots[0].position = Vec3([0.0, 0.0, 5.0]);
        scene.simulation.gravity = Vec3([0.0, 0.0, -0.001]);
    }
    scene
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn main() {
    // `cargo bench` passes --bench; `cargo test --benches` runs it once, quickly.
    let quick = !std::env::args().any(|a| a == "--bench");
    let rounds = if quick { 1 } else { 7 };
    let walk = [world(false, 1.0, 4), world(false, 3.0, 4)];
    let air = [world(true, 1.0, 4), world(true, 3.0, 4)];
    let walk1 = [world(false, 1.0, 1), world(false, 3.0, 1)];
    let air1 = [world(true, 1.0, 1), world(true, 3.0, 1)];
    let facets: usize = {
        let sim = sandsim_scene::Sim::build(&walk[0]).unwrap();
        let feet = sim.robots()[0].feet();
        feet.iter()
            .map(|f| {
                let body = &sim.world().bodies[f.body];
                body.colliders()
                    .iter()
                    .filter_map(|c| sim.granular().facets(*c))
                    .map(|m| m.len())
                    .sum::<usize>()
            })
            .sum()
    };
    // Steps per second of stepping alone: (steps of the long run - steps of
    // the short one) / (time of the long run - time of the short one).
    let rate = |worlds: &[Scene; 2]| {
        let mut steps = [0.0; 2];
        let mut times = [0.0; 2];
        for (k, w) in worlds.iter().enumerate() {
            let t = Instant::now();
            steps[k] = simulate(w, &mut []).unwrap().steps as f64;
            times[k] = t.elapsed().as_secs_f64();
        }
        (steps[1] - steps[0]) / (times[1] - times[0])
    };
    let mut walking = Vec::new();
    let mut in_air = Vec::new();
    let mut ratios = Vec::new();
    let mut walking1 = Vec::new();
    let mut in_air1 = Vec::new();
    for _ in 0..rounds {
        let (w, a) = (rate(&walk), rate(&air));
        walking.push(w);
        in_air.push(a);
        ratios.push(a / w);
        walking1.push(rate(&walk1) / w);
        in_air1.push(rate(&air1) / w);
    }
    let (sw, sa) = (median(walking), median(in_air));
    let (r1, ra1) = (median(walking1), median(in_air1));
    let dt = walk[0].simulation.timestep;
    println!(
        "hexapod, {facets} foot facets ({} per leg), dt {dt} s, one core:",
        facets / 6
    );
    println!(
        "  walking on sand: {sw:.0} steps/s, {:.1}x real time",
        sw * dt
    );
    println!(
        "  floating in the air, legs turning (rapier + controller): {sa:.0} steps/s, {:.1}x real time",
        sa * dt
    );
    println!(
        "  walking / in the air: {:.2} (median over {rounds} interleaved rounds)",
        median(ratios)
    );
    println!(
        "  at 1 substep (scene `substeps = 1`): walking {:.0} steps/s ({r1:.2}x the 4-substep rate, {:.1}x real time), in the air {:.0} steps/s ({ra1:.2}x)",
        r1 * sw,
        r1 * sw * dt,
        ra1 * sw
    );
}
