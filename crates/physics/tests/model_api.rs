//! The model's public API: validation, determinism (a recorded trace, a second
//! communication grid), exact landing on requested times.
use eel_physics::{GaitInputs, ModelError, Outputs, Params, Swimmer};

/// m and rad: agreement of the 0.01 s and 0.5 s communication grids at 0.5 s
/// intervals (measured at most 5.6e-7, at 3 s; rel_tol is 1e-6 on a 1 m body).
const POSITION_TOLERANCE: f64 = 5e-6;

#[test]
fn bad_parameters_are_refused_with_their_name_and_value() {
    let mut p = Params::default();
    p.body.tail_half_height = -0.04;
    let err = Swimmer::new(p, GaitInputs::default()).unwrap_err();
    assert!(
        matches!(err, ModelError::InvalidParameter { name: "body.tail_half_height", value, .. } if value == -0.04)
    );
    assert!(
        err.to_string().contains("body.tail_half_height = -0.04"),
        "{err}"
    );
    let err = Swimmer::new(
        Params::default(),
        GaitInputs {
            frequency: f64::NAN,
            ..GaitInputs::default()
        },
    )
    .unwrap_err();
    assert!(err.to_string().contains("gait.frequency"), "{err}");
}

#[test]
fn rejected_inputs_change_nothing() {
    let mut s = Swimmer::paper_initial();
    s.advance_to(1.0).unwrap();
    let before = (*s.outputs(), *s.inputs());
    let bad = GaitInputs {
        wavelength: -1.0,
        ..GaitInputs::default()
    };
    assert!(s.set_inputs(bad).is_err());
    assert!(s.advance_to(f64::INFINITY).is_err());
    assert!(matches!(
        s.advance_to(0.5),
        Err(ModelError::TimeGoesBackwards { .. })
    ));
    assert_eq!((*s.outputs(), *s.inputs()), before);
}

/// The schedule of the determinism tests: 3 s, the gait changed at 1.5 s.
const TRACE_END: f64 = 3.0;
const TRACE_CHANGE: f64 = 1.5;

fn changed_gait() -> GaitInputs {
    GaitInputs {
        turn_curvature: 0.4,
        frequency: 1.0,
        ..GaitInputs::default()
    }
}

/// Steps of `h` to `TRACE_END` (the gait changed at `TRACE_CHANGE`, a grid point),
/// checking that every step lands exactly on k h; the outputs every `every` steps.
fn trace(h: f64, every: usize) -> Vec<Outputs> {
    let steps = (TRACE_END / h).round() as usize;
    let change = (TRACE_CHANGE / h).round() as usize;
    let mut s = Swimmer::paper_initial();
    let mut trace = Vec::new();
    for k in 1..=steps {
        if k == change + 1 {
            s.set_inputs(changed_gait()).unwrap();
        }
        let t = k as f64 * h;
        s.advance_to(t).unwrap();
        assert_eq!(s.time(), t);
        if k % every == 0 {
            trace.push(*s.outputs());
        }
    }
    trace
}

/// The recorded trace: the outputs every 0.5 s of `trace(0.01, 50)`, one JSON object a
/// line (serde_json's shortest round-trip floats, so equal text is equal bits).
/// Rewrite it after a deliberate change of the model's numbers with
/// `EEL_RECORD_TRACE=1 cargo test --release -p eel-physics --test model_api`
/// (the test then fails once, saying so), and commit the diff.
const TRACE_FIXTURE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/trace.jsonl");

#[test]
fn outputs_are_bit_identical_to_the_recorded_trace() {
    let lines: Vec<String> = trace(0.01, 50)
        .iter()
        .map(|o| serde_json::to_string(o).unwrap())
        .collect();
    assert_eq!(lines.len(), 6);
    if std::env::var_os("EEL_RECORD_TRACE").is_some() {
        std::fs::write(TRACE_FIXTURE, lines.join("\n") + "\n").unwrap();
        panic!("rewrote {TRACE_FIXTURE}: review and commit it, then run without EEL_RECORD_TRACE");
    }
    let recorded = std::fs::read_to_string(TRACE_FIXTURE).unwrap();
    let recorded: Vec<&str> = recorded.lines().collect();
    assert_eq!(recorded.len(), lines.len(), "{TRACE_FIXTURE}");
    for (i, (now, then)) in lines.iter().zip(&recorded).enumerate() {
        assert_eq!(
            now,
            then,
            "point {i} (t = {} s) differs from {TRACE_FIXTURE}",
            0.5 * (i + 1) as f64
        );
    }
}

#[test]
fn a_coarser_communication_grid_gives_the_same_outputs_within_the_integrator_tolerance() {
    // Steps end on communication points, so grids of 0.01 s and 0.5 s take different
    // internal steps: equal to the integration error (rel_tol 1e-6), not bit for bit.
    let (fine, coarse) = (trace(0.01, 50), trace(0.5, 1));
    assert_eq!(fine.len(), coarse.len());
    let position = |o: &Outputs| [o.head_x, o.head_y, o.tail_x, o.tail_y, o.heading];
    for (a, b) in fine.iter().zip(&coarse) {
        assert_eq!(a.time, b.time);
        assert_eq!(a.cycle_count, b.cycle_count, "at {} s", a.time);
        for (x, y) in position(a).iter().zip(position(b)) {
            assert!(
                (x - y).abs() <= POSITION_TOLERANCE,
                "at {} s: {a:?} vs {b:?}",
                a.time
            );
        }
    }
    assert_ne!(
        fine, coarse,
        "different internal steps are expected to round differently"
    );
}

#[test]
fn cycle_outputs_are_zero_until_the_first_cycle_completes() {
    let mut s = Swimmer::paper_initial();
    s.advance_to(0.7).unwrap();
    let o = s.outputs();
    assert_eq!(
        (
            o.cycle_count,
            o.cycle_mean_speed,
            o.cycle_efficiency,
            o.cycle_strouhal
        ),
        (0, 0.0, 0.0, 0.0)
    );
    s.advance_to(0.8).unwrap();
    assert_eq!(s.outputs().cycle_count, 1);
    assert!(s.outputs().cycle_mean_speed > 0.0);
}

#[test]
fn a_snapshot_of_the_previous_layout_is_refused_by_its_version() {
    let mut s = Swimmer::paper_initial();
    s.advance_to(0.3).unwrap();
    let mut old = serde_json::to_value(s.snapshot()).unwrap();
    // Version 4 had no step past the swimmer's time, nor a landing to remember.
    old["version"] = serde_json::json!(4);
    let fields = old.as_object_mut().unwrap();
    fields.remove("pending").unwrap();
    fields.remove("land_exactly").unwrap();
    let parsed: eel_physics::Snapshot = serde_json::from_value(old).unwrap();
    let err = Swimmer::from_snapshot(&parsed).unwrap_err().to_string();
    assert!(err.contains("version 4"), "{err}");
}
