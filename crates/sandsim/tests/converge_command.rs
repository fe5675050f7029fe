//! `sandsim converge` runs a world at each step of its ladder, reports each
//! figure at each step with its error against the finest, writes its table,
//! JSON and plot, and refuses a ladder it cannot use with status 2.
use std::path::Path;
use std::process::Command;

fn sandsim(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("../.."))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn a_drop_at_two_steps_is_reported_and_written() {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("converge_command");
    let _ = std::fs::remove_dir_all(&out);
    let out_arg = out.to_str().unwrap();
    let run = sandsim(&[
        "converge",
        "worlds/drop.toml",
        "--ladder",
        "2,1",
        "--json",
        "--out",
        out_arg,
    ]);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let rungs = v["rungs"].as_array().unwrap();
    // 0.6 s at 2 ms and at 1 ms.
    assert_eq!(rungs.len(), 2);
    assert_eq!(rungs[0]["steps"], 300);
    assert_eq!(rungs[1]["steps"], 600);
    let figures = v["figures"].as_array().unwrap();
    assert_eq!(figures.len(), 4);
    for f in figures {
        let values = f["values"].as_array().unwrap();
        let errors = f["errors"].as_array().unwrap();
        let e = values[0].as_f64().unwrap() - values[1].as_f64().unwrap();
        // serde_json reads floats back to within an ulp or two (no
        // float_roundtrip): 1e-16 m on depths of 0.05-0.08 m.
        assert!((errors[0].as_f64().unwrap() - e).abs() < 1e-16, "{f}");
        assert_eq!(errors[1].as_f64().unwrap(), 0.0, "{f}");
        // The drop's depths settle within a micrometre of each other at 2
        // and 1 ms (docs/plugin.md): well within the 0.5 mm floor.
        assert!(e.abs() < 1e-5, "{f}");
        assert_eq!(f["within"][0], true, "{f}");
    }
    for file in ["convergence.json", "convergence.md", "convergence.svg"] {
        let text = std::fs::read_to_string(out.join(file)).unwrap();
        assert!(!text.is_empty(), "{file}");
    }
    let md = std::fs::read_to_string(out.join("convergence.md")).unwrap();
    assert!(md.contains("| sphere final depth | m |"), "{md}");
    // The text table: a row per figure and the verdict at the world's step.
    let text = sandsim(&[
        "converge",
        "worlds/drop.toml",
        "--ladder",
        "2,1",
        "--out",
        out_arg,
    ]);
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(
        text.contains("at the world's step (1 ms): 4 of 4 figures within tolerance"),
        "{text}"
    );
}

#[test]
fn a_ladder_it_cannot_use_is_refused_with_status_2() {
    for (ladder, message) in [
        ("1", "--ladder: give at least two time steps (ms), got 1"),
        (
            "1,0",
            "--ladder: every time step must be a positive number of ms, got 0",
        ),
        (
            "1,-0.5",
            "--ladder: every time step must be a positive number of ms, got -0.5",
        ),
        // The ladder's step, named as the ladder's.
        ("1,1e-9", "worlds/drop.toml: --ladder: must be between"),
    ] {
        let run = sandsim(&[
            "converge",
            "worlds/drop.toml",
            "--ladder",
            ladder,
            "--out",
            "/nonexistent/x",
        ]);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{ladder}: {stderr}");
        assert!(stderr.contains(message), "{ladder}: {stderr}");
    }
}
