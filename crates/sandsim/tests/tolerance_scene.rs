//! A body (or a world) that asks for a force tolerance instead of a
//! resolution gets the facet count `resolution_for` chooses, and `sandsim
//! run` reports it with the error it measured.
use std::process::Command;

use sandsim_exact::accuracy::{resolution_for, ExactShape};

#[test]
fn the_run_reports_the_chosen_facets() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("tolerance_scene");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let world = dir.join("world.toml");
    std::fs::write(
        &world,
        "[simulation]\nduration = 0.01\ntolerance = 1e-2\n\n\
         [[bodies]]\nname = \"ball\"\nshape = \"sphere\"\nradius = 0.0254\nmass = 0.1\ntolerance = 3e-3\n\n\
         [[bodies]]\nname = \"rod\"\nshape = \"cylinder\"\nradius = 0.01\nheight = 0.1\nmass = 0.1\nposition = [0.2, 0.0, 0.05]\n\n\
         [[bodies]]\nname = \"fine\"\nshape = \"cylinder\"\nradius = 0.01\nheight = 0.1\nmass = 0.1\nresolution = 0.001\nposition = [0.4, 0.0, 0.05]\n",
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sandsim"))
        .args(["run", "--json", "--out"])
        .arg(dir.join("out"))
        .arg(&world)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let bodies = summary["bodies"].as_array().unwrap();
    let ball = resolution_for(&ExactShape::Sphere { radius: 0.0254 }, 3e-3).unwrap();
    let rod = resolution_for(
        &ExactShape::Cylinder {
            radius: 0.01,
            height: 0.1,
        },
        1e-2,
    )
    .unwrap();
    // The body's own tolerance, the world's, and an explicit resolution (no tolerance).
    for (body, facets, requested) in [
        (&bodies[0], ball.facets, Some(3e-3)),
        (&bodies[1], rod.facets, Some(1e-2)),
    ] {
        assert_eq!(body["facets"].as_u64().unwrap() as usize, facets, "{body}");
        assert_eq!(body["tolerance"]["requested"].as_f64(), requested);
        assert!(body["tolerance"]["worst_error"].as_f64().unwrap() <= requested.unwrap());
    }
    assert!(bodies[2]["tolerance"].is_null());
    assert_eq!(bodies[2]["facets"].as_u64(), Some(4 * 63)); // ceil(2 pi R / 1 mm) = 63 sides
}
