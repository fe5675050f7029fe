//! The Python peers of the tests: Eclipse Cyclone DDS's binding and the MCAP
//! reader (ROS 2 tests), NumPy (the bench's reference), in a virtual
//! environment under target/ (made by `.ci/run`, or here if missing: outside
//! any network namespace, as pip needs the network).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The Python packages the peers need, pinned.
pub const PACKAGES: [&str; 4] = [
    "cyclonedds==11.0.1",
    "mcap==1.6.0",
    "mcap-ros2-support==0.6.0",
    "numpy==2.3.5",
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
        .args(["-c", "import cyclonedds.domain, mcap_ros2.decoder, numpy"])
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

/// A fresh folder `name` under cargo's per-target temporary directory.
pub fn workdir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes `dir/world.toml`: the burrower on its pad holding its joints (only
/// ROS 2 commands move its ram), stepped at 1 ms for `seconds`, with the
/// `[ros2]` lines `ros2`. Returns the file.
pub fn burrower_world(dir: &Path, seconds: f64, ros2: &str) -> PathBuf {
    let world = dir.join("world.toml");
    let urdf = repo().join("robots/burrower/burrower.urdf");
    std::fs::write(
        &world,
        format!(
            "[simulation]\ntimestep = 0.001\nduration = {seconds}\n\n[medium]\n\n\
             [[robots]]\nurdf = {:?}\nposition = [0.0, 0.0, 0.02]\nfeet = [\"rig\", \"probe\"]\n\
             gains = {{ stiffness = 5000.0, damping = 200.0 }}\n\n[ros2]\n{ros2}\n",
            urdf.display().to_string()
        ),
    )
    .unwrap();
    world
}

/// Column `name` of a robot CSV of `sandsim run`, with the time column:
/// `(time s, value)` for every row.
pub fn csv_column(file: &Path, name: &str) -> Vec<(f64, f64)> {
    let csv = std::fs::read_to_string(file).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header.iter().position(|h| *h == name).unwrap();
    lines
        .map(|l| {
            let cells: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (cells[0], cells[k])
        })
        .collect()
}

/// The value of `column` at time `t` (s), matched to 1 ns.
pub fn at(column: &[(f64, f64)], t: f64) -> f64 {
    column
        .iter()
        .find(|(time, _)| (time - t).abs() < 1e-9)
        .unwrap_or_else(|| panic!("no row at t = {t} s"))
        .1
}

/// The mean of `column` over the `steps` rows that end at time `t` (s),
/// summed from zero in row order as the bridge sums a reporting period; the
/// row itself at t = 0 (no step before it).
#[allow(dead_code)]
pub fn mean_until(column: &[(f64, f64)], t: f64, steps: usize) -> f64 {
    let i = column
        .iter()
        .position(|(time, _)| (time - t).abs() < 1e-9)
        .unwrap_or_else(|| panic!("no row at t = {t} s"));
    if i == 0 {
        return column[0].1;
    }
    let first = i + 1 - steps.min(i);
    let sum = column[first..=i].iter().fold(0.0, |acc, (_, v)| acc + v);
    sum / (i + 1 - first) as f64
}

/// A ROS 2 node `name` in `domain`, and a topic maker with the bridge's QoS.
pub struct Peer {
    pub node: ros2_client::Node,
    _context: ros2_client::Context,
}

impl Peer {
    pub fn new(name: &str, domain: u16) -> Peer {
        let context = ros2_client::Context::with_options(
            ros2_client::ContextOptions::new().domain_id(domain),
        )
        .unwrap();
        let node = context
            .new_node(
                ros2_client::NodeName::new("/", name).unwrap(),
                ros2_client::NodeOptions::new().enable_rosout(false),
            )
            .unwrap();
        Peer {
            node,
            _context: context,
        }
    }

    /// The sensor_msgs/JointState topic `ns/base`.
    pub fn joint_topic(&mut self, ns: &str, base: &str) -> ros2_client::dds::rustdds::Topic {
        use ros2_client::qos::{Durability, History, WhenFull};
        let qos = ros2_client::QosProfile::publisher_default()
            .reliability_reliable(WhenFull::DEFAULT)
            .durability(Durability::Volatile)
            .history(History::KeepLast { depth: 10 });
        self.node
            .create_topic(
                &ros2_client::Name::new(ns, base).unwrap(),
                ros2_client::MessageTypeName::new("sensor_msgs", "JointState"),
                &qos,
            )
            .unwrap()
    }
}

/// `sandsim run WORLD --out OUT` plus `extra` arguments, which must succeed;
/// its output (stdout holds the JSON summary with `--json`).
pub fn sandsim_run(world: &Path, out: &Path, extra: &[&std::ffi::OsStr]) -> std::process::Output {
    let run = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .arg("run")
        .arg(world)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "sandsim run {}: {}",
        world.display(),
        String::from_utf8_lossy(&run.stderr)
    );
    run
}
