//! Shared importer for the FMI tests: loads the PACKAGED shared library with
//! the importer binding of crate `fmi-importer` (libloading, every symbol
//! resolved by name), exactly as a master would, and wraps the C calls.
//!
//! Library lookup, in order:
//! 1. `$EELSWIMMER_SO`: a shared library to load directly (development, before packaging);
//! 2. `$EELSWIMMER_FMU`, else `target/fmu/EelSwimmer.fmu`: `binaries/linux64/EelSwimmer.so`
//!    is extracted with the zip crate into a fresh temporary directory.
//!
//! Logger: the standard's `fmi2CallbackLogger` is variadic, which stable Rust
//! cannot define; `fmi_importer::fmi2::callbacks` passes a callback with the
//! five fixed parameters (see `variadic_logger` there for why that is sound).
//! [`Log`] records what it receives, unescaped for convenience.
#![allow(dead_code, non_snake_case)]

pub mod degenerate;

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

use fmi_importer::fmi2::{self, Library};
pub use fmi_importer::fmi2::{fmi2CallbackFunctions as Callbacks, fmi2Status};

pub type Component = fmi2::fmi2Component;
pub type FmuState = fmi2::fmi2FMUstate;
pub type Vr = fmi2::fmi2ValueReference;
pub type Status = fmi2Status;

pub const OK: Status = fmi2Status::fmi2OK;
pub const WARNING: Status = fmi2Status::fmi2Warning;
pub const DISCARD: Status = fmi2Status::fmi2Discard;
pub const ERROR: Status = fmi2Status::fmi2Error;
pub const FATAL: Status = fmi2Status::fmi2Fatal;

pub const MODEL_EXCHANGE: c_int = fmi2::FMI2_MODEL_EXCHANGE;
pub const CO_SIMULATION: c_int = fmi2::FMI2_CO_SIMULATION;

pub const DO_STEP_STATUS: c_int = fmi2::FMI2_DO_STEP_STATUS;
pub const PENDING_STATUS: c_int = fmi2::FMI2_PENDING_STATUS;
pub const LAST_SUCCESSFUL_TIME: c_int = fmi2::FMI2_LAST_SUCCESSFUL_TIME;
pub const TERMINATED: c_int = fmi2::FMI2_TERMINATED;

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target"))
}

/// `$EELSWIMMER_FMU`, else `target/fmu/EelSwimmer.fmu`.
pub fn packaged_fmu() -> PathBuf {
    std::env::var_os("EELSWIMMER_FMU")
        .map(PathBuf::from)
        .unwrap_or_else(|| target_dir().join("fmu").join("EelSwimmer.fmu"))
}

/// The text of one entry of the packaged FMU.
pub fn packaged_text(entry: &str) -> String {
    let fmu = packaged_fmu();
    let file = std::fs::File::open(&fmu).unwrap_or_else(|e| panic!("{}: {e}", fmu.display()));
    let mut archive = zip::ZipArchive::new(file).expect("the FMU is a zip archive");
    let mut text = String::new();
    std::io::Read::read_to_string(&mut archive.by_name(entry).expect(entry), &mut text)
        .expect("UTF-8 entry");
    text
}

/// Extracts the shared library from the FMU into a fresh directory.
fn extract(fmu: &Path) -> PathBuf {
    let file = std::fs::File::open(fmu).unwrap_or_else(|e| panic!("{}: {e}", fmu.display()));
    let mut archive = zip::ZipArchive::new(file).expect("the FMU is a zip archive");
    let mut entry = archive
        .by_name("binaries/linux64/EelSwimmer.so")
        .expect("the FMU holds binaries/linux64/EelSwimmer.so");
    let dir = std::env::temp_dir().join(format!(
        "eelswimmer-fmi2-test-{}-{}",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0)
    ));
    std::fs::create_dir_all(&dir).expect("temporary directory");
    let path = dir.join("EelSwimmer.so");
    let mut out = std::fs::File::create(&path).expect("temporary file");
    std::io::copy(&mut entry, &mut out).expect("extract EelSwimmer.so");
    path
}

