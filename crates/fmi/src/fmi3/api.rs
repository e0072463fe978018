//! The FMI 3.0 functions, generic over the model. Each converts the
//! importer's pointers once (NULL checks, slices, array variables expanded to
//! their elements) and calls a safe method of [`Instance`] through the
//! boundary guard, which checks the calling-sequence mask of its [`Function`],
//! refuses re-entry and catches panics. The function table
//! (`fmi3/functions.rs`) makes them the `extern "C"` symbols. The functions
//! whose C signatures FMI 2 shares (lifetime, FMU states, the model-exchange
//! vectors) are `core::entries`', re-exported here.
//!
//! Safety contract of every `unsafe fn` here (the standard's own): `instance`
//! is NULL or an instance returned by `instantiate_co_simulation::<M>` or
//! `instantiate_model_exchange::<M>` and not yet freed; array arguments point to at least the given number of elements
//! (or are NULL); strings are NUL-terminated; out-pointers are NULL or valid
//! for writing.
#![allow(clippy::too_many_arguments)] // The standard's signatures, plus the function.

use std::ffi::c_char;

use super::Arrays;
use super::logger::Fmi3Sink;
use super::states::Function;
use super::types::*;
use crate::core::boundary::{self, slice, slice_mut, string};
use crate::core::calls;
pub use crate::core::entries::{
    completed_integrator_step, deserialize_fmu_state, enter_continuous_time_mode, enter_event_mode,
    exit_initialization_mode, free_fmu_state, free_instance, get_continuous_states,
    get_derivatives, get_event_indicators, get_fmu_state, get_nominals_of_continuous_states, reset,
    serialize_fmu_state, serialized_fmu_state_size, set_continuous_states, set_fmu_state, set_time,
    terminate,
};
use crate::core::instance::{Instance, Interface};
use crate::core::logger::{Category, LogSink, Logger};
use crate::core::model::{CoSimulation, ValueType};
use crate::core::status::Status;

/// What a model needs to be exported through FMI 3.
pub trait Fmi3Model: CoSimulation + Arrays {}
impl<M: CoSimulation + Arrays> Fmi3Model for M {}

/// The entry wrapper of every function on an instance: the boundary guard
/// (NULL, re-entry, panics), then the calling-sequence check, then the body.
///
/// # Safety
/// Module contract for `instance`.
unsafe fn guarded<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> fmi3Status {
    // SAFETY: forwarded module contract.
    unsafe { calls::guarded::<M>(function.name(), function.allowed(), instance, body) }.into()
}

/// [`guarded`] for the model-exchange functions (a co-simulation instance
/// answers "not supported").
///
/// # Safety
/// Module contract for `instance`.
unsafe fn guarded_me<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> fmi3Status {
    // SAFETY: forwarded module contract.
    unsafe {
        calls::guarded_model_exchange::<M>(function.name(), function.allowed(), instance, body)
    }
    .into()
}

use calls::null_argument;

/// The scalar value references behind `refs` (array variables expanded).
fn expand<M: Arrays>(refs: &[u32]) -> Vec<u32> {
    let mut scalars = Vec::with_capacity(refs.len());
    for &vr in refs {
        match M::array_elements(vr) {
            Some(elements) => scalars.extend_from_slice(elements),
            None => scalars.push(vr),
        }
    }
    scalars
}

/// The scalars of `refs`, whose count must be `n_values`.
fn expand_to<M: Fmi3Model>(
    inst: &Instance<M>,
    refs: &[u32],
    n_values: usize,
) -> Result<Vec<u32>, Status> {
    let scalars = expand::<M>(refs);
    if scalars.len() != n_values {
        return Err(inst.reject(format_args!(
            "nValues = {n_values}, but the value references name {} values",
            scalars.len()
        )));
    }
    Ok(scalars)
}

// ---------------------------------------------------------------------------
// Without an instance
// ---------------------------------------------------------------------------

/// `fmi3GetVersion`.
pub fn version<M>() -> *const c_char {
    VERSION.as_ptr()
}

