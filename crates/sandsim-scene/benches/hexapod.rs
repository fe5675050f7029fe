//! The hexapod of worlds/hexapod.toml (six C-legs of 804 facets each) walking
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
//! The figures are medians over the rounds. Both worlds are also run at
//! rapier's default of 4 substeps (the world has `substeps = 1`), and with
//! impulse joints (`joints = "impulse"`, each foot judged alone), and with
//! each foot's law taken once a step (`leading_rounds = 0`, first order in
//! the step), as ratios to the world's walking rate of the same round.
//!
//! A peer in the same run: with `-- --python PATH` (a Python with PyPI's
//! `mujoco` and `numpy`, e.g. `target/python-peers/bin/python`, a relative
//! path taken from the workspace's root), each round
//! also runs `benches/mujoco_hexapod.py`: the same robot in MuJoCo, floating
//! with its legs turning, walking on a rigid plane, and on sand with the same
//! law in NumPy applied each step (2 s of gait each), and the walking-on-sand
//! rate is printed as a ratio to each (medians of the rounds' ratios).
use std::path::Path;
use std::process::Command;
use std::time::Instant;

use sandsim_scene::model::{Coupling, JointModel, Vec3};
use sandsim_scene::{Scene, simulate};

/// The world for `seconds` of gait from t = 0, in the air or on the sand, at
/// its substeps or at `substeps`, with impulse joints if `impulse`.
fn world(in_air: bool, seconds: f64, substeps: Option<u32>, impulse: bool) -> Scene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/hexapod.toml");
    let mut scene = sandsim_scene::load(&path).unwrap();
    scene.simulation.duration = seconds;
    if let Some(substeps) = substeps {
        scene.simulation.substeps = substeps;
    }
    scene.robots[0].controller.start = 0.0;
    if impulse {
        scene.robots[0].joints = JointModel::Impulse;
        scene.robots[0].coupling = Some(Coupling::Links);
    }
    if in_air {
        scene.robots[0].position = Vec3([0.0, 0.0, 5.0]);
        scene.simulation.gravity = Vec3([0.0, 0.0, -0.001]);
    }
    scene
}

/// The MuJoCo peer's steps per second in its three worlds (floating, rigid
/// plane, sand) and its version, from one run of `mujoco_hexapod.py`.
fn peer(python: &str) -> ([f64; 3], String) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    // cargo runs a bench in its package's folder: a relative path (with a
    // folder in it; a bare name is looked up on PATH) is the workspace's.
    let python = match Path::new(python) {
        p if p.is_relative() && p.components().count() > 1 => dir.join("../..").join(p),
        p => p.to_path_buf(),
    };
    let out = Command::new(&python)
        .arg(dir.join("benches/mujoco_hexapod.py"))
        .arg(dir.join("../../robots/hexapod/hexapod.urdf"))
        .args(["--seconds", "2"])
        .output()
        .expect("the peer's Python starts");
    assert!(
        out.status.success(),
        "mujoco_hexapod.py: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value =
        serde_json::from_slice(&out.stdout).expect("the peer prints JSON");
    let rate = |w: &str| {
        assert_eq!(json[w]["finite"], serde_json::Value::Bool(true), "{w}");
        json[w]["steps_per_second"].as_f64().expect("a rate")
    };
    (
        [rate("floating"), rate("rigid"), rate("sand")],
        json["mujoco"].as_str().unwrap_or("?").to_string(),
    )
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn main() {
    // `cargo bench` passes --bench; `cargo test --benches` runs it once, quickly.
    let quick = !std::env::args().any(|a| a == "--bench");
    let rounds = if quick { 1 } else { 7 };
    let args: Vec<String> = std::env::args().collect();
    let python = args
        .iter()
        .position(|a| a == "--python")
        .and_then(|i| args.get(i + 1).cloned());
    let pair = |in_air, substeps, impulse| {
        [1.0, 3.0].map(|seconds| world(in_air, seconds, substeps, impulse))
    };
    let (walk, air) = (pair(false, None, false), pair(true, None, false));
    let (walk4, air4) = (pair(false, Some(4), false), pair(true, Some(4), false));
    let (walk_impulse, air_impulse) = (pair(false, None, true), pair(true, None, true));
    let walk_once = pair(false, None, false).map(|mut w| {
        w.simulation.leading_rounds = 0;
        w
    });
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
    let mut walking4 = Vec::new();
    let mut in_air4 = Vec::new();
    let mut walking_impulse = Vec::new();
    let mut in_air_impulse = Vec::new();
    let mut walking_once = Vec::new();
    let mut peers: [Vec<f64>; 3] = Default::default();
    let mut against: [Vec<f64>; 3] = Default::default();
    let mut version = String::new();
    for _ in 0..rounds {
        let (w, a) = (rate(&walk), rate(&air));
        if let Some(python) = &python {
            let (rates, v) = peer(python);
            version = v;
            for k in 0..3 {
                peers[k].push(rates[k]);
                against[k].push(w / rates[k]);
            }
        }
        walking.push(w);
        in_air.push(a);
        ratios.push(a / w);
        walking4.push(rate(&walk4) / w);
        in_air4.push(rate(&air4) / w);
        walking_impulse.push(rate(&walk_impulse) / w);
        in_air_impulse.push(rate(&air_impulse) / w);
        walking_once.push(rate(&walk_once) / w);
    }
    let (sw, sa) = (median(walking), median(in_air));
    let (r4, ra4) = (median(walking4), median(in_air4));
    let (ri, rai) = (median(walking_impulse), median(in_air_impulse));
    let once = median(walking_once);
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
        "  at 4 substeps (rapier's default; the world has {}): walking {:.0} steps/s ({r4:.2}x the world's rate, {:.1}x real time), in the air {:.0} steps/s ({ra4:.2}x)",
        walk[0].simulation.substeps,
        r4 * sw,
        r4 * sw * dt,
        ra4 * sw
    );
    println!(
        "  with impulse joints (each foot alone): walking {:.0} steps/s ({ri:.2}x the world's rate, {:.1}x real time), in the air {:.0} steps/s ({rai:.2}x)",
        ri * sw,
        ri * sw * dt,
        rai * sw
    );
    println!(
        "  with each foot's law taken once a step (first order in the step): walking {:.0} steps/s ({once:.2}x the world's rate, {:.1}x real time)",
        once * sw,
        once * sw * dt
    );
    match python {
        Some(_) => {
            let [floating, rigid, sand] = peers.map(median);
            let [r_floating, r_rigid, r_sand] = against.map(median);
            println!(
                "  MuJoCo {version}, the same robot from Python (dt 1 ms): floating, legs turning {floating:.0} steps/s; walking on a rigid plane {rigid:.0}; on sand with the law in NumPy {sand:.0}"
            );
            println!(
                "  sandsim walking on sand / MuJoCo: {r_floating:.3}x floating, {r_rigid:.3}x on a rigid plane, {r_sand:.1}x on sand in NumPy (medians of the rounds' ratios)"
            );
        }
        None => println!(
            "  (the MuJoCo peer: cargo bench -p sandsim-scene --bench hexapod -- --python PATH, a Python with mujoco and numpy)"
        ),
    }
}
