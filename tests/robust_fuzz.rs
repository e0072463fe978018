//! Every CI run fuzzes a little: the committed fuzz corpus is replayed through
//! the same decoder and invariants as the fuzz target (no fuzzer needed), and a
//! few thousand seeded random call sequences are run.
mod robust_common;

use robust_common::driver::{self, Budget, Current, Op, StepSize, Which};
use std::path::Path;

fn corpus_files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

#[test]
fn the_fuzz_corpus_replays_without_breaking_an_invariant() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/fmi2_calls");
    let files = corpus_files(&dir);
    assert!(files.len() >= 20, "only {} corpus files", files.len());
    let mut good_steps = 0;
    for file in &files {
        let data = std::fs::read(file).expect("corpus file");
        good_steps += driver::run_input(&data, Budget::FUZZ);
    }
    eprintln!("{} corpus files, {good_steps} good steps", files.len());
    // The corpus reaches the stepping part of the state machine, not just
    // refusals (the edge-minimised corpus of the campaign makes 86 good steps).
    assert!(
        good_steps >= 50,
        "only {good_steps} good steps in the corpus"
    );
}

#[test]
fn fuzz_regressions_replay_without_breaking_an_invariant() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/regressions");
    for file in corpus_files(&dir) {
        let data = std::fs::read(&file).expect("regression file");
        driver::run_input(&data, Budget::FUZZ);
    }
}

fn random_input(rng: &mut fastrand::Rng) -> Vec<u8> {
    let len = rng.usize(0..600);
    (0..len).map(|_| rng.u8(..)).collect()
}

/// A random sequence: operations decoded from random bytes, with a plain
/// 10 ms step of the first instance after every other one, so that the
/// sequences spend their time stepping between misuses.
fn random_sequence(rng: &mut fastrand::Rng, from_initialised: bool) -> Vec<Op> {
    let data = random_input(rng);
    let step = Op::DoStep {
        which: Which::First,
        current: Current::Tracked,
        step: StepSize::Default,
        no_set_prior: false,
    };
    let mut ops = if from_initialised {
        driver::initialised_prologue().to_vec()
    } else {
        Vec::new()
    };
    for op in driver::decode(&data, Budget::QUICK) {
        ops.push(op);
        if rng.bool() {
            ops.push(step.clone());
        }
    }
    ops
}

#[test]
fn three_thousand_seeded_random_call_sequences_keep_every_invariant() {
    let mut rng = fastrand::Rng::with_seed(0x5eed_ee15);
    let mut good_steps = 0;
    for i in 0..3000 {
        // Half of them start from an initialised instance.
        let ops = random_sequence(&mut rng, i % 2 == 0);
        match std::panic::catch_unwind(|| driver::run_ops(&ops, Budget::QUICK)) {
            Ok(n) => good_steps += n,
            Err(_) => panic!("sequence {i} broke an invariant: {ops:?}"),
        }
    }
    eprintln!("{good_steps} good steps in 3000 random sequences");
    assert!(good_steps > 3000, "only {good_steps} good steps");
}
