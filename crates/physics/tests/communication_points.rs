//! `solver.step_past_communication_points` (docs/model.md, "Communication points"):
//! with it, the integrator's steps go past the communication points while the
//! inputs hold, so the results do not depend on the communication grid; a change of
//! inputs still takes effect at the point where it is made. Off (the default),
//! every step ends on a communication point.
use eel_physics::{GaitInputs, Outputs, Params, Swimmer};

mod common;
use common::numbers;

fn helix() -> GaitInputs {
    GaitInputs {
        pitch_amplitude: 0.08,
        pitch_phase: std::f64::consts::FRAC_PI_2,
        ..GaitInputs::default()
    }
}

fn params(step_past: bool) -> Params {
    let mut p = Params::default();
    p.solver.step_past_communication_points = step_past;
    p
}

/// Every number an `Outputs` holds, by field name, as bits.
fn bits(o: &Outputs) -> Vec<(String, u64)> {
    numbers(o)
        .into_iter()
        .map(|(n, v)| (n, v.to_bits()))
        .collect()
}

/// The swimmer after advancing to `end` in steps of `step`.
fn run(p: &Params, step: f64, end: f64) -> Swimmer {
    let mut s = Swimmer::new(p.clone(), helix()).unwrap();
    let steps = (end / step).round() as usize;
    for k in 1..=steps {
        s.advance_to(k as f64 * step).unwrap();
    }
    s
}

#[test]
fn stepping_past_the_points_gives_the_same_bits_on_any_communication_grid() {
    let end = 4.0;
    let one_call = run(&params(true), end, end);
    assert!(
        one_call.outputs().cycle_count >= 3,
        "the runs must close cycles for the cycle outputs to be compared"
    );
    for step in [0.01, 0.25] {
        let grid = run(&params(true), step, end);
        assert_eq!(bits(grid.outputs()), bits(one_call.outputs()), "{step} s");
        assert_eq!(
            grid.integrator().accepted_steps,
            one_call.integrator().accepted_steps
        );
    }
    // Steps cut at every point: more of them, and other numbers.
    let cut = run(&params(false), 0.01, end);
    assert!(cut.integrator().accepted_steps > 2 * one_call.integrator().accepted_steps);
    assert_ne!(bits(cut.outputs()), bits(one_call.outputs()));
}

#[test]
fn the_interpolated_points_meet_the_tolerance_of_one_long_step() {
    // Against a run at rel_tol 1e-12, over 10 s in 10 ms steps: stepping past the
    // points has the error of one long run, cutting the steps there is more
    // accurate than the tolerance asks (and slower).
    let mut tight = Params::default();
    tight.solver.rel_tol = 1e-12;
    tight.solver.abs_tol = 1e-14;
    let mut reference = Swimmer::new(tight, helix()).unwrap();
    let (mut past, mut cut) = (
        Swimmer::new(params(true), helix()).unwrap(),
        Swimmer::new(params(false), helix()).unwrap(),
    );
    let distance = |a: &Outputs, b: &Outputs| {
        let d = [
            a.head_x - b.head_x,
            a.head_y - b.head_y,
            a.head_z - b.head_z,
        ];
        d.iter().map(|c| c * c).sum::<f64>().sqrt()
    };
    let (mut worst_past, mut worst_cut): (f64, f64) = (0.0, 0.0);
    for k in 1..=1000 {
        let t = k as f64 * 0.01;
        for s in [&mut reference, &mut past, &mut cut] {
            s.advance_to(t).unwrap();
        }
        worst_past = worst_past.max(distance(past.outputs(), reference.outputs()));
        worst_cut = worst_cut.max(distance(cut.outputs(), reference.outputs()));
    }
    // Measured: 8.5e-6 m and 2.7e-7 m.
    assert!(worst_past < 2e-5, "stepping past: {worst_past:e} m");
    assert!(
        worst_cut < worst_past,
        "{worst_cut:e} m against {worst_past:e} m"
    );
}

#[test]
fn a_snapshot_inside_a_step_resumes_bit_identically() {
    let mut s = run(&params(true), 0.01, 1.0);
    let snapshot = s.snapshot();
    assert!(
        snapshot.pending.is_some(),
        "1 s is inside a step of the helix"
    );
    let json = serde_json::to_string(&snapshot).unwrap();
    let mut resumed = Swimmer::from_snapshot(&serde_json::from_str(&json).unwrap()).unwrap();
    for k in 1..=100 {
        let t = 1.0 + k as f64 * 0.01;
        s.advance_to(t).unwrap();
        resumed.advance_to(t).unwrap();
        assert_eq!(bits(resumed.outputs()), bits(s.outputs()), "t = {t}");
    }
    // A step that does not hold the snapshot's time is refused.
    let mut broken = snapshot.clone();
    broken.time += 1.0;
    assert!(Swimmer::from_snapshot(&broken).is_err());
}

#[test]
fn new_inputs_take_effect_at_the_point_where_they_are_set() {
    let turn = GaitInputs {
        turn_curvature: 3.0,
        ..helix()
    };
    let (mut past, mut cut, mut unchanged) = (
        Swimmer::new(params(true), helix()).unwrap(),
        Swimmer::new(params(false), helix()).unwrap(),
        Swimmer::new(params(true), helix()).unwrap(),
    );
    let yaw = |s: &Swimmer| s.outputs().yaw_rate;
    let (mut before, mut after, mut effect): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for k in 1..=120 {
        let t = k as f64 * 0.01;
        if k == 101 {
            past.set_inputs(turn).unwrap();
            cut.set_inputs(turn).unwrap();
        }
        for s in [&mut past, &mut cut, &mut unchanged] {
            s.advance_to(t).unwrap();
        }
        let gap = (yaw(&past) - yaw(&cut)).abs();
        if k <= 100 {
            before = before.max(gap);
        } else {
            after = after.max(gap);
            effect = effect.max((yaw(&unchanged) - yaw(&cut)).abs());
        }
    }
    // The two runs take the new inputs from the same point, and agree to the
    // integration error (measured: 4.9e-6 rad/s before it, 2.1e-5 after, as the yaw
    // rate grows to 3 rad/s); going on with the old inputs in a step past the point
    // would differ by the inputs' effect over that step, of the order of 3 rad/s.
    assert!(before < 2e-5, "{before:e} rad/s");
    assert!(after < 1e-4, "{after:e} rad/s");
    assert!(effect > 1e4 * after, "{effect:e} against {after:e} rad/s");
}
