//! The call-sequence decoder and checker shared by the fuzz target
//! (`fuzz/fuzz_targets/fmi2_calls.rs`, included with `#[path]`) and the
//! regular tests (`tests/robust_fuzz.rs`: corpus replay and seeded random
//! sequences). Bytes are decoded with `arbitrary` into [`Op`]s, which call the
//! exported `extern "C"` FMI functions of the `eelswimmer` rlib directly (no
//! dlopen). [`run`] panics when an invariant breaks:
//!
//! - every status is one of the standard's, and never fmi2Fatal (which this
//!   FMU answers only after catching a panic, i.e. a bug) nor fmi2Pending;
//! - after an fmi2OK or fmi2Warning step every Real output is finite;
//! - no getter answers a non-finite value with fmi2OK: every Real read, and in
//!   model exchange after every state vector the FMU accepts (an importer's
//!   arbitrary one, see [`MeCall`]) every getter of the interface;
//! - at the end every live instance, whatever it went through (fmi2Error
//!   included), answers fmi2Reset with fmi2OK, initialises and steps again,
//!   and is freed.
//!
//! Work per input is bounded (no hang): at most [`Budget::max_steps`] calls of
//! fmi2DoStep, steps longer than [`MAX_STEP`] are not sent, the simulated time
//! per instance is capped, and the solver parameters are kept cheap (see
//! [`cheap`]); out-of-range values still pass unchanged, to be refused.
#![allow(dead_code)]

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::sync::atomic::{AtomicUsize, Ordering};

use arbitrary::{Arbitrary, Unstructured};
use eelswimmer::fmu::exchange::{FIRST_DERIVATIVE, FIRST_STATE, STATES};
use eelswimmer::fmu::fmi2_exports as fmi;
use eelswimmer::fmu::variables::{self, Causality, VarType, Variable};
use eelswimmer::model::dynamics::state;
use fmi_importer::fmi2::{self as importer, fmi2Component, fmi2FMUstate, fmi2Status};

/// Longest communication step the driver sends, s.
pub const MAX_STEP: f64 = 1.0;

/// Limits on the work of one input.
#[derive(Clone, Copy, Debug)]
pub struct Budget {
    /// fmi2DoStep calls per input.
    pub max_steps: usize,
    /// Simulated seconds per instance between resets.
    pub max_sim_time: f64,
    /// Operations decoded per input.
    pub max_ops: usize,
}

impl Budget {
    /// The fuzzing campaign's budget.
    pub const FUZZ: Budget = Budget {
        max_steps: 48,
        max_sim_time: 4.0,
        max_ops: 256,
    };
    /// A smaller one for the seeded sequences of every test run.
    pub const QUICK: Budget = Budget {
        max_steps: 12,
        max_sim_time: 0.5,
        max_ops: 64,
    };
}

/// A number as the fuzzer chooses it: special values, values at or beyond
/// the bounds of the variable it is sent to, or raw bits.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum Value {
    Nan,
    PosInf,
    NegInf,
    Zero,
    NegZero,
    Denormal,
    Max,
    Lowest,
    Huge,
    Tiny,
    /// The variable's start value.
    Start,
    /// min, and just below it (by `k` ulps-ish steps).
    AtMin(u8),
    BelowMin(u8),
    AtMax(u8),
    AboveMax(u8),
    /// Between min and max, at fraction `f / 65535`.
    Within(u16),
    Int(i32),
    Raw(f64),
}

impl Value {
    pub fn resolve(self, var: Option<&Variable>) -> f64 {
        let (min, max) = var
            .map(|v| (v.min.unwrap_or(-1e6), v.max.unwrap_or(1e6)))
            .unwrap_or((-1.0, 1.0));
        let nudge = |x: f64, k: u8| (x.abs() * 1e-12).max(1e-300) * f64::from(k);
        match self {
            Value::Nan => f64::NAN,
            Value::PosInf => f64::INFINITY,
            Value::NegInf => f64::NEG_INFINITY,
            Value::Zero => 0.0,
            Value::NegZero => -0.0,
            Value::Denormal => f64::MIN_POSITIVE / 3.0,
            Value::Max => f64::MAX,
            Value::Lowest => f64::MIN,
            Value::Huge => 1e300,
            Value::Tiny => 1e-300,
            Value::Start => var.and_then(variables::start_value).unwrap_or(0.0),
            Value::AtMin(k) => min + nudge(min, k),
            Value::BelowMin(k) => min - nudge(min, k.max(1)),
            Value::AtMax(k) => max - nudge(max, k),
            Value::AboveMax(k) => max + nudge(max, k.max(1)),
            Value::Within(f) => min + (max - min) * f64::from(f) / 65535.0,
            Value::Int(i) => f64::from(i),
            Value::Raw(x) => x,
        }
    }
}

/// A value reference: a row of the table (any type) or any number.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum Vr {
    Row(u8),
    Raw(u32),
}

impl Vr {
    fn resolve(self) -> (u32, Option<&'static Variable>) {
        match self {
            Vr::Row(i) => {
                let table = variables::variables();
                let v = &table[usize::from(i) % table.len()];
                (v.value_reference, Some(v))
            }
            Vr::Raw(vr) => (vr, None),
        }
    }
}

/// One of (up to) two instances.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum Which {
    First,
    Second,
}

#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum FmuType {
    CoSimulation,
    ModelExchange,
    Any(i32),
}

impl FmuType {
    fn code(self) -> c_int {
        match self {
            FmuType::CoSimulation => 1,
            FmuType::ModelExchange => 0,
            FmuType::Any(x) => x,
        }
    }
}

#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum Guid {
    Right,
    Wrong,
    Null,
}

/// Where fmi2DoStep's currentCommunicationPoint comes from.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum Current {
    /// The instance's own time (fmi2GetRealStatus).
    Tracked,
    /// The instance's time plus `k` times 1e-10 of it (within tolerance or not).
    Off(i8),
    Any(Value),
}

#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum StepSize {
    /// The default experiment's 10 ms.
    Default,
    /// 10^-k s, k = 0..=12.
    Decade(u8),
    /// 10 ms times 1..=100.
    Multiple(u8),
    Any(Value),
}

impl StepSize {
    fn resolve(self) -> f64 {
        match self {
            StepSize::Default => 0.01,
            StepSize::Decade(k) => 10f64.powi(-i32::from(k % 13)),
            StepSize::Multiple(k) => 0.01 * f64::from(k.max(1)),
            StepSize::Any(v) => v.resolve(None),
        }
    }
}

/// Where a serialised state comes from.
#[derive(Arbitrary, Clone, Debug)]
pub enum Blob {
    /// A blob serialised earlier, possibly damaged.
    Stored {
        index: u8,
        damage: Damage,
    },
    Bytes(Vec<u8>),
}

#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum Damage {
    None,
    Truncate(u16),
    Flip { at: u16, bits: u8 },
    Extend(u8),
}

