//! The example controller (crates/sandsim-ros2/examples/walker.rs), a ROS 2
//! node, walks the hexapod purely through the topics: the world's own
//! controller only holds the joints, yet the robot goes forward, and the
//! controller sees every leg touch down in its foot wrenches. Lockstep, so
//! the walk does not depend on timing. Runs in its own network namespace.
mod common;

use std::process::{Command, Stdio};

const TEST: &str = "the_example_controller_walks_the_hexapod_through_the_topics";

#[test]
fn the_example_controller_walks_the_hexapod_through_the_topics() {
    if !sandsim_ros2::netns::inside(TEST) {
        return;
    }
    // cargo test builds the workspace's examples beside the test binaries.
    let exe = std::env::current_exe().unwrap();
    let walker = exe
        .parent()
        .unwrap()
        .parent()
        .unwrap()
        .join("examples/walker");
    assert!(walker.exists(), "{} not built", walker.display());
    let dir = common::workdir("ros2_walker");
    let text = std::fs::read_to_string(common::repo().join("worlds/hexapod.toml")).unwrap();
    let urdf = common::repo().join("robots/hexapod/hexapod.urdf");
    let table = text.find("[robots.controller]").unwrap();
    let world = format!(
        "{}[robots.controller]\ntype = \"hold\"\n\n[ros2]\ndomain_id = 5\npublish_rate = 100.0\nmode = \"lockstep\"\ntimeout = 30.0\n",
        &text[..table]
    )
    .replace("duration = 5.0 ", "duration = 3.0 ")
    .replace("\"robots/hexapod/hexapod.urdf\"", &format!("{:?}", urdf.display().to_string()));
    let world_file = dir.join("world.toml");
    std::fs::write(&world_file, world).unwrap();
    let controller = Command::new(&walker)
        .args(["--domain", "5", "--seconds", "3.0"])
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let run = common::sandsim_run(&world_file, &dir.join("out"), &["--json".as_ref()]);
    let walked = controller.wait_with_output().unwrap();
    assert!(walked.status.success());
    let seen: serde_json::Value = serde_json::from_slice(&walked.stdout).unwrap();
    let summary: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let robot = &summary["robots"][0];
    let forward =
        robot["final_position"][0].as_f64().unwrap() - robot["start_position"][0].as_f64().unwrap();
    eprintln!("forward {forward:.4} m; the controller saw {seen}");
    // Three strides of the tripod gait: the built-in one goes 0.32 m/s.
    assert!(forward > 0.5, "{forward}");
    let touchdowns = seen["touchdowns"].as_object().unwrap();
    assert_eq!(touchdowns.len(), 6, "{seen}");
    for (leg, n) in touchdowns {
        assert!(n.as_u64().unwrap() >= 2, "{leg}: {n}");
    }
}
