//! No global mutable state: eight threads, each driving its own instances,
//! give exactly the results of one thread doing all the work.
mod common;

use common::*;

/// A short run with a gait that depends on `k`; the outputs after every step.
fn run(k: usize) -> Vec<Vec<u64>> {
    let inst = Instance::initialized(None);
    let amplitude = 0.04 + 0.01 * k as f64;
    assert_eq!(
        inst.set_real(
            &[vr("gait.amplitude"), vr("gait.turn_curvature")],
            &[amplitude, 0.1 * k as f64]
        ),
        OK
    );
    let outs = real_outputs();
    let mut t = 0.0;
    (0..60)
        .map(|_| {
            assert_eq!(inst.do_step(t, 0.01), OK);
            t += 0.01;
            bits(&inst.reals(&outs))
        })
        .collect()
}

#[test]
fn eight_threads_with_their_own_instances_match_one_thread_bit_for_bit() {
    let jobs: Vec<usize> = (0..16).collect();
    let sequential: Vec<_> = jobs.iter().map(|&k| run(k)).collect();
    let parallel: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..8)
            .map(|thread| s.spawn(move || [run(2 * thread), run(2 * thread + 1)]))
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    assert_eq!(parallel, sequential);
    assert_ne!(
        sequential[0], sequential[1],
        "the runs differ from each other"
    );
}

#[test]
fn interleaved_instances_on_threads_do_not_disturb_each_other() {
    // Two instances alive on every thread at once, stepped alternately.
    let results: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..8)
            .map(|_| {
                s.spawn(|| {
                    let a = Instance::initialized(None);
                    let b = Instance::initialized(None);
                    assert_eq!(b.set_real(&[vr("gait.amplitude")], &[0.05]), OK);
                    let mut t = 0.0;
                    for _ in 0..30 {
                        assert_eq!(a.do_step(t, 0.01), OK);
                        assert_eq!(b.do_step(t, 0.01), OK);
                        t += 0.01;
                    }
                    bits(&a.reals(&real_outputs()))
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let alone = Instance::initialized(None);
    let mut t = 0.0;
    for _ in 0..30 {
        assert_eq!(alone.do_step(t, 0.01), OK);
        t += 0.01;
    }
    let expected = bits(&alone.reals(&real_outputs()));
    assert!(results.iter().all(|r| *r == expected));
}
