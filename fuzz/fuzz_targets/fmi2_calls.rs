//! Arbitrary FMI 2.0 call sequences on the exported C API of the eelswimmer
//! rlib, in co-simulation and in model exchange with arbitrary state vectors
//! (an input whose first byte is 3 modulo 4); the decoder and the invariants
//! are shared with the test suite (`tests/robust_common/driver.rs`, replayed
//! and run from seeds by `tests/robust_fuzz.rs`).
#![no_main]

#[path = "../../tests/robust_common/driver.rs"]
mod driver;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    driver::run_input(data, driver::Budget::FUZZ);
});
