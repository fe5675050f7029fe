//! The fuzz targets' bodies, one function per input kind: any bytes go in,
//! and nothing may panic or hang. The cargo-fuzz targets (`fuzz_targets/`)
//! call them under libFuzzer; the workspace's `tests/fuzz_corpus.rs`
//! includes this file and replays the seeds and every saved finding through
//! them on each `cargo test`.

use std::path::PathBuf;

use nalgebra::{Isometry3, Vector3};
use sandsim_law::{BodyState, FacetMesh, Medium, TriMesh};

/// Any bytes as a scene file: parsed and checked, then built if valid, and
/// a valid scene stepped a few times.
pub fn scene(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // A folder that does not exist: robots' URDFs and mesh files are not
    // there to read (their errors are under test too), and none is found
    // in the working folder's ancestors.
    let Ok(mut scene) = sandsim_scene::parse(text, "/nonexistent-sandsim-fuzz/fuzz.toml") else {
        return;
    };
    // Only a few steps, on coarse meshes: the target looks for panics, not
    // for physics, and a fine sphere's 1e5 facets would slow it a
    // thousandfold.
    let steps = 3.0 * scene.simulation.timestep;
    scene.simulation.duration = scene.simulation.duration.min(steps);
    for body in &mut scene.bodies {
        let largest = body
            .size
            .map(|s| s.0.iter().fold(0.0f64, |a, b| a.max(b.abs())));
        let size = largest.or(body.radius).or(body.height).unwrap_or(0.01);
        body.tolerance = None;
        body.resolution = Some(body.resolution.unwrap_or(0.0).max(size / 4.0));
    }
    if let Ok(mut sim) = sandsim_scene::Sim::build(&scene) {
        let _ = sim.run(&mut []);
    }
}

/// Any bytes as a URDF: checked, and if they pass, built as a scene's robot
/// (rapier's URDF loader, the actuators; its feet every link with
/// collision geometry) and stepped a few times.
pub fn urdf(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let file = PathBuf::from("fuzz.urdf");
    let Ok(robot) = sandsim_urdf::validate::parse(text, &file) else {
        return;
    };
    let feet: Vec<String> = robot
        .links
        .iter()
        .filter(|l| !l.collision.is_empty())
        .map(|l| format!("{:?}", regex_quote(&l.name)))
        .collect();
    if feet.is_empty() || feet.len() > 16 || has_large_primitive(&robot) {
        return;
    }
    let dir = std::env::temp_dir().join(format!("sandsim-fuzz-urdf-{}", std::process::id()));
    if std::fs::create_dir_all(&dir).is_err() {
        return;
    }
    // The repository's robots/ beside the scene: `package://` meshes (the
    // hexapod's C-legs) resolve, and such robots are built too.
    let robots = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots");
    #[cfg(unix)]
    let _ = std::os::unix::fs::symlink(&robots, dir.join("robots"));
    let urdf = dir.join("r.urdf");
    if std::fs::write(&urdf, text).is_err() {
        return;
    }
    let scene = format!(
        // Coarse feet (1 cm facets): a fine sphere's 1e5 facets take
        // seconds to build under the sanitizer, and the target looks for
        // panics, not for physics.
        "[simulation]\nduration = 0.003\n[[robots]]\nurdf = {:?}\nposition = [0.0, 0.0, 0.3]\nfeet = [{}]\nresolution = 0.01\n",
        urdf.to_string_lossy(),
        feet.join(", ")
    );
    let Ok(scene) = sandsim_scene::parse(&scene, dir.join("world.toml")) else {
        return;
    };
    if let Ok(mut sim) = sandsim_scene::Sim::build(&scene) {
        let _ = sim.run(&mut []);
    }
}

/// Any bytes as an STL file and as an OBJ file: read, prepared into a facet
/// mesh, and the law evaluated on it half buried; a mesh the checks accept
/// must give a finite wrench.
pub fn mesh(data: &[u8]) {
    let obj = String::from_utf8_lossy(data);
    for mesh in [
        TriMesh::from_stl_bytes_with_info(data).map(|(m, _)| m).ok(),
        TriMesh::from_obj_str(&obj).ok(),
    ]
    .into_iter()
    .flatten()
    {
        let Ok(facets) = FacetMesh::new(mesh) else {
            continue;
        };
        let state = BodyState::translating(Isometry3::identity(), Vector3::new(0.1, 0.0, -1.0));
        if let Ok(evaluation) = sandsim_law::try_evaluate(&Medium::default(), &facets, &state) {
            let w = evaluation.wrench;
            assert!(
                w.force.iter().chain(w.torque.iter()).all(|x| x.is_finite()),
                "a non-finite wrench from an accepted mesh: {w:?}"
            );
        }
    }
}

/// Whether a collision primitive of `robot` has a size over 0.5 m: at the
/// target's 1 cm facets a 5 m sphere is six million facets (2.6 GB, 24 s
/// under the sanitizer), which the law's own limit (20 million) allows.
fn has_large_primitive(robot: &sandsim_urdf::urdf_rs::Robot) -> bool {
    use sandsim_urdf::urdf_rs::Geometry;
    robot
        .links
        .iter()
        .flat_map(|l| &l.collision)
        .any(|c| match &c.geometry {
            Geometry::Box { size } => size.0.iter().any(|&x| x > 0.5),
            Geometry::Cylinder { radius, length } | Geometry::Capsule { radius, length } => {
                *radius > 0.5 || *length > 0.5
            }
            Geometry::Sphere { radius } => *radius > 0.5,
            Geometry::Mesh { .. } => false,
        })
}

/// `name` as a regular expression matching only itself.
fn regex_quote(name: &str) -> String {
    let mut out = String::new();
    for c in name.chars() {
        if "\\.+*?()|[]{}^$#&-~".contains(c) {
            out.push('\\');
        }
        out.push(c);
    }
    out
}
