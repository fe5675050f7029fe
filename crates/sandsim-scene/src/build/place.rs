//! Where in a scene file a build error is.

use std::path::Path;

use crate::error::SceneError;

/// Where in a scene file an error is: the file and a field such as `bodies[2]`.
pub(crate) struct Place<'a> {
    pub file: &'a Path,
    pub field: String,
}

impl<'a> Place<'a> {
    pub fn new(file: &'a Path, field: String) -> Self {
        Place { file, field }
    }

    /// An error about the sub-field `sub`, e.g. `bodies[2].mass`.
    pub fn at(&self, sub: &str, message: impl Into<String>) -> SceneError {
        SceneError::new(self.file, format!("{}.{sub}", self.field), message)
    }

    /// An error about the whole item.
    pub fn whole(&self, message: impl Into<String>) -> SceneError {
        SceneError::new(self.file, self.field.clone(), message)
    }
}
