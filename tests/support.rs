//! Helpers for the acceptance tests: paths of the repository.
use std::path::PathBuf;

/// The repository root (the workspace folder).
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Every scene file under `worlds/` (subfolders included), sorted.
pub fn worlds() -> Vec<PathBuf> {
    fn collect(dir: &std::path::Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).expect("a readable folder").flatten() {
            let path = entry.path();
            if path.is_dir() {
                collect(&path, out);
            } else if path.extension().is_some_and(|x| x == "toml") {
                out.push(path);
            }
        }
    }
    let mut v = Vec::new();
    collect(&repo().join("worlds"), &mut v);
    v.sort();
    v
}