/// A handle passed to the FMU-state functions.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum Handle {
    Null,
    /// One this instance was given (possibly freed since).
    Own(u8),
    /// One the other instance was given.
    Foreign(u8),
    /// Any address (the FMU looks handles up, it never dereferences them).
    Bogus(u64),
}

#[derive(Arbitrary, Clone, Debug)]
pub enum Op {
    Instantiate {
        which: Which,
        guid: Guid,
        fmu_type: FmuType,
        logging_on: bool,
        with_logger: bool,
    },
    Free(Which),
    SetDebugLogging {
        which: Which,
        on: bool,
        categories: Vec<u8>,
    },
    Setup {
        which: Which,
        tolerance: Option<Value>,
        start: Value,
        stop: Option<Value>,
    },
    EnterInit(Which),
    ExitInit(Which),
    Terminate(Which),
    Reset(Which),
    SetReal {
        which: Which,
        values: Vec<(Vr, Value)>,
    },
    SetInteger {
        which: Which,
        values: Vec<(Vr, Value)>,
    },
    SetBoolean {
        which: Which,
        values: Vec<(Vr, i32)>,
    },
    SetString {
        which: Which,
        vrs: Vec<Vr>,
    },
    Get {
        which: Which,
        kind: u8,
        vrs: Vec<Vr>,
    },
    DoStep {
        which: Which,
        current: Current,
        step: StepSize,
        no_set_prior: bool,
    },
    GetState {
        which: Which,
        into: Handle,
    },
    SetState {
        which: Which,
        from: Handle,
    },
    FreeState {
        which: Which,
        handle: Handle,
    },
    Serialize {
        which: Which,
        handle: Handle,
        /// Offered buffer size relative to the size reported.
        size_delta: i8,
    },
    Deserialize {
        which: Which,
        blob: Blob,
        into: Handle,
    },
    Status {
        which: Which,
        getter: u8,
        kind: i32,
    },
    /// A model-exchange or unsupported function.
    Unsupported {
        which: Which,
        function: u8,
    },
    /// A function given NULL where an array or output pointer belongs.
    NullArgument {
        which: Which,
        function: u8,
        n: u8,
    },
}

/// One step of a model-exchange input: any operation, or a model-exchange call
/// (a separate enum, so that the co-simulation inputs of the corpus decode to
/// the operations they were found as).
#[derive(Arbitrary, Clone, Debug)]
pub enum Step {
    Op(Op),
    /// A model-exchange call with the arguments an importer's solver may pass.
    Exchange {
        which: Which,
        call: MeCall,
    },
}

/// A model-exchange call. The state vectors are the instance's own with some
/// elements changed to anything at all: the FMU either refuses one or, having
/// accepted it, answers every getter with finite values (or not OK).
#[derive(Arbitrary, Clone, Debug)]
pub enum MeCall {
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime(Value),
    /// fmi2SetContinuousStates.
    SetStates(Vec<Edit>),
    /// fmi2SetReal on the state variables' value references.
    SetStateVariables(Vec<Edit>),
    /// A step of explicit Euler, as a solver takes it: derivatives, time,
    /// states, step completion, and the event iteration if the indicator
    /// changed sign.
    EulerStep(StepSize),
    /// Every getter, checked.
    ReadAll,
}

/// One change to a state vector.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub struct Edit {
    /// The element, modulo the number of states.
    pub index: u8,
    pub value: StateValue,
}

#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum StateValue {
    /// Any number (see [`Value`]).
    Set(Value),
    /// The element times 10^k.
    Scale(i16),
    /// The whole quaternion scaled to norm n / 1000.
    QuaternionNorm(u16),
}

impl Edit {
    fn apply(self, x: &mut [f64]) {
        let i = usize::from(self.index) % x.len();
        match self.value {
            StateValue::Set(v) => x[i] = v.resolve(None),
            StateValue::Scale(k) => x[i] *= 10f64.powi(i32::from(k)),
            StateValue::QuaternionNorm(n) => {
                let q = &mut x[state::ORIENTATION..state::ORIENTATION + 4];
                let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
                q.iter_mut()
                    .for_each(|c| *c *= f64::from(n) / 1000.0 / norm);
            }
        }
    }
}

/// Messages received by the logger (counted only: the content must be UTF-8).
#[derive(Default)]
pub struct LogCount(AtomicUsize);

/// The logger with the fixed parameters of fmi2CallbackLogger (see
/// `fmi_importer::fmi2::variadic_logger`).
extern "C" fn count_log(
    env: *mut c_void,
    instance_name: *const c_char,
    status: fmi2Status,
    category: *const c_char,
    message: *const c_char,
) {
    let status = status as c_int;
    assert!((0..=4).contains(&status), "logged status {status}");
    for s in [instance_name, category, message] {
        assert!(!s.is_null(), "the FMU logged a NULL string");
        // SAFETY: the FMU passes NUL-terminated strings valid for the call.
        let text = unsafe { CStr::from_ptr(s) };
        assert!(text.to_str().is_ok(), "log string is not UTF-8");
    }
    if !env.is_null() {
        // SAFETY: `env` is the `LogCount` the driver registered; it outlives the instance.
        let count = unsafe { &*(env as *const LogCount) };
        count.0.fetch_add(1, Ordering::Relaxed);
    }
}

/// Statuses the standard defines, as plain integers (an FFI value is checked,
/// not trusted).
fn check_status(status: fmi2Status, what: &str) -> fmi2Status {
    let code = status as c_int;
    assert!(
        (0..=5).contains(&code),
        "{what}: status {code} is not an fmi2Status"
    );
    assert!(
        status != fmi2Status::fmi2Fatal,
        "{what}: fmi2Fatal (a caught panic)"
    );
    assert!(
        status != fmi2Status::fmi2Pending,
        "{what}: fmi2Pending from a synchronous FMU"
    );
    status
}

fn output_vrs() -> Vec<u32> {
    variables::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output && v.var_type == VarType::Real)
        .map(|v| v.value_reference)
        .collect()
}

/// Solver settings that would make a step expensive but are in range: kept
/// cheap so that one input cannot take seconds (the work bound). Values out of
/// range pass unchanged and are refused by the FMU.
fn cheap(vr: u32, value: f64) -> f64 {
    let in_range = |v: f64| {
        variables::variables()
            .iter()
            .find(|row| row.value_reference == vr)
            .is_some_and(|row| row.in_range(v))
    };
    if !in_range(value) {
        return value;
    }
    match vr {
        17 => value.max(1e-8),          // solver.rel_tol
        19 => value.max(1e-3),          // solver.max_step
        25 => value.min(200.0).round(), // solver.cells
        16 => value.max(1e-2),          // gait.time_constant
        _ => value,
    }
}

