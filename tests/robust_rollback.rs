//! Rollback under a retrying master: at seeded random
//! communication points the master stores the FMU state, steps, restores it
//! and steps again, with the same step size (results must be bit-identical to
//! the straight run) or with two half steps (results within integrator
//! tolerance of it).
mod robust_common;

use robust_common::capi::{Fmu, OK};

const STEPS: usize = 2000;
const H: f64 = 0.01;

/// Inputs changed along the way, as a master in a control loop would.
fn input_at(k: usize) -> Option<(&'static str, f64)> {
    match k {
        500 => Some(("gait.turn_curvature", 0.4)),
        900 => Some(("gait.frequency", 1.6)),
        1400 => Some(("gait.turn_curvature", -0.2)),
        _ => None,
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Retry {
    Never,
    SameStep,
    HalfSteps,
}

/// 20 s of 10 ms steps; at each step with probability 0.1 (seeded) the step
/// is tried, rolled back and redone as `retry` says. Returns every Real output
/// and the number of rollbacks.
fn run(retry: Retry, seed: u64) -> (Vec<f64>, usize) {
    let mut rng = fastrand::Rng::with_seed(seed);
    let mut fmu = Fmu::initialised(&[]);
    let mut state = std::ptr::null_mut();
    let mut rollbacks = 0;
    for k in 0..STEPS {
        if let Some((name, value)) = input_at(k) {
            assert_eq!(fmu.set(name, value), OK);
        }
        if retry != Retry::Never && rng.f64() < 0.1 {
            state = fmu.get_state(state);
            assert_eq!(fmu.step(H), OK);
            fmu.set_state(state);
            rollbacks += 1;
            if retry == Retry::HalfSteps {
                assert_eq!(fmu.step(H / 2.0), OK);
                assert_eq!(fmu.step(H / 2.0), OK);
                continue;
            }
        }
        assert_eq!(fmu.step(H), OK);
    }
    if !state.is_null() {
        fmu.free_state(state);
    }
    assert!((fmu.time - STEPS as f64 * H).abs() < 1e-9);
    (fmu.outputs(), rollbacks)
}

#[test]
fn rolling_back_and_redoing_a_step_with_the_same_size_is_bit_identical() {
    let (straight, _) = run(Retry::Never, 0);
    for seed in [1, 2, 3] {
        let (retried, rollbacks) = run(Retry::SameStep, seed);
        assert!(rollbacks > 100, "{rollbacks} rollbacks");
        let same = straight
            .iter()
            .zip(&retried)
            .all(|(a, b)| a.to_bits() == b.to_bits());
        assert!(
            same,
            "seed {seed}: outputs differ after {rollbacks} rollbacks"
        );
    }
}

/// The bound for redoing with two half steps: both runs solve the same ODE
/// to rel_tol 1e-6, so after 20 s the nose position agrees to 1e-5 of the
/// distance swum and the speed to 1e-5 m/s (measured differences are
/// printed).
#[test]
fn rolling_back_and_redoing_in_two_half_steps_stays_within_integrator_tolerance() {
    let (straight, _) = run(Retry::Never, 0);
    let (halves, rollbacks) = run(Retry::HalfSteps, 7);
    assert!(rollbacks > 100);
    let vr = |name: &str| {
        robust_common::capi::real_outputs()
            .iter()
            .position(|&v| v == robust_common::capi::vr(name))
            .unwrap()
    };
    let distance = straight[vr("head.x")].hypot(straight[vr("head.y")]);
    let dx = (straight[vr("head.x")] - halves[vr("head.x")])
        .hypot(straight[vr("head.y")] - halves[vr("head.y")]);
    let du = (straight[vr("head.forward_speed")] - halves[vr("head.forward_speed")]).abs();
    let dpsi = (straight[vr("head.heading")] - halves[vr("head.heading")]).abs();
    eprintln!(
        "{rollbacks} rollbacks: |dr| = {dx:.3e} m of {distance:.3} m, |du| = {du:.3e} m/s, |dpsi| = {dpsi:.3e} rad"
    );
    assert!(dx < 1e-5 * distance, "position differs by {dx} m");
    assert!(du < 1e-5, "speed differs by {du} m/s");
    assert!(dpsi < 1e-5, "heading differs by {dpsi} rad");
    assert!(
        straight != halves,
        "the half steps must actually take another path"
    );
}
