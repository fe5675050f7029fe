//! The worlds built into the program (the default hexapod with its URDF and
//! leg mesh, the paper's worlds of `sandsim figure`) are the repository's
//! files, byte for byte.
use std::path::Path;

use sandsim::assets::{HEXAPOD_LEG, HEXAPOD_URDF, HEXAPOD_WORLD, IMPACT_WORLDS, LOWERING_WORLDS};

#[test]
fn the_built_in_worlds_are_the_files_of_the_repository() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let read = |path: &str| std::fs::read(root.join(path)).unwrap();
    for (_, path, text) in LOWERING_WORLDS {
        assert!(read(path) == text.as_bytes(), "{path}");
    }
    for (_, path, text) in IMPACT_WORLDS {
        assert!(read(path) == text.as_bytes(), "{path}");
    }
    assert!(read("worlds/hexapod.toml") == HEXAPOD_WORLD.as_bytes());
    assert!(read("robots/hexapod/hexapod.urdf") == HEXAPOD_URDF.as_bytes());
    assert!(read("robots/hexapod/c_leg.stl") == HEXAPOD_LEG);
}
