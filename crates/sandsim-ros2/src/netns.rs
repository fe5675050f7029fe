//! Network safety for every test that opens DDS sockets (the project's network-safety rule): the
//! test re-runs itself inside its own network namespace (`unshare -n`,
//! loopback up with multicast routed to it), so no DDS traffic ever reaches
//! the machine's real interfaces. Outside the namespace the test body never
//! runs. Needs root (or user namespaces), util-linux's `unshare` and
//! iproute2's `ip`.
//!
//! ```no_run
//! #[test]
//! fn talks_dds() {
//!     if !sandsim_ros2::netns::inside("talks_dds") {
//!         return; // it ran, and passed, in its own namespace
//!     }
//!     // ... open DDS participants here ...
//! }
//! ```

use std::process::Command;

const INSIDE: &str = "SANDSIM_TEST_NETNS";

/// True inside the namespace (run the body); outside, runs test `name` of
/// the calling test binary in a fresh namespace, panics unless it passed, and
/// returns false.
pub fn inside(name: &str) -> bool {
    if std::env::var_os(INSIDE).is_some() {
        return true;
    }
    let exe = std::env::current_exe().expect("the test binary");
    let out = Command::new("unshare")
        .args([
            "-n",
            "--",
            "sh",
            "-c",
            "ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo && exec \"$0\" \"$@\"",
        ])
        .arg(&exe)
        .args([name, "--exact", "--nocapture", "--test-threads=1"])
        .env(INSIDE, "1")
        .output()
        .expect("unshare (util-linux) and ip (iproute2) are needed to run DDS tests");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    eprintln!("{text}");
    assert!(
        out.status.success(),
        "{name} failed in its network namespace"
    );
    assert!(
        text.contains("1 passed"),
        "{name} did not run in its network namespace"
    );
    false
}
