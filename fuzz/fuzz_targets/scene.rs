//! Scene files (see `sandsim_fuzz::scene`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| sandsim_fuzz::scene(data));
