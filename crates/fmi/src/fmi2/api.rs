//! The FMI 2.0 functions, generic over the model. Each converts the
//! importer's pointers once (NULL checks, slices) and calls a safe method of
//! [`Instance`] through [`guarded`], which checks the calling-sequence mask of
//! its [`Function`], refuses re-entry and catches panics. The function table
//! (`fmi2/functions.rs`) makes them the `extern "C"` symbols with the
//! standard's names. The functions whose C signatures FMI 3 shares
//! (lifetime, FMU states, the model-exchange vectors) are `core::entries`',
//! re-exported here.
//!
//! Safety contract of every `unsafe fn` here (the standard's own): `c` is NULL
//! or an instance returned by `instantiate::<M>` and not yet freed; array
//! arguments point to at least the given number of elements (or are NULL);
//! strings are NUL-terminated.
#![allow(clippy::too_many_arguments)] // The standard's signatures, plus the function.

use std::ffi::c_char;

use super::logger::Fmi2Sink;
use super::states::Function;
use super::types::fmi2Status::{self, *};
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

/// The entry wrapper of every function on an instance: the boundary guard
/// (NULL, re-entry, panics), then the calling-sequence check of `function`,
/// then the body.
///
/// # Safety
/// Module contract for `c`.
pub unsafe fn guarded<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> fmi2Status {
    // SAFETY: forwarded module contract.
    unsafe { calls::guarded::<M>(function.name(), function.allowed(), c, body) }.into()
}

/// [`guarded`] for the model-exchange functions (a co-simulation instance
/// answers "not supported").
///
/// # Safety
/// Module contract for `c`.
unsafe fn guarded_me<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> fmi2Status {
    // SAFETY: forwarded module contract.
    unsafe { calls::guarded_model_exchange::<M>(function.name(), function.allowed(), c, body) }
        .into()
}

fn null_argument<M: CoSimulation>(instance: &Instance<M>, name: &str) -> Status {
    calls::null_argument(instance, name)
}

// ---------------------------------------------------------------------------
// Without an instance
// ---------------------------------------------------------------------------

/// `fmi2GetTypesPlatform`.
pub fn types_platform<M>() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

/// `fmi2GetVersion`.
pub fn version<M>() -> *const c_char {
    VERSION.as_ptr()
}

/// # Safety
/// Strings NULL or NUL-terminated; `functions` NULL or a valid callback struct.
pub unsafe fn instantiate<M: CoSimulation>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let result = std::panic::catch_unwind(|| {
        // SAFETY: a non-NULL callback struct is valid for reading (caller).
        let callbacks = unsafe { functions.as_ref() }.copied();
        // SAFETY: caller's guarantee on strings.
        let name = unsafe { string(instance_name) }.unwrap_or_default();
        let sink = callbacks.and_then(|f| {
            f.logger.map(|callback| {
                Box::new(Fmi2Sink::new(callback, f.componentEnvironment, &name)) as Box<dyn LogSink>
            })
        });
        let categories: Vec<&'static str> = M::log_categories().iter().map(|(n, _)| *n).collect();
        let logger = Logger::new(sink, &categories, logging_on != FMI2_FALSE);
        let refuse = |message: String| {
            logger.log(
                Status::Error,
                Category::Error,
                &format!("fmi2Instantiate: {message}"),
            );
            std::ptr::null_mut()
        };
        let model_exchange = match fmu_type {
            FMI2_CO_SIMULATION => false,
            FMI2_MODEL_EXCHANGE if M::provides_model_exchange() => true,
            _ => {
                return refuse(format!(
                    "fmuType {fmu_type} is not supported (fmi2ModelExchange = {FMI2_MODEL_EXCHANGE}{}, fmi2CoSimulation = {FMI2_CO_SIMULATION})",
                    if M::provides_model_exchange() {
                        ""
                    } else {
                        ", not provided"
                    }
                ));
            }
        };
        // SAFETY: caller's guarantee on strings.
        let given = unsafe { string(guid) };
        if given.as_deref() != Some(M::guid()) {
            return refuse(format!(
                "GUID {} does not match this FMU's {}",
                given.as_deref().unwrap_or("NULL"),
                M::guid()
            ));
        }
        let interface = if model_exchange {
            Interface::ModelExchange
        } else {
            Interface::CoSimulation
        };
        // SAFETY: caller's guarantee on strings.
        let location = unsafe { string(resource_location) };
        let resources = crate::core::resources::from_uri(location.as_deref());
        boundary::into_raw(Instance::<M>::create(logger, interface, resources))
    });
    result.unwrap_or(std::ptr::null_mut())
}

