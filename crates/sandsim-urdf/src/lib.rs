//! # sandsim-urdf
//!
//! Robots on sand, from their URDF. [`describe`] reads a robot description
//! and checks everything the upstream loader (rapier3d-urdf) would skip
//! silently, before anything is simulated:
//!
//! - every mesh a link references exists and can be read (`package://`
//!   paths are resolved against the given package folders, e.g. `robots/`,
//!   and the URDF's own folder);
//! - the file is a regular file, bounded in size and nesting;
//! - every number is finite and within what rapier's f32 holds;
//! - the links and joints form one tree (names unique, no unknown link, no
//!   loop, one root), every link with mass has a positive-definite inertia
//!   that a rigid body can have, and every joint that moves has mass beyond
//!   it ([`validate`]);
//! - every `feet` pattern (a regular expression matched against whole link
//!   names) matches at least one link, and every foot link has collision
//!   geometry.
//!
//! Each foot's collision geometry becomes closed triangle meshes in the
//! link frame (m), ready for the granular law: boxes, cylinders (URDF's
//! axis is z, as sandsim's), spheres and capsules are generated at the
//! requested facet edge, meshes (STL, OBJ) loaded and scaled.
//!
//! ```
//! use std::path::Path;
//! let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots");
//! let urdf = robots.join("probes/probe_leg.urdf");
//! let robot = sandsim_urdf::describe(&urdf, &["foot".to_string()], &[robots], None).unwrap();
//! assert_eq!(robot.feet.len(), 1);
//! assert_eq!(robot.feet[0].link, "foot");
//! ```
//!
//! Errors name the URDF file and the link (or pattern) at fault; the robot is
//! never built with missing parts.
#![warn(missing_docs)]

pub mod actuators;
pub mod controllers;
mod describe;
mod error;
pub mod gait;
mod insert;
mod joints;
pub mod validate;

pub use describe::{describe, pose, Foot, Resolution, RobotDescription};
pub use error::UrdfError;
pub use insert::{
    FootHandles, JointHandle, JointModel, RobotHandles, HULL_VERTICES_MAX, ROBOT_GROUPS,
};
pub use rapier3d_urdf::urdf_rs;
pub(crate) use sandsim_law::input::shown;
