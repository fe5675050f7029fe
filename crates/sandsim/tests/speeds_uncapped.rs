//! Every speed a scene accepts is simulated as given: rapier's default cap
//! of 400 m/s is off, so a kinematic body keeps its prescribed 1 000 m/s and
//! a long fall reaches its free-fall speed.
use std::path::Path;
use std::process::Command;

fn summary(name: &str, scene: &str) -> serde_json::Value {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("speeds_uncapped")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("world.toml"), scene).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .args(["run", "world.toml", "--json", "--out", "out"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn a_kinematic_body_keeps_its_1000_m_s() {
    // Capped at -400 m/s from the second step before.
    let v = summary(
        "kinematic",
        "[simulation]\nduration = 0.01\n[[bodies]]\nname = \"dart\"\nshape = \"sphere\"\nradius = 0.01\n\
         motion = \"kinematic\"\nposition = [0.0, 0.0, 100.0]\nvelocity = [0.0, 0.0, -1000.0]\n",
    );
    let vz = v["bodies"][0]["final_velocity"][2].as_f64().unwrap();
    // rapier integrates in f32: 1000 m/s to its relative 6e-8.
    assert!((vz + 1000.0).abs() < 1e-4, "{vz}");
}

#[test]
fn a_fall_of_9999_m_reaches_its_free_fall_speed() {
    // Topped out at 400 m/s before. Far above the sand nothing but gravity
    // acts: v = g t at t = 45 s, 441.45 m/s, after a fall of 9 933 m.
    let v = summary(
        "fall",
        "[simulation]\nduration = 45.0\n[[bodies]]\nname = \"stone\"\nshape = \"sphere\"\nradius = 0.01\n\
         mass = 0.01\nposition = [0.0, 0.0, 9999.0]\n",
    );
    let vz = v["bodies"][0]["final_velocity"][2].as_f64().unwrap();
    // rapier's f32 velocity rounds at every step, by up to an ulp (3.05e-5
    // m/s above 256 m/s): 45 000 steps, 1.37 m/s at most, 0.31 %
    // (measured: -440.74 m/s, 0.16 % short). The cap would give -400.
    assert!((vz / -441.45 - 1.0).abs() < 0.0031, "{vz}");
}
