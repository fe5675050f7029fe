//! The house rules, one module each: no source file over 600 lines, no two
//! modules importing each other, every crate packaging on its own, and the
//! scene library free of the command line's and ROS 2's crates.

mod module_imports;
mod packaging;
mod scene_dependencies;
mod source_sizes;