/// The library to load, and whether it is a temporary extract.
fn library_path() -> (PathBuf, bool) {
    if let Some(so) = std::env::var_os("EELSWIMMER_SO") {
        return (PathBuf::from(so), false);
    }
    let fmu = packaged_fmu();
    if !fmu.exists() {
        panic!(
            "{} not found: build the FMU first with `cargo run --release -p fmu-build` \
             (or point EELSWIMMER_FMU at an .fmu, or EELSWIMMER_SO at a shared library)",
            fmu.display()
        );
    }
    (extract(&fmu), true)
}

/// The library, loaded once per test process.
pub fn api() -> &'static Library {
    static API: OnceLock<Library> = OnceLock::new();
    API.get_or_init(|| {
        let (path, temporary) = library_path();
        // SAFETY: our own FMU library; its initialisers are Rust's.
        let api = unsafe { Library::load(&path) }.unwrap_or_else(|e| panic!("{e}"));
        if temporary {
            // Once mapped, the file is no longer needed (Linux keeps the mapping).
            let _ = std::fs::remove_dir_all(path.parent().expect("a temporary directory"));
        }
        api
    })
}

pub fn guid() -> &'static str {
    eelswimmer::fmu::variables::guid()
}

/// One received log message.
#[derive(Clone, Debug)]
pub struct Record {
    pub status: Status,
    pub category: String,
    /// The message as sent (escaped).
    pub raw: String,
    pub instance_name: String,
}

impl Record {
    /// `%%` -> `%`, `##` -> `#`.
    pub fn text(&self) -> String {
        self.raw.replace("%%", "%").replace("##", "#")
    }
}

/// What the logger callback collected for one instance.
#[derive(Default)]
pub struct Log(Mutex<Vec<Record>>);

impl Log {
    pub fn records(&self) -> Vec<Record> {
        self.0.lock().unwrap().clone()
    }
    pub fn clear(&self) {
        self.0.lock().unwrap().clear();
    }
    pub fn contains(&self, needle: &str) -> bool {
        self.records().iter().any(|r| r.text().contains(needle))
    }
    pub fn dump(&self) -> String {
        self.records()
            .iter()
            .map(|r| format!("[{:?} {}] {}", r.status, r.category, r.raw))
            .collect::<Vec<_>>()
            .join("\n")
    }
}

fn lossy(p: *const c_char) -> String {
    if p.is_null() {
        return String::new();
    }
    // SAFETY: the FMU passes NUL-terminated strings.
    let s = unsafe { CStr::from_ptr(p) };
    s.to_str().expect("log strings are valid UTF-8").to_string()
}

/// The test's fmi2CallbackLogger (fixed arguments only, see the module doc).
pub extern "C" fn record_log(
    env: *mut c_void,
    instance_name: *const c_char,
    status: Status,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: `env` is the `Log` we passed as componentEnvironment; it
    // outlives the instance (see `Instance`).
    let log = unsafe { &*(env as *const Log) };
    log.0.lock().unwrap().push(Record {
        status,
        category: lossy(category),
        raw: lossy(message),
        instance_name: lossy(instance_name),
    });
}

/// Instantiates with explicit arguments; returns the component (maybe NULL).
pub fn instantiate_raw(
    name: Option<&str>,
    fmu_type: c_int,
    guid: Option<&str>,
    callbacks: Option<&Callbacks>,
    logging_on: bool,
) -> Component {
    let name = name.map(|n| CString::new(n).unwrap());
    let guid = guid.map(|g| CString::new(g).unwrap());
    let resources = c"file:///nonexistent/resources";
    let ptr = |s: &Option<CString>| s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr());
    // SAFETY: valid strings or NULL, callbacks valid for the call.
    unsafe {
        (api().fmi2Instantiate)(
            ptr(&name),
            fmu_type,
            ptr(&guid),
            resources.as_ptr(),
            callbacks.map_or(std::ptr::null(), |c| c as *const Callbacks),
            0,
            c_int::from(logging_on),
        )
    }
}

