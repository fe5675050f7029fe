//! `sandsim validate` (the default job) passes every check, reports figures
//! consistent with its own tolerances, and writes its plots and summary.
use std::path::Path;
use std::process::Command;

#[test]
fn validate_passes_and_writes_its_plots() {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("validate_command");
    let _ = std::fs::remove_dir_all(&out);
    let run = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .args(["validate", "--json", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(v["passed"], true);
    let intruders = v["intruders"].as_array().unwrap();
    assert_eq!(intruders.len(), 15);
    for i in intruders {
        // The accuracy target at the validation resolution.
        assert!(i["normal_error"].as_f64().unwrap() < 1e-4, "{i}");
        // Coarser default resolution: larger error, and the table says how much.
        assert!(
            i["default_resolution_error"].as_f64().unwrap() > i["normal_error"].as_f64().unwrap()
        );
    }
    for c in v["convergence"].as_array().unwrap() {
        let order = c["order"].as_f64().unwrap();
        assert!((order - 2.0).abs() < 0.15, "{c}");
    }
    for name in [
        "validate_cylinders.svg",
        "validate_cones.svg",
        "validate_spheres.svg",
        "validate.json",
    ] {
        let meta = std::fs::metadata(out.join(name)).unwrap_or_else(|_| panic!("{name} missing"));
        assert!(meta.len() > 1000, "{name} is nearly empty");
    }
    let svg = std::fs::read_to_string(out.join("validate_spheres.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("sphere R=5.05cm computed"));
}
