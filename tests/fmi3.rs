//! The FMI 3.0 entry points of the PACKAGED FMI 3 archive
//! (`target/fmu/fmi3/EelSwimmer.fmu`, or `$EELSWIMMER_FMU3`), loaded with the
//! importer binding `fmi_importer::fmi3` as a master would: the co-simulation
//! state machine, get/set of scalars and arrays, FMU state get/set/serialise,
//! the refusals, and the same numbers as the FMI 2 archive; model exchange:
//! its state machine, the same derivatives and directional derivatives as FMI
//! 2's model exchange bit for bit, and its FMU states.
#![allow(non_snake_case)]

mod common;
#[path = "recorded/mod.rs"]
mod recorded;

use std::ffi::{CStr, CString, c_void};
use std::path::{Path, PathBuf};
use std::ptr::{null, null_mut};
use std::sync::{Mutex, OnceLock};

use eelswimmer::fmu::variables::{self, Causality, VarType};
use fmi_importer::fmi3::{self, Library, fmi3Instance, fmi3Status};

const OK: fmi3Status = fmi3Status::fmi3OK;
const ERROR: fmi3Status = fmi3Status::fmi3Error;
const STEP: f64 = 0.01;

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target"))
}

fn fmu3_path() -> PathBuf {
    std::env::var_os("EELSWIMMER_FMU3")
        .map(PathBuf::from)
        .unwrap_or_else(|| target_dir().join("fmu").join("fmi3").join("EelSwimmer.fmu"))
}

fn entry(fmu: &Path, name: &str) -> Vec<u8> {
    let file = std::fs::File::open(fmu).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; build it first with `cargo run --release -p fmu-build`",
            fmu.display()
        )
    });
    let mut archive = zip::ZipArchive::new(file).expect("the FMU is a zip archive");
    let mut entry = archive
        .by_name(name)
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut entry, &mut bytes).expect("readable entry");
    bytes
}

const SO3: &str = "binaries/x86_64-linux/EelSwimmer.so";

fn lib() -> &'static Library {
    static LIB: OnceLock<Library> = OnceLock::new();
    LIB.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("eelswimmer-fmi3-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temporary directory");
        let so = dir.join("EelSwimmer.so");
        std::fs::write(&so, entry(&fmu3_path(), SO3)).expect("extract the library");
        // SAFETY: our own FMU's library, whose symbols have the standard's
        // signatures (they are generated from the same table as the binding).
        unsafe { Library::load(&so) }.expect("load the FMI 3 library")
    })
}

/// Log messages of one instance, "category: message".
type Log = Mutex<Vec<String>>;

extern "C" fn record(
    env: *mut c_void,
    _status: fmi3Status,
    category: *const i8,
    message: *const i8,
) {
    // SAFETY: `env` is the `Log` passed at instantiation, alive for the
    // instance; the strings are the FMU's, NUL-terminated.
    let (log, category, message) = unsafe {
        (
            &*(env as *const Log),
            fmi3::text(category),
            fmi3::text(message),
        )
    };
    log.lock().unwrap().push(format!("{category}: {message}"));
}

fn token() -> CString {
    CString::new(variables::guid()).unwrap()
}

struct Fmu {
    c: fmi3Instance,
    log: Box<Log>,
}

impl Fmu {
    fn try_new(token: &CStr, event_mode_used: bool) -> (fmi3Instance, Box<Log>) {
        let log: Box<Log> = Box::default();
        let name = c"eel";
        // SAFETY: valid strings and callback; the log outlives the instance.
        let c = unsafe {
            (lib().fmi3InstantiateCoSimulation)(
                name.as_ptr(),
                token.as_ptr(),
                null(),
                0,
                0,
                u8::from(event_mode_used),
                0,
                null(),
                0,
                &*log as *const Log as *mut c_void,
                Some(record),
                None,
            )
        };
        (c, log)
    }

    fn try_new_me(token: &CStr) -> (fmi3Instance, Box<Log>) {
        Fmu::try_new_me_at(token, None)
    }

    /// A model-exchange instantiation told its resources are at `resources`.
    fn try_new_me_at(token: &CStr, resources: Option<&CStr>) -> (fmi3Instance, Box<Log>) {
        let log: Box<Log> = Box::default();
        // SAFETY: valid strings and callback; the log outlives the instance.
        let c = unsafe {
            (lib().fmi3InstantiateModelExchange)(
                c"me".as_ptr(),
                token.as_ptr(),
                resources.map_or(null(), CStr::as_ptr),
                0,
                0,
                &*log as *const Log as *mut c_void,
                Some(record),
            )
        };
        (c, log)
    }

    /// A model-exchange instance, instantiated.
    fn new_me() -> Fmu {
        let (c, log) = Fmu::try_new_me(&token());
        assert!(
            !c.is_null(),
            "instantiation failed: {:?}",
            log.lock().unwrap()
        );
        Fmu { c, log }
    }

    fn new() -> Fmu {
        let (c, log) = Fmu::try_new(&token(), false);
        assert!(
            !c.is_null(),
            "instantiation failed: {:?}",
            log.lock().unwrap()
        );
        Fmu { c, log }
    }

    /// Instantiated, initialised from 0 without a stop time, in step mode.
    fn stepping() -> Fmu {
        let f = Fmu::new();
        assert_eq!(f.enter_init(0.0, None), OK);
        // SAFETY (here and below): a live instance of ours.
        assert_eq!(unsafe { (lib().fmi3ExitInitializationMode)(f.c) }, OK);
        f
    }