/// The logger of an instance being created.
fn new_logger<M: Fmi3Model>(
    logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
) -> Logger {
    let sink = log_message
        .map(|callback| Box::new(Fmi3Sink::new(callback, environment)) as Box<dyn LogSink>);
    let categories: Vec<&'static str> = M::log_categories().iter().map(|(n, _)| *n).collect();
    Logger::new(sink, &categories, is_true(logging_on))
}

fn log_refusal(logger: &Logger, function: &str, message: &str) -> fmi3Instance {
    logger.log(
        Status::Error,
        Category::Error,
        &format!("{function}: {message}"),
    );
    std::ptr::null_mut()
}

/// Refuses a token that is not this FMU's (the message for the log), or NULL.
///
/// # Safety
/// `token` NULL or NUL-terminated.
unsafe fn check_token<M: Fmi3Model>(token: fmi3String) -> Result<(), String> {
    // SAFETY: caller's guarantee on strings.
    let given = unsafe { string(token) };
    if given.as_deref() == Some(M::guid()) {
        return Ok(());
    }
    Err(format!(
        "instantiationToken {} does not match this FMU's {}",
        given.as_deref().unwrap_or("NULL"),
        M::guid()
    ))
}

/// The instance of either instantiation function, told where its resources are.
///
/// # Safety
/// `resource_path` NULL or NUL-terminated.
unsafe fn create<M: Fmi3Model>(
    logger: Logger,
    interface: Interface,
    resource_path: fmi3String,
) -> fmi3Instance {
    // SAFETY: the caller's guarantee on the string.
    let path = unsafe { string(resource_path) };
    let resources = crate::core::resources::from_path(path.as_deref());
    boundary::into_raw(Instance::<M>::create(logger, interface, resources))
}

/// # Safety
/// Strings NULL or NUL-terminated; `required` NULL or `n_required` elements.
pub unsafe fn instantiate_co_simulation<M: Fmi3Model>(
    _instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
    environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
    _intermediate_update: Option<fmi3IntermediateUpdateCallback>,
) -> fmi3Instance {
    let result = std::panic::catch_unwind(|| {
        let logger = new_logger::<M>(logging_on, environment, log_message);
        let refuse =
            |message: String| log_refusal(&logger, "fmi3InstantiateCoSimulation", &message);
        // SAFETY: caller's guarantee on strings.
        if let Err(message) = unsafe { check_token::<M>(token) } {
            return refuse(message);
        }
        if is_true(event_mode_used) {
            return refuse(
                "eventModeUsed = true is not supported: this FMU has no events in co-simulation (hasEventMode is false)"
                    .into(),
            );
        }
        if n_required_intermediate_variables != 0 {
            return refuse(format!(
                "nRequiredIntermediateVariables = {n_required_intermediate_variables}: this FMU \
                 provides no intermediate update (providesIntermediateUpdate is false)"
            ));
        }
        // Early return is never used: every step runs to its end.
        // SAFETY: caller's guarantee on strings.
        unsafe { create::<M>(logger, Interface::CoSimulation, resource_path) }
    });
    result.unwrap_or(std::ptr::null_mut())
}

/// An instance for model exchange: initialisation ends in event mode, and the
/// importer's solver integrates the continuous states.
///
/// # Safety
/// Strings NULL or NUL-terminated.
pub unsafe fn instantiate_model_exchange<M: Fmi3Model>(
    _instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
) -> fmi3Instance {
    let result = std::panic::catch_unwind(|| {
        let logger = new_logger::<M>(logging_on, environment, log_message);
        let refuse =
            |message: String| log_refusal(&logger, "fmi3InstantiateModelExchange", &message);
        if !M::provides_model_exchange() {
            return refuse("not supported (model exchange; this FMU is co-simulation only)".into());
        }
        // SAFETY: caller's guarantee on strings.
        if let Err(message) = unsafe { check_token::<M>(token) } {
            return refuse(message);
        }
        // SAFETY: caller's guarantee on strings.
        unsafe { create::<M>(logger, Interface::ModelExchange, resource_path) }
    });
    result.unwrap_or(std::ptr::null_mut())
}

