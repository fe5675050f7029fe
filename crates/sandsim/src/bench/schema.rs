//! `bench.json`: what `sandsim bench` measured, in this field order (SI
//! units; times in s per evaluation or step).

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

/// The whole bench.
#[derive(Serialize)]
pub struct BenchJson {
    /// The CPU, its cores and the kernel variant.
    pub machine: String,
    /// Whether the short run was asked for.
    pub quick: bool,
    /// Force error against facets and time, per case and resolution.
    pub force: Vec<ForceJson>,
    /// The force error's order in the facet edge, per case.
    pub convergence_order: Vec<OrderJson>,
    /// The true-surface quadrature of a tilted cylinder against its facets.
    pub quadrature: Quadrature,
    /// The drops' final-depth error against the time step.
    pub dynamics: Vec<DropJson>,
    /// The final depth's order in the time step, per drop world and resolution.
    pub dynamics_order: Vec<OrderJson>,
    /// What each effect costs, and bodies away from the sand.
    pub effects: EffectsJson,
    /// The kernel's throughput.
    pub kernel: KernelJson,
}

/// One case at one resolution.
#[derive(Serialize)]
pub struct ForceJson {
    pub case: String,
    pub edge_divisions: f64,
    /// Facet edge, m.
    pub edge_length: f64,
    pub facets: usize,
    /// Largest relative force error over the case's states.
    pub error: f64,
    pub seconds_per_evaluation: f64,
    pub facets_per_second: f64,
}

/// A convergence order (`None`: exact to rounding, or too few points).
#[derive(Serialize)]
pub struct OrderJson {
    pub case: String,
    pub order: Option<f64>,
}

/// The exact integral on the true surface against facets.
#[derive(Serialize)]
pub struct Quadrature {
    pub case: String,
    pub seconds_per_evaluation: f64,
    pub error: &'static str,
    /// The resolution that costs about as much.
    pub facets_at_equal_time: Option<AtEqualTime>,
}

/// A facet resolution at the quadrature's cost.
#[derive(Serialize)]
pub struct AtEqualTime {
    pub facets: usize,
    pub error: f64,
    pub seconds: f64,
}

/// One drop world at one time step and resolution.
#[derive(Serialize)]
pub struct DropJson {
    pub world: String,
    pub facet_edge_divisions: f64,
    /// s.
    pub timestep: f64,
    /// Worst relative final-depth error against the exact solution.
    pub error: f64,
    pub wall_seconds_per_simulated_second: f64,
}

/// The cost of each effect and of bodies away from the sand.
#[derive(Serialize)]
pub struct EffectsJson {
    /// Facets of the sphere measured.
    pub facets: usize,
    pub per_evaluation: Vec<EffectCost>,
    pub bodies_away: BodiesAway,
}

/// One set of effects.
#[derive(Serialize)]
pub struct EffectCost {
    pub effects: &'static str,
    pub seconds_per_evaluation: f64,
    /// Against the quasi-static term alone.
    pub relative: f64,
}

/// A rapier world with bodies far above the sand, tracked or not (s per step).
#[derive(Serialize)]
pub struct BodiesAway {
    pub bodies: usize,
    pub one_body_in_sand_seconds_per_step: f64,
    pub plus_bodies_untracked_seconds_per_step: f64,
    pub plus_bodies_tracked_seconds_per_step: f64,
    pub plugin_seconds_per_body_away_per_step: f64,
    pub rapier_seconds_per_body_per_step: f64,
}

/// The kernel's throughput on one mesh.
#[derive(Serialize)]
pub struct KernelJson {
    pub facets: usize,
    pub cases: KernelCases,
    pub numpy_reference: NumpyJson,
    /// With the `parallel` feature: the speed-up on large meshes.
    pub parallel: Option<String>,
}

/// The three states the kernel is timed in.
#[derive(Serialize)]
pub struct KernelCases {
    pub half_submerged: KernelCase,
    pub buried: KernelCase,
    pub tilted_spinning: KernelCase,
}

/// The kernel in one state, as used and its lane loop alone.
#[derive(Serialize)]
pub struct KernelCase {
    pub seconds_per_evaluation: f64,
    pub facets_per_second: f64,
    pub grouped_facets: usize,
    pub clipped_facets: usize,
    pub lane_loop_alone: Throughput,
}

/// Time per evaluation and facets per second.
#[derive(Serialize)]
pub struct Throughput {
    pub seconds_per_evaluation: f64,
    pub facets_per_second: f64,
}

/// The NumPy reference: its figures, or why it did not run.
#[derive(Serialize)]
#[serde(untagged)]
pub enum NumpyJson {
    /// It ran.
    Ran {
        /// NumPy's version.
        numpy: String,
        seconds_per_evaluation: f64,
        /// NumPy's time over sandsim's.
        ratio: f64,
        /// The larger of the force's and the torque's relative difference.
        agreement: f64,
    },
    /// It did not.
    Failed { error: String },
}

/// What the NumPy script is given (`numpy_case.json`).
#[derive(Serialize)]
pub struct NumpyCase {
    /// The mesh's triangles, 9 little-endian f64 each.
    pub triangles: PathBuf,
    /// Row-major rotation of the body frame.
    pub rotation: Vec<f64>,
    pub translation: Vec<f64>,
    /// m/s.
    pub velocity: Vec<f64>,
    /// m.
    pub surface: f64,
    /// K, N/m^3.
    pub k: f64,
    /// How long to time, s.
    pub seconds: f64,
}

/// What the NumPy script prints.
#[derive(Deserialize)]
pub struct NumpyOutput {
    pub force: [f64; 3],
    pub torque: [f64; 3],
    pub seconds_per_evaluation: f64,
    #[serde(default)]
    pub numpy: Option<String>,
}
