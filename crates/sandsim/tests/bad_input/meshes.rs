//! A missing, empty, open, inward-wound or garbage mesh file gives one line
//! naming the scene, the body's field and the mesh file, exit status 2.
use std::process::Command;

use super::*;

fn mesh_scene(file: &str) -> String {
    format!("[[bodies]]\nname = \"foot\"\nshape = \"mesh\"\nmesh = \"{file}\"\nvelocity = [0.0, 0.0, -0.1]\n")
}

/// ASCII STL of the triangles (each given as three corners).
fn stl(triangles: &[[[f64; 3]; 3]]) -> Vec<u8> {
    let mut s = String::from("solid test\n");
    for t in triangles {
        s.push_str("  facet normal 0 0 0\n    outer loop\n");
        for v in t {
            s.push_str(&format!("      vertex {} {} {}\n", v[0], v[1], v[2]));
        }
        s.push_str("    endloop\n  endfacet\n");
    }
    s.push_str("endsolid test\n");
    s.into_bytes()
}

/// A tetrahedron wound outward.
fn tetrahedron() -> Vec<[[f64; 3]; 3]> {
    let (a, b, c, d) = (
        [0.0, 0.0, 0.0],
        [0.03, 0.0, 0.0],
        [0.0, 0.03, 0.0],
        [0.0, 0.0, 0.03],
    );
    vec![[a, c, b], [a, b, d], [a, d, c], [b, c, d]]
}

#[test]
fn missing_mesh_file() {
    let line = rejects(
        "missing_mesh",
        &mesh_scene("nowhere.stl"),
        &[],
        "bodies[0].mesh",
    );
    assert!(line.contains("nowhere.stl"), "{line}");
}

#[test]
fn empty_mesh_file() {
    let line = rejects(
        "empty_mesh",
        &mesh_scene("empty.stl"),
        &[("empty.stl", b"")],
        "bodies[0].mesh",
    );
    assert!(line.contains("empty.stl"), "{line}");
}

#[test]
fn non_closed_mesh() {
    let open = stl(&tetrahedron()[..3]);
    let line = rejects(
        "open_mesh",
        &mesh_scene("open.stl"),
        &[("open.stl", &open)],
        "bodies[0].mesh",
    );
    assert!(
        line.contains("open.stl") && line.contains("closed"),
        "{line}"
    );
}

#[test]
fn inward_wound_mesh() {
    let inward: Vec<[[f64; 3]; 3]> = tetrahedron()
        .into_iter()
        .map(|[a, b, c]| [a, c, b])
        .collect();
    let line = rejects(
        "inward_mesh",
        &mesh_scene("inward.stl"),
        &[("inward.stl", &stl(&inward))],
        "bodies[0].mesh",
    );
    assert!(
        line.contains("inward.stl") && line.contains("inward"),
        "{line}"
    );
}

#[test]
fn garbage_mesh_file() {
    rejects(
        "garbage_mesh",
        &mesh_scene("junk.obj"),
        &[("junk.obj", b"v 0 0 0\nf 1 2 3\n")],
        "bodies[0].mesh",
    );
}

#[test]
fn missing_scene_file() {
    let dir = workdir("missing_scene");
    let out = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .arg("force")
        .arg(dir.join("none.toml"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.lines().count(), 1);
    assert!(stderr.contains("none.toml"));
}

#[test]
fn a_good_mesh_loads() {
    // The control: the same pipeline accepts the outward tetrahedron.
    let dir = workdir("good_mesh");
    std::fs::write(dir.join("tet.stl"), stl(&tetrahedron())).unwrap();
    std::fs::write(dir.join("world.toml"), mesh_scene("tet.stl")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .arg("force")
        .arg(dir.join("world.toml"))
        .arg("--json")
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["bodies"][0]["facets"], 4);
}

#[test]
fn mesh_that_is_a_device() {
    // zero.stl -> /dev/zero was read until memory ran out before.
    let dir = workdir("mesh_device_source");
    let link = dir.join("zero.stl");
    std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
    let scene = mesh_scene(link.to_str().unwrap());
    let line = rejects("mesh_dev_zero", &scene, &[], "bodies[0].mesh");
    assert!(
        line.contains("zero.stl: not a regular file (a device)"),
        "{line}"
    );
}

#[test]
fn scene_file_that_is_a_fifo() {
    // A FIFO was read forever; now refused before it is opened.
    let dir = workdir("scene_fifo");
    let fifo = dir.join("world.toml");
    if !Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success())
    {
        return; // no mkfifo here: nothing to test
    }
    let out = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .arg("force")
        .arg(&fifo)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("world.toml") && stderr.contains("not a regular file (a FIFO)"),
        "{stderr}"
    );
}