/// Scheduled execution: logged and refused (NULL).
///
/// # Safety
/// None needed beyond the standard's: no pointer argument is read.
pub unsafe fn refuse_instantiation<M: Fmi3Model>(
    _instance_name: fmi3String,
    logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
    function: &str,
    what: &str,
) -> fmi3Instance {
    let result = std::panic::catch_unwind(|| {
        let logger = new_logger::<M>(logging_on, environment, log_message);
        log_refusal(&logger, function, &format!("not supported ({what})"))
    });
    result.unwrap_or(std::ptr::null_mut())
}

// ---------------------------------------------------------------------------
// Instance lifetime
// ---------------------------------------------------------------------------

/// # Safety
/// Module contract; `categories` NULL or `n` valid strings.
pub unsafe fn set_debug_logging<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    logging_on: fmi3Boolean,
    n_categories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: module contract (the strings' too).
    unsafe {
        guarded::<M>(function, instance, |inst| {
            calls::set_debug_logging(inst, is_true(logging_on), n_categories, categories)
        })
    }
}

/// FMI 3 folds fmi2SetupExperiment into this call: the experiment is checked
/// and set first, and nothing changes (the state included) if it is refused.
///
/// # Safety
/// Module contract.
pub unsafe fn enter_initialization_mode<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    let stop = is_true(stop_time_defined).then_some(stop_time);
    // SAFETY: module contract.
    unsafe {
        guarded::<M>(function, instance, |inst| {
            match inst.setup_experiment(start_time, stop) {
                Status::Ok => inst.enter_initialization_mode(),
                refused => refused,
            }
        })
    }
}

// ---------------------------------------------------------------------------
// Getters and setters
// ---------------------------------------------------------------------------

/// Reads `n_values` values of `value_type` through an f64 buffer, each
/// converted by `convert`.
///
/// # Safety
/// Module contract; `vr` NULL or `nvr` elements, `values` NULL or `n_values`.
unsafe fn get_values<M: Fmi3Model, T>(
    function: Function,
    instance: fmi3Instance,
    value_type: ValueType,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: usize,
    convert: impl Fn(f64) -> T,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        guarded::<M>(function, instance, |inst| {
            // SAFETY: the lengths of the module contract, distinct arrays.
            let (Some(refs), Some(out)) = (slice(vr, nvr), slice_mut(values, n_values)) else {
                return null_argument(inst, "valueReferences[] or values[]");
            };
            let scalars = match expand_to(inst, refs, n_values) {
                Ok(s) => s,
                Err(status) => return status,
            };
            let mut buffer = vec![0.0; n_values];
            let status = read_scalars(inst, value_type, &scalars, &mut buffer);
            if status == Status::Ok {
                for (o, v) in out.iter_mut().zip(&buffer) {
                    *o = convert(*v);
                }
            }
            status
        })
    }
}

/// The variables the front end answers itself, not the model: the independent
/// variable (the instance time) and the event indicators (the model-exchange
/// vector, which FMI 3 names as variables).
enum Answered {
    Time,
    EventIndicator(usize),
}

fn answered_here<M: Fmi3Model>(value_reference: u32) -> Option<Answered> {
    if value_reference == M::independent_variable() {
        return Some(Answered::Time);
    }
    M::event_indicator_variables()
        .iter()
        .position(|&r| r == value_reference)
        .map(Answered::EventIndicator)
}

