//! Numerical extremes: inputs at and beyond their bounds,
//! abrupt input steps, tiny and huge communication steps, an hour of
//! swimming. The model either computes finite, physically sane results (the
//! energy balance P_act = dKE/dt + P_f, exact to round-off in this
//! discretisation, docs/model.md) or the FMU answers fmi2Discard with a clear
//! message and its last good state intact. The envelope is docs/limits.md.
mod robust_common;

use eelswimmer::model::Swimmer;
use eelswimmer::{GaitInputs, GaitLaw, Params};
use robust_common::capi::{DISCARD, ERROR, Fmu, OK, WARNING};
use std::f64::consts::PI;

/// Largest |P_act - dKE/dt - P_f| relative to max |P_act| at 10 ms points.
struct Run {
    balance: f64,
    finite: bool,
    outside_envelope: bool,
    /// Largest indicators seen: turn per cell, fold, coil, cycle speed in L/s.
    worst: [f64; 4],
    error: Option<String>,
    swimmer: Swimmer,
}

fn swim(params: Params, inputs: GaitInputs, dt: f64, duration: f64) -> Run {
    swim_with(params, inputs, dt, duration, |_, g| g)
}

/// Swims with 10 ms communication points; `schedule(k, inputs)` gives the
/// inputs held over step k.
fn swim_with(
    params: Params,
    inputs: GaitInputs,
    dt: f64,
    duration: f64,
    schedule: impl Fn(usize, GaitInputs) -> GaitInputs,
) -> Run {
    let mut s = Swimmer::new(params, inputs).expect("valid");
    let (mut worst, mut scale) = (0.0f64, 0.0f64);
    let mut finite = true;
    let mut outside = false;
    let mut indicators = [0.0f64; 4];
    let mut error = None;
    let steps = (duration / dt).round() as usize;
    for k in 0..steps {
        s.set_inputs(schedule(k, inputs)).expect("valid inputs");
        if let Err(e) = s.advance_by(dt) {
            error = Some(e.to_string());
            break;
        }
        let o = s.outputs();
        let d = s.diagnostics();
        worst =
            worst.max((d.internal_power - d.evaluation.kinetic_energy_rate - o.power_fluid).abs());
        scale = scale.max(o.power_actuation.abs());
        finite &= [
            o.head_x,
            o.head_y,
            o.heading,
            o.forward_speed,
            o.power_fluid,
            o.power_actuation,
        ]
        .iter()
        .all(|v| v.is_finite());
        let e = s.envelope();
        outside |= !e.violations().is_empty();
        for (w, v) in
            indicators
                .iter_mut()
                .zip([e.max_turn_per_cell, e.fold, e.coil, e.speed_body_lengths])
        {
            *w = w.max(v);
        }
    }
    Run {
        balance: worst / scale.max(1e-300),
        finite,
        outside_envelope: outside,
        worst: indicators,
        error,
        swimmer: s,
    }
}

fn with(f: impl Fn(&mut GaitInputs)) -> GaitInputs {
    let mut g = GaitInputs::default();
    f(&mut g);
    g
}

