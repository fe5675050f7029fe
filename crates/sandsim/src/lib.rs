//! # sandsim
//!
//! The `sandsim` command line program: scene files (`worlds/*.toml`),
//! `sandsim run`, `sandsim force`, `sandsim validate`, `sandsim figure`. The physics lives in
//! [`sandsim_law`]; this crate reads scenes, runs commands and writes plots.
//!
//! ```
//! use sandsim::scene;
//! let text = r#"
//! [[bodies]]
//! name = "probe"
//! shape = "sphere"
//! radius = 0.0254
//! position = [0.0, 0.0, 0.0]
//! velocity = [0.0, 0.0, -0.01]
//! "#;
//! let s = scene::parse(text, std::path::Path::new("inline.toml")).unwrap();
//! let body = &s.bodies[0];
//! let facets = body.facets(&s.file).unwrap();
//! let state = sandsim_law::BodyState {
//!     world_from_body: body.world_from_body,
//!     linear_velocity: body.velocity,
//!     angular_velocity: body.angular_velocity,
//! };
//! let f = sandsim_law::evaluate(&s.medium, &facets, &state).wrench.force;
//! assert!(f.z > 0.0);
//! ```
#![warn(missing_docs)]

pub mod bench;
pub mod cli;
pub mod figure;
pub mod plot;
pub mod robots;
pub mod run;
pub mod scene;
pub mod validate;