// ---------------------------------------------------------------------------
// Instance lifetime
// ---------------------------------------------------------------------------

/// # Safety
/// Module contract; `categories` NULL or `n` valid strings.
pub unsafe fn set_debug_logging<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: module contract (the strings' too).
    unsafe {
        guarded::<M>(function, c, |inst| {
            calls::set_debug_logging(inst, logging_on != FMI2_FALSE, n_categories, categories)
        })
    }
}

/// # Safety
/// Module contract.
pub unsafe fn setup_experiment<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    let stop = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
    // SAFETY: module contract.
    unsafe { guarded::<M>(function, c, |inst| inst.setup_experiment(start_time, stop)) }
}

/// # Safety
/// Module contract.
pub unsafe fn enter_initialization_mode<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe { guarded::<M>(function, c, Instance::enter_initialization_mode) }
}

// ---------------------------------------------------------------------------
// Getters and setters
// ---------------------------------------------------------------------------

/// # Safety
/// Module contract; `vr` and `value` NULL or `nvr` elements.
pub unsafe fn get_real<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        guarded::<M>(function, c, |inst| {
            // SAFETY: `nvr` elements each, distinct arrays (module contract).
            let (Some(refs), Some(out)) = (slice(vr, nvr), slice_mut(value, nvr)) else {
                return null_argument(inst, "vr[] or value[]");
            };
            inst.get_values(ValueType::Real, refs, out)
        })
    }
}

/// Integer and Boolean getters: through an f64 buffer, then converted.
///
/// # Safety
/// Module contract; `vr` and `value` NULL or `nvr` elements.
unsafe fn get_ints<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    value_type: ValueType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        guarded::<M>(function, c, |inst| {
            // SAFETY: `nvr` elements each (module contract).
            let (Some(refs), Some(out)) = (slice(vr, nvr), slice_mut(value, nvr)) else {
                return null_argument(inst, "vr[] or value[]");
            };
            let mut buffer = vec![0.0; nvr];
            let status = inst.get_values(value_type, refs, &mut buffer);
            if status == Status::Ok {
                for (o, v) in out.iter_mut().zip(&buffer) {
                    *o = match value_type {
                        ValueType::Boolean => (*v != 0.0) as fmi2Integer,
                        _ => *v as fmi2Integer,
                    };
                }
            }
            status
        })
    }
}

/// # Safety
/// See [`get_real`].
pub unsafe fn get_integer<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_ints::<M>(function, c, ValueType::Integer, vr, nvr, value) }
}

/// # Safety
/// See [`get_real`].
pub unsafe fn get_boolean<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_ints::<M>(function, c, ValueType::Boolean, vr, nvr, value) }
}