    fn enter_init(&self, start: f64, stop: Option<f64>) -> fmi3Status {
        unsafe {
            (lib().fmi3EnterInitializationMode)(
                self.c,
                0,
                0.0,
                start,
                u8::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    fn messages(&self) -> Vec<String> {
        self.log.lock().unwrap().clone()
    }

    fn last_message(&self) -> String {
        self.messages().last().cloned().unwrap_or_default()
    }

    /// A step with its out-arguments: (status, lastSuccessfulTime, [event, terminate, early]).
    fn step(&self, t: f64, h: f64) -> (fmi3Status, f64, [u8; 3]) {
        let (mut event, mut terminate, mut early, mut last) = (9u8, 9u8, 9u8, f64::NAN);
        let status = unsafe {
            (lib().fmi3DoStep)(
                self.c,
                t,
                h,
                0,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        (status, last, [event, terminate, early])
    }

    fn run(&self, from_step: usize, steps: usize) {
        for i in from_step..from_step + steps {
            assert_eq!(self.step(i as f64 * STEP, STEP).0, OK, "step {i}");
        }
    }

    fn get64(&self, vrs: &[u32], n_values: usize) -> (fmi3Status, Vec<f64>) {
        let mut values = vec![f64::NAN; n_values];
        let status = unsafe {
            (lib().fmi3GetFloat64)(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                n_values,
            )
        };
        (status, values)
    }

    fn set64(&self, vrs: &[u32], values: &[f64]) -> fmi3Status {
        unsafe {
            (lib().fmi3SetFloat64)(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    /// Every Float64 output, arrays expanded, as bits.
    fn outputs(&self) -> Vec<u64> {
        let vrs = real_outputs();
        let (status, values) = self.get64(&vrs, vrs.len());
        assert_eq!(status, OK);
        values.iter().map(|v| v.to_bits()).collect()
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { (lib().fmi3FreeInstance)(self.c) }
    }
}

/// The instance time after `steps` steps of [`STEP`] from 0: the FMU adds
/// each step to its time (it does not multiply).
fn time_after(steps: usize) -> f64 {
    (0..steps).fold(0.0, |t, _| t + STEP)
}

fn vr(name: &str) -> u32 {
    variables::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

fn real_outputs() -> Vec<u32> {
    variables::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output && v.var_type == VarType::Real)
        .map(|v| v.value_reference)
        .collect()
}

#[test]
fn version_and_refused_instantiations() {
    // SAFETY: fmi3GetVersion returns a static NUL-terminated string.
    let version = unsafe { CStr::from_ptr((lib().fmi3GetVersion)()) };
    assert_eq!(version.to_str().unwrap(), "3.0");

    let (c, log) = Fmu::try_new(c"{not-ours}", false);
    assert!(c.is_null());
    assert!(log.lock().unwrap()[0].contains("instantiationToken {not-ours} does not match"));

    let (c, log) = Fmu::try_new(&token(), true);
    assert!(c.is_null());
    assert!(log.lock().unwrap()[0].contains("eventModeUsed = true is not supported"));

    let (me, log) = Fmu::try_new_me(c"{not-ours}");
    assert!(me.is_null());
    assert!(log.lock().unwrap()[0].contains("fmi3InstantiateModelExchange: instantiationToken"));

    let log: Box<Log> = Box::default();
    let env = &*log as *const Log as *mut c_void;
    let t = token();
    // SAFETY: valid strings and callback; the log outlives the call.
    let se = unsafe {
        (lib().fmi3InstantiateScheduledExecution)(
            c"s".as_ptr(),
            t.as_ptr(),
            null(),
            0,
            0,
            env,
            Some(record),
            None,
            None,
            None,
        )
    };
    assert!(se.is_null());
    let log = log.lock().unwrap();
    assert!(log[0].contains("fmi3InstantiateScheduledExecution: not supported"));
}

#[test]
fn the_co_simulation_state_machine_is_enforced() {
    let f = Fmu::new();
    // Instantiated: no get, no step, no exit, no terminate.
    assert_eq!(f.get64(&[vr("head.x")], 1).0, ERROR);
    assert!(
        f.last_message()
            .contains("fmi3GetFloat64: illegal call sequence")
    );
    assert_eq!(f.step(0.0, STEP).0, ERROR);
    assert_eq!(unsafe { (lib().fmi3ExitInitializationMode)(f.c) }, ERROR);
    assert_eq!(unsafe { (lib().fmi3Terminate)(f.c) }, ERROR);
    // A refused experiment changes nothing: still Instantiated.
    assert_eq!(f.enter_init(1.0, Some(0.5)), ERROR);
    assert!(
        f.last_message()
            .contains("stopTime = 0.5 must be finite and >= startTime = 1")
    );
    assert_eq!(f.enter_init(0.0, Some(0.05)), OK);
    assert_eq!(f.enter_init(0.0, None), ERROR, "twice");
    assert_eq!(f.step(0.0, STEP).0, ERROR, "no step in initialisation mode");
    assert_eq!(unsafe { (lib().fmi3ExitInitializationMode)(f.c) }, OK);
    // Step mode.
    assert_eq!(f.step(0.5, STEP).0, ERROR, "wrong communication point");
    assert!(
        f.last_message()
            .contains("currentCommunicationPoint = 0.5 differs")
    );
    let (status, last, flags) = f.step(0.0, STEP);
    assert_eq!((status, last, flags), (OK, STEP, [0, 0, 0]));
    assert_eq!(f.step(STEP, 1.0).0, ERROR, "past stopTime");
    assert_eq!(
        unsafe { (lib().fmi3EnterInitializationMode)(f.c, 0, 0.0, 0.0, 0, 0.0) },
        ERROR
    );
    // NULL out-arguments refuse the step before it runs.
    let mut b = 0u8;
    let status =
        unsafe { (lib().fmi3DoStep)(f.c, STEP, STEP, 0, &mut b, &mut b, null_mut(), null_mut()) };
    assert_eq!(status, ERROR);
    assert_eq!(f.get64(&[0], 1), (OK, vec![STEP]), "time is unchanged");
    // Terminated: get yes, set and step no; reset goes back to Instantiated.
    assert_eq!(unsafe { (lib().fmi3Terminate)(f.c) }, OK);
    assert_eq!(f.get64(&[vr("head.x")], 1).0, OK);
    assert_eq!(f.set64(&[vr("gait.frequency")], &[1.0]), ERROR);
    assert_eq!(f.step(STEP, STEP).0, ERROR);
    assert_eq!(unsafe { (lib().fmi3Reset)(f.c) }, OK);
    assert_eq!(f.get64(&[vr("head.x")], 1).0, ERROR, "Instantiated again");
    assert_eq!(f.enter_init(0.0, None), OK);
}

#[test]
fn capabilities_we_lack_are_refused_with_a_message() {
    let f = Fmu::stepping();
    let c = f.c;
    let l = lib();
    let mut n = 0usize;
    let mut x = [0.0f64; 4];
    let refused: Vec<(&str, fmi3Status)> = unsafe {
        vec![
            // Event mode is model exchange's only (eventModeUsed = false in co-simulation).
            ("model exchange", (l.fmi3EnterEventMode)(c)),
            ("event mode", (l.fmi3EnterStepMode)(c)),
            ("configuration mode", (l.fmi3EnterConfigurationMode)(c)),
            (
                "model exchange",
                (l.fmi3GetNumberOfContinuousStates)(c, &mut n),
            ),
            (
                "model exchange",
                (l.fmi3GetContinuousStates)(c, x.as_mut_ptr(), 4),
            ),
            ("model exchange", (l.fmi3SetTime)(c, 0.0)),
            (
                "clocks",
                (l.fmi3GetShiftDecimal)(c, null(), 0, x.as_mut_ptr()),
            ),
            (
                "adjoint derivatives",
                (l.fmi3GetAdjointDerivative)(c, null(), 0, null(), 0, null(), 0, null_mut(), 0),
            ),
            (
                "variable dependencies",
                (l.fmi3GetNumberOfVariableDependencies)(c, 200, &mut n),
            ),
            (
                "output derivatives",
                (l.fmi3GetOutputDerivatives)(c, null(), 0, null(), null_mut(), 0),
            ),
            (
                "scheduled execution",
                (l.fmi3ActivateModelPartition)(c, 0, 0.0),
            ),
        ]
    };
    let messages = f.messages();
    assert_eq!(messages.len(), refused.len());
    for ((what, status), message) in refused.iter().zip(&messages) {
        assert_eq!(*status, ERROR, "{what}");
        assert!(
            message.contains("not supported") && message.contains(what),
            "{message}"
        );
    }
    // The instance is unharmed.
    f.run(0, 1);
}

#[test]
fn arrays_scalars_time_and_the_other_types() {
    let f = Fmu::stepping();
    f.run(0, 20);
    let scalars: Vec<u32> = (1..=9)
        .map(|i| vr(&format!("torque.bending[{i}]")))
        .collect();
    let (status, by_element) = f.get64(&scalars, 9);
    assert_eq!(status, OK);
    let (status, array) = f.get64(&[500], 9);
    assert_eq!(status, OK);
    assert_eq!(array, by_element);
    assert!(
        array.iter().any(|m| *m != 0.0),
        "the swimmer bends: {array:?}"
    );
    // Mixed: a scalar, an array, time; 11 values in order.
    let (status, mixed) = f.get64(&[vr("head.x"), 502, 0], 11);
    assert_eq!(status, OK);
    assert_eq!(mixed[0], f.get64(&[vr("head.x")], 1).1[0]);
    assert_eq!(mixed[1..10], f.get64(&[502], 9).1[..]);
    assert_eq!(mixed[10], time_after(20));
    // nValues must count the elements.
    assert_eq!(f.get64(&[500], 1).0, ERROR);
    assert!(
        f.last_message()
            .contains("nValues = 1, but the value references name 9 values")
    );
    // Sets: outputs, arrays of outputs, time and out-of-range values refused, nothing changed.
    let freq = vr("gait.frequency");
    let before = f.get64(&[freq], 1).1;
    assert_eq!(f.set64(&[501], &[0.0; 9]), ERROR);
    assert_eq!(f.set64(&[0], &[1.0]), ERROR);
    assert!(f.last_message().contains("independent variable"));
    assert_eq!(f.set64(&[freq], &[99.0]), ERROR);
    assert!(f.last_message().contains("gait.frequency = 99"));
    assert_eq!(f.get64(&[freq], 1).1, before);
    assert_eq!(f.set64(&[freq], &[1.5]), OK);
    assert_eq!(f.get64(&[freq], 1).1, [1.5]);
    // Int32 and Boolean.
    let (cells, law, tail) = (vr("solver.cells"), vr("gait.law"), vr("hydro.tail_force"));
    let mut ints = [0i32; 2];
    let status =
        unsafe { (lib().fmi3GetInt32)(f.c, [cells, law].as_ptr(), 2, ints.as_mut_ptr(), 2) };
    assert_eq!(status, OK);
    let row = |vr: u32| {
        variables::variables()
            .iter()
            .find(|v| v.value_reference == vr)
            .unwrap()
    };
    assert_eq!(
        ints.map(f64::from),
        [cells, law].map(|r| variables::start_value(row(r)).unwrap())
    );
    let mut b = [7u8];
    assert_eq!(
        unsafe { (lib().fmi3GetBoolean)(f.c, [tail].as_ptr(), 1, b.as_mut_ptr(), 1) },
        OK
    );
    assert_eq!(f64::from(b[0]), variables::start_value(row(tail)).unwrap());
    // Types without variables: any value reference is unknown, none is a no-op.
    let mut x = [0.0f32];
    assert_eq!(
        unsafe { (lib().fmi3GetFloat32)(f.c, [200].as_ptr(), 1, x.as_mut_ptr(), 1) },
        ERROR
    );
    assert!(
        f.last_message()
            .contains("unknown Float32 value reference 200")
    );
    assert_eq!(
        unsafe { (lib().fmi3GetFloat32)(f.c, null(), 0, x.as_mut_ptr(), 0) },
        OK
    );
}

fn get_state(f: &Fmu) -> fmi3::fmi3FMUState {
    let mut s = null_mut();
    assert_eq!(unsafe { (lib().fmi3GetFMUState)(f.c, &mut s) }, OK);
    s
}

fn serialize(f: &Fmu, s: fmi3::fmi3FMUState) -> Vec<u8> {
    let mut size = 0usize;
    assert_eq!(
        unsafe { (lib().fmi3SerializedFMUStateSize)(f.c, s, &mut size) },
        OK
    );
    let mut bytes = vec![0u8; size];
    assert_eq!(
        unsafe { (lib().fmi3SerializeFMUState)(f.c, s, bytes.as_mut_ptr(), size) },
        OK
    );
    bytes
}

#[test]
fn fmu_states_restore_and_serialise_bit_for_bit() {
    let f = Fmu::stepping();
    f.run(0, 30);
    let mut saved = get_state(&f);
    f.run(30, 30);
    let reference = f.outputs();
    // Restore in place, step again: the same bits.
    assert_eq!(unsafe { (lib().fmi3SetFMUState)(f.c, saved) }, OK);
    assert_eq!(f.get64(&[0], 1).1, [time_after(30)]);
    f.run(30, 30);
    assert_eq!(f.outputs(), reference);
    // Serialised, then deserialised into another instance: the same bits.
    let bytes = serialize(&f, saved);
    let g = Fmu::new();
    let mut restored = null_mut();
    let status =
        unsafe { (lib().fmi3DeserializeFMUState)(g.c, bytes.as_ptr(), bytes.len(), &mut restored) };
    assert_eq!(status, OK);
    assert_eq!(unsafe { (lib().fmi3SetFMUState)(g.c, restored) }, OK);
    g.run(30, 30);
    assert_eq!(g.outputs(), reference);
    // A corrupted blob and a freed state are refused.
    let mut corrupted = bytes.clone();
    let last = corrupted.len() - 2;
    corrupted[last] ^= 1;
    let mut other = null_mut();
    let status = unsafe {
        (lib().fmi3DeserializeFMUState)(g.c, corrupted.as_ptr(), corrupted.len(), &mut other)
    };
    assert_eq!(status, ERROR);
    assert!(g.last_message().contains("corrupted"));
    let stale = saved;
    assert_eq!(unsafe { (lib().fmi3FreeFMUState)(f.c, &mut saved) }, OK);
    assert!(saved.is_null());
    assert_eq!(unsafe { (lib().fmi3SetFMUState)(f.c, stale) }, ERROR);
    assert!(f.last_message().contains("not a live FMU state"));
}

/// The FMI 2 archive's library, driven through FMI 2 for the same experiment.
fn fmi2_outputs(steps: usize) -> Vec<u64> {
    let fmu2 = common::Instance::initialized(None);
    for i in 0..steps {
        assert_eq!(
            fmu2.do_step(i as f64 * STEP, STEP),
            common::OK,
            "FMI 2 step {i}"
        );
    }
    common::bits(&fmu2.reals(&real_outputs()))
}

#[test]
fn fmi2_and_fmi3_give_the_same_numbers_bit_for_bit() {
    let so2 = entry(
        &target_dir().join("fmu").join("EelSwimmer.fmu"),
        "binaries/linux64/EelSwimmer.so",
    );
    assert_eq!(
        so2,
        entry(&fmu3_path(), SO3),
        "both archives carry the same library"
    );
    let f = Fmu::stepping();
    f.run(0, 200);
    assert_eq!(f.outputs(), fmi2_outputs(200));
}

#[test]
fn debug_logging_switches_declared_categories_and_refuses_others() {
    let f = Fmu::stepping();
    let calls = [c"logCalls".as_ptr()];
    let unknown = [c"logNothing".as_ptr()];
    // SAFETY: a live instance and valid category strings.
    assert_eq!(
        unsafe { (lib().fmi3SetDebugLogging)(f.c, 1, 1, unknown.as_ptr()) },
        ERROR
    );
    assert!(
        f.last_message().contains("logNothing"),
        "{}",
        f.last_message()
    );
    assert_eq!(f.get64(&[0], 1).0, OK);
    assert!(
        !f.last_message().starts_with("logCalls"),
        "calls are off by default"
    );
    assert_eq!(
        unsafe { (lib().fmi3SetDebugLogging)(f.c, 1, 1, calls.as_ptr()) },
        OK
    );
    assert_eq!(f.get64(&[0], 1).0, OK);
    assert_eq!(f.last_message(), "logCalls: fmi3GetFloat64");
}

#[test]
fn the_control_point_curvatures_are_one_input_array() {
    let f = Fmu::stepping();
    let values = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0];
    assert_eq!(f.set64(&[503], &values), OK);
    let scalars: Vec<u32> = (1..=8)
        .map(|i| vr(&format!("gait.curvature[{i}]")))
        .collect();
    assert_eq!(f.get64(&scalars, 8), (OK, values.to_vec()));
    assert_eq!(f.get64(&[503], 8), (OK, values.to_vec()));
    // Seven values for eight elements: refused, nothing changed.
    assert_eq!(f.set64(&[503], &values[..7]), ERROR);
    assert_eq!(f.get64(&[503], 8).1, values.to_vec());
    // An element out of range: refused by name.
    let mut far = values;
    far[5] = -60.0;
    assert_eq!(f.set64(&[503], &far), ERROR);
    assert!(
        f.last_message().contains("gait.curvature[6]"),
        "{}",
        f.last_message()
    );
    assert_eq!(f.get64(&[503], 8).1, values.to_vec());
}

/// The packaged FMI 3 archive unpacked; its resources folder with the trailing
/// separator FMI 3.0 section 2.3.1 asks for.
fn fmi3_resource_path() -> CString {
    let dir =
        std::env::temp_dir().join(format!("eelswimmer-fmi3-resources-{}", std::process::id()));
    let file = std::fs::File::open(fmu3_path()).expect("the FMI 3 archive");
    zip::ZipArchive::new(file)
        .expect("a zip archive")
        .extract(&dir)
        .expect("unpack");
    CString::new(format!("{}/resources/", dir.display())).unwrap()
}

fn get_strings(f: &Fmu, vrs: &[u32], n_values: usize) -> (fmi3Status, Vec<String>) {
    let mut values = vec![null(); n_values];
    // SAFETY: a live instance, arrays of the lengths given.
    let status = unsafe {
        (lib().fmi3GetString)(f.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), n_values)
    };
    let texts = values
        .iter()
        .filter(|p| !p.is_null())
        // SAFETY: NUL-terminated strings valid until the next call on the instance.
        .map(|&p| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
        .collect();
    (status, texts)
}

fn set_strings(f: &Fmu, vrs: &[u32], values: &[&CStr]) -> fmi3Status {
    let pointers: Vec<_> = values.iter().map(|v| v.as_ptr()).collect();
    // SAFETY: a live instance, arrays of the lengths given.
    unsafe {
        (lib().fmi3SetString)(
            f.c,
            vrs.as_ptr(),
            vrs.len(),
            pointers.as_ptr(),
            pointers.len(),
        )
    }
}

#[test]
fn body_profile_is_a_string_found_through_the_resource_path() {
    let log: Box<Log> = Box::default();
    let path = fmi3_resource_path();
    // SAFETY: valid strings and callback; the log outlives the instance.
    let c = unsafe {
        (lib().fmi3InstantiateCoSimulation)(
            c"eel".as_ptr(),
            token().as_ptr(),
            path.as_ptr(),
            0,
            0,
            0,
            0,
            null(),
            0,
            &*log as *const Log as *mut c_void,
            Some(record),
            None,
        )
    };
    assert!(!c.is_null(), "{:?}", log.lock().unwrap());
    let f = Fmu { c, log };
    let profile = vr("body.profile");
    // Set before initialisation, read in initialisation mode (the standard's states).
    assert_eq!(set_strings(&f, &[profile], &[c"paper_default"]), OK);
    assert_eq!(f.enter_init(0.0, None), OK);
    assert_eq!(
        get_strings(&f, &[profile], 1),
        (OK, vec!["paper_default".into()])
    );
    assert_eq!(set_strings(&f, &[profile], &[c"anguilliform"]), OK);
    assert_eq!(
        get_strings(&f, &[profile], 2).0,
        ERROR,
        "nValues must be nvr"
    );
    assert!(
        f.last_message().contains("nValues = 2"),
        "{}",
        f.last_message()
    );
    assert_eq!(
        get_strings(&f, &[profile], 1),
        (OK, vec!["anguilliform".into()])
    );
    // SAFETY: a live instance.
    assert_eq!(
        unsafe { (lib().fmi3ExitInitializationMode)(f.c) },
        OK,
        "{:?}",
        f.messages()
    );
    f.run(0, 300);
    let x = f.get64(&[vr("head.x")], 1).1[0];
    assert!(x > 0.3, "the anguilliform body swam to x = {x} in 3 s");
    assert_eq!(
        set_strings(&f, &[profile], &[c""]),
        ERROR,
        "a fixed parameter"
    );
}

/// Model exchange is told where the resources are too (both FMI 3 instantiation
/// functions go through one constructor): a shipped profile loads, and the
/// tabulated body's initial state differs from the parametric one.
#[test]
fn a_shipped_profile_loads_through_model_exchange_as_through_co_simulation() {
    let path = fmi3_resource_path();
    let (c, log) = Fmu::try_new_me_at(&token(), Some(&path));
    assert!(!c.is_null(), "{:?}", log.lock().unwrap());
    let f = Fmu { c, log };
    let parametric = Fmu::new_me();
    for (fmu, profile) in [(&f, c"anguilliform"), (&parametric, c"")] {
        assert_eq!(set_strings(fmu, &[vr("body.profile")], &[profile]), OK);
        assert_eq!(fmu.enter_init(0.0, None), OK);
        // SAFETY: a live instance.
        let exit = unsafe { (lib().fmi3ExitInitializationMode)(fmu.c) };
        assert_eq!(exit, OK, "{profile:?}: {:?}", fmu.messages());
    }
    assert_ne!(
        bits(&f.dx()),
        bits(&parametric.dx()),
        "the profile shapes the body"
    );
}

// ---------------------------------------------------------------------------
// Model exchange
// ---------------------------------------------------------------------------

use eelswimmer::fmu::exchange::{FIRST_DERIVATIVE, FIRST_STATE, STATES};

/// The value reference FMI 3 gives the event indicator.
const EVENT_INDICATOR: u32 = eelswimmer::fmu::arrays::EVENT_INDICATOR_VALUE_REFERENCE;

/// The out-arguments of fmi3UpdateDiscreteStates.
#[derive(Debug, Default, PartialEq)]
struct Update {
    need_update: u8,
    terminate: u8,
    nominals_changed: u8,
    values_changed: u8,
    next_time_defined: u8,
    next_time: f64,
}

impl Fmu {
    fn update(&self) -> (fmi3Status, Update) {
        let mut u = Update::default();
        let status = unsafe {
            (lib().fmi3UpdateDiscreteStates)(
                self.c,
                &mut u.need_update,
                &mut u.terminate,
                &mut u.nominals_changed,
                &mut u.values_changed,
                &mut u.next_time_defined,
                &mut u.next_time,
            )
        };
        (status, u)
    }

    /// Initialised from 0 and in continuous-time mode, as fmpy leaves it.
    fn continuous() -> Fmu {
        let f = Fmu::new_me();
        assert_eq!(f.enter_init(0.0, None), OK);
        assert_eq!(unsafe { (lib().fmi3ExitInitializationMode)(f.c) }, OK);
        assert_eq!(f.update(), (OK, Update::default()));
        assert_eq!(unsafe { (lib().fmi3EnterContinuousTimeMode)(f.c) }, OK);
        f
    }

    fn vector(
        &self,
        get: unsafe extern "C" fn(fmi3Instance, *mut f64, usize) -> fmi3Status,
        n: usize,
    ) -> (fmi3Status, Vec<f64>) {
        let mut v = vec![f64::NAN; n];
        (unsafe { get(self.c, v.as_mut_ptr(), n) }, v)
    }

    fn x(&self) -> Vec<f64> {
        let (s, x) = self.vector(lib().fmi3GetContinuousStates, STATES);
        assert_eq!(s, OK, "{:?}", self.messages());
        x
    }

    fn dx(&self) -> Vec<f64> {
        let (s, dx) = self.vector(lib().fmi3GetContinuousStateDerivatives, STATES);
        assert_eq!(s, OK, "{:?}", self.messages());
        dx
    }

    fn set_x(&self, x: &[f64]) -> fmi3Status {
        unsafe { (lib().fmi3SetContinuousStates)(self.c, x.as_ptr(), x.len()) }
    }

    fn set_time(&self, t: f64) -> fmi3Status {
        unsafe { (lib().fmi3SetTime)(self.c, t) }
    }

    fn completed(&self) -> (fmi3Status, u8, u8) {
        let (mut enter, mut terminate) = (9u8, 9u8);
        let s =
            unsafe { (lib().fmi3CompletedIntegratorStep)(self.c, 1, &mut enter, &mut terminate) };
        (s, enter, terminate)
    }

    fn directional(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
    ) -> (fmi3Status, Vec<f64>) {
        let mut out = vec![f64::NAN; unknowns.len()];
        let s = unsafe {
            (lib().fmi3GetDirectionalDerivative)(
                self.c,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                seed.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        (s, out)
    }

    fn count(&self, get: unsafe extern "C" fn(fmi3Instance, *mut usize) -> fmi3Status) -> usize {
        let mut n = usize::MAX;
        assert_eq!(unsafe { get(self.c, &mut n) }, OK, "{:?}", self.messages());
        n
    }

    /// Explicit Euler over `steps` steps of `h` from `t0`, with the event
    /// handling of a master (event mode when the indicator changes sign).
    fn euler(&self, t0: f64, steps: usize, h: f64) -> usize {
        let mut events = 0;
        let mut z = self.vector(lib().fmi3GetEventIndicators, 1).1[0];
        for k in 1..=steps {
            let (x, dx) = (self.x(), self.dx());
            let next: Vec<f64> = x.iter().zip(&dx).map(|(x, d)| x + h * d).collect();
            assert_eq!(self.set_time(t0 + k as f64 * h), OK);
            assert_eq!(self.set_x(&next), OK, "{:?}", self.messages());
            let (s, enter, _) = self.completed();
            assert_eq!((s, enter), (OK, 0));
            let z_now = self.vector(lib().fmi3GetEventIndicators, 1).1[0];
            if (z < 0.0) != (z_now < 0.0) {
                events += 1;
                assert_eq!(unsafe { (lib().fmi3EnterEventMode)(self.c) }, OK);
                assert_eq!(self.update().0, OK);
                assert_eq!(unsafe { (lib().fmi3EnterContinuousTimeMode)(self.c) }, OK);
            }
            z = self.vector(lib().fmi3GetEventIndicators, 1).1[0];
        }
        events
    }
}

/// fmi3SetFloat64 on continuous states is fmi3SetContinuousStates element by
/// element in continuous-time mode (as importers such as CasADi set them);
/// a derivative stays refused.
#[test]
fn states_set_through_fmi3_set_float64_equal_the_state_vector_setter() {
    let by_vector = Fmu::new_me();
    let by_name = Fmu::new_me();
    for f in [&by_vector, &by_name] {
        assert_eq!(f.enter_init(0.0, None), OK);
        assert_eq!(unsafe { (lib().fmi3ExitInitializationMode)(f.c) }, OK);
        assert_eq!(f.update().0, OK);
        assert_eq!(unsafe { (lib().fmi3EnterContinuousTimeMode)(f.c) }, OK);
    }
    let mut x = by_vector.x();
    x[0] += 0.5;
    x[11] = -0.2;
    assert_eq!(by_vector.set_x(&x), OK);
    let first = eelswimmer::fmu::exchange::FIRST_STATE;
    assert_eq!(by_name.set64(&[first, first + 11], &[x[0], x[11]]), OK);
    assert_eq!(bits(&by_name.x()), bits(&x));
    assert_eq!(bits(&by_name.dx()), bits(&by_vector.dx()));
    let derivative = eelswimmer::fmu::exchange::FIRST_DERIVATIVE;
    assert_eq!(by_name.set64(&[derivative], &[1.0]), ERROR);
    assert!(
        by_name.last_message().contains("state derivative"),
        "{}",
        by_name.last_message()
    );
}

/// An illegal call: fmi3Error, logged with the function's name, and nothing changed.
fn illegal(f: &Fmu, status: fmi3Status, name: &str) {
    assert_eq!(status, ERROR, "{name}");
    assert!(
        f.messages()
            .iter()
            .any(|m| m.contains("illegal call sequence") && m.contains(name)),
        "{name}: {:?}",
        f.messages()
    );
    f.log.lock().unwrap().clear();
}

#[test]
fn the_model_exchange_state_machine_is_enforced_and_illegal_calls_leave_the_instance_usable() {
    let f = Fmu::new_me();
    // Counts are known from instantiation on.
    assert_eq!(f.count(lib().fmi3GetNumberOfContinuousStates), STATES);
    assert_eq!(f.count(lib().fmi3GetNumberOfEventIndicators), 1);
    // Instantiated: no ME call but the counts.
    illegal(
        &f,
        unsafe { (lib().fmi3EnterContinuousTimeMode)(f.c) },
        "fmi3EnterContinuousTimeMode",
    );
    illegal(&f, f.set_time(0.5), "fmi3SetTime");
    illegal(
        &f,
        f.vector(lib().fmi3GetContinuousStates, STATES).0,
        "fmi3GetContinuousStates",
    );
    assert_eq!(f.enter_init(0.0, None), OK);
    illegal(&f, f.update().0, "fmi3UpdateDiscreteStates");
    assert_eq!(unsafe { (lib().fmi3ExitInitializationMode)(f.c) }, OK);
    // Event mode: no DoStep, no SetContinuousStates, no CompletedIntegratorStep.
    let (mut e, mut t, mut r, mut last) = (0u8, 0u8, 0u8, 0.0);
    illegal(
        &f,
        unsafe { (lib().fmi3DoStep)(f.c, 0.0, 0.01, 0, &mut e, &mut t, &mut r, &mut last) },
        "fmi3DoStep",
    );
    let x0 = f.x();
    illegal(&f, f.set_x(&x0), "fmi3SetContinuousStates");
    illegal(&f, f.completed().0, "fmi3CompletedIntegratorStep");
    assert_eq!(f.update(), (OK, Update::default()));
    assert_eq!(unsafe { (lib().fmi3EnterContinuousTimeMode)(f.c) }, OK);
    // Continuous-time mode: no event update, no re-entry into initialisation.
    illegal(&f, f.update().0, "fmi3UpdateDiscreteStates");
    illegal(&f, f.enter_init(0.0, None), "fmi3EnterInitializationMode");
    // The nominals are the model's, whatever the state.
    let (s, nominals) = f.vector(lib().fmi3GetNominalsOfContinuousStates, STATES);
    let expected: Vec<f64> = (0..STATES)
        .map(eelswimmer::fmu::exchange::nominal)
        .collect();
    assert_eq!((s, nominals), (OK, expected));
    // Still usable: the derivatives of the unchanged state are the same.
    let dx = f.dx();
    assert_eq!(f.set_x(&x0), OK);
    assert_eq!(bits(&f.dx()), bits(&dx));
    // A wrong length names the argument and changes nothing.
    assert_eq!(f.set_x(&x0[..3]), ERROR);
    let expected = format!("nx = 3, but the model has {STATES}");
    assert!(f.last_message().contains(&expected), "{}", f.last_message());
    assert_eq!(bits(&f.x()), bits(&x0));
    // Time and event indicator read as variables.
    assert_eq!(f.set_time(0.25), OK);
    let (s, v) = f.get64(&[0, EVENT_INDICATOR], 2);
    let z = f.vector(lib().fmi3GetEventIndicators, 1).1;
    assert_eq!((s, v[0], v[1].to_bits()), (OK, 0.25, z[0].to_bits()));
    assert_eq!(unsafe { (lib().fmi3EnterEventMode)(f.c) }, OK);
    assert_eq!(unsafe { (lib().fmi3Terminate)(f.c) }, OK);
    let (s, _) = f.vector(lib().fmi3GetContinuousStateDerivatives, STATES);
    assert_eq!(s, OK, "derivatives may be read after termination");
}

#[test]
fn a_co_simulation_instance_refuses_model_exchange_by_name() {
    let f = Fmu::stepping();
    let s = f.vector(lib().fmi3GetContinuousStates, STATES).0;
    assert_eq!(s, ERROR);
    assert!(f.last_message().contains(
        "fmi3GetContinuousStates: not supported (model exchange; this instance is co-simulation)"
    ));
    assert_eq!(unsafe { (lib().fmi3EnterEventMode)(f.c) }, ERROR);
    f.run(0, 3);
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// An FMI 2 model-exchange instance of the FMI 2 archive, initialised, in
/// continuous-time mode.
fn fmi2_me() -> common::Instance {
    let log = Box::new(common::Log::default());
    let callbacks = common::callbacks_for(&log);
    let c = common::instantiate_raw(
        Some("me2"),
        common::MODEL_EXCHANGE,
        Some(common::guid()),
        Some(&callbacks),
        false,
    );
    assert!(!c.is_null(), "{}", log.dump());
    let inst = common::Instance { c, log };
    assert_eq!(inst.setup(0.0, None), common::OK);
    assert_eq!(inst.enter_init(), common::OK);
    assert_eq!(inst.exit_init(), common::OK);
    let mut info = fmi_importer::fmi2::fmi2EventInfo::default();
    let api = common::api();
    assert_eq!(
        unsafe { (api.fmi2NewDiscreteStates)(inst.c, &mut info) },
        common::OK
    );
    assert_eq!(
        unsafe { (api.fmi2EnterContinuousTimeMode)(inst.c) },
        common::OK
    );
    inst
}

#[test]
fn derivatives_and_directional_derivatives_equal_fmi2_bit_for_bit() {
    let f3 = Fmu::continuous();
    let f2 = fmi2_me();
    let api = common::api();
    // The same state, moved off the start so that every term is non-zero.
    let mut x = f3.x();
    for (i, xi) in x.iter_mut().enumerate() {
        *xi += 1e-3 * ((i * 7919) % 13) as f64 / 13.0;
    }
    for (t, h) in [(0.0, 0.0), (0.37, 0.0)] {
        let _ = h;
        assert_eq!(f3.set_time(t), OK);
        assert_eq!(unsafe { (api.fmi2SetTime)(f2.c, t) }, common::OK);
        assert_eq!(f3.set_x(&x), OK);
        assert_eq!(
            unsafe { (api.fmi2SetContinuousStates)(f2.c, x.as_ptr(), x.len()) },
            common::OK
        );
        let mut dx2 = vec![0.0; STATES];
        assert_eq!(
            unsafe { (api.fmi2GetDerivatives)(f2.c, dx2.as_mut_ptr(), STATES) },
            common::OK
        );
        assert_eq!(bits(&f3.dx()), bits(&dx2), "t = {t}");
        // Every column of the Jacobian of the derivatives over states and inputs.
        let unknowns: Vec<u32> = (0..STATES as u32).map(|i| FIRST_DERIVATIVE + i).collect();
        let inputs: Vec<u32> = variables::variables()
            .iter()
            .filter(|v| v.causality == Causality::Input && v.var_type == VarType::Real)
            .map(|v| v.value_reference)
            .collect();
        let knowns = (0..STATES as u32).map(|i| FIRST_STATE + i).chain(inputs);
        for known in knowns {
            let (s3, d3) = f3.directional(&unknowns, &[known], &[1.0]);
            assert_eq!(s3, OK, "{:?}", f3.messages());
            let mut d2 = vec![0.0; STATES];
            let s2 = unsafe {
                (api.fmi2GetDirectionalDerivative)(
                    f2.c,
                    unknowns.as_ptr(),
                    unknowns.len(),
                    &known,
                    1,
                    [1.0].as_ptr(),
                    d2.as_mut_ptr(),
                )
            };
            assert_eq!(s2, common::OK);
            assert_eq!(bits(&d3), bits(&d2), "column of {known}");
        }
    }
    // Lengths that do not match the value references are refused by name.
    let (s, _) = f3.directional(&[FIRST_DERIVATIVE], &[FIRST_STATE, FIRST_STATE + 1], &[1.0]);
    assert_eq!(s, ERROR);
    assert!(f3.last_message().contains("nSeed = 1"));
}

#[test]
fn an_fmu_state_taken_in_continuous_time_restores_and_serialises_bit_for_bit() {
    let f = Fmu::continuous();
    let h = 1e-3;
    f.euler(0.0, 200, h);
    let mut saved = get_state(&f);
    let events = f.euler(200.0 * h, 400, h);
    assert!(events > 0, "the run crosses cycle samples");
    let (x_ref, out_ref) = (bits(&f.x()), f.outputs());
    // Restored in place, in event mode meanwhile: back to continuous time.
    assert_eq!(unsafe { (lib().fmi3EnterEventMode)(f.c) }, OK);
    assert_eq!(unsafe { (lib().fmi3SetFMUState)(f.c, saved) }, OK);
    assert_eq!(f.get64(&[0], 1).1, [200.0 * h]);
    assert_eq!(f.euler(200.0 * h, 400, h), events);
    assert_eq!(
        (bits(&f.x()), f.outputs()),
        (x_ref.clone(), out_ref.clone())
    );
    // Serialised, then deserialised into a fresh ME instance.
    let bytes = serialize(&f, saved);
    let g = Fmu::new_me();
    let mut restored = null_mut();
    let status =
        unsafe { (lib().fmi3DeserializeFMUState)(g.c, bytes.as_ptr(), bytes.len(), &mut restored) };
    assert_eq!(status, OK);
    assert_eq!(unsafe { (lib().fmi3SetFMUState)(g.c, restored) }, OK);
    assert_eq!(g.euler(200.0 * h, 400, h), events);
    assert_eq!((bits(&g.x()), g.outputs()), (x_ref, out_ref));
    assert_eq!(unsafe { (lib().fmi3FreeFMUState)(f.c, &mut saved) }, OK);
}

/// The model-exchange states an importer can reach (FMI 3.0 section 3.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum MeState {
    Instantiated,
    Initialization,
    Event,
    ContinuousTime,
    Terminated,
}

const ME_STATES: [MeState; 5] = [
    MeState::Instantiated,
    MeState::Initialization,
    MeState::Event,
    MeState::ContinuousTime,
    MeState::Terminated,
];

fn me_in(state: MeState) -> Fmu {
    let f = Fmu::new_me();
    let ok = |s: fmi3Status| assert_eq!(s, OK, "driving to {state:?}: {:?}", f.messages());
    if state != MeState::Instantiated {
        ok(f.enter_init(0.0, None));
    }
    if matches!(
        state,
        MeState::Event | MeState::ContinuousTime | MeState::Terminated
    ) {
        ok(unsafe { (lib().fmi3ExitInitializationMode)(f.c) });
    }
    if state == MeState::ContinuousTime {
        ok(f.update().0);
        ok(unsafe { (lib().fmi3EnterContinuousTimeMode)(f.c) });
    }
    if state == MeState::Terminated {
        ok(unsafe { (lib().fmi3Terminate)(f.c) });
    }
    f.log.lock().unwrap().clear();
    f
}

/// One row: the function's C name, a call of it, and the states in which the
/// standard allows it, written here from the standard's state machine (FMI
/// 3.0 section 3.2, as the Reference FMUs' `fmi3Functions.c` encodes it), not
/// from the FMU's table: the four state-vector getters are allowed in
/// Initialization Mode too.
type Call = fn(&Fmu) -> fmi3Status;

fn me_rows() -> Vec<(&'static str, Call, &'static [MeState])> {
    use MeState::*;
    const RUNNING: &[MeState] = &[Event, ContinuousTime];
    const READ: &[MeState] = &[Initialization, Event, ContinuousTime, Terminated];
    vec![
        (
            "fmi3EnterInitializationMode",
            |f| f.enter_init(0.0, None),
            &[Instantiated],
        ),
        (
            "fmi3ExitInitializationMode",
            |f| unsafe { (lib().fmi3ExitInitializationMode)(f.c) },
            &[Initialization],
        ),
        (
            "fmi3EnterEventMode",
            |f| unsafe { (lib().fmi3EnterEventMode)(f.c) },
            RUNNING,
        ),
        ("fmi3UpdateDiscreteStates", |f| f.update().0, &[Event]),
        (
            "fmi3EnterContinuousTimeMode",
            |f| unsafe { (lib().fmi3EnterContinuousTimeMode)(f.c) },
            &[Event],
        ),
        (
            "fmi3CompletedIntegratorStep",
            |f| f.completed().0,
            &[ContinuousTime],
        ),
        ("fmi3SetTime", |f| f.set_time(0.0), RUNNING),
        (
            "fmi3SetContinuousStates",
            |f| f.set_x(&resting_state()),
            &[ContinuousTime],
        ),
        (
            "fmi3GetContinuousStates",
            |f| f.vector(lib().fmi3GetContinuousStates, STATES).0,
            READ,
        ),
        (
            "fmi3GetContinuousStateDerivatives",
            |f| f.vector(lib().fmi3GetContinuousStateDerivatives, STATES).0,
            READ,
        ),
        (
            "fmi3GetEventIndicators",
            |f| f.vector(lib().fmi3GetEventIndicators, 1).0,
            READ,
        ),
        (
            "fmi3GetNominalsOfContinuousStates",
            |f| f.vector(lib().fmi3GetNominalsOfContinuousStates, STATES).0,
            READ,
        ),
        (
            "fmi3GetNumberOfContinuousStates",
            |f| {
                let mut n = 0;
                unsafe { (lib().fmi3GetNumberOfContinuousStates)(f.c, &mut n) }
            },
            &ME_STATES,
        ),
        (
            "fmi3GetNumberOfEventIndicators",
            |f| {
                let mut n = 0;
                unsafe { (lib().fmi3GetNumberOfEventIndicators)(f.c, &mut n) }
            },
            &ME_STATES,
        ),
        ("fmi3GetFloat64", |f| f.get64(&[vr("head.x")], 1).0, READ),
        (
            "fmi3GetDirectionalDerivative",
            |f| f.directional(&[FIRST_DERIVATIVE], &[FIRST_STATE], &[1.0]).0,
            READ,
        ),
        (
            "fmi3SetFloat64",
            |f| f.set64(&[vr("gait.turn_curvature")], &[0.1]),
            &[Instantiated, Initialization, Event, ContinuousTime],
        ),
        ("fmi3DoStep", |f| f.step(0.0, STEP).0, &[]),
        (
            "fmi3Terminate",
            |f| unsafe { (lib().fmi3Terminate)(f.c) },
            RUNNING,
        ),
        (
            "fmi3Reset",
            |f| unsafe { (lib().fmi3Reset)(f.c) },
            &ME_STATES,
        ),
    ]
}

#[test]
fn every_model_exchange_function_in_every_state_answers_as_the_standard_says() {
    let mut checked = 0;
    for state in ME_STATES {
        for (name, call, allowed) in me_rows() {
            let f = me_in(state);
            let status = call(&f);
            if allowed.contains(&state) {
                assert_eq!(status, OK, "{name} in {state:?}: {:?}", f.messages());
            } else {
                assert_eq!(status, ERROR, "{name} in {state:?}");
                assert!(
                    f.messages()
                        .iter()
                        .any(|m| m.contains("illegal call sequence") && m.contains(name)),
                    "{name} in {state:?}: {:?}",
                    f.messages()
                );
                // Refused, and still usable: the counts are always answered.
                let mut n = 0;
                let s = unsafe { (lib().fmi3GetNumberOfContinuousStates)(f.c, &mut n) };
                assert_eq!((s, n), (OK, STATES));
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 5 * 20);
}

/// In Initialization Mode the state-vector getters answer the state as set so
/// far: the one fmi3GetFloat64 gives for the state variables, moved by a
/// parameter set there, and the one model exchange then starts from.
#[test]
fn state_vector_getters_in_initialization_mode_answer_the_state_as_set_so_far() {
    let f = Fmu::new_me();
    assert_eq!(f.enter_init(0.0, None), OK);
    let default_x = f.x();
    assert_eq!(f.set64(&[vr("initial.x")], &[0.25]), OK);
    let x = f.x();
    let dx = f.dx();
    let (s, nominals) = f.vector(lib().fmi3GetNominalsOfContinuousStates, STATES);
    assert_eq!(s, OK, "{:?}", f.messages());
    let (s, z) = f.vector(lib().fmi3GetEventIndicators, 1);
    assert_eq!(s, OK, "{:?}", f.messages());
    assert_ne!(bits(&x), bits(&default_x), "initial.x moved the state");
    let state_vrs: Vec<u32> = (0..STATES as u32).map(|i| FIRST_STATE + i).collect();
    let (s, by_value) = f.get64(&state_vrs, STATES);
    assert_eq!(s, OK);
    assert_eq!(bits(&x), bits(&by_value));
    assert!(x.iter().chain(&dx).chain(&nominals).all(|v| v.is_finite()));

    assert_eq!(unsafe { (lib().fmi3ExitInitializationMode)(f.c) }, OK);
    assert_eq!(bits(&f.x()), bits(&x));
    assert_eq!(bits(&f.dx()), bits(&dx));
    let (_, nominals_after) = f.vector(lib().fmi3GetNominalsOfContinuousStates, STATES);
    assert_eq!(bits(&nominals_after), bits(&nominals));
    let (_, z_after) = f.vector(lib().fmi3GetEventIndicators, 1);
    assert_eq!(bits(&z_after), bits(&z));
}

/// A state the model takes: the default swimmer's initial state (an all-zero
/// vector has no attitude and no wavelength, and is refused).
fn resting_state() -> [f64; STATES] {
    let swimmer = eelswimmer::Swimmer::new(Default::default(), Default::default());
    *swimmer.expect("the default swimmer").state()
}

/// The FMI 3 archive's side of the recorded outputs (`tests/recorded/mod.rs`).
struct Fmi3(Fmu);

impl Fmi3 {
    fn initialised(f: Fmu, start: &[(&variables::Variable, f64)]) -> Fmu {
        for &(v, value) in start {
            let status = match v.var_type {
                VarType::Integer => unsafe {
                    (lib().fmi3SetInt32)(f.c, &v.value_reference, 1, &(value as i32), 1)
                },
                _ => f.set64(&[v.value_reference], &[value]),
            };
            assert_eq!(status, OK, "{} = {value}: {:?}", v.name, f.messages());
        }
        assert_eq!(f.enter_init(0.0, None), OK, "{:?}", f.messages());
        assert_eq!(unsafe { (lib().fmi3ExitInitializationMode)(f.c) }, OK);
        f
    }
}

impl recorded::Binding for Fmi3 {
    fn co_simulation(start: &[(&variables::Variable, f64)]) -> Self {
        Fmi3(Fmi3::initialised(Fmu::new(), start))
    }

    fn model_exchange(start: &[(&variables::Variable, f64)]) -> Self {
        let f = Fmi3::initialised(Fmu::new_me(), start);
        assert_eq!(f.update(), (OK, Update::default()));
        assert_eq!(unsafe { (lib().fmi3EnterContinuousTimeMode)(f.c) }, OK);
        Fmi3(f)
    }

    fn set_real(&self, vr: u32, value: f64) {
        assert_eq!(self.0.set64(&[vr], &[value]), OK, "{:?}", self.0.messages());
    }

    fn do_step(&self, t: f64, h: f64) {
        assert_eq!(
            self.0.step(t, h).0,
            OK,
            "step from {t}: {:?}",
            self.0.messages()
        );
    }

    fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        let (status, values) = self.0.get64(vrs, vrs.len());
        assert_eq!(status, OK, "{:?}", self.0.messages());
        values
    }

    fn states(&self) -> Vec<f64> {
        self.0.x()
    }

    fn derivatives(&self) -> Vec<f64> {
        self.0.dx()
    }

    fn set_time(&self, t: f64) {
        assert_eq!(self.0.set_time(t), OK);
    }

    fn set_states(&self, x: &[f64]) {
        assert_eq!(self.0.set_x(x), OK, "{:?}", self.0.messages());
    }

    fn completed_integrator_step(&self) {
        assert_eq!(self.0.completed(), (OK, 0, 0), "{:?}", self.0.messages());
    }

    fn directional(&self, unknowns: &[u32], knowns: &[u32], seed: &[f64]) -> Vec<f64> {
        let (status, out) = self.0.directional(unknowns, knowns, seed);
        assert_eq!(status, OK, "{:?}", self.0.messages());
        out
    }
}

#[test]
fn fmi3_outputs_are_bit_identical_to_the_recorded_ones() {
    recorded::check(&recorded::record::<Fmi3>(), "FMI 3");
}

// ---------------------------------------------------------------------------
// Model exchange at degenerate states (`common::degenerate`)
// ---------------------------------------------------------------------------

use common::degenerate::{self, Exchange, Reading, Setter, Sweep};

type VectorGetter3 = unsafe extern "C" fn(fmi3Instance, *mut f64, usize) -> fmi3Status;

fn all_of(var_type: VarType) -> Vec<u32> {
    variables::variables()
        .iter()
        .filter(|v| v.var_type == var_type)
        .map(|v| v.value_reference)
        .collect()
}

impl Fmu {
    /// Runs `call`, returning what it logged.
    fn logged<T>(&self, call: impl FnOnce() -> T) -> (T, Vec<String>) {
        self.log.lock().unwrap().clear();
        let result = call();
        (result, self.messages())
    }

    fn reading(
        &self,
        getter: &'static str,
        call: impl FnOnce() -> (fmi3Status, Vec<f64>),
    ) -> Reading {
        let ((status, values), messages) = self.logged(call);
        Reading {
            getter,
            ok: status == OK,
            values,
            messages,
        }
    }

    /// Time, the event indicator and every Float64 scalar.
    fn every_float64(&self) -> (fmi3Status, Vec<f64>) {
        let mut vrs = vec![0, EVENT_INDICATOR];
        vrs.extend(all_of(VarType::Real));
        self.get64(&vrs, vrs.len())
    }

    fn every_int32(&self) -> (fmi3Status, Vec<f64>) {
        let vrs = all_of(VarType::Integer);
        let mut v = vec![0i32; vrs.len()];
        let s = unsafe {
            (lib().fmi3GetInt32)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len())
        };
        (s, v.into_iter().map(f64::from).collect())
    }

    fn every_boolean(&self) -> (fmi3Status, Vec<f64>) {
        let vrs = all_of(VarType::Boolean);
        let mut v = vec![0u8; vrs.len()];
        let s = unsafe {
            (lib().fmi3GetBoolean)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len())
        };
        (s, v.into_iter().map(f64::from).collect())
    }

    /// A dense seed: every state and Float64 input moved at once, every
    /// derivative and Float64 output asked for.
    fn dense_directional_derivative(&self) -> (fmi3Status, Vec<f64>) {
        let mut unknowns: Vec<u32> = (0..STATES as u32).map(|i| FIRST_DERIVATIVE + i).collect();
        unknowns.extend(real_outputs());
        let mut knowns = degenerate::state_references();
        knowns.extend(
            variables::variables()
                .iter()
                .filter(|v| v.var_type == VarType::Real && v.causality == Causality::Input)
                .map(|v| v.value_reference),
        );
        self.directional(&unknowns, &knowns, &vec![1.0; knowns.len()])
    }

    /// fmi3GetFMUState, then its serialisation (as bytes).
    fn serialised_state(&self) -> (fmi3Status, Vec<f64>) {
        let mut state = null_mut();
        let s = unsafe { (lib().fmi3GetFMUState)(self.c, &mut state) };
        if s != OK {
            return (s, Vec::new());
        }
        let mut size = 0usize;
        let mut s = unsafe { (lib().fmi3SerializedFMUStateSize)(self.c, state, &mut size) };
        let mut bytes = vec![0u8; size];
        if s == OK {
            s = unsafe { (lib().fmi3SerializeFMUState)(self.c, state, bytes.as_mut_ptr(), size) };
        }
        assert_eq!(unsafe { (lib().fmi3FreeFMUState)(self.c, &mut state) }, OK);
        (s, bytes.into_iter().map(f64::from).collect())
    }

    fn vector_reading(&self, getter: &'static str, get: VectorGetter3, n: usize) -> Reading {
        self.reading(getter, || self.vector(get, n))
    }
}

impl Exchange for Fmu {
    fn set(&self, setter: Setter, x: &[f64]) -> (bool, Vec<String>) {
        let (status, messages) = self.logged(|| match setter {
            Setter::Vector => self.set_x(x),
            Setter::StateVariables => self.set64(&degenerate::state_references(), x),
        });
        (status == OK, messages)
    }

    fn readings(&self) -> Vec<Reading> {
        let l = lib();
        vec![
            self.reading("fmi3GetFloat64", || self.every_float64()),
            self.reading("fmi3GetInt32", || self.every_int32()),
            self.reading("fmi3GetBoolean", || self.every_boolean()),
            self.vector_reading(
                "fmi3GetContinuousStateDerivatives",
                l.fmi3GetContinuousStateDerivatives,
                STATES,
            ),
            self.vector_reading("fmi3GetEventIndicators", l.fmi3GetEventIndicators, 1),
            self.vector_reading("fmi3GetContinuousStates", l.fmi3GetContinuousStates, STATES),
            self.vector_reading(
                "fmi3GetNominalsOfContinuousStates",
                l.fmi3GetNominalsOfContinuousStates,
                STATES,
            ),
            self.reading("fmi3GetDirectionalDerivative", || {
                self.dense_directional_derivative()
            }),
            self.reading("fmi3GetFMUState and fmi3SerializeFMUState", || {
                self.serialised_state()
            }),
        ]
    }
}

#[test]
fn no_fmi3_getter_answers_a_non_finite_value_with_ok_at_a_degenerate_state() {
    let base = Fmu::continuous().x();
    let mut sweep = Sweep::default();
    for case in degenerate::degenerate_states(&base) {
        for setter in [Setter::Vector, Setter::StateVariables] {
            sweep.check(&Fmu::continuous(), setter, &base, &case);
        }
    }
    eprintln!("refused {}, accepted {}", sweep.refused, sweep.accepted);
    sweep.assert_clean();
}
