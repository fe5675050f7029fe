//! The bridge survives a misbehaving peer: a flood of commands, commands for
//! a joint the robot does not have (warned once, ignored), non-finite targets
//! (refused: they never reach the physics) and a subscriber that disappears
//! mid-run. The run ends normally and the last valid command holds. Runs in
//! its own network namespace.
mod common;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use sandsim_ros2::msg::JointState;

const TEST: &str = "a_flood_of_bad_commands_and_a_vanishing_subscriber_do_no_harm";

fn command(joint: &str, position: f64) -> JointState {
    JointState {
        name: vec![joint.into()],
        position: vec![position],
        ..JointState::default()
    }
}

/// Floods commands until `stop`: the ram to 5 cm, a joint "knee" the robot
/// lacks, a NaN for the ram; meanwhile a subscriber to the joint states
/// comes and goes. Returns how many commands it sent.
fn peer(stop: Arc<AtomicBool>) -> std::thread::JoinHandle<usize> {
    std::thread::spawn(move || {
        let mut peer = common::Peer::new("rude_peer", 4);
        let t = peer.joint_topic("/burrower", "joint_commands");
        let commands = peer.node.create_publisher::<JointState>(&t, None).unwrap();
        let t = peer.joint_topic("/burrower", "joint_states");
        let mut listener = Some(
            peer.node
                .create_subscription::<JointState>(&t, None)
                .unwrap(),
        );
        let mut sent = 0;
        let start = std::time::Instant::now();
        while !stop.load(Ordering::Relaxed) {
            for c in [
                command("knee", 0.3),
                command("ram", f64::NAN),
                command("ram", 0.05),
            ] {
                commands.publish(c).unwrap();
                sent += 1;
            }
            if let Some(l) = &listener {
                let _ = l.take();
                if start.elapsed() > Duration::from_millis(700) {
                    listener = None; // the subscriber goes away mid-run
                }
            }
            std::thread::sleep(Duration::from_micros(300));
        }
        sent
    })
}

#[test]
fn a_flood_of_bad_commands_and_a_vanishing_subscriber_do_no_harm() {
    if !sandsim_ros2::netns::inside(TEST) {
        return;
    }
    let dir = common::workdir("ros2_robust");
    let world = common::burrower_world(
        &dir,
        2.0,
        "domain_id = 4\npublish_rate = 500.0\nreal_time_factor = 1.0",
    );
    let stop = Arc::new(AtomicBool::new(false));
    let flooding = peer(stop.clone());
    let out = dir.join("out");
    let run = common::sandsim_run(&world, &out, &["--json".as_ref()]);
    stop.store(true, Ordering::Relaxed);
    let sent = flooding.join().unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    eprintln!("the peer sent {sent} commands; sandsim said:\n{stderr}");
    assert!(sent > 3000, "{sent}");
    // Each problem is warned once, however often it comes.
    let lines: Vec<&str> = stderr.lines().filter(|l| l.contains("ros2")).collect();
    assert_eq!(lines.len(), 2, "{lines:?}");
    assert!(lines
        .iter()
        .any(|l| l.contains("no actuated joint \"knee\"")));
    assert!(lines
        .iter()
        .any(|l| l.contains("\"ram\": non-finite target refused")));
    // The valid command held: the probe pushed 5 cm down, all finite.
    let summary: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let probe = &summary["robots"][0]["feet"][1];
    assert_eq!(probe["link"], "probe");
    let depth = probe["final_depth"].as_f64().unwrap();
    eprintln!("probe tip {depth:.4} m deep");
    // 5 cm of ram plus the pad's sinking (about 1 cm), less the servo's give.
    assert!((0.04..0.07).contains(&depth), "{depth}");
}
