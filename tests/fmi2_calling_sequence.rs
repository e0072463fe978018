//! The co-simulation state machine (FMI 2.0 section 4.2.4), table-driven:
//! every function called in every reachable state, with the expected status
//! and, for an illegal call, the "illegal call sequence" log naming the function.
//! The expectations are written here from the standard, independently of the
//! FMU's own table.
mod common;

use common::*;
use std::ffi::{CStr, c_char, c_int};
use std::sync::OnceLock;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum St {
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}
use St::*;

const ALL: [St; 6] = [
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];

/// Parameters under which one long step cannot be completed (the integrator
/// exceeds its step budget): the instance ends in StepFailed.
fn discard_parameters(inst: &Instance) {
    assert_eq!(inst.set_integer(&[vr("solver.cells")], &[8]), OK);
    assert_eq!(
        inst.set_real(
            &[vr("gait.time_constant"), vr("solver.max_step")],
            &[1e-3, 10.0]
        ),
        OK
    );
}

pub fn failed_step_instance() -> Instance {
    let inst = Instance::new();
    discard_parameters(&inst);
    inst.enter_init();
    assert_eq!(inst.exit_init(), OK);
    assert_eq!(inst.do_step(0.0, 1000.0), DISCARD, "{}", inst.log.dump());
    inst
}

/// A serialised FMU state taken in StepFailed, so that state is reached cheaply.
fn step_failed_blob() -> &'static [u8] {
    static BLOB: OnceLock<Vec<u8>> = OnceLock::new();
    BLOB.get_or_init(|| {
        let inst = failed_step_instance();
        let (s, state) = inst.get_state();
        assert_eq!(s, OK);
        let (s, bytes) = inst.serialize(state);
        assert_eq!(s, OK);
        bytes
    })
}

fn drive(st: St) -> Instance {
    let inst = Instance::new();
    let ok = |s: Status| assert_eq!(s, OK, "driving to {st:?}: {}", inst.log.dump());
    match st {
        Instantiated => {}
        Init => ok(inst.enter_init()),
        StepComplete | Terminated => {
            ok(inst.setup(0.0, None));
            ok(inst.enter_init());
            ok(inst.exit_init());
            if st == Terminated {
                ok(inst.terminate());
            }
        }
        Error => {
            // Each value in range, together inconsistent: the model cannot be built.
            ok(inst.set_real(&[vr("body.head_length")], &[2.0]));
            ok(inst.enter_init());
            assert_eq!(inst.exit_init(), ERROR);
        }
        StepFailed => {
            let (s, state) = inst.deserialize(step_failed_blob());
            ok(s);
            ok(inst.set_state(state));
        }
    }
    inst.log.clear();
    inst
}

/// What a function answers when its call is legal (with the benign arguments below).
#[derive(Clone, Copy, Debug)]
enum Legal {
    Ok,
    /// The status kind is not provided: fmi2Discard.
    Discard,
    /// A capability this FMU lacks: fmi2Error with "not supported".
    NotSupported,
}

struct Case {
    name: &'static str,
    allowed: &'static [St],
    legal: Legal,
    call: fn(&Instance) -> Status,
}

const READ: &[St] = &[Init, StepComplete, StepFailed, Terminated, Error];
const WRITE: &[St] = &[Instantiated, Init, StepComplete];
const ANY: &[St] = &ALL;
const STATUS: &[St] = &[StepComplete, StepFailed, Terminated];