/// # Safety
/// See [`get_real`].
pub unsafe fn get_string<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        guarded::<M>(function, c, |inst| {
            // SAFETY: `nvr` elements each (module contract).
            let (Some(refs), Some(out)) = (slice(vr, nvr), slice_mut(value, nvr)) else {
                return null_argument(inst, "vr[] or value[]");
            };
            match inst.get_strings(refs) {
                Ok(strings) => {
                    // The pointers stay valid until the next get_strings on
                    // this instance, which keeps the CStrings.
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
/// Module contract; `vr` and `value` NULL or `nvr` elements.
pub unsafe fn set_real<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        guarded::<M>(function, c, |inst| {
            // SAFETY: `nvr` elements each (module contract).
            let (Some(refs), Some(values)) = (slice(vr, nvr), slice(value, nvr)) else {
                return null_argument(inst, "vr[] or value[]");
            };
            inst.set_values(ValueType::Real, refs, values)
        })
    }
}

/// # Safety
/// Module contract; `vr` and `value` NULL or `nvr` elements.
unsafe fn set_ints<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    value_type: ValueType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        guarded::<M>(function, c, |inst| {
            // SAFETY: `nvr` elements each (module contract).
            let (Some(refs), Some(values)) = (slice(vr, nvr), slice(value, nvr)) else {
                return null_argument(inst, "vr[] or value[]");
            };
            let values: Vec<f64> = values
                .iter()
                .map(|&v| match value_type {
                    // C truth: any non-zero fmi2Boolean is true.
                    ValueType::Boolean => f64::from(u8::from(v != FMI2_FALSE)),
                    _ => f64::from(v),
                })
                .collect();
            inst.set_values(value_type, refs, &values)
        })
    }
}

/// # Safety
/// See [`set_real`].
pub unsafe fn set_integer<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { set_ints::<M>(function, c, ValueType::Integer, vr, nvr, value) }
}

/// # Safety
/// See [`set_real`].
pub unsafe fn set_boolean<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { set_ints::<M>(function, c, ValueType::Boolean, vr, nvr, value) }
}

/// # Safety
/// See [`set_real`].
pub unsafe fn set_string<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        guarded::<M>(function, c, |inst| {
            // SAFETY: `nvr` elements each (module contract).
            let (Some(refs), Some(given)) = (slice(vr, nvr), slice(value, nvr)) else {
                return null_argument(inst, "vr[] or value[]");
            };
            // SAFETY: each non-NULL element is NUL-terminated (module contract).
            match boundary::utf8_strings(given, refs) {
                Ok(values) => inst.set_strings(refs, &values),
                Err(e) => inst.reject(e),
            }
        })
    }
}

/// # Safety
/// Module contract; the value reference arrays NULL or `n_unknown`/`n_known`
/// elements, `dv_known` `n_known` and `dv_unknown` `n_unknown` elements.
pub unsafe fn get_directional_derivative<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    unknown_refs: *const fmi2ValueReference,
    n_unknown: usize,
    known_refs: *const fmi2ValueReference,
    n_known: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        guarded::<M>(function, c, |inst| {
            // SAFETY: the lengths of the module contract.
            let arrays = (
                slice(unknown_refs, n_unknown),
                slice(known_refs, n_known),
                slice(dv_known, n_known),
                slice_mut(dv_unknown, n_unknown),
            );
            let (Some(unknowns), Some(knowns), Some(seed), Some(sensitivity)) = arrays else {
                return null_argument(
                    inst,
                    "vUnknown_ref[], vKnown_ref[], dvKnown[] or dvUnknown[]",
                );
            };
            inst.directional_derivative(unknowns, knowns, seed, sensitivity)
        })
    }
}

// ---------------------------------------------------------------------------
// FMU state
// ---------------------------------------------------------------------------

// ---------------------------------------------------------------------------
// Co-simulation
// ---------------------------------------------------------------------------

/// # Safety
/// Module contract.
pub unsafe fn do_step<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        guarded::<M>(function, c, |inst| {
            inst.do_step(current_communication_point, communication_step_size)
        })
    }
}

/// The standard's answer for a status kind a getter does not provide.
fn status_not_available(instance: &Instance<impl CoSimulation>, kind: fmi2StatusKind) -> Status {
    instance.discard(format_args!("status kind {kind} is not provided"))
}

