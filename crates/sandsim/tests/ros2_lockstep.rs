//! Lockstep: the run advances one control period only once the controller's
//! command for the state it published has come, so the same controller run
//! twice gives byte-identical trajectories. The controller here (a ros2-client
//! node in this test, on the world's namespace `/lab`) ramps the burrower's ram to 10 cm over the first second
//! of simulated time, answering each state with its stamp. Runs in its own
//! network namespace.
mod common;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use sandsim_ros2::msg::JointState;

const TEST: &str = "the_same_controller_in_lockstep_gives_the_same_run";

/// The ram's target for the state at `t` (s): 0.1 m t / 1 s, then 0.1 m.
fn target(t: f64) -> f64 {
    0.1 * t.min(1.0)
}

/// Answers every joint state of the burrower until `stop`; returns how many.
fn controller(stop: Arc<AtomicBool>) -> std::thread::JoinHandle<usize> {
    std::thread::spawn(move || {
        let mut peer = common::Peer::new("controller", 3);
        let t = peer.joint_topic("/lab", "joint_states");
        let states = peer
            .node
            .create_subscription::<JointState>(&t, None)
            .unwrap();
        let t = peer.joint_topic("/lab", "joint_commands");
        let commands = peer.node.create_publisher::<JointState>(&t, None).unwrap();
        let mut answered = 0;
        while !stop.load(Ordering::Relaxed) {
            match states.take() {
                Ok(Some((state, _))) => {
                    commands
                        .publish(JointState {
                            header: state.header.clone(),
                            name: vec!["ram".into()],
                            position: vec![target(state.header.stamp.seconds())],
                            ..JointState::default()
                        })
                        .unwrap();
                    answered += 1;
                }
                _ => std::thread::sleep(Duration::from_micros(100)),
            }
        }
        answered
    })
}

#[test]
fn the_same_controller_in_lockstep_gives_the_same_run() {
    if !sandsim_ros2::netns::inside(TEST) {
        return;
    }
    let dir = common::workdir("ros2_lockstep");
    let world = common::burrower_world(
        &dir,
        1.5,
        "namespace = \"/lab\"\ndomain_id = 3\npublish_rate = 100.0\nmode = \"lockstep\"\ntimeout = 20.0",
    );
    let stop = Arc::new(AtomicBool::new(false));
    let answering = controller(stop.clone());
    let mut csvs = Vec::new();
    for run in ["a", "b"] {
        let out = dir.join(run);
        common::sandsim_run(&world, &out, &[]);
        csvs.push(std::fs::read_to_string(out.join("robot_burrower.csv")).unwrap());
    }
    stop.store(true, Ordering::Relaxed);
    let answered = answering.join().unwrap();
    // 151 states a run (t = 0, 0.01, ..., 1.5 s), some sent again while waiting.
    eprintln!("the controller answered {answered} states");
    assert!(answered >= 2 * 151, "{answered}");
    assert!(csvs[0] == csvs[1], "the two lockstep runs differ");
    // The commands drove the ram: the probe's tip went 10 cm down, plus the
    // pad's own sinking (about 1 cm), less the servo's compliance.
    let last = csvs[0].lines().last().unwrap().to_string();
    let header: Vec<&str> = csvs[0].lines().next().unwrap().split(',').collect();
    let depth = header.iter().position(|h| *h == "probe_depth_m").unwrap();
    let tip: f64 = last.split(',').nth(depth).unwrap().parse().unwrap();
    eprintln!("tip {tip:.4} m deep at the end");
    assert!((0.09..0.12).contains(&tip), "{tip}");
}
