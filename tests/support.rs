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

/// A scene of one robot on the paper's glass beads (alpha 35, mu 0.40, rho
/// 1480 kg/m^3, quasi-static law), stepped at `dt` for `duration` s; `robot`
/// is the `[[robots]]` table (TOML) and `medium` extra `[medium]` lines. The
/// scene file is taken to be in `worlds/`, so `robots/...` paths resolve.
pub fn robot_scene(robot: &str, medium: &str, dt: f64, duration: f64) -> sandsim::scene::Scene {
    let text = format!(
        "[simulation]\ntimestep = {dt}\nduration = {duration}\ngravity = [0.0, 0.0, -9.81]\n\n\
         [medium]\nalpha = 35.0\nfriction = 0.40\ndensity = 1480.0\nsurface = 0.0\n{medium}\n\n{robot}\n"
    );
    sandsim::scene::parse(&text, &repo().join("worlds/test_robot.toml"))
        .unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// The `[[robots]]` table of the example world `worlds/<name>.toml` (from
/// its `[[robots]]` line to the end of the file).
pub fn robot_table(name: &str) -> String {
    let text = std::fs::read_to_string(repo().join(format!("worlds/{name}.toml"))).unwrap();
    let at = text.find("[[robots]]").expect("a [[robots]] table");
    text[at..].to_string()
}

/// The example world's robot table with its controller replaced by `hold`.
pub fn standing_table(name: &str) -> String {
    let table = robot_table(name);
    let at = table.find("[robots.controller]").unwrap_or(table.len());
    format!("{}[robots.controller]\ntype = \"hold\"\n", &table[..at])
}