#[test]
fn gaits_at_the_bounds_of_every_input_stay_finite_with_the_energy_balance_at_round_off() {
    let d = Params::default();
    let law2 = {
        let mut p = Params::default();
        p.gait.law = GaitLaw::CurvatureWave;
        p
    };
    // (case, whether it leaves the envelope of docs/limits.md, params, inputs)
    let cases: Vec<(&str, bool, Params, GaitInputs)> = vec![
        ("A = 0.5", false, d.clone(), with(|g| g.amplitude = 0.5)),
        ("A = -0.5", false, d.clone(), with(|g| g.amplitude = -0.5)),
        (
            "K_turn = 20",
            true,
            d.clone(),
            with(|g| g.turn_curvature = 20.0),
        ),
        (
            "K_turn = -20",
            true,
            d.clone(),
            with(|g| g.turn_curvature = -20.0),
        ),
        (
            "K_turn = 2 pi / L",
            true,
            d.clone(),
            with(|g| g.turn_curvature = 2.0 * PI),
        ),
        ("f = 10", true, d.clone(), with(|g| g.frequency = 10.0)),
        ("f = -10", true, d.clone(), with(|g| g.frequency = -10.0)),
        ("f = 1e-6", false, d.clone(), with(|g| g.frequency = 1e-6)),
        ("f = 0", false, d.clone(), with(|g| g.frequency = 0.0)),
        (
            "lambda = 100",
            false,
            d.clone(),
            with(|g| g.wavelength = 100.0),
        ),
        ("alpha = 10", false, d.clone(), with(|g| g.alpha = 10.0)),
        (
            "law 2, K0 = 50",
            true,
            law2.clone(),
            with(|g| {
                g.amplitude = 0.0;
                g.curvature_amplitude = 50.0
            }),
        ),
    ];
    for (name, outside, params, inputs) in cases {
        let run = swim(params, inputs, 0.01, 5.0);
        eprintln!(
            "{name}: balance {:.1e}, u = {:.3} m/s, outside envelope: {}, max |kappa| h {:.3}, fold {:.3}, coil {:.2} rad, cycle speed {:.2} L/s, error: {:?}",
            run.balance,
            run.swimmer.outputs().forward_speed,
            run.outside_envelope,
            run.worst[0],
            run.worst[1],
            run.worst[2],
            run.worst[3],
            run.error
        );
        assert!(run.error.is_none(), "{name}: {:?}", run.error);
        assert!(run.finite, "{name}: non-finite output");
        assert!(
            run.balance < 1e-10,
            "{name}: energy balance {:.1e}",
            run.balance
        );
        assert_eq!(run.outside_envelope, outside, "{name}: envelope");
    }
}

#[test]
fn abrupt_input_steps_at_every_communication_point_keep_the_balance_and_stay_finite() {
    // Every 10 ms the inputs jump between the two ends of a wide range.
    let schedule = |k: usize, g: GaitInputs| {
        let hi = k.is_multiple_of(2);
        GaitInputs {
            amplitude: if hi { 0.3 } else { -0.3 },
            frequency: if hi { 10.0 } else { -10.0 },
            turn_curvature: if k.is_multiple_of(3) { 6.0 } else { -6.0 },
            wavelength: if hi { 0.5 } else { 2.0 },
            alpha: if hi { 5.0 } else { -2.0 },
            ..g
        }
    };
    let run = swim_with(
        Params::default(),
        GaitInputs::default(),
        0.01,
        5.0,
        schedule,
    );
    eprintln!("abrupt: balance {:.1e}, error {:?}", run.balance, run.error);
    assert!(run.error.is_none(), "{:?}", run.error);
    assert!(run.finite);
    assert!(run.balance < 1e-10, "energy balance {:.1e}", run.balance);
}

/// Runs the default gait through the C API with communication step `h` until `t_end`.
fn fmu_run(h: f64, t_end: f64) -> Fmu {
    let mut fmu = Fmu::initialised(&[]);
    let n = (t_end / h).round() as usize;
    for _ in 0..n {
        assert_eq!(fmu.step(h), OK, "{:?}", fmu.records());
    }
    fmu
}

#[test]
fn tiny_communication_steps_of_a_nanosecond_are_exact_continuations() {
    // 1000 steps of 1e-9 s, then the default 10 ms steps: the tiny steps must
    // neither fail nor disturb the run (the integrator is told every point).
    let mut tiny = Fmu::initialised(&[]);
    for _ in 0..1000 {
        assert_eq!(tiny.step(1e-9), OK, "{:?}", tiny.records());
        assert!(tiny.outputs().iter().all(|v| v.is_finite()));
    }
    assert!((tiny.time - 1e-6).abs() < 1e-15, "t = {}", tiny.time);
    let mut reference = Fmu::initialised(&[]);
    assert_eq!(reference.step(1e-6), OK);
    for _ in 0..100 {
        assert_eq!(tiny.step(0.01), OK);
        assert_eq!(reference.step(0.01), OK);
    }
    let (a, b) = (tiny.real("head.x"), reference.real("head.x"));
    eprintln!("head.x after 1 s: {a} (1000 x 1e-9 s first) vs {b}");
    assert!((a - b).abs() < 1e-8, "{a} vs {b}");
}

