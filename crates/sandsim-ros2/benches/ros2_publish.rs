//! What the ROS 2 bridge costs: the hexapod of worlds/hexapod.toml walking
//! for 2 s at dt = 1 ms, bare against publishing every topic at 1 kHz (as
//! fast as it goes, no subscriber), interleaved rounds, medians. It opens DDS
//! sockets, so it re-runs itself in its own network namespace (`unshare -n`,
//! loopback multicast) first.
//!
//! `cargo bench -p sandsim-ros2 --bench ros2_publish`
use std::process::Command;
use std::time::Instant;

use sandsim_ros2::link::Ros2Link;
use sandsim_scene::model::Ros2;
use sandsim_scene::{Recorder, Scene, Sim};

const INSIDE: &str = "SANDSIM_BENCH_NETNS";

fn world() -> Scene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/hexapod.toml");
    let mut scene = sandsim_scene::load(&path).unwrap();
    scene.simulation.duration = 2.0;
    scene.robots[0].controller.start = 0.0;
    scene
}

/// Runs `scene` as `sandsim run` does (recording, and the bridge if `ros2`).
fn simulate(scene: &Scene, ros2: Option<&Ros2>) {
    let mut sim = Sim::build(scene).unwrap();
    let mut recorder = Recorder::new(&sim);
    match ros2 {
        Some(r) => {
            let mut link = Ros2Link::start(&sim, Some(r), None).unwrap();
            sim.run(&mut [&mut recorder, &mut link]).unwrap();
        }
        None => sim.run(&mut [&mut recorder]).unwrap(),
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn main() {
    if std::env::var_os(INSIDE).is_none() {
        let exe = std::env::current_exe().unwrap();
        let status = Command::new("unshare")
            .args([
                "-n",
                "--",
                "sh",
                "-c",
                "ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo && exec \"$0\" \"$@\"",
            ])
            .arg(exe)
            .args(std::env::args().skip(1))
            .env(INSIDE, "1")
            .status()
            .expect("unshare and ip are needed: the bench opens DDS sockets");
        std::process::exit(status.code().unwrap_or(1));
    }
    let quick = !std::env::args().any(|a| a == "--bench");
    let rounds = if quick { 1 } else { 5 };
    let scene = world();
    // Every topic at 1 kHz, as fast as it goes.
    let bridge = Ros2 {
        domain_id: 11,
        publish_rate: 1000.0,
        real_time_factor: 0.0,
        ..Ros2::default()
    };
    let mut ratios = Vec::new();
    let mut times = (Vec::new(), Vec::new());
    for _ in 0..rounds {
        let t = Instant::now();
        simulate(&scene, None);
        let tb = t.elapsed().as_secs_f64();
        let t = Instant::now();
        simulate(&scene, Some(&bridge));
        let tp = t.elapsed().as_secs_f64();
        times.0.push(tb);
        times.1.push(tp);
        ratios.push(tp / tb);
    }
    println!("hexapod walking 2 s at dt 1 ms, one core:");
    println!("  bare: {:.3} s", median(times.0));
    println!(
        "  publishing /clock, 6 wrenches, joint states and /tf at 1 kHz: {:.3} s",
        median(times.1)
    );
    println!(
        "  with the bridge / bare: {:.2} (median over {rounds} interleaved rounds)",
        median(ratios)
    );
}
