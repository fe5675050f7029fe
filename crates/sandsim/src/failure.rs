//! What went wrong at the command line, and with which exit status.

use sandsim_scene::{SceneError, WriteError};

/// What went wrong, and with which exit status.
#[derive(Debug)]
pub enum Failure {
    /// Bad input (scene, mesh, arguments): status 2.
    Input(String),
    /// A check missed or an output could not be written: status 1.
    Runtime(anyhow::Error),
}

impl From<SceneError> for Failure {
    fn from(e: SceneError) -> Self {
        Failure::Input(e.to_string())
    }
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Self {
        Failure::Runtime(e)
    }
}

impl From<WriteError> for Failure {
    fn from(e: WriteError) -> Self {
        Failure::Runtime(e.into())
    }
}

impl From<std::io::Error> for Failure {
    fn from(e: std::io::Error) -> Self {
        Failure::Runtime(e.into())
    }
}
