//! URDFs (see `sandsim_fuzz::urdf`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| sandsim_fuzz::urdf(data));
