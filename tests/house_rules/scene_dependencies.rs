//! The scene library stays a library: neither the command line's crates
//! (clap, plotters) nor the ROS 2 stack (ros2-client) are in its dependency
//! tree, so that Rust and Python users embed it without them.
use std::process::Command;

#[test]
fn the_scene_crate_has_no_cli_plot_or_ros2_dependency() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(sandsim_acceptance::repo())
        .args([
            "tree",
            "--offline",
            "-p",
            "sandsim-scene",
            "-e",
            "normal,build",
            "--prefix",
            "none",
        ])
        .output()
        .unwrap();
    let tree = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let crates: Vec<&str> = tree
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    // The positive control: the tree was read (the law and rapier are in it).
    assert!(
        crates.contains(&"sandsim-law") && crates.contains(&"rapier3d"),
        "{tree}"
    );
    for banned in [
        "clap",
        "plotters",
        "ros2-client",
        "rustdds",
        "sandsim-ros2",
        "sandsim",
    ] {
        assert!(
            !crates.contains(&banned),
            "{banned} is in sandsim-scene's tree:\n{tree}"
        );
    }
}