struct Slot {
    c: fmi2Component,
    log: Box<LogCount>,
    handles: Vec<fmi2FMUstate>,
    /// Simulated time stepped since the last reset or instantiation.
    stepped: f64,
    /// Instantiated for model exchange (fmi2DoStep is never legal on it).
    model_exchange: bool,
    /// Model exchange: the time last set with fmi2SetTime.
    time: f64,
}

/// The state of one run: instances, handles and blobs handed out.
pub struct Driver {
    budget: Budget,
    slots: [Option<Slot>; 2],
    blobs: Vec<Vec<u8>>,
    steps: usize,
    outputs: Vec<u32>,
    /// fmi2DoStep calls that answered fmi2OK or fmi2Warning.
    pub good_steps: usize,
}

fn index(which: Which) -> usize {
    match which {
        Which::First => 0,
        Which::Second => 1,
    }
}

fn cstring_ptr(s: &Option<CString>) -> *const c_char {
    s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr())
}

impl Driver {
    pub fn new(budget: Budget) -> Self {
        Driver {
            budget,
            slots: [None, None],
            blobs: Vec::new(),
            steps: 0,
            outputs: output_vrs(),
            good_steps: 0,
        }
    }

    fn handle(&self, which: Which, h: Handle) -> fmi2FMUstate {
        let own = index(which);
        let pick = |slot: usize, i: u8| {
            self.slots[slot]
                .as_ref()
                .and_then(|s| {
                    (!s.handles.is_empty()).then(|| s.handles[usize::from(i) % s.handles.len()])
                })
                .unwrap_or(std::ptr::null_mut())
        };
        match h {
            Handle::Null => std::ptr::null_mut(),
            Handle::Own(i) => pick(own, i),
            Handle::Foreign(i) => pick(1 - own, i),
            Handle::Bogus(addr) => addr as usize as fmi2FMUstate,
        }
    }

    fn component(&self, which: Which) -> Option<fmi2Component> {
        self.slots[index(which)].as_ref().map(|s| s.c)
    }

    /// Runs one operation; invariants are asserted inside.
    pub fn apply(&mut self, op: &Op) {
        match op {
            Op::Instantiate {
                which,
                guid,
                fmu_type,
                logging_on,
                with_logger,
            } => self.instantiate(*which, *guid, *fmu_type, *logging_on, *with_logger),
            Op::Free(which) => {
                if let Some(slot) = self.slots[index(*which)].take() {
                    // SAFETY: a live instance of ours, freed once (taken from its slot).
                    unsafe { fmi::fmi2FreeInstance(slot.c) };
                }
            }
            other => {
                let which = op_which(other);
                match self.component(which) {
                    // SAFETY: `c` is a live instance of this driver (or NULL,
                    // which every function must refuse); all arrays given are
                    // of the lengths passed.
                    Some(c) => unsafe { self.call(c, which, other) },
                    // The NULL instance must be refused, never dereferenced.
                    // SAFETY: as above, with c = NULL.
                    None => unsafe { self.call(std::ptr::null_mut(), which, other) },
                }
            }
        }
    }

    fn instantiate(
        &mut self,
        which: Which,
        guid: Guid,
        fmu_type: FmuType,
        logging_on: bool,
        with_logger: bool,
    ) {
        if self.slots[index(which)].is_some() {
            return;
        }
        let log = Box::new(LogCount::default());
        let callbacks = importer::callbacks(
            with_logger.then_some(count_log as importer::FixedLogger),
            &*log as *const LogCount as *mut c_void,
        );
        let guid = match guid {
            Guid::Right => Some(CString::new(variables::guid()).expect("no NUL")),
            Guid::Wrong => Some(c"{00000000-0000-0000-0000-000000000000}".to_owned()),
            Guid::Null => None,
        };
        let name = Some(c"fuzz".to_owned());
        // SAFETY: strings NUL-terminated or NULL; the callback struct lives
        // for the call and the logger environment for the instance.
        let c = unsafe {
            fmi::fmi2Instantiate(
                cstring_ptr(&name),
                fmu_type.code(),
                cstring_ptr(&guid),
                c"file:///nonexistent".as_ptr(),
                &callbacks,
                0,
                c_int::from(logging_on),
            )
        };
        if !c.is_null() {
            self.slots[index(which)] = Some(Slot {
                c,
                log,
                handles: Vec::new(),
                stepped: 0.0,
                model_exchange: fmu_type.code() == importer::FMI2_MODEL_EXCHANGE,
                time: 0.0,
            });
        }
    }

    fn slot_mut(&mut self, which: Which) -> Option<&mut Slot> {
        self.slots[index(which)].as_mut()
    }

