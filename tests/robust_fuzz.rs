//! Every CI run fuzzes a little: the committed fuzz corpus is replayed through
//! the same decoder and invariants as the fuzz target (no fuzzer needed), and a
//! few thousand seeded random call sequences are run, in co-simulation and in
//! model exchange with arbitrary state vectors.
mod robust_common;

use arbitrary::{Arbitrary, Unstructured};
use robust_common::driver::{self, Budget, Current, Edit, MeCall, Op, Step, StepSize, Which};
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
    // refusals (the edge-minimised corpus of the campaign makes 86 good steps;
    // read with its inputs whose first byte is 3 modulo 4 as model-exchange
    // ones, 96 with their Euler steps).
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

/// Up to a few arbitrary changes to a state vector.
fn random_edits(rng: &mut fastrand::Rng) -> Vec<Edit> {
    let bytes: Vec<u8> = (0..rng.usize(4..40)).map(|_| rng.u8(..)).collect();
    Vec::<Edit>::arbitrary(&mut Unstructured::new(&bytes)).unwrap_or_default()
}

/// A random model-exchange sequence from continuous-time mode: the decoded
/// operations with, after most of them, a 10 ms Euler step of the first
/// instance or an arbitrary change to its state vector (by vector or through
/// the state variables).
fn random_exchange_sequence(rng: &mut fastrand::Rng) -> Vec<Step> {
    let data = random_input(rng);
    let me = |call| Step::Exchange {
        which: Which::First,
        call,
    };
    let mut ops = driver::model_exchange_prologue().to_vec();
    for op in driver::decode_steps(&data, Budget::QUICK) {
        ops.push(op);
        match rng.u8(0..4) {
            0 => ops.push(me(MeCall::SetStates(random_edits(rng)))),
            1 => ops.push(me(MeCall::SetStateVariables(random_edits(rng)))),
            2 => ops.push(me(MeCall::EulerStep(StepSize::Default))),
            _ => {}
        }
    }
    ops
}

#[test]
fn a_thousand_seeded_model_exchange_sequences_with_arbitrary_states_keep_every_invariant() {
    let mut rng = fastrand::Rng::with_seed(0x005e_ed3e);
    let mut good_steps = 0;
    for i in 0..1000 {
        let ops = random_exchange_sequence(&mut rng);
        match std::panic::catch_unwind(|| driver::run_steps(&ops, Budget::QUICK)) {
            Ok(n) => good_steps += n,
            Err(_) => panic!("sequence {i} broke an invariant: {ops:?}"),
        }
    }
    let sets = driver::state_sets();
    eprintln!("{good_steps} good Euler steps, state vectors {sets:?}");
    // The sequences reach both sides of the setters and the solver's loop.
    assert!(sets.accepted > 1000 && sets.refused > 300, "{sets:?}");
    assert!(good_steps > 1000, "only {good_steps} good steps");
}
