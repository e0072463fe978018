//! Gait laws 3 (polynomial envelope) and 4 (curvature at control points) through the
//! whole swimmer: each against the law it must reduce to, the filters' behaviour, and
//! the refusal of inputs that would make law 3 singular.
use eel_physics::dynamics::state;
use eel_physics::gait::{CONTROL_CURVATURE, ENVELOPE, N_FILTERS};
use eel_physics::params::CONTROL_POINTS;
use eel_physics::{GaitInputs, GaitLaw, ModelError, Params, Swimmer};
use std::f64::consts::TAU;

mod common;
use common::numbers;

fn params(law: GaitLaw) -> Params {
    let mut p = Params::default();
    p.gait.law = law;
    p
}

/// Runs two swimmers through the same schedule of (time, inputs of each) and checks
/// that every output agrees within `rel` of that output's largest magnitude over the run.
fn assert_same_outputs(
    mut a: Swimmer,
    mut b: Swimmer,
    schedule: &[(f64, GaitInputs, GaitInputs)],
    end: f64,
    rel: f64,
) {
    let mut rows = Vec::new();
    let mut t = 0.0;
    let mut next = 0;
    while t < end - 1e-12 {
        t += 0.05;
        while next < schedule.len() && schedule[next].0 <= t - 0.05 + 1e-12 {
            a.set_inputs(schedule[next].1).unwrap();
            b.set_inputs(schedule[next].2).unwrap();
            next += 1;
        }
        a.advance_to(t).unwrap();
        b.advance_to(t).unwrap();
        rows.push((numbers(a.outputs()), numbers(b.outputs())));
    }
    let columns = rows[0].0.len();
    for c in 0..columns {
        let scale = rows.iter().map(|(x, _)| x[c].1.abs()).fold(1e-12, f64::max);
        for (x, y) in &rows {
            let (name, u, v) = (&x[c].0, x[c].1, y[c].1);
            let time = x.iter().find(|(n, _)| n == "time").unwrap().1;
            assert!(
                (u - v).abs() <= rel * scale,
                "{name} at t = {time}: {u} vs {v} (scale {scale})"
            );
        }
    }
}

#[test]
fn law_four_with_eight_equal_curvatures_is_law_two_uniform_turn() {
    // The integrator's error norm runs over every state, so both runs must have the
    // same filters moving with the same values, or their step sizes (and so their
    // numbers, to within the tolerance) would differ: each run also sets, to the same
    // values, the inputs that its law ignores (law 2 the control points, law 4 K0).
    let turn = |k: f64, dive: f64| GaitInputs {
        amplitude: 0.0,
        curvature_amplitude: 0.0,
        turn_curvature: k,
        curvature: [k; CONTROL_POINTS],
        dive_curvature: dive,
        ..GaitInputs::default()
    };
    let points = |k: f64, dive: f64| GaitInputs {
        amplitude: 0.0,
        curvature_amplitude: k,
        turn_curvature: 0.0,
        curvature: [k; CONTROL_POINTS],
        dive_curvature: dive,
        ..GaitInputs::default()
    };
    // Bend, unbend the other way and dive: the body moves and turns.
    let schedule = [
        (0.0, turn(2.0, 0.0), points(2.0, 0.0)),
        (0.6, turn(-3.0, 0.5), points(-3.0, 0.5)),
        (1.2, turn(1.0, -0.5), points(1.0, -0.5)),
    ];
    let a = Swimmer::new(params(GaitLaw::CurvatureWave), schedule[0].1).unwrap();
    let b = Swimmer::new(params(GaitLaw::ControlPoints), schedule[0].2).unwrap();
    let mut probe = Swimmer::new(params(GaitLaw::ControlPoints), schedule[0].2).unwrap();
    probe.advance_to(0.6).unwrap();
    assert!(
        probe.outputs().heading.abs() > 1e-3,
        "the bending must move the swimmer for the comparison to mean something"
    );
    assert_same_outputs(a, b, &schedule, 2.0, 1e-12);
}

#[test]
fn law_three_with_a_constant_envelope_is_law_one_without_growth() {
    let law_one = GaitInputs {
        alpha: 0.0,
        pitch_amplitude: 0.02,
        pitch_phase: 0.4,
        ..GaitInputs::default()
    };
    // alpha is ignored by law 3; a different value proves it.
    let law_three = GaitInputs {
        alpha: 2.5,
        ..law_one
    };
    let later = |g: GaitInputs| GaitInputs {
        amplitude: 0.06,
        turn_curvature: 0.3,
        ..g
    };
    let schedule = [(1.0, later(law_one), later(law_three))];
    let a = Swimmer::new(params(GaitLaw::LateralDeflection), law_one).unwrap();
    let b = Swimmer::new(params(GaitLaw::PolynomialEnvelope), law_three).unwrap();
    assert_same_outputs(a, b, &schedule, 3.0, 1e-12);
}

/// Carling et al. 1998's linear envelope, (s + 0.03125) / 1.03125, on the default body.
fn carling() -> GaitInputs {
    GaitInputs {
        amplitude: 0.125,
        wavelength: 1.0,
        frequency: 1.0,
        envelope_c0: 0.03125,
        envelope_c1: 1.0,
        envelope_c2: 0.0,
        ..GaitInputs::default()
    }
}