    /// # Safety
    /// `c` is NULL or a live instance of this driver.
    unsafe fn call(&mut self, c: fmi2Component, which: Which, op: &Op) {
        // SAFETY (every block below): `c` per this function's contract; every
        // pointer passed is NULL or an array of exactly the length passed, or
        // a writable out-parameter of the right type.
        match op {
            Op::SetDebugLogging { on, categories, .. } => {
                let names: Vec<&CStr> = categories
                    .iter()
                    .take(8)
                    .map(|&i| {
                        variables::LOG_CATEGORIES.get(usize::from(i)).map_or(
                            c"noSuchCategory",
                            |(n, _)| match *n {
                                "logStatusWarning" => c"logStatusWarning",
                                "logStatusDiscard" => c"logStatusDiscard",
                                "logStatusError" => c"logStatusError",
                                "logStatusFatal" => c"logStatusFatal",
                                "logEvents" => c"logEvents",
                                _ => c"logCalls",
                            },
                        )
                    })
                    .collect();
                let ptrs: Vec<*const c_char> = names.iter().map(|n| n.as_ptr()).collect();
                let s = unsafe {
                    fmi::fmi2SetDebugLogging(c, c_int::from(*on), ptrs.len(), ptrs.as_ptr())
                };
                check_status(s, "fmi2SetDebugLogging");
            }
            Op::Setup {
                tolerance,
                start,
                stop,
                ..
            } => {
                let tol = tolerance.map_or(0.0, |v| v.resolve(None));
                let start = start.resolve(None);
                let stop_value = stop.map_or(0.0, |v| v.resolve(None));
                let s = unsafe {
                    fmi::fmi2SetupExperiment(
                        c,
                        c_int::from(tolerance.is_some()),
                        tol,
                        start,
                        c_int::from(stop.is_some()),
                        stop_value,
                    )
                };
                check_status(s, "fmi2SetupExperiment");
            }
            Op::EnterInit(_) => {
                check_status(
                    unsafe { fmi::fmi2EnterInitializationMode(c) },
                    "fmi2EnterInitializationMode",
                );
            }
            Op::ExitInit(_) => {
                check_status(
                    unsafe { fmi::fmi2ExitInitializationMode(c) },
                    "fmi2ExitInitializationMode",
                );
            }
            Op::Terminate(_) => {
                check_status(unsafe { fmi::fmi2Terminate(c) }, "fmi2Terminate");
            }
            Op::Reset(_) => {
                let s = check_status(unsafe { fmi::fmi2Reset(c) }, "fmi2Reset");
                if s == fmi2Status::fmi2OK
                    && let Some(slot) = self.slot_mut(which)
                {
                    slot.stepped = 0.0;
                    slot.time = 0.0;
                }
            }
            Op::SetReal { values, .. } => {
                let (vrs, vals) = resolve_values(values);
                let s = unsafe { fmi::fmi2SetReal(c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) };
                check_status(s, "fmi2SetReal");
            }
            Op::SetInteger { values, .. } => {
                let (vrs, vals) = resolve_values(values);
                let ints: Vec<c_int> = vals.iter().map(|&v| v as c_int).collect();
                let s = unsafe { fmi::fmi2SetInteger(c, vrs.as_ptr(), vrs.len(), ints.as_ptr()) };
                check_status(s, "fmi2SetInteger");
            }
            Op::SetBoolean { values, .. } => {
                let vrs: Vec<u32> = values
                    .iter()
                    .take(16)
                    .map(|(vr, _)| vr.resolve().0)
                    .collect();
                let vals: Vec<c_int> = values.iter().take(16).map(|(_, b)| *b).collect();
                let s = unsafe { fmi::fmi2SetBoolean(c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) };
                check_status(s, "fmi2SetBoolean");
            }
            Op::SetString { vrs, .. } => {
                let vrs: Vec<u32> = vrs.iter().take(16).map(|vr| vr.resolve().0).collect();
                let strings: Vec<*const c_char> = vrs.iter().map(|_| c"x".as_ptr()).collect();
                let s = unsafe { fmi::fmi2SetString(c, vrs.as_ptr(), vrs.len(), strings.as_ptr()) };
                check_status(s, "fmi2SetString");
            }
            Op::Get { kind, vrs, .. } => unsafe { self.get(c, *kind, vrs) },
            Op::DoStep {
                current,
                step,
                no_set_prior,
                ..
            } => unsafe { self.do_step(c, which, *current, *step, *no_set_prior) },
            Op::GetState { into, .. } => {
                let mut handle = self.handle(which, *into);
                let s = check_status(
                    unsafe { fmi::fmi2GetFMUstate(c, &mut handle) },
                    "fmi2GetFMUstate",
                );
                if s == fmi2Status::fmi2OK
                    && let Some(slot) = self.slot_mut(which)
                    && !slot.handles.contains(&handle)
                {
                    assert!(!handle.is_null(), "fmi2GetFMUstate OK but no handle");
                    slot.handles.push(handle);
                }
            }
            Op::SetState { from, .. } => {
                let handle = self.handle(which, *from);
                let s = check_status(
                    unsafe { fmi::fmi2SetFMUstate(c, handle) },
                    "fmi2SetFMUstate",
                );
                if s == fmi2Status::fmi2OK
                    && let Some(slot) = self.slot_mut(which)
                {
                    // The restored time may be anything: count the budget from scratch.
                    slot.stepped = 0.0;
                }
            }
            Op::FreeState { handle, .. } => {
                let mut h = self.handle(which, *handle);
                let before = h;
                let s = check_status(
                    unsafe { fmi::fmi2FreeFMUstate(c, &mut h) },
                    "fmi2FreeFMUstate",
                );
                if s == fmi2Status::fmi2OK
                    && !before.is_null()
                    && let Some(slot) = self.slot_mut(which)
                {
                    assert!(
                        h.is_null(),
                        "fmi2FreeFMUstate OK but the handle was not cleared"
                    );
                    slot.handles.retain(|&x| x != before);
                }
            }
            Op::Serialize {
                handle, size_delta, ..
            } => unsafe { self.serialize(c, which, *handle, *size_delta) },
            Op::Deserialize { blob, into, .. } => unsafe {
                self.deserialize(c, which, blob, *into)
            },
            Op::Status { getter, kind, .. } => unsafe { status(c, *getter, *kind) },
            Op::Unsupported { function, .. } => unsafe { unsupported(c, *function) },
            Op::NullArgument { function, n, .. } => unsafe { null_argument(c, *function, *n) },
            Op::Instantiate { .. } | Op::Free(_) => unreachable!("handled by apply"),
        }
    }

    /// # Safety
    /// As [`Driver::call`].
    unsafe fn get(&mut self, c: fmi2Component, kind: u8, vrs: &[Vr]) {
        let vrs: Vec<u32> = vrs.iter().take(32).map(|vr| vr.resolve().0).collect();
        let n = vrs.len();
        // SAFETY: output arrays of n elements.
        let s = unsafe {
            match kind % 4 {
                0 => fmi::fmi2GetReal(c, vrs.as_ptr(), n, vec![0.0; n].as_mut_ptr()),
                1 => fmi::fmi2GetInteger(c, vrs.as_ptr(), n, vec![0; n].as_mut_ptr()),
                2 => fmi::fmi2GetBoolean(c, vrs.as_ptr(), n, vec![0; n].as_mut_ptr()),
                _ => fmi::fmi2GetString(c, vrs.as_ptr(), n, vec![std::ptr::null(); n].as_mut_ptr()),
            }
        };
        check_status(s, "fmi2Get*");
        if kind.is_multiple_of(4) && s == fmi2Status::fmi2OK {
            // SAFETY: as above.
            unsafe { assert_reals_finite(c, &vrs, "fmi2GetReal") };
        }
    }

    /// # Safety
    /// As [`Driver::call`].
    unsafe fn do_step(
        &mut self,
        c: fmi2Component,
        which: Which,
        current: Current,
        step: StepSize,
        no_set_prior: bool,
    ) {
        let h = step.resolve();
        let budget = self.budget;
        let stepped = self.slots[index(which)].as_ref().map_or(0.0, |s| s.stepped);
        if self.steps >= budget.max_steps
            || h > MAX_STEP
            || (h > 0.0 && stepped + h > budget.max_sim_time)
        {
            return;
        }
        self.steps += 1;
        let mut now = 0.0;
        // SAFETY: a writable f64.
        unsafe { fmi::fmi2GetRealStatus(c, 2, &mut now) };
        let point = match current {
            Current::Tracked => now,
            Current::Off(k) => now + f64::from(k) * 1e-10 * now.abs().max(h),
            Current::Any(v) => v.resolve(None),
        };
        // SAFETY: plain values.
        let s = check_status(
            unsafe { fmi::fmi2DoStep(c, point, h, c_int::from(no_set_prior)) },
            "fmi2DoStep",
        );
        if matches!(s, fmi2Status::fmi2OK | fmi2Status::fmi2Warning) {
            self.good_steps += 1;
            if let Some(slot) = self.slot_mut(which) {
                slot.stepped += h;
            }
            // SAFETY: as above.
            unsafe { self.assert_outputs_finite(c, h) };
        }
    }

