//! Interoperability with an independent DDS: a ROS 2 peer on Eclipse Cyclone
//! DDS (its Python binding, tests/ros2/cyclone_peer.py) receives `/clock`,
//! the burrower's foot wrench and joint states from `sandsim run --ros2` with
//! the values the run reports, and its joint command moves the ram (closed
//! loop). Runs in its own network namespace.
mod common;

use std::io::{BufRead, BufReader, Read};
use std::process::{Command, Stdio};

use common::repo;

const TEST: &str = "a_cyclone_dds_peer_hears_the_run_and_drives_a_joint";

#[test]
fn a_cyclone_dds_peer_hears_the_run_and_drives_a_joint() {
    let python = common::python();
    if !sandsim_ros2::netns::inside(TEST) {
        return;
    }
    let dir = common::workdir("ros2_cyclone");
    let world = common::burrower_world(
        &dir,
        3.0,
        "domain_id = 0\npublish_rate = 100.0\nreal_time_factor = 1.0",
    );
    let mut peer = Command::new(&python)
        .arg(repo().join("crates/sandsim/tests/ros2/cyclone_peer.py"))
        .args(["burrower", "probe", "ram", "0.05", "5.0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .unwrap();
    // The run starts once the peer's readers exist (it says `ready`), not
    // after a guess at how long Python takes to import Cyclone DDS; then
    // 200 ms for the two participants to discover each other.
    let mut stdout = BufReader::new(peer.stdout.take().unwrap());
    let mut first = String::new();
    stdout.read_line(&mut first).unwrap();
    assert_eq!(first.trim(), "ready", "the peer's first line");
    std::thread::sleep(std::time::Duration::from_millis(200));
    let out = dir.join("out");
    common::sandsim_run(&world, &out, &[]);
    let mut printed = Vec::new();
    stdout.read_to_end(&mut printed).unwrap();
    assert!(peer.wait().unwrap().success());
    let heard: serde_json::Value = serde_json::from_slice(&printed).unwrap();

    // /clock: 100 Hz for 3 s, stamps increasing, the last at the end.
    let clock: Vec<i64> = heard["clock"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_i64().unwrap())
        .collect();
    eprintln!(
        "cyclone heard {} clock messages, last {} ns",
        clock.len(),
        clock.last().unwrap_or(&0)
    );
    assert!(clock.len() > 200, "{} clock messages", clock.len());
    assert!(clock.windows(2).all(|w| w[1] > w[0]));
    assert_eq!(*clock.last().unwrap(), 3_000_000_000);

    // The probe's wrench: the run's own figures (its CSV, every step),
    // averaged over each reporting period (100 Hz: the 10 steps before it).
    let fz = common::csv_column(&out.join("robot_burrower.csv"), "probe_fz_n");
    let wrenches = heard["wrench"].as_array().unwrap();
    assert!(wrenches.len() > 200);
    let mut compared = 0;
    for w in wrenches {
        let t = w[0].as_i64().unwrap() as f64 * 1e-9;
        assert_eq!(w[1], "world");
        // The same f64 through CDR and Python's repr on one side, the CSV's
        // shortest decimal on the other; serde_json's default float parser
        // may round the last bit (1 ulp: 2.2e-16 relative).
        let (got, want) = (w[4].as_f64().unwrap(), common::mean_until(&fz, t, 10));
        assert!(
            (got - want).abs() <= 4e-16 * want.abs(),
            "at t = {t} s: {got} vs {want}"
        );
        compared += 1;
    }
    // Closed loop: the ram went where the peer asked, 5 cm down.
    let joints = heard["joints"].as_array().unwrap();
    let last = joints.last().unwrap();
    assert_eq!(last[1][0], "ram");
    let ram = last[2][0].as_f64().unwrap();
    eprintln!("{compared} wrenches matched the run; the ram ended at {ram:.5} m (asked 0.05)");
    // The servo (5000 N/m) holds the probe 5 cm deep against the sand's
    // ~3 N there: within 1 mm.
    assert!((ram - 0.05).abs() < 1e-3, "{ram}");
}
