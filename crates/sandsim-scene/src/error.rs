//! Errors: a scene that cannot be used (one line naming the file and the
//! field at fault) and a simulation that went wrong while stepping.

use std::fmt;
use std::path::{Path, PathBuf};

/// A scene-file error: the file, the dotted path of the field, and what is
/// wrong, e.g. `worlds/drop.toml: bodies[1].radius: must be > 0, got -0.01`.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The scene file.
    pub file: PathBuf,
    /// Dotted path of the field at fault, e.g. `bodies[0].radius` (empty for the whole file).
    pub field: String,
    /// What is wrong, one line.
    pub message: String,
}

impl SceneError {
    /// An error about `field` of `file`.
    pub fn new(file: &Path, field: impl Into<String>, message: impl Into<String>) -> Self {
        SceneError {
            file: file.to_path_buf(),
            field: field.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.field.is_empty() {
            write!(f, "{}: {}", self.file.display(), self.message)
        } else {
            write!(
                f,
                "{}: {}: {}",
                self.file.display(),
                self.field,
                self.message
            )
        }
    }
}

impl std::error::Error for SceneError {}

/// What stopped a simulation.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The scene cannot be built (bad input: a CLI exits with status 2).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A body or robot reached a non-finite state.
    #[error("{file}: {what} reached a non-finite state at t = {time} s")]
    NonFinite {
        /// The scene file.
        file: PathBuf,
        /// `body "name"` or `robot "name"`.
        what: String,
        /// Simulated time, s.
        time: f64,
    },
    /// An observer stopped the run.
    #[error("{0}")]
    Observer(#[from] ObserverError),
}

/// An observer's reason to stop a run (one line).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct ObserverError(pub String);
