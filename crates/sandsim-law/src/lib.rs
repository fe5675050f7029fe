//! # sandsim-law
//!
//! The granular resistive force of Brzinski, Mayor & Durian (PRL 111, 168002, 2013) on
//! triangulated bodies, independent of any physics engine.
//!
//! On every surface element `dA` of a body that moves into the grains (a *leading*
//! element, `n . v > 0`) and lies at depth `z` below the free surface, the medium
//! pushes back along the inward normal:
//!
//! `dF = -alpha mu rho g (1 - U/Uc) z n dA`
//!
//! plus, where enabled, inertial drag `-C rho (n . v)^2 n dA` and tangential friction.
//! Units are SI (m, kg, s, N); z is up and the free surface is the plane
//! `z = surface`. The kernel integrates every facet exactly, clipping at the surface.
//!
//! ```
//! use nalgebra::{Isometry3, Vector3};
//! use sandsim_law::{evaluate, BodyState, FacetMesh, Medium, TriMesh};
//!
//! let medium = Medium::default(); // the paper's glass beads, quasi-static term
//! let radius = 0.0254;
//! let sphere = FacetMesh::new(TriMesh::sphere(radius, radius / 100.0).unwrap()).unwrap();
//! // lowest point 2 cm deep, moving down at 1 cm/s
//! let state = BodyState::translating(
//!     Isometry3::translation(0.0, 0.0, radius - 0.02),
//!     Vector3::new(0.0, 0.0, -0.01),
//! );
//! let force = evaluate(&medium, &sphere, &state).wrench.force; // N, world frame
//! // the closed form for a sphere submerged to z <= R: K pi (R - z/3) z^2
//! let z = 0.02;
//! let exact = medium.pressure_gradient() * std::f64::consts::PI * (radius - z / 3.0) * z * z;
//! assert!((force.z / exact - 1.0).abs() < 1e-3);
//! ```
#![warn(missing_docs)]

mod clip;
mod drag;
mod evaluate;
mod facets;
mod fma;
mod frame;
pub mod input;
mod kernel;
mod medium;
pub mod mesh;
mod normal;
mod options;
mod recheck;
pub mod rft;
mod rft_lanes;
mod rft_sums;
mod tangential;
mod variant;
mod wrench;

pub use evaluate::{
    evaluate, evaluate_with, try_evaluate, try_evaluate_with, StateError, NEUTRAL_TOLERANCE,
};
pub use facets::FacetMesh;
pub use medium::{Effect, Effects, Law, Medium, MediumError, MediumParams};
pub use mesh::{MeshError, MeshReport, TriMesh};
pub use normal::PARALLEL_MIN_FACETS;
pub use options::EvalOptions;
pub use variant::Kernel;
pub use wrench::{BodyState, EvalStats, Evaluation, Wrench};