    /// # Safety
    /// As [`Driver::call`].
    unsafe fn assert_outputs_finite(&self, c: fmi2Component, h: f64) {
        let mut values = vec![f64::NAN; self.outputs.len()];
        // SAFETY: arrays of the same length.
        let s = unsafe {
            fmi::fmi2GetReal(
                c,
                self.outputs.as_ptr(),
                self.outputs.len(),
                values.as_mut_ptr(),
            )
        };
        assert_eq!(
            s,
            fmi2Status::fmi2OK,
            "outputs unreadable after a good step"
        );
        for (vr, v) in self.outputs.iter().zip(&values) {
            assert!(
                v.is_finite(),
                "output {vr} = {v} after a good step of {h} s"
            );
        }
    }

    /// # Safety
    /// As [`Driver::call`].
    unsafe fn serialize(&mut self, c: fmi2Component, which: Which, handle: Handle, delta: i8) {
        let h = self.handle(which, handle);
        let mut size = 0usize;
        // SAFETY: a writable usize.
        let s = check_status(
            unsafe { fmi::fmi2SerializedFMUstateSize(c, h, &mut size) },
            "fmi2SerializedFMUstateSize",
        );
        if s != fmi2Status::fmi2OK {
            return;
        }
        assert!(size < 1 << 24, "serialised size {size}");
        let offered = size.saturating_add_signed(isize::from(delta));
        let mut buffer = vec![0 as c_char; offered];
        // SAFETY: a buffer of `offered` bytes.
        let s = check_status(
            unsafe { fmi::fmi2SerializeFMUstate(c, h, buffer.as_mut_ptr(), offered) },
            "fmi2SerializeFMUstate",
        );
        if s == fmi2Status::fmi2OK && self.blobs.len() < 8 {
            buffer.truncate(size);
            self.blobs.push(buffer.iter().map(|&b| b as u8).collect());
        }
    }

    /// # Safety
    /// As [`Driver::call`].
    unsafe fn deserialize(&mut self, c: fmi2Component, which: Which, blob: &Blob, into: Handle) {
        let bytes = match blob {
            Blob::Bytes(b) => b.clone(),
            Blob::Stored { index, damage } => {
                if self.blobs.is_empty() {
                    return;
                }
                let mut b = self.blobs[usize::from(*index) % self.blobs.len()].clone();
                apply_damage(&mut b, *damage);
                b
            }
        };
        let mut handle = self.handle(which, into);
        // SAFETY: `bytes` holds exactly bytes.len() bytes; a writable handle.
        let s = check_status(
            unsafe {
                fmi::fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), bytes.len(), &mut handle)
            },
            "fmi2DeSerializeFMUstate",
        );
        if s == fmi2Status::fmi2OK
            && let Some(slot) = self.slot_mut(which)
            && !slot.handles.contains(&handle)
        {
            slot.handles.push(handle);
        }
    }

    /// Every live instance must come back with fmi2Reset, work again and be freed.
    pub fn finish(&mut self) {
        for i in 0..2 {
            let Some(slot) = self.slots[i].take() else {
                continue;
            };
            // SAFETY: a live instance of ours; plain arguments.
            unsafe {
                let s = fmi::fmi2Reset(slot.c);
                assert_eq!(s, fmi2Status::fmi2OK, "fmi2Reset of a live instance");
                assert_eq!(
                    fmi::fmi2SetupExperiment(slot.c, 0, 0.0, 0.0, 0, 0.0),
                    fmi2Status::fmi2OK
                );
                assert_eq!(fmi::fmi2EnterInitializationMode(slot.c), fmi2Status::fmi2OK);
                assert_eq!(fmi::fmi2ExitInitializationMode(slot.c), fmi2Status::fmi2OK);
                if slot.model_exchange {
                    // Event mode after initialisation: no step, one event iteration, then
                    // continuous time.
                    assert_eq!(fmi::fmi2DoStep(slot.c, 0.0, 0.01, 1), fmi2Status::fmi2Error);
                    let mut info = importer::fmi2EventInfo::default();
                    assert_eq!(
                        fmi::fmi2NewDiscreteStates(slot.c, &mut info),
                        fmi2Status::fmi2OK
                    );
                    assert_eq!(
                        fmi::fmi2EnterContinuousTimeMode(slot.c),
                        fmi2Status::fmi2OK,
                        "a reset ME instance reaches continuous time"
                    );
                    self.assert_outputs_finite(slot.c, 0.0);
                } else {
                    assert_eq!(
                        fmi::fmi2DoStep(slot.c, 0.0, 0.01, 1),
                        fmi2Status::fmi2OK,
                        "a reset instance steps"
                    );
                    self.assert_outputs_finite(slot.c, 0.01);
                }
                fmi::fmi2FreeInstance(slot.c);
            }
            drop(slot.log);
        }
    }
}

fn op_which(op: &Op) -> Which {
    match op {
        Op::Instantiate { which, .. }
        | Op::SetDebugLogging { which, .. }
        | Op::Setup { which, .. }
        | Op::SetReal { which, .. }
        | Op::SetInteger { which, .. }
        | Op::SetBoolean { which, .. }
        | Op::SetString { which, .. }
        | Op::Get { which, .. }
        | Op::DoStep { which, .. }
        | Op::GetState { which, .. }
        | Op::SetState { which, .. }
        | Op::FreeState { which, .. }
        | Op::Serialize { which, .. }
        | Op::Deserialize { which, .. }
        | Op::Status { which, .. }
        | Op::Unsupported { which, .. }
        | Op::NullArgument { which, .. } => *which,
        Op::Free(w) | Op::EnterInit(w) | Op::ExitInit(w) | Op::Terminate(w) | Op::Reset(w) => *w,
    }
}

fn resolve_values(values: &[(Vr, Value)]) -> (Vec<u32>, Vec<f64>) {
    values
        .iter()
        .take(16)
        .map(|(vr, value)| {
            let (vr, var) = vr.resolve();
            (vr, cheap(vr, value.resolve(var)))
        })
        .unzip()
}

fn apply_damage(bytes: &mut Vec<u8>, damage: Damage) {
    match damage {
        Damage::None => {}
        Damage::Truncate(n) => bytes.truncate(usize::from(n) % (bytes.len() + 1)),
        Damage::Flip { at, bits } => {
            if !bytes.is_empty() {
                let i = usize::from(at) % bytes.len();
                bytes[i] ^= bits.max(1);
            }
        }
        Damage::Extend(n) => bytes.extend(std::iter::repeat_n(b'7', usize::from(n))),
    }
}

/// # Safety
/// `c` is NULL or a live instance.
unsafe fn status(c: fmi2Component, getter: u8, kind: i32) {
    // SAFETY: writable out-parameters of the right types.
    let s = unsafe {
        match getter % 5 {
            0 => fmi::fmi2GetStatus(c, kind, &mut fmi2Status::fmi2OK),
            1 => fmi::fmi2GetRealStatus(c, kind, &mut 0.0),
            2 => fmi::fmi2GetIntegerStatus(c, kind, &mut 0),
            3 => fmi::fmi2GetBooleanStatus(c, kind, &mut 0),
            _ => fmi::fmi2GetStringStatus(c, kind, &mut std::ptr::null()),
        }
    };
    check_status(s, "fmi2Get*Status");
}

