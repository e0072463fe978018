//! Load: 64 instances in 8 threads for 60 simulated seconds
//! each give, bit for bit, the results of a single instance, and memory does
//! not grow from the first 32 instances to the next 32.
mod robust_common;

use robust_common::capi::{Fmu, OK};

/// Gait of instance `i`: four different ones, so threads do not all run the same.
fn gait(i: usize) -> Vec<(&'static str, f64)> {
    match i % 4 {
        0 => vec![],
        1 => vec![("gait.turn_curvature", 0.5)],
        2 => vec![("gait.amplitude", 0.06), ("gait.wavelength", 0.52)],
        _ => vec![("gait.frequency", -1.0)],
    }
}

/// Every Real output after 60 s of 10 ms steps, as bits.
fn sixty_seconds(i: usize) -> Vec<u64> {
    let mut fmu = Fmu::initialised(&gait(i));
    for _ in 0..6000 {
        assert_eq!(fmu.step(0.01), OK);
    }
    fmu.outputs().iter().map(|v| v.to_bits()).collect()
}

fn rss_kib() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let resident: u64 = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    resident * 4
}

/// 8 threads, each running 4 instances one after the other; instance
/// numbers start at `first`.
fn round_of_32(first: usize) -> Vec<(usize, Vec<u64>)> {
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..8)
            .map(|thread| {
                scope.spawn(move || {
                    (0..4)
                        .map(|k| {
                            let i = first + thread * 4 + k;
                            (i, sixty_seconds(i))
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("a thread panicked"))
            .collect()
    })
}

/// Bound on RSS growth from the first round of 32 instances (the warm-up:
/// thread stacks and the allocator's per-thread arenas) to the second.
const GROWTH_BOUND_KIB: u64 = 2048;

#[test]
fn sixty_four_instances_in_eight_threads_match_a_single_instance_bit_for_bit() {
    let reference: Vec<Vec<u64>> = (0..4).map(sixty_seconds).collect();
    let start = rss_kib();
    let mut results = round_of_32(0);
    let warm = rss_kib();
    results.extend(round_of_32(32));
    let end = rss_kib();
    eprintln!(
        "RSS: {start} KiB before, {warm} KiB after 32 instances in 8 threads, {end} KiB after 64"
    );
    assert_eq!(results.len(), 64);
    for (i, bits) in results {
        assert_eq!(
            bits,
            reference[i % 4],
            "instance {i} differs from its single-instance run"
        );
    }
    assert!(
        end <= warm + GROWTH_BOUND_KIB,
        "RSS grew from {warm} KiB to {end} KiB"
    );
}
