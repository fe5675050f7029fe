//! `sandsim run`'s outputs are all or nothing (and every other command's
//! `--out` is checked before its work): an unusable `--out` is refused
//! before the simulation, a run that cannot write its files leaves
//! the earlier run's complete files as they were, a rerun leaves only its
//! own files (by the manifest) and no one else's, and a name of any length
//! makes a usable file name.
use std::path::{Path, PathBuf};
use std::process::Command;

/// A fresh folder for one test.
fn workdir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("run_outputs")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A 0.05 s world of spheres named `names`, written into `dir`.
fn spheres(dir: &Path, names: &[&str]) -> PathBuf {
    let mut scene = String::from("[simulation]\nduration = 0.05\n");
    for (i, name) in names.iter().enumerate() {
        scene += &format!(
            "[[bodies]]\nname = \"{name}\"\nshape = \"sphere\"\nradius = 0.01\nmass = 0.05\nposition = [{}, 0.0, 0.005]\n",
            0.05 * i as f64
        );
    }
    let world = dir.join("world.toml");
    std::fs::write(&world, scene).unwrap();
    world
}

fn run(world: &Path, out: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .arg("run")
        .arg(world)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Every file of `dir` with its bytes.
fn contents(dir: &Path) -> Vec<(String, Vec<u8>)> {
    listing(dir)
        .into_iter()
        .map(|n| {
            let bytes = std::fs::read(dir.join(&n)).unwrap();
            (n, bytes)
        })
        .collect()
}

#[test]
fn an_unusable_out_is_refused_before_the_simulation() {
    let dir = workdir("unusable");
    let world = spheres(&dir, &["ball"]);
    std::fs::write(dir.join("taken"), "a file").unwrap();
    let out = run(&world, &dir.join("taken/out"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("--out: cannot create") && stderr.contains("taken/out"),
        "{stderr}"
    );
    // No summary: the simulation did not run.
    assert!(out.stdout.is_empty());
    assert_eq!(listing(&dir), ["taken", "world.toml"]);
}

#[test]
fn a_rerun_leaves_only_its_own_files_and_no_one_elses() {
    let dir = workdir("rerun");
    let out = dir.join("out");
    let two = spheres(&dir, &["a", "b"]);
    assert!(run(&two, &out).status.success());
    std::fs::write(out.join("notes.txt"), "the user's").unwrap();
    let one = spheres(&dir, &["a"]);
    assert!(run(&one, &out).status.success());
    // b.csv and force_b.svg were the first run's, not the second's.
    assert_eq!(
        listing(&out),
        [
            "a.csv",
            "depth.svg",
            "force_a.svg",
            "manifest.txt",
            "notes.txt",
            "summary.json"
        ]
    );
    let manifest = std::fs::read_to_string(out.join("manifest.txt")).unwrap();
    let files: Vec<&str> = manifest.lines().skip(1).collect();
    assert_eq!(files, ["summary.json", "a.csv", "force_a.svg", "depth.svg"]);
}

#[test]
fn a_run_that_cannot_write_leaves_the_earlier_outputs() {
    let dir = workdir("cannot_write");
    let out = dir.join("out");
    let world = spheres(&dir, &["a", "b"]);
    assert!(run(&world, &out).status.success());
    let before = contents(&out);
    // Files of at most 4 kB (sh counts 512-byte blocks; the CSVs are larger): with SIGXFSZ ignored a
    // write fails as on a full disk; with it, the process is killed midway.
    for trap in ["trap '' XFSZ;", ""] {
        let script = format!("{trap} ulimit -f 8; exec \"$0\" run \"$1\" --out \"$2\"",);
        let failed = Command::new("sh")
            .arg("-c")
            .arg(&script)
            .arg(env!("CARGO_BIN_EXE_sandsim"))
            .arg(&world)
            .arg(&out)
            .output()
            .unwrap();
        assert!(!failed.status.success(), "{trap}: the run wrote its files");
        if !trap.is_empty() {
            let stderr = String::from_utf8_lossy(&failed.stderr);
            assert_eq!(stderr.lines().count(), 1, "{stderr}");
            assert!(
                stderr.contains("cannot write") && stderr.contains("File too large"),
                "{stderr}"
            );
            // Its staged files removed: the folder is byte for byte as before.
            assert_eq!(contents(&out), before);
        } else {
            // Killed: the earlier files are intact beside its staged ones.
            for (name, bytes) in &before {
                assert_eq!(&std::fs::read(out.join(name)).unwrap(), bytes, "{name}");
            }
        }
    }
    // The next run clears the killed run's staged files.
    assert!(run(&world, &out).status.success());
    assert_eq!(
        listing(&out),
        before.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>()
    );
}

#[test]
fn a_name_of_any_length_makes_a_usable_file_name() {
    // A 300-character name failed after the run (`File name too long`).
    let dir = workdir("long_name");
    let long = "b".repeat(300);
    let world = spheres(&dir, &[&long, &format!("{long}2")]);
    let out = dir.join("out");
    let status = run(&world, &out);
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let stem = "b".repeat(64);
    // Cut to 64 characters, the two stems clash and get their index.
    assert!(
        out.join(format!("{stem}_0.csv")).exists(),
        "{:?}",
        listing(&out)
    );
    assert!(
        out.join(format!("{stem}_1.csv")).exists(),
        "{:?}",
        listing(&out)
    );
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains(&long), "the summary keeps the whole name");
}

#[test]
fn every_command_checks_its_out_before_its_work() {
    let dir = workdir("commands");
    let world = spheres(&dir, &["ball"]);
    std::fs::write(dir.join("taken"), "a file").unwrap();
    let out = dir.join("taken/out");
    let world = world.to_string_lossy().into_owned();
    let commands: [&[&str]; 5] = [
        &["converge", &world, "--ladder", "1,0.5"],
        &["validate"],
        &["figure", "1"],
        &["figure", "3"],
        &["bench", "--quick"],
    ];
    for command in commands {
        let started = std::time::Instant::now();
        let output = Command::new(env!("CARGO_BIN_EXE_sandsim"))
            .args(command)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{command:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{command:?}: {stderr}");
        assert!(
            stderr.contains("--out: cannot create"),
            "{command:?}: {stderr}"
        );
        // Refused before the work: nothing was computed or printed.
        assert!(output.stdout.is_empty(), "{command:?}");
        eprintln!("{command:?}: refused in {:?}", started.elapsed());
    }
    assert_eq!(listing(&dir), ["taken", "world.toml"]);
}

#[test]
fn a_command_refused_after_opening_its_out_leaves_no_folder() {
    // The ladder's 1 s step is refused by the time-step check (the 0.05 kg
    // sphere's time scale in the sand is ~22 ms), after `--out` was opened.
    let dir = workdir("refused_ladder");
    let world = spheres(&dir, &["ball"]);
    let output = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .arg("converge")
        .arg(&world)
        .args(["--ladder", "1000,500", "--out"])
        .arg(dir.join("new/out"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("--ladder: 1000 ms is longer than"),
        "{stderr}"
    );
    assert_eq!(listing(&dir), ["world.toml"]);
}
