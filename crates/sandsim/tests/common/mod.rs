//! The Python peers of the ROS 2 tests: Eclipse Cyclone DDS's binding and the
//! MCAP reader, in a virtual environment under target/ (made by `.ci/run`, or
//! here if missing: outside any network namespace, as pip needs the network).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The Python packages the peers need, pinned.
pub const PACKAGES: [&str; 3] = [
    "cyclonedds==11.0.1",
    "mcap==1.6.0",
    "mcap-ros2-support==0.6.0",
];

pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The Python of the virtual environment (`SANDSIM_TEST_PYTHON` if set).
pub fn python() -> PathBuf {
    if let Some(p) = std::env::var_os("SANDSIM_TEST_PYTHON") {
        return PathBuf::from(p);
    }
    let venv = repo().join("target/python-peers");
    let python = venv.join("bin/python");
    let ready = Command::new(&python)
        .args(["-c", "import cyclonedds.domain, mcap_ros2.decoder"])
        .status()
        .is_ok_and(|s| s.success());
    if !ready {
        let ok = Command::new("python3")
            .args(["-m", "venv"])
            .arg(&venv)
            .status()
            .is_ok_and(|s| s.success())
            && Command::new(venv.join("bin/pip"))
                .args(["install", "--quiet"])
                .args(PACKAGES)
                .status()
                .is_ok_and(|s| s.success());
        assert!(ok, "could not install {PACKAGES:?} into {}", venv.display());
    }
    python
}
