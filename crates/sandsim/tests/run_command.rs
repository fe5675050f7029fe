//! `sandsim run` on the drop world stops both bodies at the exact depth,
//! reports rest, and writes its summary, CSV trajectories and plots; bare
//! `sandsim` runs the built-in hexapod world and writes its foot forces; a
//! robot whose servos settle within half a step is noted on stderr and runs.
use std::path::Path;
use std::process::Command;

/// `sandsim run WORLD --json --out OUT`, which must succeed; its JSON summary.
fn run_json(world: &Path, out: &Path) -> serde_json::Value {
    let mut run = Command::new(env!("CARGO_BIN_EXE_sandsim"));
    run.arg("run")
        .arg(world)
        .arg("--json")
        .arg("--out")
        .arg(out);
    summary_of(&mut run)
}

/// Runs `command` (a `sandsim run ... --json`), which must succeed; its
/// JSON summary.
fn summary_of(command: &mut Command) -> serde_json::Value {
    let run = command.output().unwrap();
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    serde_json::from_slice(&run.stdout).unwrap()
}

fn world() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/drop.toml")
}

#[test]
fn run_writes_a_summary_that_matches_the_exact_drop() {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("run_command");
    let _ = std::fs::remove_dir_all(&out);
    let run = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .arg("run")
        .arg(world())
        .arg("--json")
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(0), "{stderr}");
    // Not a terminal: no progress bar.
    assert!(stderr.is_empty(), "{stderr}");
    let v: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(v, file, "stdout and summary.json differ");
    assert_eq!(v["steps"], 600);
    assert!(v["robots"].as_array().unwrap().is_empty());
    let bodies = v["bodies"].as_array().unwrap();
    assert_eq!(bodies.len(), 2);
    for b in bodies {
        let name = b["name"].as_str().unwrap();
        let depth = b["final_depth"].as_f64().unwrap();
        let exact = b["exact_final_depth"].as_f64().unwrap();
        // The plugin's drop tests hold 5e-3 at 1 ms (measured 1.4e-3 at worst).
        assert!(
            (depth / exact - 1.0).abs() < 5e-3,
            "{name}: {depth} vs {exact}"
        );
        // It stopped there: max depth is the final one, and it came to rest.
        assert!(
            (b["max_depth"].as_f64().unwrap() - depth).abs() < 1e-9,
            "{b}"
        );
        let rest = b["time_to_rest"].as_f64().unwrap();
        // 0.2 s of free fall from 20 cm, then ~0.05 s in the sand.
        assert!(rest > 0.2 && rest < 0.35, "{name}: rest at {rest}");
        let velocity = b["final_velocity"].as_array().unwrap();
        let speed: f64 = velocity
            .iter()
            .map(|x| x.as_f64().unwrap().powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(speed < 1e-6, "{name}: {speed}");
        // Peak of weight plus deceleration: well above m g, below the impact bound.
        assert!(b["max_force"].as_f64().unwrap() > 1.0, "{b}");
        let csv = std::fs::read_to_string(out.join(format!("{name}.csv"))).unwrap();
        let mut lines = csv.lines();
        assert!(lines.next().unwrap().starts_with("time_s,x_m,y_m,z_m"));
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), 601, "initial state plus one row per step");
        assert!(rows
            .iter()
            .all(|r| r.len() == 18 && r.iter().all(|x| x.is_finite())));
        // The last row is the summary's final state.
        assert_eq!(rows[600][10], depth);
        let svg = std::fs::read_to_string(out.join(format!("force_{name}.svg"))).unwrap();
        assert!(svg.contains("analytic quasi-static F(z)"));
    }
    assert!(std::fs::metadata(out.join("depth.svg")).unwrap().len() > 1000);
}

#[test]
fn bare_sandsim_runs_the_built_in_hexapod_world() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bare_sandsim");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = String::from_utf8_lossy(&run.stdout);
    assert!(text.contains("built-in hexapod world"), "{text}");
    assert!(text.contains("robot hexapod (5.000 kg): moved"), "{text}");
    assert!(text.contains("written to out/hexapod/"), "{text}");
    assert!(dir.join("out/hexapod/feet_hexapod.svg").exists());
    assert!(dir.join("out/hexapod/robot_hexapod.csv").exists());
}

#[test]
fn near_fluidisation_the_sphere_rests_on_the_bed_floor() {
    let world = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/fluidised.toml");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("run_fluidised");
    let v = run_json(&world, &out);
    let b = &v["bodies"][0];
    let depth = b["final_depth"].as_f64().unwrap();
    // On the floor 0.2 m down: rapier lets a resting contact penetrate by up
    // to its allowed linear error (1 mm by default).
    assert!((depth - 0.2).abs() < 1e-3, "{b}");
    // The granular force alone would stop it metres lower: no exact depth above the floor.
    assert!(b["exact_final_depth"].is_null(), "{b}");
    assert!(b["time_to_rest"].as_f64().is_some(), "{b}");
    for x in b["final_position"].as_array().unwrap() {
        assert!(x.as_f64().unwrap().is_finite());
    }
}

