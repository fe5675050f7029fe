//! `sandsim run --record FILE.mcap` writes the bridge's messages with their
//! ROS 2 schemas in CDR, and an independent reader (the `mcap` and
//! `mcap-ros2-support` Python packages) decodes them to the simulated values:
//! the clock, the foot wrenches equal to the run's CSV, the joint states and
//! the link frames. No bridge is started, so no network is touched.
mod common;

use std::process::Command;

#[test]
fn an_independent_reader_decodes_the_recording_to_the_run() {
    let python = common::python();
    let dir = common::workdir("ros2_record");
    let world = dir.join("world.toml");
    let text = std::fs::read_to_string(common::repo().join("worlds/burrower.toml")).unwrap();
    let urdf = common::repo().join("robots/burrower/burrower.urdf");
    std::fs::write(
        &world,
        text.replace("duration = 8.0 ", "duration = 1.5 ").replace(
            "\"robots/burrower/burrower.urdf\"",
            &format!("{:?}", urdf.display().to_string()),
        ),
    )
    .unwrap();
    let mcap = dir.join("rec/run.mcap");
    let out = dir.join("out");
    common::sandsim_run(&world, &out, &["--record".as_ref(), mcap.as_os_str()]);
    let read = Command::new(&python)
        .arg(common::repo().join("crates/sandsim/tests/ros2/read_mcap.py"))
        .arg(&mcap)
        .output()
        .unwrap();
    assert!(
        read.status.success(),
        "{}",
        String::from_utf8_lossy(&read.stderr)
    );
    let topics: serde_json::Value = serde_json::from_slice(&read.stdout).unwrap();

    // 100 Hz (the default rate) over 1.5 s, and the initial state: 151 each.
    let expect = [
        ("/clock", "rosgraph_msgs/msg/Clock"),
        (
            "/burrower/rig/granular_wrench",
            "geometry_msgs/msg/WrenchStamped",
        ),
        (
            "/burrower/probe/granular_wrench",
            "geometry_msgs/msg/WrenchStamped",
        ),
        ("/burrower/joint_states", "sensor_msgs/msg/JointState"),
        ("/tf", "tf2_msgs/msg/TFMessage"),
    ];
    assert_eq!(topics.as_object().unwrap().len(), expect.len(), "{topics}");
    for (topic, schema) in expect {
        let t = &topics[topic];
        assert_eq!(t["schema"], schema);
        assert_eq!(t["encoding"], "cdr");
        assert_eq!(t["messages"].as_array().unwrap().len(), 151, "{topic}");
    }
    let clock = topics["/clock"]["messages"].as_array().unwrap();
    for (k, m) in clock.iter().enumerate() {
        let ns = k as i64 * 10_000_000;
        assert_eq!(m[0].as_i64().unwrap(), ns);
        assert_eq!(m[1].as_i64().unwrap(), ns);
    }
    // The probe's wrench at each recorded time is the mean of the run's CSV
    // rows over the reporting period (100 Hz: the 10 steps of 1 ms before it).
    let fz = common::csv_column(&out.join("robot_burrower.csv"), "probe_fz_n");
    let wrenches = topics["/burrower/probe/granular_wrench"]["messages"]
        .as_array()
        .unwrap();
    for m in wrenches {
        let t = m[0].as_i64().unwrap() as f64 * 1e-9;
        assert_eq!(m[1][0], "world");
        // The same f64 (serde_json's parser may round the last bit).
        let (got, want) = (m[1][3].as_f64().unwrap(), common::mean_until(&fz, t, 10));
        assert!(
            (got - want).abs() <= 4e-16 * want.abs().max(1e-300),
            "t = {t}: {got} vs {want}"
        );
    }
    // The burrower's cycle pushes the ram: its position grows.
    let joints = topics["/burrower/joint_states"]["messages"]
        .as_array()
        .unwrap();
    assert_eq!(joints[0][1][0][0], "ram");
    let ram = |k: usize| joints[k][1][1][0].as_f64().unwrap();
    eprintln!("ram {} m at 0, {} m at 1.5 s", ram(0), ram(150));
    assert!(ram(150) > ram(0) + 0.05, "{} -> {}", ram(0), ram(150));
    let frames = &topics["/tf"]["messages"][0][1];
    assert_eq!(frames, &serde_json::json!(["rig", "probe"]));
}
