//! The fuzz targets' inputs never panic: the shipped worlds, URDFs and
//! meshes (the fuzzers' seeds) and every finding the fuzzers saved
//! (`fuzz/regressions/<target>/`) replayed through the targets' own bodies
//! (`fuzz/src/lib.rs`, included here) on every `cargo test`.
#[path = "../fuzz/src/lib.rs"]
mod harness;

use std::path::{Path, PathBuf};

/// Files under `dir` (recursively) whose extension is one of `extensions`
/// (any, if empty).
fn files(dir: &Path, extensions: &[&str]) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return out;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            out.extend(files(&path, extensions));
        } else if extensions.is_empty()
            || path
                .extension()
                .is_some_and(|x| extensions.iter().any(|e| x.eq_ignore_ascii_case(e)))
        {
            out.push(path);
        }
    }
    out.sort();
    out
}

fn replay(target: fn(&[u8]), seeds: &[PathBuf], name: &str) -> usize {
    let repo = sandsim_acceptance::repo();
    let mut inputs: Vec<PathBuf> = seeds.to_vec();
    inputs.extend(files(&repo.join("fuzz/regressions").join(name), &[]));
    for input in &inputs {
        let bytes = std::fs::read(input).unwrap();
        // A panic names the input that caused it.
        let outcome = std::panic::catch_unwind(|| target(&bytes));
        assert!(outcome.is_ok(), "{name}: {} panicked", input.display());
    }
    inputs.len()
}

#[test]
fn the_scene_target_takes_the_worlds_and_its_findings() {
    let seeds = files(&sandsim_acceptance::repo().join("worlds"), &["toml"]);
    assert!(seeds.len() >= 8, "{} worlds", seeds.len());
    replay(harness::scene, &seeds, "scene");
}

#[test]
fn the_urdf_target_takes_the_robots_and_its_findings() {
    let seeds = files(&sandsim_acceptance::repo().join("robots"), &["urdf"]);
    assert!(seeds.len() >= 7, "{} URDFs", seeds.len());
    replay(harness::urdf, &seeds, "urdf");
}

#[test]
fn the_mesh_target_takes_the_meshes_and_its_findings() {
    let seeds = files(&sandsim_acceptance::repo().join("robots"), &["stl", "obj"]);
    assert!(seeds.len() >= 4, "{} meshes", seeds.len());
    replay(harness::mesh, &seeds, "mesh");
}