#[test]
fn law_three_swims_forward_with_a_linear_envelope() {
    let mut s = Swimmer::new(params(GaitLaw::PolynomialEnvelope), carling()).unwrap();
    s.advance_to(8.0).unwrap();
    let o = s.outputs();
    // A travelling wave at 1 m/s: forward, slower than the wave.
    assert!(
        o.head_x > 1.0 && o.cycle_mean_speed > 0.2 && o.cycle_mean_speed < 1.0,
        "{o:?}"
    );
}

#[test]
fn law_four_swims_forward_with_a_sampled_travelling_wave() {
    // c_i = K0 sin(k X_i - 2 pi f t), held for 0.01 s steps: what a CPG drives.
    let (k0, k, f) = (6.0, TAU, 1.0);
    let wave = |t: f64| GaitInputs {
        amplitude: 0.0,
        frequency: f,
        curvature: std::array::from_fn(|i| k0 * (k * i as f64 / 7.0 - TAU * f * t).sin()),
        ..GaitInputs::default()
    };
    let mut s = Swimmer::new(params(GaitLaw::ControlPoints), wave(0.0)).unwrap();
    for step in 1..=800 {
        let t = step as f64 * 0.01;
        s.advance_to(t).unwrap();
        s.set_inputs(wave(t)).unwrap();
        let rates = &s.state()[state::FILTER_RATE..state::ENERGY_FLUID];
        assert!(rates.iter().all(|r| r.is_finite()));
    }
    let o = s.outputs();
    assert!(o.head_x > 0.5 && o.cycle_mean_speed > 0.1, "{o:?}");
}

#[test]
fn the_filtered_envelope_sum_stays_positive_through_a_change() {
    let mut s = Swimmer::new(params(GaitLaw::PolynomialEnvelope), carling()).unwrap();
    s.advance_to(1.0).unwrap();
    // From sum 1.03125 to sum 0.01, with large coefficients of both signs.
    let sharp = GaitInputs {
        envelope_c0: 2.0,
        envelope_c1: -4.99,
        envelope_c2: 3.0,
        ..carling()
    };
    s.set_inputs(sharp).unwrap();
    let mut smallest = f64::INFINITY;
    for step in 1..=100 {
        s.advance_to(1.0 + 0.01 * step as f64).unwrap();
        let e = &s.state()[state::FILTER + ENVELOPE..state::FILTER + ENVELOPE + 3];
        smallest = smallest.min(e.iter().sum());
        let rates = &s.state()[state::FILTER_RATE + ENVELOPE..state::FILTER_RATE + ENVELOPE + 3];
        assert!(rates.iter().all(|r| r.is_finite()));
    }
    // A positively weighted average of 1.03125 and 0.01 (round-off aside).
    assert!((0.01 - 1e-9..0.02).contains(&smallest), "{smallest}");
    assert!(s.outputs().power_actuation.is_finite());
}

#[test]
fn a_singular_or_sign_changing_envelope_is_refused_with_the_names_and_values() {
    let mut s = Swimmer::new(params(GaitLaw::PolynomialEnvelope), carling()).unwrap();
    s.advance_to(0.5).unwrap();
    let before = (*s.outputs(), *s.inputs(), *s.state());
    for (e0, e1, e2) in [
        (0.0, 0.0, 0.0),
        (1.0, -1.0, 0.0),
        (-1.0, 0.0, 0.0),
        (1.0, -1.0005, 0.0),
    ] {
        let bad = GaitInputs {
            envelope_c0: e0,
            envelope_c1: e1,
            envelope_c2: e2,
            ..carling()
        };
        let err = s.set_inputs(bad).unwrap_err();
        assert!(matches!(err, ModelError::InvalidLawInputs(_)), "{err}");
        let text = err.to_string();
        for (name, v) in [("c0", e0), ("c1", e1), ("c2", e2)] {
            assert!(
                text.contains(&format!("gait.envelope_{name} = {v}")),
                "{text}"
            );
        }
        assert!(Swimmer::new(params(GaitLaw::PolynomialEnvelope), bad).is_err());
    }
    let nan_point = GaitInputs {
        curvature: [0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0],
        ..carling()
    };
    let text = s.set_inputs(nan_point).unwrap_err().to_string();
    assert!(
        text.contains("gait.curvature[3]") && text.contains("NaN"),
        "{text}"
    );
    assert_eq!((*s.outputs(), *s.inputs(), *s.state()), before);
}

#[test]
fn the_new_filters_start_where_the_spec_says() {
    let inputs = GaitInputs {
        curvature: [1.0; CONTROL_POINTS],
        ..carling()
    };
    let s = Swimmer::new(params(GaitLaw::ControlPoints), inputs).unwrap();
    let y = s.state();
    assert_eq!(state::LEN, 67);
    assert_eq!(N_FILTERS, 24);
    // The envelope starts at its inputs, the control points at 0 (the body starts straight).
    assert_eq!(&y[state::FILTER + ENVELOPE..][..3], &[0.03125, 1.0, 0.0]);
    assert!(
        y[state::FILTER + CONTROL_CURVATURE..][..CONTROL_POINTS]
            .iter()
            .all(|&c| c == 0.0)
    );
}