#[test]
fn a_hundred_second_communication_step_matches_ten_millisecond_steps() {
    let mut big = Fmu::initialised(&[]);
    assert_eq!(big.step(100.0), OK, "{:?}", big.records());
    let small = fmu_run(0.01, 100.0);
    let (a, b) = (big.outputs(), small.outputs());
    assert!(a.iter().all(|v| v.is_finite()));
    let (xa, xb) = (big.real("head.x"), small.real("head.x"));
    let (ua, ub) = (big.real("cycle.mean_speed"), small.real("cycle.mean_speed"));
    eprintln!("after 100 s: head.x {xa} vs {xb}, cycle speed {ua} vs {ub}");
    // Same ODE, different internal step sequences: integrator tolerance.
    assert!((xa - xb).abs() < 1e-3 * xb.abs(), "head.x {xa} vs {xb}");
    assert!((ua - ub).abs() < 1e-4 * ub.abs(), "speed {ua} vs {ub}");
    drop(b);
}

#[test]
fn one_hour_of_swimming_in_ten_second_steps_has_no_drift() {
    let mut s = Swimmer::paper_initial();
    let mut speeds = Vec::new();
    let mut headings = Vec::new();
    let (mut worst, mut scale) = (0.0f64, 0.0f64);
    let ke0 = s.diagnostics().kinetic_energy;
    for _ in 0..360 {
        s.advance_by(10.0).expect("an hour of the default gait");
        let o = s.outputs();
        let d = s.diagnostics();
        worst =
            worst.max((d.internal_power - d.evaluation.kinetic_energy_rate - o.power_fluid).abs());
        scale = scale.max(o.power_actuation.abs());
        speeds.push(o.cycle_mean_speed);
        headings.push(o.heading);
        assert!(o.head_x.is_finite() && o.heading.is_finite());
    }
    let o = s.outputs();
    // Integrated balance: E_act - E_f = KE(t) - KE(0), to integrator accuracy.
    let residual = o.energy_actuation - o.energy_fluid - (s.diagnostics().kinetic_energy - ke0);
    let spread = speeds[6..]
        .iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    eprintln!(
        "1 h: balance {:.1e}, integrated residual {residual:.3e} J of {:.3e} J, cycle speed {:.6}..{:.6} m/s, heading {}",
        worst / scale,
        o.energy_actuation,
        spread.0,
        spread.1,
        o.heading
    );
    assert!(worst / scale < 1e-10);
    assert!(
        residual.abs() < 1e-6 * o.energy_actuation.abs(),
        "residual {residual}"
    );
    // Steady swimming: the cycle speed after the first minute does not drift.
    assert!(spread.1 - spread.0 < 1e-4 * spread.1, "speed {spread:?}");
    // Straight: after the start-up transient the heading stays put.
    let drift = o.heading - headings[5];
    eprintln!("heading at 60 s {}, at 3600 s {}", headings[5], o.heading);
    assert!(drift.abs() < 5e-3, "heading drift {drift} rad");
}

#[test]
fn out_of_range_inputs_are_refused_by_name_and_change_nothing() {
    let fmu = Fmu::initialised(&[]);
    for (name, bad) in [
        ("gait.amplitude", 0.5000001),
        ("gait.amplitude", f64::NAN),
        ("gait.curvature_amplitude", -50.5),
        ("gait.alpha", 10.5),
        ("gait.wavelength", 0.0099),
        ("gait.frequency", 10.01),
        ("gait.frequency", f64::INFINITY),
        ("gait.turn_curvature", -20.1),
    ] {
        let before = fmu.real(name);
        fmu.clear_log();
        assert_eq!(fmu.set(name, bad), ERROR, "{name} = {bad}");
        let message = fmu.records_of("logStatusError");
        assert!(
            message
                .iter()
                .any(|r| r.text.contains(name) && r.text.contains(&bad.to_string())),
            "{name} = {bad}: {message:?}"
        );
        assert_eq!(fmu.real(name).to_bits(), before.to_bits(), "{name} changed");
    }
}

