//! No source file of the workspace is over 600 lines (one concern per file):
//! the crates' sources, tests, benches and examples, and these tests.
use std::path::{Path, PathBuf};

/// Longest a source file may be, lines.
const MAX_LINES: usize = 600;

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|x| x == "rs" || x == "py") {
            out.push(path);
        }
    }
}

#[test]
fn every_source_file_is_at_most_600_lines() {
    let repo = sandsim_acceptance::repo();
    let mut files = Vec::new();
    for dir in ["crates", "tests", "robots", "scripts"] {
        if repo.join(dir).is_dir() {
            rust_files(&repo.join(dir), &mut files);
        }
    }
    assert!(files.len() > 100, "{} files found", files.len());
    let long: Vec<String> = files
        .iter()
        .filter_map(|f| {
            let n = std::fs::read_to_string(f).unwrap().lines().count();
            (n > MAX_LINES).then(|| format!("{} ({n} lines)", f.display()))
        })
        .collect();
    assert!(long.is_empty(), "over {MAX_LINES} lines: {long:#?}");
}