/// Calls `then` with a fresh FMU state (NULL if none could be taken, e.g. for a NULL instance).
fn with_state(inst: &Instance, then: impl FnOnce(&Instance, FmuState) -> Status) -> Status {
    let (_, state) = inst.get_state();
    then(inst, state)
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "fmi2SetDebugLogging",
            allowed: ANY,
            legal: Legal::Ok,
            call: |i| i.set_debug_logging(true, &[]),
        },
        Case {
            name: "fmi2SetupExperiment",
            allowed: &[Instantiated],
            legal: Legal::Ok,
            call: |i| i.setup(0.0, Some(20.0)),
        },
        Case {
            name: "fmi2EnterInitializationMode",
            allowed: &[Instantiated],
            legal: Legal::Ok,
            call: |i| i.enter_init(),
        },
        Case {
            name: "fmi2ExitInitializationMode",
            allowed: &[Init],
            legal: Legal::Ok,
            call: |i| i.exit_init(),
        },
        Case {
            name: "fmi2Terminate",
            allowed: &[StepComplete, StepFailed],
            legal: Legal::Ok,
            call: |i| i.terminate(),
        },
        Case {
            name: "fmi2Reset",
            allowed: ANY,
            legal: Legal::Ok,
            call: |i| i.reset(),
        },
        Case {
            name: "fmi2GetReal",
            allowed: READ,
            legal: Legal::Ok,
            call: |i| i.get_real(&[vr("body.length")]).0,
        },
        Case {
            name: "fmi2GetInteger",
            allowed: READ,
            legal: Legal::Ok,
            call: |i| i.get_integer(&[vr("gait.law")]).0,
        },
        Case {
            name: "fmi2GetBoolean",
            allowed: READ,
            legal: Legal::Ok,
            call: |i| i.get_boolean(&[vr("hydro.tail_force")]).0,
        },
        Case {
            name: "fmi2GetString",
            allowed: READ,
            legal: Legal::Ok,
            // SAFETY: nvr = 0, no array is read.
            call: |i| unsafe {
                (api().fmi2GetString)(i.c, std::ptr::null(), 0, std::ptr::null_mut())
            },
        },
        Case {
            name: "fmi2SetReal",
            allowed: WRITE,
            legal: Legal::Ok,
            call: |i| i.set_real(&[vr("gait.amplitude")], &[0.05]),
        },
        Case {
            name: "fmi2SetInteger",
            allowed: WRITE,
            legal: Legal::Ok,
            call: |i| i.set_integer(&[], &[]),
        },
        Case {
            name: "fmi2SetBoolean",
            allowed: WRITE,
            legal: Legal::Ok,
            call: |i| i.set_boolean(&[], &[]),
        },
        Case {
            name: "fmi2SetString",
            allowed: WRITE,
            legal: Legal::Ok,
            // SAFETY: nvr = 0, no array is read.
            call: |i| unsafe { (api().fmi2SetString)(i.c, std::ptr::null(), 0, std::ptr::null()) },
        },
        Case {
            name: "fmi2GetFMUstate",
            allowed: ANY,
            legal: Legal::Ok,
            call: |i| i.get_state().0,
        },
        Case {
            name: "fmi2SetFMUstate",
            allowed: ANY,
            legal: Legal::Ok,
            call: |i| with_state(i, |i, s| i.set_state(s)),
        },
        Case {
            name: "fmi2FreeFMUstate",
            allowed: ANY,
            legal: Legal::Ok,
            call: |i| with_state(i, |i, s| i.free_state(s)),
        },
        Case {
            name: "fmi2SerializedFMUstateSize",
            allowed: ANY,
            legal: Legal::Ok,
            call: |i| {
                with_state(i, |i, s| {
                    let mut n = 0usize;
                    // SAFETY: valid out-pointer.
                    unsafe { (api().fmi2SerializedFMUstateSize)(i.c, s, &mut n) }
                })
            },
        },
        Case {
            name: "fmi2SerializeFMUstate",
            allowed: ANY,
            legal: Legal::Ok,
            call: |i| with_state(i, |i, s| i.serialize(s).0),
        },
        Case {
            name: "fmi2DeSerializeFMUstate",
            allowed: ANY,
            legal: Legal::Ok,
            call: |i| i.deserialize(step_failed_blob()).0,
        },
        Case {
            name: "fmi2GetDirectionalDerivative",
            allowed: READ,
            legal: Legal::Ok,
            // SAFETY: all counts 0; the FMU reads no array.
            call: |i| unsafe {
                (api().fmi2GetDirectionalDerivative)(
                    i.c,
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    std::ptr::null_mut(),
                )
            },
        },
        // Model exchange: a co-simulation instance answers "not supported" in every state.
        // SAFETY (all below): counts 0 or NULL pointers the FMU does not touch.
        Case {
            name: "fmi2EnterEventMode",
            allowed: ANY,
            legal: Legal::NotSupported,
            call: |i| unsafe { (api().fmi2EnterEventMode)(i.c) },
        },
        Case {
            name: "fmi2NewDiscreteStates",
            allowed: ANY,
            legal: Legal::NotSupported,
            call: |i| unsafe { (api().fmi2NewDiscreteStates)(i.c, std::ptr::null_mut()) },
        },
        Case {
            name: "fmi2EnterContinuousTimeMode",
            allowed: ANY,
            legal: Legal::NotSupported,
            call: |i| unsafe { (api().fmi2EnterContinuousTimeMode)(i.c) },
        },
        Case {
            name: "fmi2CompletedIntegratorStep",
            allowed: ANY,
            legal: Legal::NotSupported,
            call: |i| unsafe {
                (api().fmi2CompletedIntegratorStep)(
                    i.c,
                    1,
                    std::ptr::null_mut(),
                    std::ptr::null_mut(),
                )
            },
        },
        Case {
            name: "fmi2SetTime",
            allowed: ANY,
            legal: Legal::NotSupported,
            call: |i| unsafe { (api().fmi2SetTime)(i.c, 0.0) },
        },
        Case {
            name: "fmi2SetContinuousStates",
            allowed: ANY,
            legal: Legal::NotSupported,
            call: |i| unsafe { (api().fmi2SetContinuousStates)(i.c, std::ptr::null(), 0) },
        },
        Case {
            name: "fmi2GetDerivatives",
            allowed: ANY,
            legal: Legal::NotSupported,
            call: |i| unsafe { (api().fmi2GetDerivatives)(i.c, std::ptr::null_mut(), 0) },
        },
        Case {
            name: "fmi2GetEventIndicators",
            allowed: ANY,
            legal: Legal::NotSupported,
            call: |i| unsafe { (api().fmi2GetEventIndicators)(i.c, std::ptr::null_mut(), 0) },
        },
        Case {
            name: "fmi2GetContinuousStates",
            allowed: ANY,
            legal: Legal::NotSupported,
            call: |i| unsafe { (api().fmi2GetContinuousStates)(i.c, std::ptr::null_mut(), 0) },
        },
        Case {
            name: "fmi2GetNominalsOfContinuousStates",
            allowed: ANY,
            legal: Legal::NotSupported,
            call: |i| unsafe {
                (api().fmi2GetNominalsOfContinuousStates)(i.c, std::ptr::null_mut(), 0)
            },
        },
        Case {
            name: "fmi2SetRealInputDerivatives",
            allowed: WRITE,
            legal: Legal::NotSupported,
            call: |i| unsafe {
                (api().fmi2SetRealInputDerivatives)(
                    i.c,
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    std::ptr::null(),
                )
            },
        },
        Case {
            name: "fmi2GetRealOutputDerivatives",
            allowed: &[StepComplete, StepFailed, Terminated, Error],
            legal: Legal::NotSupported,
            call: |i| unsafe {
                (api().fmi2GetRealOutputDerivatives)(
                    i.c,
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    std::ptr::null_mut(),
                )
            },
        },
        Case {
            name: "fmi2DoStep",
            allowed: &[StepComplete],
            legal: Legal::Ok,
            call: |i| i.do_step(0.0, 0.01),
        },
        // Only in StepInProgress, which this FMU never enters.
        Case {
            name: "fmi2CancelStep",
            allowed: &[],
            legal: Legal::Ok,
            call: |i| unsafe { (api().fmi2CancelStep)(i.c) },
        },
        Case {
            name: "fmi2GetStatus",
            allowed: STATUS,
            legal: Legal::Ok,
            call: |i| {
                let mut v = FATAL;
                // SAFETY: valid out-pointer.
                unsafe { (api().fmi2GetStatus)(i.c, DO_STEP_STATUS, &mut v) }
            },
        },
        Case {
            name: "fmi2GetRealStatus",
            allowed: STATUS,
            legal: Legal::Ok,
            call: |i| i.real_status(LAST_SUCCESSFUL_TIME).0,
        },
        Case {
            name: "fmi2GetIntegerStatus",
            allowed: STATUS,
            legal: Legal::Discard,
            call: |i| {
                let mut v: c_int = -1;
                // SAFETY: valid out-pointer.
                unsafe { (api().fmi2GetIntegerStatus)(i.c, DO_STEP_STATUS, &mut v) }
            },
        },
        Case {
            name: "fmi2GetBooleanStatus",
            allowed: STATUS,
            legal: Legal::Ok,
            call: |i| {
                let mut v: c_int = -1;
                // SAFETY: valid out-pointer.
                unsafe { (api().fmi2GetBooleanStatus)(i.c, TERMINATED, &mut v) }
            },
        },
        Case {
            name: "fmi2GetStringStatus",
            allowed: STATUS,
            legal: Legal::Discard,
            call: |i| {
                let mut v: *const c_char = std::ptr::null();
                // SAFETY: valid out-pointer.
                unsafe { (api().fmi2GetStringStatus)(i.c, PENDING_STATUS, &mut v) }
            },
        },
    ]
}

