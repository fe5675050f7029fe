//! STL and OBJ meshes (see `sandsim_fuzz::mesh`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| sandsim_fuzz::mesh(data));
