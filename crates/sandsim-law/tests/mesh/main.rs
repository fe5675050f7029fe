//! Tests of `sandsim_law::mesh`: the generated primitives, the mesh files
//! and `TriMesh::prepare`, one module each.

#[path = "../common/mod.rs"]
mod common;

mod files;
mod prepare;
mod primitives;