#[test]
fn every_function_in_every_state_answers_as_the_standard_says() {
    let mut failures = Vec::new();
    let cases = cases();
    assert_eq!(
        cases.len(),
        40,
        "every function taking an instance except fmi2FreeInstance"
    );
    for st in ALL {
        for case in &cases {
            let inst = drive(st);
            let status = (case.call)(&inst);
            let legal = case.allowed.contains(&st);
            let expected = match (legal, case.legal) {
                (false, _) => ERROR,
                (true, Legal::Ok) => OK,
                (true, Legal::Discard) => DISCARD,
                (true, Legal::NotSupported) => ERROR,
            };
            if status != expected {
                failures.push(format!(
                    "{} in {st:?}: status {status:?}, expected {expected:?}; log: {}",
                    case.name,
                    inst.log.dump()
                ));
                continue;
            }
            let illegal_logged = inst.log.records().iter().any(|r| {
                r.status == ERROR
                    && r.text().contains("illegal call sequence")
                    && r.text().contains(case.name)
            });
            if illegal_logged == legal {
                failures.push(format!(
                    "{} in {st:?}: \"illegal call sequence\" logged: {illegal_logged}; log: {}",
                    case.name,
                    inst.log.dump()
                ));
            }
            if legal
                && matches!(case.legal, Legal::NotSupported)
                && !inst.log.contains("not supported")
            {
                failures.push(format!("{} in {st:?}: no \"not supported\" log", case.name));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// fmi2FreeInstance is allowed in every state: with logCalls on, the call is
/// logged as entered (the instance is freed only past that check) and no
/// "illegal call sequence" is.
#[test]
fn free_instance_works_in_every_state_and_accepts_null() {
    for st in ALL {
        let inst = drive(st);
        assert_eq!(inst.set_debug_logging(true, &["logCalls"]), OK, "{st:?}");
        inst.log.clear();
        // SAFETY: freeing a live instance; `forget` below keeps Drop from
        // freeing it again (and keeps the log alive for the logger).
        unsafe { (api().fmi2FreeInstance)(inst.c) };
        let log = &inst.log;
        let records = log.records();
        assert!(
            records
                .iter()
                .any(|r| r.status == OK && r.text() == "fmi2FreeInstance"),
            "fmi2FreeInstance in {st:?} was not entered: {}",
            log.dump()
        );
        assert!(
            !records.iter().any(|r| r.status == ERROR),
            "fmi2FreeInstance in {st:?}: {}",
            log.dump()
        );
        std::mem::forget(inst);
    }
    // SAFETY: NULL is explicitly allowed and ignored.
    unsafe { (api().fmi2FreeInstance)(std::ptr::null_mut()) };
}

#[test]
fn a_null_instance_gets_fmi2_error_from_every_function() {
    let null = std::ptr::null_mut();
    let fake = Instance {
        c: null,
        log: Box::default(),
    };
    for case in cases() {
        assert_eq!((case.call)(&fake), ERROR, "{}", case.name);
    }
    std::mem::forget(fake);
}

#[test]
fn types_platform_and_version_are_the_standard_strings() {
    // SAFETY: the functions return static NUL-terminated strings.
    let (platform, version) = unsafe {
        (
            CStr::from_ptr((api().fmi2GetTypesPlatform)()),
            CStr::from_ptr((api().fmi2GetVersion)()),
        )
    };
    assert_eq!(platform.to_str().unwrap(), "default");
    assert_eq!(version.to_str().unwrap(), "2.0");
}

#[test]
fn a_legal_sequence_moves_through_the_states() {
    let inst = drive(StepComplete);
    assert_eq!(inst.do_step(0.0, 0.01), OK);
    assert_eq!(inst.do_step(0.01, 0.01), OK);
    assert_eq!(inst.terminate(), OK);
    assert_eq!(inst.do_step(0.02, 0.01), ERROR);
    assert_eq!(inst.reset(), OK);
    // Back in Instantiated: initialisation may start again.
    assert_eq!(inst.setup(0.0, None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK);
    assert_eq!(inst.do_step(0.0, 0.01), OK);
}