/// # Safety
/// `c` is NULL or a live instance.
unsafe fn unsupported(c: fmi2Component, function: u8) {
    let mut x = [0.0f64; 4];
    let mut flags = [0 as c_int; 2];
    let vr = [200u32];
    let order = [1 as c_int];
    // SAFETY: arrays at least as long as the counts passed.
    let s = unsafe {
        match function % 15 {
            0 => fmi::fmi2EnterEventMode(c),
            1 => fmi::fmi2NewDiscreteStates(c, std::ptr::null_mut()),
            2 => fmi::fmi2EnterContinuousTimeMode(c),
            3 => fmi::fmi2CompletedIntegratorStep(c, 1, &mut flags[0], &mut flags[1]),
            4 => fmi::fmi2SetTime(c, 1.0),
            5 => fmi::fmi2SetContinuousStates(c, x.as_ptr(), x.len()),
            6 => fmi::fmi2GetDerivatives(c, x.as_mut_ptr(), x.len()),
            7 => fmi::fmi2GetEventIndicators(c, x.as_mut_ptr(), x.len()),
            8 => fmi::fmi2GetContinuousStates(c, x.as_mut_ptr(), x.len()),
            9 => fmi::fmi2GetNominalsOfContinuousStates(c, x.as_mut_ptr(), x.len()),
            10 => fmi::fmi2SetRealInputDerivatives(c, vr.as_ptr(), 1, order.as_ptr(), x.as_ptr()),
            11 => {
                fmi::fmi2GetRealOutputDerivatives(c, vr.as_ptr(), 1, order.as_ptr(), x.as_mut_ptr())
            }
            12 => fmi::fmi2CancelStep(c),
            13 => fmi::fmi2GetDirectionalDerivative(
                c,
                vr.as_ptr(),
                1,
                vr.as_ptr(),
                1,
                x.as_ptr(),
                x.as_mut_ptr(),
            ),
            _ => {
                let platform = CStr::from_ptr(fmi::fmi2GetTypesPlatform());
                let version = CStr::from_ptr(fmi::fmi2GetVersion());
                assert_eq!(platform, c"default");
                assert_eq!(version, c"2.0");
                fmi2Status::fmi2OK
            }
        }
    };
    check_status(s, "unsupported function");
}

/// # Safety
/// `c` is NULL or a live instance.
unsafe fn null_argument(c: fmi2Component, function: u8, n: u8) {
    let n = usize::from(n % 4);
    let null_vr = std::ptr::null();
    let vr = [1u32; 4];
    // SAFETY: every non-NULL array has 4 >= n elements; NULL with n > 0 must
    // be refused by the FMU before any access.
    let s = unsafe {
        match function % 10 {
            0 => fmi::fmi2GetReal(c, null_vr, n, std::ptr::null_mut()),
            1 => fmi::fmi2GetReal(c, vr.as_ptr(), n, std::ptr::null_mut()),
            2 => fmi::fmi2SetReal(c, vr.as_ptr(), n, std::ptr::null()),
            3 => fmi::fmi2SetInteger(c, null_vr, n, std::ptr::null()),
            4 => fmi::fmi2GetFMUstate(c, std::ptr::null_mut()),
            5 => fmi::fmi2SerializedFMUstateSize(c, std::ptr::null_mut(), std::ptr::null_mut()),
            6 => fmi::fmi2DeSerializeFMUstate(c, std::ptr::null(), n, std::ptr::null_mut()),
            7 => fmi::fmi2SetDebugLogging(c, 1, n, std::ptr::null()),
            8 => fmi::fmi2GetRealStatus(c, 2, std::ptr::null_mut()),
            _ => fmi::fmi2FreeFMUstate(c, std::ptr::null_mut()),
        }
    };
    check_status(s, "NULL argument");
}

/// Decodes `data` into operations (within the budget).
pub fn decode(data: &[u8], budget: Budget) -> Vec<Op> {
    let mut u = Unstructured::new(data);
    let mut ops = Vec::new();
    while !u.is_empty() && ops.len() < budget.max_ops {
        match Op::arbitrary(&mut u) {
            Ok(op) => ops.push(op),
            Err(_) => break,
        }
    }
    ops
}

/// Instantiates the first instance and initialises it at t = 0.
pub fn initialised_prologue() -> [Op; 4] {
    [
        Op::Instantiate {
            which: Which::First,
            guid: Guid::Right,
            fmu_type: FmuType::CoSimulation,
            logging_on: false,
            with_logger: true,
        },
        Op::Setup {
            which: Which::First,
            tolerance: None,
            start: Value::Zero,
            stop: None,
        },
        Op::EnterInit(Which::First),
        Op::ExitInit(Which::First),
    ]
}

/// Decodes and runs one input, then resets and frees every instance; panics
/// on a broken invariant. Returns the number of good steps.
pub fn run(data: &[u8], budget: Budget) -> usize {
    run_ops(&decode(data, budget), budget)
}

/// As [`run`], starting with the first instance initialised, so that random
/// bytes reach the stepping part of the state machine.
pub fn run_initialised(data: &[u8], budget: Budget) -> usize {
    let mut ops = initialised_prologue().to_vec();
    ops.extend(decode(data, budget));
    run_ops(&ops, budget)
}

pub fn run_ops(ops: &[Op], budget: Budget) -> usize {
    let mut driver = Driver::new(budget);
    for op in ops {
        driver.apply(op);
    }
    driver.finish();
    driver.good_steps
}

/// One fuzz input as the fuzz target and the corpus replay read it: the first
/// byte picks whether the sequence starts from an initialised co-simulation
/// instance (even), from a model-exchange one in continuous-time mode (3 modulo
/// 4) or from nothing (1 modulo 4); the rest are the operations.
pub fn run_input(data: &[u8], budget: Budget) -> usize {
    match data.split_first() {
        Some((first, rest)) if first % 2 == 0 => run_initialised(rest, budget),
        Some((first, rest)) if first % 4 == 3 => run_model_exchange(rest, budget),
        Some((_, rest)) => run(rest, budget),
        None => 0,
    }
}