/// The two hopeless cases measured by the lead (docs/limits.md): one cell
/// per wavelength, and law 1 with alpha = -10 (an envelope e^10 times larger
/// at the nose). Both must end in fmi2Discard within the first simulated
/// second, say why, keep a finite last good state, and recover by rollback.
#[test]
fn unresolved_gaits_fail_fast_with_fmi2_discard_and_keep_the_last_good_state() {
    for (name, value) in [("gait.wavelength", 0.01), ("gait.alpha", -10.0)] {
        let mut fmu = Fmu::initialised(&[]);
        for _ in 0..50 {
            assert_eq!(fmu.step(0.01), OK);
        }
        let good = fmu.get_state(std::ptr::null_mut());
        let at_good = fmu.outputs();
        let t_good = fmu.time;
        assert!(matches!(fmu.set(name, value), OK), "{name}");
        let mut status = OK;
        let mut steps = 0;
        while matches!(status, OK | WARNING) && steps < 100 {
            status = fmu.step(0.01);
            steps += 1;
        }
        assert_eq!(status, DISCARD, "{name} = {value}: {steps} steps");
        let discard = fmu.records_of("logStatusDiscard");
        eprintln!(
            "{name} = {value}: discard after {steps} steps: {:?}",
            discard.last().map(|r| &r.text)
        );
        assert!(
            discard.iter().any(|r| r.text.contains("work budget")),
            "{discard:?}"
        );
        // The last good state: finite, at the time reported.
        assert!(fmu.outputs().iter().all(|v| v.is_finite()));
        assert!(fmu.time > t_good && fmu.time < t_good + 1.0);
        // Rollback to the state before the bad input, default gait again.
        fmu.set_state(good);
        assert_eq!(fmu.time, t_good);
        let restored = fmu.outputs();
        assert!(
            restored
                .iter()
                .zip(&at_good)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
        assert_eq!(fmu.step(0.01), OK);
        fmu.free_state(good);
    }
}

#[test]
fn leaving_the_envelope_warns_once_and_again_only_after_reentering() {
    let mut fmu = Fmu::initialised(&[]);
    let warnings = |fmu: &Fmu| fmu.records_of("logStatusWarning");
    for _ in 0..100 {
        assert_eq!(
            fmu.step(0.01),
            OK,
            "the default gait is inside the envelope"
        );
    }
    assert!(warnings(&fmu).is_empty());
    // 5 cells per wavelength: outside from the first step.
    assert_eq!(fmu.set("gait.wavelength", 0.05), OK);
    assert_eq!(fmu.step(0.01), WARNING);
    let first = warnings(&fmu);
    assert_eq!(first.len(), 1, "{first:?}");
    assert!(
        first[0].text.contains("cells per wavelength"),
        "{}",
        first[0].text
    );
    assert_eq!(first[0].status, WARNING as i32);
    for _ in 0..20 {
        assert!(
            matches!(fmu.step(0.01), OK),
            "no second warning while outside"
        );
    }
    assert_eq!(warnings(&fmu).len(), 1);
    // Back inside, then out again: one more warning.
    assert_eq!(fmu.set("gait.wavelength", 1.0), OK);
    for _ in 0..300 {
        assert_eq!(fmu.step(0.01), OK, "{:?}", warnings(&fmu));
    }
    assert_eq!(fmu.set("gait.wavelength", 0.05), OK);
    assert_eq!(fmu.step(0.01), WARNING);
    assert_eq!(warnings(&fmu).len(), 2);
}
