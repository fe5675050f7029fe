//! The hexapod of worlds/hexapod.toml (six C-legs of 2004 facets each) walking
//! on sand at dt = 1 ms: steps per second and real-time factor on one core,
//! against the same robot turning its legs in the air (its root fixed 1 m up:
//! rapier and the controller alone, the plugin culling every leg), measured
//! in the same run.
//!
//! `cargo bench -p sandsim --bench hexapod`
//!
//! Each round simulates 2 s of tripod gait (from t = 0) in both worlds,
//! interleaved; the figures are medians over the rounds. The whole of `sandsim
//! run`'s stepping is timed (granular forces, controller, rapier, recording),
//! not the scene parsing.
use std::time::Instant;

use sandsim::run::simulate;
use sandsim::scene;

fn world(in_air: bool) -> scene::Scene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/hexapod.toml");
    let mut text = std::fs::read_to_string(&path).unwrap();
    text = text.replace("duration = 5.0 ", "duration = 2.0 ");
    text = text.replace("start = 0.5 ", "start = 0.0 ");
    if in_air {
        text = text.replace(
            "position = [0.0, 0.0, 0.16]",
            "fixed = true\nposition = [0.0, 0.0, 1.0]",
        );
    }
    scene::parse(&text, &path).unwrap()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn main() {
    // `cargo bench` passes --bench; `cargo test --benches` runs it once, quickly.
    let quick = !std::env::args().any(|a| a == "--bench");
    let rounds = if quick { 1 } else { 7 };
    let (walk, air) = (world(false), world(true));
    let facets: usize = walk.robots[0]
        .description
        .feet
        .iter()
        .map(|f| f.parts.iter().map(|p| p.triangles.len()).sum::<usize>())
        .sum();
    let mut walking = Vec::new();
    let mut in_air = Vec::new();
    let mut ratios = Vec::new();
    for _ in 0..rounds {
        let t = Instant::now();
        let w = simulate(&walk, false).unwrap();
        let tw = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let a = simulate(&air, false).unwrap();
        let ta = t.elapsed().as_secs_f64();
        walking.push(w.steps as f64 / tw);
        in_air.push(a.steps as f64 / ta);
        ratios.push(tw / ta);
    }
    let (sw, sa) = (median(walking), median(in_air));
    let dt = walk.simulation.timestep;
    println!(
        "hexapod, {facets} foot facets ({} per leg), dt {dt} s, one core:",
        facets / 6
    );
    println!(
        "  walking on sand: {sw:.0} steps/s, {:.1}x real time",
        sw * dt
    );
    println!(
        "  legs turning in the air (rapier + controller): {sa:.0} steps/s, {:.1}x real time",
        sa * dt
    );
    println!(
        "  walking / in the air: {:.2} (median over {rounds} interleaved rounds)",
        median(ratios)
    );
}
