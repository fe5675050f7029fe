//! No two modules of a crate import each other: every `crate::`, `super::`,
//! `self::` or child-module path a file's code names, in `use` trees too
//! (re-exports and test modules aside), points one way only.
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use regex::Regex;

/// A crate's source files by module path (`[]` for the crate root).
fn modules(src: &Path) -> BTreeMap<Vec<String>, PathBuf> {
    fn walk(dir: &Path, prefix: &[String], out: &mut BTreeMap<Vec<String>, PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap().flatten() {
            let path = entry.path();
            let name = path.file_stem().unwrap().to_string_lossy().to_string();
            if path.is_dir() {
                let mut p = prefix.to_vec();
                p.push(name);
                walk(&path, &p, out);
            } else if path.extension().is_some_and(|x| x == "rs") {
                let mut p = prefix.to_vec();
                if !(name == "mod" || (prefix.is_empty() && (name == "lib" || name == "main"))) {
                    p.push(name);
                }
                out.insert(p, path);
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(src, &[], &mut out);
    out
}

/// The module a path `base + segments` names: its longest prefix that is a module.
fn target(
    modules: &BTreeMap<Vec<String>, PathBuf>,
    base: &[String],
    segments: &[&str],
) -> Option<Vec<String>> {
    let mut path = base.to_vec();
    path.extend(segments.iter().map(|s| s.to_string()));
    (0..=path.len())
        .rev()
        .map(|n| path[..n].to_vec())
        .find(|p| modules.contains_key(p))
}

/// The paths a `use` tree names, braces expanded: `a::{b, c::{d, e}}` gives
/// `a::b`, `a::c::d`, `a::c::e`.
fn expand(tree: &str) -> Vec<String> {
    let tree = tree.trim();
    let Some(open) = tree.find('{') else {
        let path = tree.split(" as ").next().unwrap_or(tree).trim();
        return vec![path.trim_end_matches("::*").to_string()];
    };
    let prefix = &tree[..open];
    let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
    // Split the inner list at top-level commas.
    let (mut parts, mut depth, mut start) = (Vec::new(), 0, 0);
    for (i, c) in inner.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&inner[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&inner[start..]);
    parts
        .into_iter()
        .filter(|p| !p.trim().is_empty())
        .flat_map(|p| match p.trim() {
            "self" => vec![prefix.trim_end_matches("::").to_string()],
            p => expand(p)
                .into_iter()
                .map(|q| format!("{prefix}{q}"))
                .collect(),
        })
        .collect()
}

/// The code of a file as statements: a `use` (possibly over several lines)
/// whole, its braces expanded into one path per line; a re-export (`pub use`,
/// `pub(crate) use`) dropped; other lines as they are.
fn statements(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    // The `use` statement being read, and whether it is a re-export.
    let mut pending: Option<(String, bool)> = None;
    for line in text.lines() {
        let code = line.trim_start();
        if let Some((stmt, _)) = &mut pending {
            stmt.push_str(code);
        } else if let Some(rest) = code.strip_prefix("use ") {
            pending = Some((rest.to_string(), false));
        } else if let Some(rest) = ["pub use ", "pub(crate) use "]
            .iter()
            .find_map(|p| code.strip_prefix(p))
        {
            pending = Some((rest.to_string(), true));
        } else {
            out.push(line.to_string());
            continue;
        }
        if pending
            .as_ref()
            .is_some_and(|(s, _)| s.trim_end().ends_with(';'))
        {
            let (stmt, re_export) = pending.take().unwrap_or_default();
            if !re_export {
                let tree = stmt.trim_end().trim_end_matches(';');
                out.extend(expand(tree).into_iter().map(|p| format!("use {p}::_;")));
            }
        }
    }
    out
}

/// The modules each module's code names.
fn imports(src: &Path) -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let modules = modules(src);
    let path_re = Regex::new(r"(?:^|[^\w:])((?:crate|super|self)(?:::\w+)*|\w+)::").unwrap();
    let mut edges = BTreeMap::new();
    for (module, file) in &modules {
        let text = std::fs::read_to_string(file).unwrap();
        let children: BTreeSet<&str> = modules
            .keys()
            .filter(|k| k.len() == module.len() + 1 && k.starts_with(module))
            .map(|k| k.last().unwrap().as_str())
            .collect();
        let mut named = BTreeSet::new();
        for line in statements(&text) {
            let line = line.as_str();
            let code = line.trim_start();
            if code.starts_with("#[cfg(test)]") {
                break; // the file's test module comes last
            }
            if code.starts_with("//") {
                continue;
            }
            for c in path_re.captures_iter(line) {
                let segments: Vec<&str> = c[1].split("::").collect();
                let found = match segments[0] {
                    "crate" => target(&modules, &[], &segments[1..]),
                    "self" => target(&modules, module, &segments[1..]),
                    "super" => {
                        let supers = segments.iter().take_while(|s| **s == "super").count();
                        let base = &module[..module.len().saturating_sub(supers)];
                        target(&modules, base, &segments[supers..])
                    }
                    child if children.contains(child) => target(&modules, module, &segments),
                    _ => None,
                };
                if let Some(t) = found.filter(|t| t != module) {
                    named.insert(t);
                }
            }
        }
        edges.insert(module.clone(), named);
    }
    edges
}

#[test]
fn no_two_modules_import_each_other() {
    let repo = sandsim_acceptance::repo();
    let mut pairs = Vec::new();
    let mut crates = 0;
    for entry in std::fs::read_dir(repo.join("crates")).unwrap().flatten() {
        let src = entry.path().join("src");
        if !src.is_dir() {
            continue;
        }
        crates += 1;
        let edges = imports(&src);
        for (a, named) in &edges {
            for b in named {
                if a < b && edges.get(b).is_some_and(|n| n.contains(a)) {
                    pairs.push(format!(
                        "{}: {} <-> {}",
                        entry.file_name().to_string_lossy(),
                        a.join("::"),
                        b.join("::")
                    ));
                }
            }
        }
    }
    assert!(crates >= 7, "{crates} crates read");
    assert!(
        pairs.is_empty(),
        "modules that import each other: {pairs:#?}"
    );
}

#[test]
fn the_check_sees_a_cycle_through_use_and_through_a_child_path() {
    // The positive control: a crate whose modules do import each other.
    let src = Path::new(env!("CARGO_TARGET_TMPDIR")).join("module_imports/src");
    let _ = std::fs::remove_dir_all(&src);
    std::fs::create_dir_all(src.join("c")).unwrap();
    let files = [
        (
            "lib.rs",
            "mod a;\nmod b;\nmod c;\nmod e;\nmod f;\npub use a::A;\n",
        ),
        ("a.rs", "use crate::b::B;\npub struct A;\n"),
        (
            "b.rs",
            "pub struct B;\nfn f() -> crate::a::A { crate::a::A }\n",
        ),
        ("c/mod.rs", "mod d;\nfn g() { d::h() }\n"),
        ("c/d.rs", "use super::*;\npub fn h() {}\n"),
        (
            "e.rs",
            "use crate::{\n    a::A,\n    f::{self, F},\n};\npub struct E;\n",
        ),
        ("f.rs", "use crate::e::E;\npub struct F;\n"),
    ];
    for (name, text) in files {
        std::fs::write(src.join(name), text).unwrap();
    }
    let edges = imports(&src);
    let a = vec!["a".to_string()];
    let b = vec!["b".to_string()];
    let c = vec!["c".to_string()];
    let d = vec!["c".to_string(), "d".to_string()];
    assert!(
        edges[&a].contains(&b) && edges[&b].contains(&a),
        "{edges:?}"
    );
    assert!(
        edges[&c].contains(&d) && edges[&d].contains(&c),
        "{edges:?}"
    );
    // A re-export is no import: the root imports nothing.
    assert!(edges[&vec![]].is_empty(), "{edges:?}");
}