/// Reads `vrs` as Reals and, if the FMU says OK, asserts every value is finite.
///
/// # Safety
/// `c` is NULL or a live instance.
unsafe fn assert_reals_finite(c: fmi2Component, vrs: &[u32], what: &str) {
    let mut values = vec![f64::NAN; vrs.len()];
    // SAFETY: arrays of vrs.len() elements.
    let s = unsafe { fmi::fmi2GetReal(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
    assert_ok_means_finite(check_status(s, what), &values, what);
}

fn assert_ok_means_finite(status: fmi2Status, values: &[f64], what: &str) {
    if status != fmi2Status::fmi2OK {
        return;
    }
    if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        panic!("{what} answered fmi2OK with element {i} = {v}");
    }
}

fn references(var_type: VarType, causality: Option<Causality>) -> Vec<u32> {
    variables::variables()
        .iter()
        .filter(|v| v.var_type == var_type && causality.is_none_or(|c| v.causality == c))
        .map(|v| v.value_reference)
        .collect()
}

fn state_references() -> Vec<u32> {
    (0..STATES as u32).map(|i| FIRST_STATE + i).collect()
}

type VectorGetter = unsafe extern "C" fn(fmi2Component, *mut f64, usize) -> fmi2Status;

/// # Safety
/// `c` is NULL or a live instance.
unsafe fn read_vector(
    c: fmi2Component,
    get: VectorGetter,
    n: usize,
    what: &str,
) -> Option<Vec<f64>> {
    let mut v = vec![f64::NAN; n];
    // SAFETY: an array of n elements.
    let s = check_status(unsafe { get(c, v.as_mut_ptr(), n) }, what);
    assert_ok_means_finite(s, &v, what);
    (s == fmi2Status::fmi2OK).then_some(v)
}

/// Every getter of the interface once (every Real, Integer and Boolean, the
/// four state-vector getters, a dense directional derivative, an FMU state
/// and its serialisation): none answers a non-finite value with fmi2OK.
///
/// # Safety
/// `c` is NULL or a live instance.
pub unsafe fn assert_every_getter_finite(c: fmi2Component) {
    // SAFETY (every block below): `c` per the contract; arrays of the lengths passed.
    unsafe {
        assert_reals_finite(c, &references(VarType::Real, None), "fmi2GetReal");
        let ints = references(VarType::Integer, None);
        let mut out = vec![0 as c_int; ints.len()];
        check_status(
            fmi::fmi2GetInteger(c, ints.as_ptr(), ints.len(), out.as_mut_ptr()),
            "fmi2GetInteger",
        );
        let bools = references(VarType::Boolean, None);
        let mut out = vec![0 as c_int; bools.len()];
        check_status(
            fmi::fmi2GetBoolean(c, bools.as_ptr(), bools.len(), out.as_mut_ptr()),
            "fmi2GetBoolean",
        );
        read_vector(c, fmi::fmi2GetDerivatives, STATES, "fmi2GetDerivatives");
        read_vector(c, fmi::fmi2GetEventIndicators, 1, "fmi2GetEventIndicators");
        read_vector(
            c,
            fmi::fmi2GetContinuousStates,
            STATES,
            "fmi2GetContinuousStates",
        );
        read_vector(
            c,
            fmi::fmi2GetNominalsOfContinuousStates,
            STATES,
            "fmi2GetNominalsOfContinuousStates",
        );
        let mut unknowns: Vec<u32> = (0..STATES as u32).map(|i| FIRST_DERIVATIVE + i).collect();
        unknowns.extend(references(VarType::Real, Some(Causality::Output)));
        let mut knowns = state_references();
        knowns.extend(references(VarType::Real, Some(Causality::Input)));
        let seed = vec![1.0; knowns.len()];
        let mut sensitivity = vec![f64::NAN; unknowns.len()];
        let s = check_status(
            fmi::fmi2GetDirectionalDerivative(
                c,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                sensitivity.as_mut_ptr(),
            ),
            "fmi2GetDirectionalDerivative",
        );
        assert_ok_means_finite(s, &sensitivity, "fmi2GetDirectionalDerivative");
        let mut fmu_state: fmi2FMUstate = std::ptr::null_mut();
        let s = check_status(fmi::fmi2GetFMUstate(c, &mut fmu_state), "fmi2GetFMUstate");
        if s == fmi2Status::fmi2OK {
            let mut size = 0usize;
            let s = check_status(
                fmi::fmi2SerializedFMUstateSize(c, fmu_state, &mut size),
                "fmi2SerializedFMUstateSize",
            );
            if s == fmi2Status::fmi2OK {
                let mut bytes = vec![0 as c_char; size];
                check_status(
                    fmi::fmi2SerializeFMUstate(c, fmu_state, bytes.as_mut_ptr(), size),
                    "fmi2SerializeFMUstate",
                );
            }
            check_status(fmi::fmi2FreeFMUstate(c, &mut fmu_state), "fmi2FreeFMUstate");
        }
    }
}

/// What the state-vector setters did over a run (for the tests' own checks).
#[derive(Clone, Copy, Debug, Default)]
pub struct StateSets {
    pub accepted: usize,
    pub refused: usize,
}

thread_local! {
    static STATE_SETS: std::cell::Cell<StateSets> = const {
        std::cell::Cell::new(StateSets { accepted: 0, refused: 0 })
    };
}

/// The state vectors accepted and refused so far on this thread (a test's own).
pub fn state_sets() -> StateSets {
    STATE_SETS.get()
}

fn count_state_set(s: fmi2Status) {
    let mut sets = STATE_SETS.get();
    if s == fmi2Status::fmi2OK {
        sets.accepted += 1;
    } else {
        sets.refused += 1;
    }
    STATE_SETS.set(sets);
}

impl Driver {
    /// Runs one step of a model-exchange input; invariants are asserted inside.
    pub fn apply_step(&mut self, step: &Step) {
        match step {
            Step::Op(op) => self.apply(op),
            Step::Exchange { which, call } => {
                let c = self.component(*which).unwrap_or(std::ptr::null_mut());
                // SAFETY: `c` is a live instance of this driver or NULL, which
                // every function must refuse.
                unsafe { self.exchange(c, *which, call) }
            }
        }
    }

    /// # Safety
    /// As [`Driver::call`].
    unsafe fn exchange(&mut self, c: fmi2Component, which: Which, call: &MeCall) {
        // SAFETY (every block below): as the function's contract; arrays of the
        // lengths passed, writable out-parameters.
        match call {
            MeCall::EnterEventMode => {
                check_status(unsafe { fmi::fmi2EnterEventMode(c) }, "fmi2EnterEventMode");
            }
            MeCall::NewDiscreteStates => {
                let mut info = importer::fmi2EventInfo::default();
                check_status(
                    unsafe { fmi::fmi2NewDiscreteStates(c, &mut info) },
                    "fmi2NewDiscreteStates",
                );
            }
            MeCall::EnterContinuousTimeMode => {
                check_status(
                    unsafe { fmi::fmi2EnterContinuousTimeMode(c) },
                    "fmi2EnterContinuousTimeMode",
                );
            }
            MeCall::CompletedIntegratorStep => {
                let (mut enter, mut terminate) = (0, 0);
                check_status(
                    unsafe { fmi::fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut terminate) },
                    "fmi2CompletedIntegratorStep",
                );
            }
            MeCall::SetTime(t) => {
                let t = t.resolve(None);
                let s = check_status(unsafe { fmi::fmi2SetTime(c, t) }, "fmi2SetTime");
                if s == fmi2Status::fmi2OK
                    && let Some(slot) = self.slot_mut(which)
                {
                    slot.time = t;
                }
            }
            MeCall::SetStates(edits) => unsafe { self.set_states(c, edits, false) },
            MeCall::SetStateVariables(edits) => unsafe { self.set_states(c, edits, true) },
            MeCall::EulerStep(step) => unsafe { self.euler_step(c, which, *step) },
            MeCall::ReadAll => unsafe { assert_every_getter_finite(c) },
        }
    }

    /// The instance's states with `edits` applied, set by vector or by the
    /// state variables; after an acceptance every getter is checked.
    ///
    /// # Safety
    /// As [`Driver::call`].
    unsafe fn set_states(&mut self, c: fmi2Component, edits: &[Edit], by_variables: bool) {
        // SAFETY: as the contract.
        let Some(mut x) = (unsafe {
            read_vector(
                c,
                fmi::fmi2GetContinuousStates,
                STATES,
                "fmi2GetContinuousStates",
            )
        }) else {
            return;
        };
        for edit in edits.iter().take(16) {
            edit.apply(&mut x);
        }
        // SAFETY: arrays of STATES elements.
        let s = unsafe { set_state_vector(c, &x, by_variables) };
        count_state_set(s);
        if s == fmi2Status::fmi2OK {
            // SAFETY: as the contract.
            unsafe { assert_every_getter_finite(c) };
        }
    }

    /// # Safety
    /// As [`Driver::call`].
    unsafe fn euler_step(&mut self, c: fmi2Component, which: Which, step: StepSize) {
        let h = step.resolve();
        let (time, stepped) = self.slots[index(which)]
            .as_ref()
            .map_or((0.0, 0.0), |s| (s.time, s.stepped));
        if self.steps >= self.budget.max_steps
            || !(h > 0.0 && h <= MAX_STEP)
            || stepped + h > self.budget.max_sim_time
        {
            return;
        }
        self.steps += 1;
        // SAFETY (every block below): as the contract; arrays of the lengths passed.
        unsafe {
            let (Some(x), Some(dx), Some(z)) = (
                read_vector(
                    c,
                    fmi::fmi2GetContinuousStates,
                    STATES,
                    "fmi2GetContinuousStates",
                ),
                read_vector(c, fmi::fmi2GetDerivatives, STATES, "fmi2GetDerivatives"),
                read_vector(c, fmi::fmi2GetEventIndicators, 1, "fmi2GetEventIndicators"),
            ) else {
                return;
            };
            if check_status(fmi::fmi2SetTime(c, time + h), "fmi2SetTime") != fmi2Status::fmi2OK {
                return;
            }
            let next: Vec<f64> = x.iter().zip(&dx).map(|(x, d)| x + h * d).collect();
            let s = set_state_vector(c, &next, false);
            count_state_set(s);
            if let Some(slot) = self.slot_mut(which) {
                slot.time = time + h;
            }
            if s != fmi2Status::fmi2OK {
                return;
            }
            let (mut enter, mut terminate) = (0, 0);
            let s = check_status(
                fmi::fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut terminate),
                "fmi2CompletedIntegratorStep",
            );
            if s != fmi2Status::fmi2OK {
                return;
            }
            self.good_steps += 1;
            if let Some(slot) = self.slot_mut(which) {
                slot.stepped += h;
            }
            let z_now = read_vector(c, fmi::fmi2GetEventIndicators, 1, "fmi2GetEventIndicators");
            if z_now.is_some_and(|z_now| (z[0] < 0.0) != (z_now[0] < 0.0)) {
                check_status(fmi::fmi2EnterEventMode(c), "fmi2EnterEventMode");
                let mut info = importer::fmi2EventInfo::default();
                check_status(
                    fmi::fmi2NewDiscreteStates(c, &mut info),
                    "fmi2NewDiscreteStates",
                );
                check_status(
                    fmi::fmi2EnterContinuousTimeMode(c),
                    "fmi2EnterContinuousTimeMode",
                );
            }
        }
    }
}