pub fn callbacks_for(log: &Log) -> Callbacks {
    fmi2::callbacks(Some(record_log), log as *const Log as *mut c_void)
}

/// An instance with a recording logger; freed on drop.
pub struct Instance {
    pub c: Component,
    pub log: Box<Log>,
}

// SAFETY: an instance is driven by one thread at a time (it is moved, not shared).
unsafe impl Send for Instance {}

impl Instance {
    pub fn new() -> Instance {
        Self::with_logging("eel", false)
    }

    pub fn with_logging(name: &str, logging_on: bool) -> Instance {
        let log = Box::new(Log::default());
        let callbacks = callbacks_for(&log);
        let c = instantiate_raw(
            Some(name),
            CO_SIMULATION,
            Some(guid()),
            Some(&callbacks),
            logging_on,
        );
        assert!(!c.is_null(), "fmi2Instantiate failed: {}", log.dump());
        Instance { c, log }
    }

    /// Instantiated -> initialised at t = 0 with an optional stop time.
    pub fn initialized(stop_time: Option<f64>) -> Instance {
        let inst = Instance::new();
        inst.setup(0.0, stop_time);
        inst.enter_init();
        inst.exit_init();
        inst
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> Status {
        // SAFETY: live instance.
        unsafe {
            (api().fmi2SetupExperiment)(
                self.c,
                0,
                0.0,
                start,
                c_int::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter_init(&self) -> Status {
        // SAFETY: live instance.
        unsafe { (api().fmi2EnterInitializationMode)(self.c) }
    }

    pub fn exit_init(&self) -> Status {
        // SAFETY: live instance.
        unsafe { (api().fmi2ExitInitializationMode)(self.c) }
    }

    pub fn terminate(&self) -> Status {
        // SAFETY: live instance.
        unsafe { (api().fmi2Terminate)(self.c) }
    }

    pub fn reset(&self) -> Status {
        // SAFETY: live instance.
        unsafe { (api().fmi2Reset)(self.c) }
    }

    pub fn do_step(&self, t: f64, h: f64) -> Status {
        // SAFETY: live instance.
        unsafe { (api().fmi2DoStep)(self.c, t, h, 1) }
    }

    pub fn set_real(&self, vrs: &[Vr], values: &[f64]) -> Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: arrays of nvr elements.
        unsafe { (api().fmi2SetReal)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn set_integer(&self, vrs: &[Vr], values: &[c_int]) -> Status {
        // SAFETY: arrays of nvr elements.
        unsafe { (api().fmi2SetInteger)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn set_boolean(&self, vrs: &[Vr], values: &[c_int]) -> Status {
        // SAFETY: arrays of nvr elements.
        unsafe { (api().fmi2SetBoolean)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn get_real(&self, vrs: &[Vr]) -> (Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: arrays of nvr elements.
        let s = unsafe { (api().fmi2GetReal)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }

    /// Values that must be readable (panics otherwise).
    pub fn reals(&self, vrs: &[Vr]) -> Vec<f64> {
        let (s, v) = self.get_real(vrs);
        assert_eq!(s, OK, "fmi2GetReal: {}", self.log.dump());
        v
    }

    pub fn get_integer(&self, vrs: &[Vr]) -> (Status, Vec<c_int>) {
        let mut out = vec![-12345; vrs.len()];
        // SAFETY: arrays of nvr elements.
        let s =
            unsafe { (api().fmi2GetInteger)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }

    pub fn get_boolean(&self, vrs: &[Vr]) -> (Status, Vec<c_int>) {
        let mut out = vec![-12345; vrs.len()];
        // SAFETY: arrays of nvr elements.
        let s =
            unsafe { (api().fmi2GetBoolean)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }

    /// String values (copied before the next call, as the standard requires).
    pub fn get_string(&self, vrs: &[Vr]) -> (Status, Vec<Option<String>>) {
        let mut out = vec![std::ptr::null(); vrs.len()];
        // SAFETY: arrays of nvr elements.
        let s = unsafe { (api().fmi2GetString)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        let texts = out
            .iter()
            // SAFETY: the FMU hands out NUL-terminated strings valid until the next call.
            .map(|&p| {
                (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
            })
            .collect();
        (s, texts)
    }

    pub fn set_string(&self, vrs: &[Vr], values: &[&str]) -> Status {
        let owned: Vec<CString> = values.iter().map(|v| CString::new(*v).unwrap()).collect();
        let pointers: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        self.set_string_raw(vrs, &pointers)
    }

    /// fmi2SetString with the importer's own pointers (NULL, bad UTF-8...).
    pub fn set_string_raw(&self, vrs: &[Vr], values: &[*const c_char]) -> Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: arrays of nvr elements; each pointer NULL or NUL-terminated.
        unsafe { (api().fmi2SetString)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    /// Asserts that every parameter and input reads back its start value, bit for bit.
    pub fn assert_start_values(&self, context: &str) {
        use eelswimmer::fmu::variables::{self, Causality, VarType, start_text, start_value};
        for v in variables::variables()
            .iter()
            .filter(|v| !matches!(v.causality, Causality::Output | Causality::Local))
        {
            if v.var_type == VarType::String {
                let (status, got) = self.get_string(&[v.value_reference]);
                assert_eq!(status, OK, "{} {context}", v.name);
                assert_eq!(got[0], start_text(v), "{} {context}", v.name);
                continue;
            }
            let start = start_value(v).unwrap();
            let got = match v.var_type {
                VarType::Real => self.reals(&[v.value_reference])[0],
                VarType::Integer => f64::from(self.get_integer(&[v.value_reference]).1[0]),
                VarType::Boolean => f64::from(self.get_boolean(&[v.value_reference]).1[0]),
                VarType::String => unreachable!("handled above"),
            };
            assert_eq!(got.to_bits(), start.to_bits(), "{} {context}", v.name);
        }
    }

    pub fn get_state(&self) -> (Status, FmuState) {
        let mut state: FmuState = std::ptr::null_mut();
        // SAFETY: valid out-pointer.
        let s = unsafe { (api().fmi2GetFMUstate)(self.c, &mut state) };
        (s, state)
    }

    pub fn set_state(&self, state: FmuState) -> Status {
        // SAFETY: live instance; the handle is checked by the FMU.
        unsafe { (api().fmi2SetFMUstate)(self.c, state) }
    }

    pub fn free_state(&self, mut state: FmuState) -> Status {
        // SAFETY: valid in/out pointer.
        unsafe { (api().fmi2FreeFMUstate)(self.c, &mut state) }
    }

    pub fn serialize(&self, state: FmuState) -> (Status, Vec<u8>) {
        let mut size = 0usize;
        // SAFETY: valid out-pointer.
        let s = unsafe { (api().fmi2SerializedFMUstateSize)(self.c, state, &mut size) };
        if s != OK {
            return (s, Vec::new());
        }
        let mut bytes = vec![0u8; size];
        // SAFETY: buffer of `size` bytes.
        let s = unsafe {
            (api().fmi2SerializeFMUstate)(self.c, state, bytes.as_mut_ptr().cast(), size)
        };
        (s, bytes)
    }

    pub fn deserialize(&self, bytes: &[u8]) -> (Status, FmuState) {
        let mut state: FmuState = std::ptr::null_mut();
        // SAFETY: buffer of `len` bytes, valid out-pointer.
        let s = unsafe {
            (api().fmi2DeSerializeFMUstate)(self.c, bytes.as_ptr().cast(), bytes.len(), &mut state)
        };
        (s, state)
    }

    pub fn real_status(&self, kind: c_int) -> (Status, f64) {
        let mut v = f64::NAN;
        // SAFETY: valid out-pointer.
        let s = unsafe { (api().fmi2GetRealStatus)(self.c, kind, &mut v) };
        (s, v)
    }

    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap())
            .collect();
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: array of valid strings.
        unsafe { (api().fmi2SetDebugLogging)(self.c, c_int::from(on), ptrs.len(), ptrs.as_ptr()) }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the instance is live and freed exactly once; the log box
        // outlives it (dropped after this).
        unsafe { (api().fmi2FreeInstance)(self.c) }
    }
}

/// Value references by name, from the variable table.
pub fn vr(name: &str) -> Vr {
    eelswimmer::fmu::variables::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

/// Every Real output's value reference, in table order.
pub fn real_outputs() -> Vec<Vr> {
    use eelswimmer::fmu::variables::{Causality, VarType, variables};
    variables()
        .iter()
        .filter(|v| v.causality == Causality::Output && v.var_type == VarType::Real)
        .map(|v| v.value_reference)
        .collect()
}

pub fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

impl Instance {
    /// Instantiated for `fmu_type`, `start` set (Integer variables through
    /// fmi2SetInteger, the others through fmi2SetReal), initialised from t = 0.
    pub fn initialised_with(
        fmu_type: c_int,
        start: &[(&eelswimmer::fmu::variables::Variable, f64)],
    ) -> Instance {
        use eelswimmer::fmu::variables::VarType;
        let log = Box::new(Log::default());
        let callbacks = callbacks_for(&log);
        let c = instantiate_raw(Some("eel"), fmu_type, Some(guid()), Some(&callbacks), false);
        assert!(!c.is_null(), "fmi2Instantiate: {}", log.dump());
        let inst = Instance { c, log };
        assert_eq!(inst.setup(0.0, None), OK);
        for &(v, value) in start {
            let status = match v.var_type {
                VarType::Integer => inst.set_integer(&[v.value_reference], &[value as c_int]),
                _ => inst.set_real(&[v.value_reference], &[value]),
            };
            assert_eq!(status, OK, "{} = {value}: {}", v.name, inst.log.dump());
        }
        assert_eq!(inst.enter_init(), OK, "{}", inst.log.dump());
        assert_eq!(inst.exit_init(), OK, "{}", inst.log.dump());
        inst
    }

    /// A Model Exchange instance with `start` set, initialised, after the first event
    /// iteration, in Continuous-Time Mode (as fmpy leaves it).
    pub fn continuous_time_with(
        start: &[(&eelswimmer::fmu::variables::Variable, f64)],
    ) -> Instance {
        let inst = Instance::initialised_with(MODEL_EXCHANGE, start);
        let mut info = fmi2::fmi2EventInfo::default();
        // SAFETY: a live instance; `info` is writable.
        assert_eq!(
            unsafe { (api().fmi2NewDiscreteStates)(inst.c, &mut info) },
            OK
        );
        assert_eq!(info.newDiscreteStatesNeeded, 0);
        // SAFETY: a live instance.
        assert_eq!(unsafe { (api().fmi2EnterContinuousTimeMode)(inst.c) }, OK);
        inst
    }

    /// fmi2GetDirectionalDerivative of `unknowns` along `seed` over `knowns`.
    pub fn directional_derivative(
        &self,
        unknowns: &[Vr],
        knowns: &[Vr],
        seed: &[f64],
    ) -> (Status, Vec<f64>) {
        assert_eq!(knowns.len(), seed.len());
        let mut out = vec![0.0; unknowns.len()];
        // SAFETY: a live instance; arrays of the lengths passed.
        let s = unsafe {
            (api().fmi2GetDirectionalDerivative)(
                self.c,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        (s, out)
    }
}