/// Writes a status answer through `out`.
///
/// # Safety
/// Module contract; `out` NULL or valid for writing.
unsafe fn status_query<M: CoSimulation, T>(
    function: Function,
    c: fmi2Component,
    out: *mut T,
    answer: impl FnOnce(&Instance<M>) -> Result<T, Status>,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        guarded::<M>(function, c, |inst| {
            // SAFETY: a non-NULL `out` is valid for writing (contract).
            let Some(slot) = out.as_mut() else {
                return null_argument(inst, "value");
            };
            match answer(inst) {
                Ok(v) => {
                    *slot = v;
                    Status::Ok
                }
                Err(status) => status,
            }
        })
    }
}

/// # Safety
/// Module contract; `value` NULL or valid for writing.
pub unsafe fn get_status<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        status_query::<M, _>(function, c, value, |i| match kind {
            // Never pending: a step is always finished when fmi2DoStep returns.
            FMI2_DO_STEP_STATUS => Ok(fmi2OK),
            _ => Err(status_not_available(i, kind)),
        })
    }
}

/// # Safety
/// Module contract; `value` NULL or valid for writing.
pub unsafe fn get_real_status<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        status_query::<M, _>(function, c, value, |i| match kind {
            FMI2_LAST_SUCCESSFUL_TIME => Ok(i.time()),
            _ => Err(status_not_available(i, kind)),
        })
    }
}

/// # Safety
/// Module contract; `value` NULL or valid for writing.
pub unsafe fn get_integer_status<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { status_query::<M, _>(function, c, value, |i| Err(status_not_available(i, kind))) }
}

/// # Safety
/// Module contract; `value` NULL or valid for writing.
pub unsafe fn get_boolean_status<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        status_query::<M, _>(function, c, value, |i| match kind {
            // The slave never asks to end the simulation.
            FMI2_TERMINATED => Ok(FMI2_FALSE),
            _ => Err(status_not_available(i, kind)),
        })
    }
}

/// # Safety
/// Module contract; `value` NULL or valid for writing.
pub unsafe fn get_string_status<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { status_query::<M, _>(function, c, value, |i| Err(status_not_available(i, kind))) }
}

/// Every function for a capability this FMU declares false: the state table
/// still applies, then an error "not supported".
///
/// # Safety
/// Module contract (no other argument is touched).
pub unsafe fn unsupported<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    what: &'static str,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe { guarded::<M>(function, c, |inst| inst.unsupported(what)) }
}

// ---------------------------------------------------------------------------
// Model exchange
// ---------------------------------------------------------------------------

fn boolean(b: bool) -> fmi2Boolean {
    if b { FMI2_TRUE } else { FMI2_FALSE }
}

/// # Safety
/// Module contract; `event_info` NULL or valid for writing.
pub unsafe fn new_discrete_states<M: CoSimulation>(
    function: Function,
    c: fmi2Component,
    event_info: *mut fmi2EventInfo,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        guarded_me::<M>(function, c, |inst| {
            // SAFETY: a non-NULL `event_info` is valid for writing (contract).
            let Some(info) = event_info.as_mut() else {
                return null_argument(inst, "fmi2EventInfo");
            };
            match inst.new_discrete_states() {
                Ok(update) => {
                    *info = fmi2EventInfo {
                        newDiscreteStatesNeeded: boolean(update.discrete_states_need_update),
                        terminateSimulation: boolean(update.terminate_simulation),
                        nominalsOfContinuousStatesChanged: boolean(
                            update.nominals_of_continuous_states_changed,
                        ),
                        valuesOfContinuousStatesChanged: boolean(
                            update.values_of_continuous_states_changed,
                        ),
                        nextEventTimeDefined: boolean(update.next_event_time.is_some()),
                        nextEventTime: update.next_event_time.unwrap_or(0.0),
                    };
                    Status::Ok
                }
                Err(status) => status,
            }
        })
    }
}