/// # Safety
/// `c` is NULL or a live instance; `x` has [`STATES`] elements.
unsafe fn set_state_vector(c: fmi2Component, x: &[f64], by_variables: bool) -> fmi2Status {
    let what = if by_variables {
        "fmi2SetReal (states)"
    } else {
        "fmi2SetContinuousStates"
    };
    // SAFETY: arrays of x.len() elements.
    let s = unsafe {
        if by_variables {
            let vrs = state_references();
            fmi::fmi2SetReal(c, vrs.as_ptr(), vrs.len(), x.as_ptr())
        } else {
            fmi::fmi2SetContinuousStates(c, x.as_ptr(), x.len())
        }
    };
    check_status(s, what)
}

/// Instantiates the first instance for model exchange, initialises it at t = 0
/// and takes it to continuous-time mode, as a solver starts.
pub fn model_exchange_prologue() -> [Step; 6] {
    let me = |call| Step::Exchange {
        which: Which::First,
        call,
    };
    [
        Step::Op(Op::Instantiate {
            which: Which::First,
            guid: Guid::Right,
            fmu_type: FmuType::ModelExchange,
            logging_on: false,
            with_logger: true,
        }),
        Step::Op(Op::Setup {
            which: Which::First,
            tolerance: None,
            start: Value::Zero,
            stop: None,
        }),
        Step::Op(Op::EnterInit(Which::First)),
        Step::Op(Op::ExitInit(Which::First)),
        me(MeCall::NewDiscreteStates),
        me(MeCall::EnterContinuousTimeMode),
    ]
}

/// Decodes `data` into model-exchange steps (within the budget).
pub fn decode_steps(data: &[u8], budget: Budget) -> Vec<Step> {
    let mut u = Unstructured::new(data);
    let mut steps = Vec::new();
    while !u.is_empty() && steps.len() < budget.max_ops {
        match Step::arbitrary(&mut u) {
            Ok(step) => steps.push(step),
            Err(_) => break,
        }
    }
    steps
}

/// Runs model-exchange steps, then resets and frees every instance; panics on
/// a broken invariant. Returns the number of good steps (co-simulation steps
/// and Euler steps).
pub fn run_steps(steps: &[Step], budget: Budget) -> usize {
    let mut driver = Driver::new(budget);
    for step in steps {
        driver.apply_step(step);
    }
    driver.finish();
    driver.good_steps
}

/// Starting with the first instance in model exchange's continuous-time mode,
/// the steps decoded from `data`, so that random bytes reach the state-vector
/// setters and the getters after them.
pub fn run_model_exchange(data: &[u8], budget: Budget) -> usize {
    let mut steps = model_exchange_prologue().to_vec();
    steps.extend(decode_steps(data, budget));
    run_steps(&steps, budget)
}
