//! fmi2DoStep: communication points, step sizes, stop time, failed steps,
//! status queries, and bit-for-bit agreement with the model library.
mod common;

use common::*;
use eelswimmer::fmu::variables::{self, Access, Causality};
use eelswimmer::model::Outputs;
use eelswimmer::{GaitInputs, Params, Swimmer};
use std::ffi::c_int;

fn outputs_of(o: &Outputs) -> Vec<f64> {
    variables::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .filter_map(|v| match v.access {
            Access::Output { get, .. } => Some(get(o)),
            _ => None,
        })
        .collect()
}

/// Every output of the FMU (Real and Integer) in table order, as f64.
fn fmu_outputs(inst: &Instance) -> Vec<f64> {
    use variables::VarType;
    variables::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| match v.var_type {
            VarType::Real => inst.reals(&[v.value_reference])[0],
            _ => f64::from(inst.get_integer(&[v.value_reference]).1[0]),
        })
        .collect()
}

#[test]
fn a_step_from_a_wrong_communication_point_is_refused_and_changes_nothing() {
    let inst = Instance::initialized(None);
    let before = fmu_outputs(&inst);
    for t in [0.5, -0.01, 1e-6, f64::NAN] {
        assert_eq!(inst.do_step(t, 0.01), ERROR, "t = {t}");
        assert_eq!(inst.real_status(LAST_SUCCESSFUL_TIME), (OK, 0.0));
    }
    assert!(inst.log.contains("fmi2DoStep") && inst.log.contains("currentCommunicationPoint"));
    assert_eq!(bits(&fmu_outputs(&inst)), bits(&before));
    // Within the relative 1e-9 the point is accepted and snapped to the instance time.
    assert_eq!(inst.do_step(0.0, 0.01), OK);
    assert_eq!(inst.do_step(0.01 * (1.0 + 1e-12), 0.01), OK);
    assert_eq!(
        inst.real_status(LAST_SUCCESSFUL_TIME).1.to_bits(),
        (0.01f64 + 0.01).to_bits()
    );
    assert_eq!(inst.do_step(0.02 * (1.0 + 1e-7), 0.01), ERROR);
}

#[test]
fn zero_negative_and_non_finite_step_sizes_are_refused() {
    let inst = Instance::initialized(None);
    let before = fmu_outputs(&inst);
    for h in [0.0, -0.01, f64::NAN, f64::INFINITY, -0.0] {
        assert_eq!(inst.do_step(0.0, h), ERROR, "h = {h}");
        assert!(inst.log.contains("communicationStepSize"));
    }
    assert_eq!(inst.real_status(LAST_SUCCESSFUL_TIME), (OK, 0.0));
    assert_eq!(bits(&fmu_outputs(&inst)), bits(&before));
}

#[test]
fn a_step_past_the_stop_time_is_refused() {
    let inst = Instance::initialized(Some(0.05));
    assert_eq!(inst.do_step(0.0, 0.1), ERROR);
    assert!(inst.log.contains("stopTime"), "{}", inst.log.dump());
    let mut t = 0.0;
    for _ in 0..5 {
        assert_eq!(inst.do_step(t, 0.01), OK, "t = {t}");
        t += 0.01;
    }
    assert_eq!(inst.do_step(t, 0.01), ERROR);
}

#[test]
fn a_stop_time_before_the_start_time_is_refused() {
    let inst = Instance::new();
    assert_eq!(inst.setup(1.0, Some(0.5)), ERROR);
    assert_eq!(inst.setup(f64::NAN, None), ERROR);
    assert_eq!(inst.setup(1.0, Some(2.0)), OK);
}