/// The values of `scalars`: time and event indicators from the front end,
/// every other value the model's.
fn read_scalars<M: Fmi3Model>(
    inst: &mut Instance<M>,
    value_type: ValueType,
    scalars: &[u32],
    out: &mut [f64],
) -> Status {
    let ours = |r: u32| value_type == ValueType::Real && answered_here::<M>(r).is_some();
    if !scalars.iter().any(|&r| ours(r)) {
        return inst.get_values(value_type, scalars, out);
    }
    let mut indicators = vec![0.0; M::event_indicator_variables().len()];
    let wants_indicators = scalars
        .iter()
        .any(|&r| matches!(answered_here::<M>(r), Some(Answered::EventIndicator(_))));
    if wants_indicators {
        let status = inst.event_indicators(&mut indicators);
        if status != Status::Ok {
            return status;
        }
    }
    let model_refs: Vec<u32> = scalars.iter().copied().filter(|&r| !ours(r)).collect();
    let mut model_values = vec![0.0; model_refs.len()];
    let status = inst.get_values(value_type, &model_refs, &mut model_values);
    let mut from_model = model_values.into_iter();
    for (o, &r) in out.iter_mut().zip(scalars) {
        *o = match answered_here::<M>(r) {
            Some(Answered::Time) => inst.time(),
            Some(Answered::EventIndicator(k)) => indicators[k],
            None => from_model.next().unwrap_or(0.0),
        };
    }
    status
}

/// Writes `n_values` values of `value_type`, each converted to f64 by `convert`.
///
/// # Safety
/// Module contract; `vr` NULL or `nvr` elements, `values` NULL or `n_values`.
unsafe fn set_values<M: Fmi3Model, T: Copy>(
    function: Function,
    instance: fmi3Instance,
    value_type: ValueType,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    convert: impl Fn(T) -> f64,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        guarded::<M>(function, instance, |inst| {
            // SAFETY: the lengths of the module contract.
            let (Some(refs), Some(given)) = (slice(vr, nvr), slice(values, n_values)) else {
                return null_argument(inst, "valueReferences[] or values[]");
            };
            let scalars = match expand_to(inst, refs, n_values) {
                Ok(s) => s,
                Err(status) => return status,
            };
            if value_type == ValueType::Real && scalars.contains(&M::independent_variable()) {
                return inst.reject(format_args!(
                    "value reference {} is the independent variable (time), which cannot be set",
                    M::independent_variable()
                ));
            }
            let converted: Vec<f64> = given.iter().map(|&v| convert(v)).collect();
            inst.set_values(value_type, &scalars, &converted)
        })
    }
}

/// # Safety
/// Module contract; `vr` NULL or `nvr` elements, `values` NULL or `n_values`.
pub unsafe fn get_float64<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe {
        get_values::<M, _>(
            function,
            instance,
            ValueType::Real,
            vr,
            nvr,
            values,
            n_values,
            |v| v,
        )
    }
}

/// # Safety
/// See [`get_float64`].
pub unsafe fn get_int32<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract. Integers are exact in f64.
    unsafe {
        get_values::<M, _>(
            function,
            instance,
            ValueType::Integer,
            vr,
            nvr,
            values,
            n_values,
            |v| v as fmi3Int32,
        )
    }
}

/// # Safety
/// See [`get_float64`].
pub unsafe fn get_boolean<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe {
        get_values::<M, _>(
            function,
            instance,
            ValueType::Boolean,
            vr,
            nvr,
            values,
            n_values,
            |v| fmi3Boolean::from(v != 0.0),
        )
    }
}

/// # Safety
/// See [`get_float64`].
pub unsafe fn set_float64<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe {
        set_values::<M, _>(
            function,
            instance,
            ValueType::Real,
            vr,
            nvr,
            values,
            n_values,
            |v| v,
        )
    }
}

/// # Safety
/// See [`get_float64`].
pub unsafe fn set_int32<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe {
        set_values::<M, _>(
            function,
            instance,
            ValueType::Integer,
            vr,
            nvr,
            values,
            n_values,
            f64::from,
        )
    }
}

/// # Safety
/// See [`get_float64`].
pub unsafe fn set_boolean<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract. C truth: any non-zero byte is true.
    unsafe {
        set_values::<M, _>(
            function,
            instance,
            ValueType::Boolean,
            vr,
            nvr,
            values,
            n_values,
            |v| f64::from(u8::from(is_true(v))),
        )
    }
}

