//! The ROS 2 bridge costs nothing unless asked: a robot world without a
//! `[ros2]` table runs without opening a single socket or starting a thread,
//! where a bridge opens DDS sockets and threads (the check's positive
//! control). Runs in its own network namespace, in case it is wrong.
use std::path::Path;

use sandsim_scene::{Observer, ObserverError, Recorder, Sim};

const TEST: &str = "without_ros2_no_socket_and_no_thread";

/// Open sockets and threads of this process.
fn sockets_and_threads() -> (usize, usize) {
    let sockets = std::fs::read_dir("/proc/self/fd")
        .unwrap()
        .filter_map(|e| std::fs::read_link(e.ok()?.path()).ok())
        .filter(|l| l.to_string_lossy().starts_with("socket:"))
        .count();
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let threads = status
        .lines()
        .find_map(|l| l.strip_prefix("Threads:"))
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    (sockets, threads)
}

/// The most sockets and threads seen after any step.
struct Most((usize, usize));

impl Observer for Most {
    fn after_step(&mut self, _: &mut Sim) -> Result<(), ObserverError> {
        let now = sockets_and_threads();
        self.0 = (self.0 .0.max(now.0), self.0 .1.max(now.1));
        Ok(())
    }
}

#[test]
fn without_ros2_no_socket_and_no_thread() {
    if !sandsim_ros2::netns::inside(TEST) {
        return;
    }
    let world = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/burrower.toml");
    let scene = sandsim_scene::load(&world).unwrap();
    assert!(scene.ros2.is_none());
    let before = sockets_and_threads();
    // As `sandsim run` steps a world without the bridge: the recording only.
    let mut sim = Sim::build(&scene).unwrap();
    let mut recorder = Recorder::new(&sim);
    let mut most = Most(before);
    sim.run(&mut [&mut recorder, &mut most]).unwrap();
    let during = most.0;
    eprintln!("without the bridge: (sockets, threads) {before:?} before, at most {during:?} while running");
    assert_eq!(during, before, "the run opened sockets or started threads");
    // Positive control: a bridge does open sockets and start threads.
    let bridge = sandsim_ros2::bridge::Bridge::new(&sandsim_ros2::bridge::BridgeConfig {
        domain_id: 9,
        robots: vec![],
    })
    .unwrap();
    let with = sockets_and_threads();
    eprintln!("with a bridge: {with:?}");
    assert!(
        with.0 > before.0 && with.1 > before.1,
        "{with:?} vs {before:?}"
    );
    drop(bridge);
}