#[test]
fn fmu_outputs_equal_the_model_library_bit_for_bit() {
    let inst = Instance::initialized(Some(3.0));
    let mut swimmer = Swimmer::new(Params::default(), GaitInputs::default()).unwrap();
    let h = 0.01;
    let mut t = 0.0;
    let turn = GaitInputs {
        amplitude: 0.1,
        turn_curvature: 0.5,
        ..GaitInputs::default()
    };
    for k in 0..300 {
        if k == 100 {
            let vrs = [
                vr("gait.amplitude"),
                vr("gait.turn_curvature"),
                vr("hydro.cd2"),
            ];
            assert_eq!(inst.set_real(&vrs, &[0.1, 0.5, 2.5]), OK);
            swimmer.set_inputs(turn).unwrap();
            let mut tunables = swimmer.params().tunables();
            tunables.cd2 = 2.5;
            swimmer.set_tunables(tunables).unwrap();
        }
        assert_eq!(inst.do_step(t, h), OK);
        t += h;
        swimmer.advance_to(t).unwrap();
        assert_eq!(
            bits(&fmu_outputs(&inst)),
            bits(&outputs_of(swimmer.outputs())),
            "step {k}, t = {t}"
        );
    }
    assert!(
        swimmer.outputs().cycle_count >= 3,
        "the run covers whole gait cycles"
    );
}

/// An instance with `solver.step_past_communication_points` on and the helix gait.
fn stepping_past() -> Instance {
    let inst = Instance::new();
    inst.setup(0.0, None);
    assert_eq!(
        inst.set_boolean(&[vr("solver.step_past_communication_points")], &[1]),
        OK
    );
    let helix = [vr("gait.pitch_amplitude"), vr("gait.pitch_phase")];
    assert_eq!(
        inst.set_real(&helix, &[0.08, std::f64::consts::FRAC_PI_2]),
        OK
    );
    inst.enter_init();
    inst.exit_init();
    inst
}

#[test]
fn stepping_past_the_points_makes_the_outputs_independent_of_the_communication_step() {
    let (long, short) = (stepping_past(), stepping_past());
    assert_eq!(long.do_step(0.0, 2.0), OK);
    let mut t = 0.0;
    for _ in 0..199 {
        assert_eq!(short.do_step(t, 0.01), OK);
        t = short.real_status(LAST_SUCCESSFUL_TIME).1;
    }
    // The last step ends on 2.0 exactly, where the long one ends.
    assert_eq!(short.do_step(t, 2.0 - t), OK);
    assert_eq!(short.real_status(LAST_SUCCESSFUL_TIME).1, 2.0);
    let (a, b) = (fmu_outputs(&long), fmu_outputs(&short));
    assert_eq!(bits(&a), bits(&b));
    // Off (the default), each point ends a step: the numbers differ.
    let cut = Instance::initialized(None);
    let helix = [vr("gait.pitch_amplitude"), vr("gait.pitch_phase")];
    assert_eq!(
        cut.set_real(&helix, &[0.08, std::f64::consts::FRAC_PI_2]),
        OK
    );
    assert_eq!(cut.do_step(0.0, 2.0), OK);
    assert_ne!(bits(&fmu_outputs(&cut)), bits(&a));
}

#[test]
fn an_fmu_state_taken_inside_a_step_past_the_point_resumes_bit_identically() {
    let inst = stepping_past();
    for k in 0..100 {
        assert_eq!(inst.do_step(k as f64 * 0.01, 0.01), OK);
    }
    let (status, state) = inst.get_state();
    assert_eq!(status, OK);
    let (status, bytes) = inst.serialize(state);
    assert_eq!(status, OK);
    let mut expected = Vec::new();
    for k in 100..150 {
        assert_eq!(inst.do_step(k as f64 * 0.01, 0.01), OK);
        expected.push(bits(&fmu_outputs(&inst)));
    }
    let other = stepping_past();
    let (status, restored) = other.deserialize(&bytes);
    assert_eq!(status, OK);
    assert_eq!(other.set_state(restored), OK);
    for (k, want) in (100..150).zip(&expected) {
        assert_eq!(other.do_step(k as f64 * 0.01, 0.01), OK);
        assert_eq!(&bits(&fmu_outputs(&other)), want, "step {k}");
    }
    inst.free_state(state);
    other.free_state(restored);
}

