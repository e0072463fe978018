//! The `eel` command line.
fn main() {}
