//! Every crate packages on its own: `cargo package --list` succeeds for each,
//! and every file its sources embed (`include_str!`, `include_bytes!`) lies
//! inside the crate, so that no crate reaches into the repository around it.
use std::path::{Path, PathBuf};
use std::process::Command;

use regex::Regex;

const CRATES: [&str; 7] = [
    "sandsim-law",
    "sandsim-exact",
    "sandsim-rapier",
    "sandsim-urdf",
    "sandsim-scene",
    "sandsim-ros2",
    "sandsim",
];

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|x| x == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn every_crate_lists_its_package_and_embeds_only_its_own_files() {
    let repo = sandsim_acceptance::repo();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let include = Regex::new(r#"include_(?:str|bytes)!\(\s*"([^"]+)"\s*\)"#).unwrap();
    for name in CRATES {
        let out = Command::new(&cargo)
            .current_dir(&repo)
            .args([
                "package",
                "--offline",
                "--allow-dirty",
                "--no-verify",
                "--list",
                "-p",
                name,
            ])
            .output()
            .unwrap();
        let listing = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            listing.lines().any(|l| l == "Cargo.toml"),
            "{name}: {listing}"
        );
        let root = repo.join("crates").join(name).canonicalize().unwrap();
        let mut files = Vec::new();
        sources(&root.join("src"), &mut files);
        for file in files {
            let text = std::fs::read_to_string(&file).unwrap();
            for c in include.captures_iter(&text) {
                let embedded = file.parent().unwrap().join(&c[1]);
                let embedded = embedded
                    .canonicalize()
                    .unwrap_or_else(|e| panic!("{}: {}: {e}", file.display(), &c[1]));
                assert!(
                    embedded.starts_with(&root),
                    "{} embeds {}, outside {name}",
                    file.display(),
                    embedded.display()
                );
                let inside = embedded
                    .strip_prefix(&root)
                    .unwrap()
                    .to_string_lossy()
                    .to_string();
                assert!(
                    listing.lines().any(|l| l == inside),
                    "{name}: {inside} is embedded but not packaged"
                );
            }
        }
    }
}