#[test]
fn a_body_that_never_reaches_the_sand_still_gets_its_outputs() {
    // A tilted box held above the surface (kinematic, at rest): its force
    // plot has no point in the sand and no closed form.
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("run_above");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let world = dir.join("above.toml");
    std::fs::write(
        &world,
        "[simulation]\nduration = 0.01\n[[bodies]]\nname = \"lid\"\nshape = \"box\"\nsize = [0.1, 0.1, 0.01]\nmotion = \"kinematic\"\nposition = [0.0, 0.0, 0.5]\norientation_rpy_deg = [10.0, 0.0, 0.0]\n",
    )
    .unwrap();
    let v = run_json(&world, &dir.join("out"));
    let b = &v["bodies"][0];
    assert!(b["final_depth"].as_f64().unwrap() < -0.4, "{b}");
    assert_eq!(b["max_force"].as_f64().unwrap(), 0.0);
    assert_eq!(
        b["time_to_rest"].as_f64(),
        Some(0.0),
        "at rest from the start"
    );
    assert!(dir.join("out/force_lid.svg").exists());
}

#[test]
fn a_robot_world_reports_each_robot_and_writes_its_foot_forces() {
    let world = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds/quadruped.toml");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("run_quadruped");
    let _ = std::fs::remove_dir_all(&out);
    let summary = run_json(&world, &out);
    let robot = &summary["robots"][0];
    assert_eq!(robot["name"], "quadruped");
    let f = |k: &str| robot[k].as_f64().unwrap_or_else(|| panic!("{k}: {robot}"));
    assert!((f("mass") - 2.32).abs() < 1e-9, "the URDF's inertials");
    // 3.5 s of trot at two strides a second: measured 1.36 m.
    assert!(
        f("distance") > 0.5 && f("mean_speed") > 0.5 / 3.5,
        "{robot}"
    );
    assert!(
        f("mechanical_work") > 0.0 && f("cost_of_transport") > 0.0,
        "{robot}"
    );
    // A trotting foot carries at least the weight shared by two feet at times.
    assert!(f("peak_foot_force") > 2.32 * 9.81 / 2.0, "{robot}");
    let feet = robot["feet"].as_array().unwrap();
    let links: Vec<&str> = feet.iter().map(|x| x["link"].as_str().unwrap()).collect();
    assert_eq!(links, ["shank_lf", "shank_rf", "shank_lh", "shank_rh"]);
    for foot in feet {
        let (last, max) = (
            foot["final_depth"].as_f64().unwrap(),
            foot["max_depth"].as_f64().unwrap(),
        );
        assert!(max > 0.0 && last <= max, "{foot}");
    }
    let csv = std::fs::read_to_string(out.join("robot_quadruped.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("time_s,base_x_m,base_y_m,base_z_m,shank_lf_fx_n"),
        "{header}"
    );
    assert_eq!(
        csv.lines().count(),
        4001 + 1,
        "every step and the start, plus the header"
    );
    assert!(out.join("feet_quadruped.svg").exists());
}

#[test]
fn a_scene_named_without_its_folder_finds_its_robot_from_the_current_folder_up() {
    // A copy of the hexapod world, 10 steps long, in worlds/ of a scratch
    // folder with a copy of robots/hexapod/ beside it: `sandsim run
    // world.toml` from worlds/ finds the robot one folder up (it once
    // looked only in "", the bare name's folder).
    let root = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bare_scene_name");
    let _ = std::fs::remove_dir_all(&root);
    let (worlds, robot) = (root.join("worlds"), root.join("robots/hexapod"));
    std::fs::create_dir_all(&worlds).unwrap();
    std::fs::create_dir_all(&robot).unwrap();
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for file in std::fs::read_dir(repo.join("robots/hexapod")).unwrap() {
        let file = file.unwrap().path();
        std::fs::copy(&file, robot.join(file.file_name().unwrap())).unwrap();
    }
    let text = std::fs::read_to_string(repo.join("worlds/hexapod.toml")).unwrap();
    let short = text.replace("duration = 5.0", "duration = 0.01");
    assert_ne!(short, text, "the world's duration line moved");
    std::fs::write(worlds.join("world.toml"), short).unwrap();
    let summary = summary_of(
        Command::new(env!("CARGO_BIN_EXE_sandsim"))
            .args(["run", "world.toml", "--json", "--out", "out"])
            .current_dir(&worlds),
    );
    assert_eq!(summary["steps"], 10);
    assert_eq!(summary["robots"][0]["name"], "hexapod");
}

#[test]
fn a_robot_whose_servos_outpace_the_step_is_noted_and_still_runs() {
    // The quadruped's world without its motors' armature, 0.1 s of it.
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let world = std::fs::read_to_string(repo.join("worlds/quadruped.toml")).unwrap();
    let urdf = repo.join("robots/quadruped/quadruped.urdf");
    let scene: String = world
        .lines()
        .filter(|l| !l.starts_with("armature"))
        .map(|l| match l {
            l if l.starts_with("urdf") => format!("urdf = {:?}", urdf.display().to_string()),
            l if l.starts_with("duration") => "duration = 0.1".to_string(),
            l => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n");
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("run_noted");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("light_knees.toml");
    std::fs::write(&file, scene).unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(dir.join("out"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(0), "{stderr}");
    let notes: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("sandsim: note: "))
        .collect();
    assert_eq!(notes.len(), 1, "{stderr}");
    assert!(
        notes[0].contains("light_knees.toml: robots[0]: the servos of knee_lf")
            && notes[0].contains("robots[0].armature"),
        "{}",
        notes[0]
    );
    assert!(dir.join("out/robot_quadruped.csv").exists());
}
