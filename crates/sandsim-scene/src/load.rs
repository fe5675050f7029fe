//! Reading a scene file: TOML into the model, then validation.

use std::path::Path;

use sandsim_law::input;

use crate::error::SceneError;
use crate::model::Scene;

/// Reads and validates the scene file `path` (it builds nothing: meshes,
/// URDFs and tolerance ladders wait for [`Sim::build`](crate::Sim::build)).
pub fn load(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
    let path = path.as_ref();
    let cannot = |e: String| SceneError::new(path, "", format!("cannot read the scene file: {e}"));
    let bytes =
        input::read_bounded(path, input::SCENE_BYTES_MAX).map_err(|e| cannot(e.to_string()))?;
    let text = input::utf8(bytes).map_err(cannot)?;
    parse(&text, path)
}

/// Parses and validates scene text; `path` names the file in errors and
/// anchors relative paths (it need not exist).
///
/// ```
/// let scene = sandsim_scene::parse(
///     "[[bodies]]\nname = \"probe\"\nshape = \"sphere\"\nradius = 0.0254\n",
///     "inline.toml",
/// )
/// .unwrap();
/// assert_eq!(scene.simulation.timestep, 0.001); // s, the default
/// assert_eq!(scene.bodies[0].radius, Some(0.0254));
/// ```
pub fn parse(text: &str, path: impl AsRef<Path>) -> Result<Scene, SceneError> {
    let scene = parse_unchecked(text, path.as_ref())?;
    scene.validate()?;
    Ok(scene)
}

/// The scene text as a model, without validation.
fn parse_unchecked(text: &str, path: &Path) -> Result<Scene, SceneError> {
    let de = toml::Deserializer::parse(text)
        .map_err(|e| SceneError::new(path, "", format!("malformed TOML: {}", located(text, &e))))?;
    let mut scene: Scene = serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        let field = if field == "." { String::new() } else { field };
        SceneError::new(path, field, located(text, &e.into_inner()))
    })?;
    scene.file = path.to_path_buf();
    Ok(scene)
}

/// Line and column (1-based) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// A TOML error's message on one line, with its line and column.
fn located(text: &str, e: &toml::de::Error) -> String {
    let at = e
        .span()
        .map(|s| {
            let (l, c) = line_col(text, s.start);
            format!(" (line {l}, column {c})")
        })
        .unwrap_or_default();
    format!("{}{at}", e.message().trim())
}
