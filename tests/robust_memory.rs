//! 10 000 sequential instantiate/initialise/step/free cycles do not grow the
//! resident memory. Alone in its test binary, so no other
//! test allocates while RSS is measured.
mod robust_common;

use robust_common::capi::{Fmu, OK};

fn rss_kib() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let resident: u64 = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    resident * 4
}

/// One full life of an instance, FMU state included.
fn cycle() -> f64 {
    let mut fmu = Fmu::initialised(&[]);
    assert_eq!(fmu.step(0.01), OK);
    let state = fmu.get_state(std::ptr::null_mut());
    assert_eq!(fmu.step(0.01), OK);
    fmu.set_state(state);
    fmu.real("head.x")
}

/// Bound on growth over 10 000 cycles after the warm-up: 1 MiB, i.e. a leak
/// of more than about 100 bytes per cycle fails.
const GROWTH_BOUND_KIB: u64 = 1024;

#[test]
fn ten_thousand_instantiate_free_cycles_do_not_grow_resident_memory() {
    let first = cycle();
    for _ in 0..1000 {
        assert_eq!(cycle().to_bits(), first.to_bits());
    }
    let before = rss_kib();
    for _ in 0..10_000 {
        assert_eq!(
            cycle().to_bits(),
            first.to_bits(),
            "a cycle differs from the first"
        );
    }
    let after = rss_kib();
    eprintln!("RSS after 1000 warm-up cycles {before} KiB, after 10 000 more {after} KiB");
    assert!(
        after <= before + GROWTH_BOUND_KIB,
        "RSS grew from {before} KiB to {after} KiB"
    );
}
