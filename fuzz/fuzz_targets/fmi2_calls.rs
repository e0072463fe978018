//! Arbitrary FMI 2.0 call sequences on the exported C API of the eelswimmer
//! rlib; the decoder and the invariants are shared with the test suite
//! (`tests/robust_common/driver.rs`, replayed by `tests/robust_fuzz.rs`).
#![no_main]

#[path = "../../tests/robust_common/driver.rs"]
mod driver;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    driver::run_input(data, driver::Budget::FUZZ);
});