/// String values: one per value reference (no String arrays), kept by the
/// instance until the next get so that the pointers handed out stay valid.
///
/// # Safety
/// Module contract; `vr` NULL or `nvr` elements, `values` NULL or `n_values`.
pub unsafe fn get_string<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3String,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        guarded::<M>(function, instance, |inst| {
            // SAFETY: the lengths of the module contract, distinct arrays.
            let (Some(refs), Some(out)) = (slice(vr, nvr), slice_mut(values, n_values)) else {
                return null_argument(inst, "valueReferences[] or values[]");
            };
            if n_values != nvr {
                return string_count(inst, nvr, n_values);
            }
            match inst.get_strings(refs) {
                Ok(strings) => {
                    for (o, s) in out.iter_mut().zip(strings) {
                        *o = s.as_ptr();
                    }
                    Status::Ok
                }
                Err(status) => status,
            }
        })
    }
}

/// # Safety
/// Module contract; `vr` NULL or `nvr` elements, `values` NULL or `n_values`
/// NULL or NUL-terminated strings.
pub unsafe fn set_string<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3String,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        guarded::<M>(function, instance, |inst| {
            // SAFETY: the lengths of the module contract.
            let (Some(refs), Some(given)) = (slice(vr, nvr), slice(values, n_values)) else {
                return null_argument(inst, "valueReferences[] or values[]");
            };
            if n_values != nvr {
                return string_count(inst, nvr, n_values);
            }
            // SAFETY: each non-NULL element is NUL-terminated (module contract).
            match boundary::utf8_strings(given, refs) {
                Ok(strings) => inst.set_strings(refs, &strings),
                Err(e) => inst.reject(e),
            }
        })
    }
}

/// The model has no String arrays: one value per value reference.
fn string_count<M: Fmi3Model>(inst: &Instance<M>, nvr: usize, n_values: usize) -> Status {
    inst.reject(format_args!(
        "nValues = {n_values}, but the {nvr} String value references take {nvr} values"
    ))
}

/// Get and set of a type of which the model has no variable: any value
/// reference is unknown (none at all is a successful no-op).
///
/// # Safety
/// Module contract; `vr` NULL or `nvr` elements (no other argument is touched).
pub unsafe fn no_variables_of_type<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    type_name: &'static str,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        guarded::<M>(function, instance, |inst| {
            // SAFETY: `nvr` elements (module contract).
            let Some(refs) = slice(vr, nvr) else {
                return null_argument(inst, "valueReferences[]");
            };
            match refs.first() {
                None => Status::Ok,
                Some(r) => inst.reject(format_args!(
                    "unknown {type_name} value reference {r} (this FMU has no {type_name} variables)"
                )),
            }
        })
    }
}

/// # Safety
/// Module contract; each array NULL or of its given length.
pub unsafe fn get_directional_derivative<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const fmi3Float64,
    n_seed: usize,
    sensitivity: *mut fmi3Float64,
    n_sensitivity: usize,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        guarded::<M>(function, instance, |inst| {
            // SAFETY: the lengths of the module contract.
            let arrays = (
                slice(unknowns, n_unknowns),
                slice(knowns, n_knowns),
                slice(seed, n_seed),
                slice_mut(sensitivity, n_sensitivity),
            );
            let (Some(unknowns), Some(knowns), Some(seed), Some(sensitivity)) = arrays else {
                return null_argument(inst, "unknowns[], knowns[], seed[] or sensitivity[]");
            };
            let (unknowns, knowns) = (expand::<M>(unknowns), expand::<M>(knowns));
            if seed.len() != knowns.len() || sensitivity.len() != unknowns.len() {
                return inst.reject(format_args!(
                    "nSeed = {} and nSensitivity = {}, but the knowns name {} values and the unknowns {}",
                    seed.len(),
                    sensitivity.len(),
                    knowns.len(),
                    unknowns.len()
                ));
            }
            inst.directional_derivative(&unknowns, &knowns, seed, sensitivity)
        })
    }
}

// ---------------------------------------------------------------------------
// FMU state
// ---------------------------------------------------------------------------

// ---------------------------------------------------------------------------
// Co-simulation
// ---------------------------------------------------------------------------

