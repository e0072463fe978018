//! Runs 10 simulated seconds of the paper's initial gait in one advance, for profiling
//! (`valgrind --tool=callgrind target/release/examples/rhs_profile`).
use eelswimmer::Swimmer;
fn main() {
    let mut s = Swimmer::paper_initial();
    s.advance_to(10.0).unwrap();
    println!("x = {}", s.outputs().head_x);
}
