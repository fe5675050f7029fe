//! Worlds built into the program, so that it runs from any folder: the
//! default world (the hexapod of `worlds/hexapod.toml` with its URDF and leg
//! mesh) and the paper's worlds of `sandsim figure`. They are copies of the
//! repository's `worlds/` and `robots/` files, kept identical by a test.

use std::path::PathBuf;

use anyhow::{Context, Result};
use sandsim_scene::Scene;

use crate::failure::Failure;

/// `worlds/hexapod.toml`: the RHex-style hexapod's tripod gait.
pub const HEXAPOD_WORLD: &str = include_str!("../assets/hexapod.toml");
/// `robots/hexapod/hexapod.urdf`.
pub const HEXAPOD_URDF: &str = include_str!("../assets/robots/hexapod/hexapod.urdf");
/// `robots/hexapod/c_leg.stl`.
pub const HEXAPOD_LEG: &[u8] = include_bytes!("../assets/robots/hexapod/c_leg.stl");

/// The lowering worlds of figures 1 and 2 with their U/Uc.
pub const LOWERING_WORLDS: [(f64, &str, &str); 4] = [
    (
        -0.5,
        "worlds/paper/lowering_u-0.5.toml",
        include_str!("../assets/paper/lowering_u-0.5.toml"),
    ),
    (
        0.0,
        "worlds/paper/lowering_u0.toml",
        include_str!("../assets/paper/lowering_u0.toml"),
    ),
    (
        0.5,
        "worlds/paper/lowering_u0.5.toml",
        include_str!("../assets/paper/lowering_u0.5.toml"),
    ),
    (
        0.8,
        "worlds/paper/lowering_u0.8.toml",
        include_str!("../assets/paper/lowering_u0.8.toml"),
    ),
];

/// The impact worlds of figure 3 (and of the bench's drops).
pub const IMPACT_WORLDS: [(&str, &str, &str); 2] = [
    (
        "sphere",
        "worlds/paper/impact_sphere.toml",
        include_str!("../assets/paper/impact_sphere.toml"),
    ),
    (
        "cylinder",
        "worlds/paper/impact_cylinder.toml",
        include_str!("../assets/paper/impact_cylinder.toml"),
    ),
];

/// A built-in world written out with its robot's files into a fresh folder
/// (laid out as the repository is, `worlds/` beside `robots/`), removed
/// again when dropped.
pub struct DefaultWorld {
    root: PathBuf,
    /// The scene file.
    pub path: PathBuf,
}

impl DefaultWorld {
    /// Writes the default world into a new folder under the system's
    /// temporary folder (one it creates itself: never one that exists).
    pub fn write() -> Result<DefaultWorld> {
        let temp = std::env::temp_dir();
        let mut root = None;
        for k in 0..100 {
            let candidate = temp.join(format!("sandsim-default-{}-{k}", std::process::id()));
            match std::fs::create_dir(&candidate) {
                Ok(()) => {
                    root = Some(candidate);
                    break;
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => {
                    return Err(e).with_context(|| format!("cannot create {}", candidate.display()))
                }
            }
        }
        let root = root.with_context(|| {
            format!(
                "cannot create a folder for the default world in {}",
                temp.display()
            )
        })?;
        let files: [(&str, &[u8]); 3] = [
            ("worlds/hexapod.toml", HEXAPOD_WORLD.as_bytes()),
            ("robots/hexapod/hexapod.urdf", HEXAPOD_URDF.as_bytes()),
            ("robots/hexapod/c_leg.stl", HEXAPOD_LEG),
        ];
        let world = DefaultWorld {
            path: root.join(files[0].0),
            root,
        };
        for (name, bytes) in files {
            let path = world.root.join(name);
            if let Some(folder) = path.parent() {
                std::fs::create_dir_all(folder)
                    .with_context(|| format!("cannot create {}", folder.display()))?;
            }
            std::fs::write(&path, bytes)
                .with_context(|| format!("cannot write {}", path.display()))?;
        }
        Ok(world)
    }
}

impl Drop for DefaultWorld {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.root);
    }
}

/// A built-in world, named `<path> (built in)` in errors.
pub fn built_in(path: &str, text: &str) -> Result<Scene, Failure> {
    Ok(sandsim_scene::parse(
        text,
        PathBuf::from(format!("{path} (built in)")),
    )?)
}

#[cfg(test)]
mod tests {
    // The worlds built into the program are the repository's files, byte for byte.
    use std::path::Path;

    use super::*;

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
}
