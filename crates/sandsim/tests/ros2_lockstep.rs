//! Lockstep: the run advances one control period only once the controller's
//! command for the state it published has come, so the same controller run
//! twice gives byte-identical trajectories. The controller here (a ros2-client
//! node in this test) ramps the burrower's ram to 10 cm over the first second
//! of simulated time, answering each state with its stamp. Runs in its own
//! network namespace.
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use ros2_client::qos::{Durability, History, WhenFull};
use ros2_client::{
    Context, ContextOptions, MessageTypeName, Name, NodeName, NodeOptions, QosProfile,
};
use sandsim_ros2::msg::JointState;

const TEST: &str = "the_same_controller_in_lockstep_gives_the_same_run";

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The ram's target for the state at `t` (s): 0.1 m t / 1 s, then 0.1 m.
fn target(t: f64) -> f64 {
    0.1 * t.min(1.0)
}

/// Answers every joint state of the burrower until `stop`; returns how many.
fn controller(stop: Arc<AtomicBool>) -> std::thread::JoinHandle<usize> {
    std::thread::spawn(move || {
        let qos = QosProfile::publisher_default()
            .reliability_reliable(WhenFull::DEFAULT)
            .durability(Durability::Volatile)
            .history(History::KeepLast { depth: 10 });
        let context = Context::with_options(ContextOptions::new().domain_id(3)).unwrap();
        let mut node = context
            .new_node(
                NodeName::new("/", "controller").unwrap(),
                NodeOptions::new().enable_rosout(false),
            )
            .unwrap();
        let states = node
            .create_topic(
                &Name::new("/burrower", "joint_states").unwrap(),
                MessageTypeName::new("sensor_msgs", "JointState"),
                &qos,
            )
            .unwrap();
        let states = node
            .create_subscription::<JointState>(&states, None)
            .unwrap();
        let commands = node
            .create_topic(
                &Name::new("/burrower", "joint_commands").unwrap(),
                MessageTypeName::new("sensor_msgs", "JointState"),
                &qos,
            )
            .unwrap();
        let commands = node
            .create_publisher::<JointState>(&commands, None)
            .unwrap();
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
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("ros2_lockstep");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let world = dir.join("world.toml");
    let urdf = repo().join("robots/burrower/burrower.urdf");
    std::fs::write(
        &world,
        format!(
            "[simulation]\ntimestep = 0.001\nduration = 1.5\n\n[medium]\n\n\
             [[robots]]\nurdf = {:?}\nposition = [0.0, 0.0, 0.02]\nfeet = [\"rig\", \"probe\"]\n\
             gains = {{ stiffness = 5000.0, damping = 200.0 }}\n\n\
             [ros2]\ndomain_id = 3\npublish_rate = 100.0\nmode = \"lockstep\"\ntimeout = 20.0\n",
            urdf.display().to_string()
        ),
    )
    .unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let answering = controller(stop.clone());
    let mut csvs = Vec::new();
    for run in ["a", "b"] {
        let out = dir.join(run);
        let done = Command::new(env!("CARGO_BIN_EXE_sandsim"))
            .arg("run")
            .arg(&world)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert!(
            done.status.success(),
            "{}",
            String::from_utf8_lossy(&done.stderr)
        );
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
