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
//! use sandsim_law::{analytic, evaluate, BodyState, FacetMesh, Medium, TriMesh};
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
//! let exact = analytic::sphere_force(medium.pressure_gradient(), radius, 0.02);
//! assert!((force.z / exact - 1.0).abs() < 1e-3);
//! ```
#![warn(missing_docs)]

pub mod accuracy;
pub mod analytic;
mod facets;
pub mod impact;
mod kernel;
#[doc(hidden)]
pub use kernel::{force_group_sums, force_kernel, kernel_variant, Kernel};
mod medium;
pub mod mesh;
pub mod validation;
mod wrench;

pub use facets::FacetMesh;
pub use medium::{Effect, Effects, Law, Medium, MediumError, MediumParams};
pub use mesh::{MeshError, MeshReport, TriMesh};
pub use wrench::{
    evaluate, set_parallel, try_evaluate, BodyState, EvalStats, Evaluation, StateError, Wrench,
    NEUTRAL_TOLERANCE, PARALLEL_MIN_FACETS,
};