#[test]
fn a_start_time_shifts_the_communication_points() {
    let inst = Instance::new();
    assert_eq!(inst.setup(5.0, None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK);
    assert_eq!(inst.do_step(0.0, 0.01), ERROR);
    assert_eq!(inst.do_step(5.0, 0.01), OK);
    assert_eq!(inst.real_status(LAST_SUCCESSFUL_TIME), (OK, 5.01));
}

#[test]
fn a_failed_step_is_discarded_at_the_last_good_time_and_can_be_rolled_back() {
    // Discards are reported in logStatusDiscard, which debug logging switches on.
    let inst = Instance::with_logging("eel", true);
    assert_eq!(inst.set_integer(&[vr("solver.cells")], &[8]), OK);
    assert_eq!(
        inst.set_real(
            &[vr("gait.time_constant"), vr("solver.max_step")],
            &[1e-3, 10.0]
        ),
        OK
    );
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK);
    let (s, saved) = inst.get_state();
    assert_eq!(s, OK);
    assert_eq!(inst.do_step(0.0, 1000.0), DISCARD);
    assert!(
        inst.log
            .records()
            .iter()
            .any(|r| r.status == DISCARD && r.category == "logStatusDiscard"),
        "the discard is logged: {}",
        inst.log.dump()
    );
    // The model library fails at the same internal step.
    let mut p = Params::default();
    p.solver.cells = 8;
    p.gait.time_constant = 1e-3;
    p.solver.max_step = 10.0;
    let mut swimmer = Swimmer::new(p, GaitInputs::default()).unwrap();
    assert!(swimmer.advance_to(1000.0).is_err());
    let (s, last_good) = inst.real_status(LAST_SUCCESSFUL_TIME);
    assert_eq!(s, OK);
    assert!(last_good > 0.0 && last_good < 1000.0, "{last_good}");
    assert_eq!(last_good.to_bits(), swimmer.time().to_bits());
    assert_eq!(
        bits(&fmu_outputs(&inst)),
        bits(&outputs_of(swimmer.outputs()))
    );
    // StepFailed: no further step, but the terminate flag can be read.
    assert_eq!(inst.do_step(last_good, 0.01), ERROR);
    let mut terminated: c_int = -1;
    // SAFETY: valid out-pointer.
    assert_eq!(
        unsafe { (api().fmi2GetBooleanStatus)(inst.c, TERMINATED, &mut terminated) },
        OK
    );
    assert_eq!(terminated, 0);
    // Roll back and take smaller steps.
    assert_eq!(inst.set_state(saved), OK);
    assert_eq!(inst.real_status(LAST_SUCCESSFUL_TIME), (OK, 0.0));
    assert_eq!(inst.do_step(0.0, 0.5), OK);
}

#[test]
fn status_queries_answer_per_the_standard() {
    let inst = Instance::initialized(None);
    assert_eq!(inst.do_step(0.0, 0.25), OK);
    let a = api();
    // Not a status the query may answer: it must be overwritten.
    let mut status = FATAL;
    let mut flag: c_int = -1;
    let mut int: c_int = -1;
    let mut string: *const std::ffi::c_char = std::ptr::null();
    // SAFETY: valid out-pointers; NULL where the refusal is tested.
    unsafe {
        assert_eq!((a.fmi2GetStatus)(inst.c, DO_STEP_STATUS, &mut status), OK);
        assert_eq!(status, OK, "never pending");
        assert_eq!(
            (a.fmi2GetStatus)(inst.c, PENDING_STATUS, &mut status),
            DISCARD
        );
        assert_eq!((a.fmi2GetBooleanStatus)(inst.c, TERMINATED, &mut flag), OK);
        assert_eq!(flag, 0);
        assert_eq!(
            (a.fmi2GetBooleanStatus)(inst.c, DO_STEP_STATUS, &mut flag),
            DISCARD
        );
        assert_eq!(
            (a.fmi2GetIntegerStatus)(inst.c, DO_STEP_STATUS, &mut int),
            DISCARD
        );
        assert_eq!(
            (a.fmi2GetStringStatus)(inst.c, PENDING_STATUS, &mut string),
            DISCARD
        );
        assert_eq!(
            (a.fmi2GetRealStatus)(inst.c, DO_STEP_STATUS, &mut 0.0),
            DISCARD
        );
        assert_eq!(
            (a.fmi2GetStatus)(inst.c, DO_STEP_STATUS, std::ptr::null_mut()),
            ERROR
        );
        assert_eq!(
            (a.fmi2GetRealStatus)(inst.c, LAST_SUCCESSFUL_TIME, std::ptr::null_mut()),
            ERROR
        );
    }
    assert_eq!(inst.real_status(LAST_SUCCESSFUL_TIME), (OK, 0.25));
}
