//! Builds target/fmu/EelSwimmer.fmu.
fn main() {}