/// A step, with FMI 3's out-arguments: no event handling, no termination
/// request and no early return are ever asked for; `lastSuccessfulTime` is
/// the instance time after the call (the step's end, or after a discard the
/// last good time). They are written whatever the step's status; a NULL one
/// refuses the call before anything runs.
///
/// # Safety
/// Module contract; the four out-pointers NULL or valid for writing.
pub unsafe fn do_step<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        guarded::<M>(function, instance, |inst| {
            // SAFETY: non-NULL out-pointers are valid for writing (contract).
            let outs = (
                event_handling_needed.as_mut(),
                terminate_simulation.as_mut(),
                early_return.as_mut(),
                last_successful_time.as_mut(),
            );
            let (Some(event), Some(terminate), Some(early), Some(last)) = outs else {
                return null_argument(
                    inst,
                    "eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime",
                );
            };
            let status = inst.do_step(current_communication_point, communication_step_size);
            *event = FMI3_FALSE;
            *terminate = FMI3_FALSE;
            *early = FMI3_FALSE;
            *last = inst.time();
            status
        })
    }
}

/// Every function for a capability this FMU lacks: the state table still
/// applies, then an error "not supported".
///
/// # Safety
/// Module contract (no other argument is touched).
pub unsafe fn unsupported<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    what: &'static str,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe { guarded::<M>(function, instance, |inst| inst.unsupported(what)) }
}

// ---------------------------------------------------------------------------
// Model exchange (FMI 3.0 section 3)
// ---------------------------------------------------------------------------

fn boolean(b: bool) -> fmi3Boolean {
    if b { FMI3_TRUE } else { FMI3_FALSE }
}

/// One event iteration. The six out-arguments are checked before the model
/// runs (a NULL one refuses the call and changes nothing).
///
/// # Safety
/// Module contract; the out-pointers NULL or valid for writing.
pub unsafe fn update_discrete_states<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    discrete_states_need_update: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    nominals_changed: *mut fmi3Boolean,
    values_changed: *mut fmi3Boolean,
    next_event_time_defined: *mut fmi3Boolean,
    next_event_time: *mut fmi3Float64,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        guarded_me::<M>(function, instance, |inst| {
            // SAFETY: non-NULL out-pointers are valid for writing (contract).
            let outs = (
                discrete_states_need_update.as_mut(),
                terminate_simulation.as_mut(),
                nominals_changed.as_mut(),
                values_changed.as_mut(),
                next_event_time_defined.as_mut(),
                next_event_time.as_mut(),
            );
            let (
                Some(update),
                Some(terminate),
                Some(nominals),
                Some(values),
                Some(defined),
                Some(time),
            ) = outs
            else {
                return null_argument(
                    inst,
                    "discreteStatesNeedUpdate, terminateSimulation, nominalsOfContinuousStatesChanged, \
                     valuesOfContinuousStatesChanged, nextEventTimeDefined or nextEventTime",
                );
            };
            match inst.new_discrete_states() {
                Ok(u) => {
                    *update = boolean(u.discrete_states_need_update);
                    *terminate = boolean(u.terminate_simulation);
                    *nominals = boolean(u.nominals_of_continuous_states_changed);
                    *values = boolean(u.values_of_continuous_states_changed);
                    *defined = boolean(u.next_event_time.is_some());
                    *time = u.next_event_time.unwrap_or(0.0);
                    Status::Ok
                }
                Err(status) => status,
            }
        })
    }
}

/// # Safety
/// Module contract; `n` NULL or valid for writing.
pub unsafe fn get_number_of_continuous_states<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    n: *mut usize,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        guarded_me::<M>(function, instance, |inst| {
            let count = inst.continuous_state_count();
            calls::write_out(inst, n, "nContinuousStates", count)
        })
    }
}

/// # Safety
/// Module contract; `n` NULL or valid for writing.
pub unsafe fn get_number_of_event_indicators<M: Fmi3Model>(
    function: Function,
    instance: fmi3Instance,
    n: *mut usize,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        guarded_me::<M>(function, instance, |inst| {
            let count = inst.event_indicator_count();
            calls::write_out(inst, n, "nEventIndicators", count)
        })
    }
}
