//! Scenes: a scene file loaded and validated, with the fields a script
//! changes between runs.

use std::path::PathBuf;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sandsim_scene::SceneError;

/// A scene error as Python's `ValueError`, with its one line.
pub(crate) fn value_error(e: SceneError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A validated scene (see `sandsim.Scene`).
#[pyclass(module = "sandsim._sandsim", name = "Scene")]
#[derive(Clone)]
pub struct Scene {
    pub(crate) inner: sandsim_scene::Scene,
}

/// Reads and validates the scene file at `path`.
#[pyfunction]
pub fn load(path: PathBuf) -> PyResult<Scene> {
    sandsim_scene::load(&path)
        .map(|inner| Scene { inner })
        .map_err(value_error)
}

/// Validates the scene `text`, as if read from `path` (relative paths in it
/// are found from there).
#[pyfunction]
pub fn parse(text: &str, path: PathBuf) -> PyResult<Scene> {
    sandsim_scene::parse(text, &path)
        .map(|inner| Scene { inner })
        .map_err(value_error)
}

impl Scene {
    /// Changes a field with `edit`, validates the scene again, and restores
    /// it if the change is refused.
    fn edit(&mut self, edit: impl FnOnce(&mut sandsim_scene::Scene)) -> PyResult<()> {
        let before = self.inner.clone();
        edit(&mut self.inner);
        self.inner.validate().map_err(|e| {
            self.inner = before;
            value_error(e)
        })
    }
}

#[pymethods]
impl Scene {
    /// The scene file.
    #[getter]
    fn path(&self) -> PathBuf {
        self.inner.file.clone()
    }

    /// The time step, s.
    #[getter]
    fn timestep(&self) -> f64 {
        self.inner.simulation.timestep
    }

    #[setter]
    fn set_timestep(&mut self, seconds: f64) -> PyResult<()> {
        self.edit(|s| s.simulation.timestep = seconds)
    }

    /// The simulated duration of a run, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.simulation.duration
    }

    #[setter]
    fn set_duration(&mut self, seconds: f64) -> PyResult<()> {
        self.edit(|s| s.simulation.duration = seconds)
    }

    /// The names of the scene's bodies, in scene order.
    #[getter]
    fn body_names(&self) -> Vec<String> {
        self.inner.bodies.iter().map(|b| b.name.clone()).collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene({:?}, timestep={}, duration={}, {} bodies, {} robots)",
            self.inner.file.display().to_string(),
            self.inner.simulation.timestep,
            self.inner.simulation.duration,
            self.inner.bodies.len(),
            self.inner.robots.len()
        )
    }
}
