//! The C functions whose signatures FMI 2 and FMI 3 share (the same C types:
//! `void*` instance and FMU state, `double`, `size_t`, bytes), written once:
//! each front end's table forwards its rows to these (its `api` module
//! re-exports them), with its own [`Entry`] (the row's function: name and
//! calling-sequence mask). They answer the core's [`Status`]; the export
//! emitter converts it to the version's status type.
//!
//! Safety contract of every `unsafe fn` here (the standard's own, for both
//! versions): `instance` is NULL or an instance of the front end, not yet
//! freed; array arguments are NULL or point to at least the given number of
//! elements; out-pointers are NULL or valid for writing (and reading, where a
//! value is passed in).
use std::ffi::c_void;

use super::calls::{self, StateNames};
use super::instance::Instance;
use super::model::Model;
use super::state::Mask;
use super::status::Status;

/// A row of a front end's function table: what the guard needs to know.
pub trait Entry: Copy {
    /// The C name, for the log.
    fn name(self) -> &'static str;
    /// The states in which the standard allows the call.
    fn allowed(self) -> Mask;
    /// The version's names in FMU-state messages.
    fn state_names(self) -> StateNames;
}

/// A byte of a serialised FMU state: `char` in FMI 2 (signed on x86_64, unsigned
/// on aarch64), `uint8_t` in FMI 3.
pub trait Byte: Copy {}
impl Byte for u8 {}
impl Byte for i8 {}

/// A C boolean: `int` in FMI 2, `bool` (one byte) in FMI 3.
pub trait Boolean: Copy {
    const FALSE: Self;
    const TRUE: Self;
}
impl Boolean for i32 {
    const FALSE: Self = 0;
    const TRUE: Self = 1;
}
impl Boolean for u8 {
    const FALSE: Self = 0;
    const TRUE: Self = 1;
}

fn boolean<B: Boolean>(b: bool) -> B {
    if b { B::TRUE } else { B::FALSE }
}

/// # Safety
/// Module contract.
unsafe fn guarded<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe { calls::guarded(function.name(), function.allowed(), instance, body) }
}

/// # Safety
/// Module contract.
unsafe fn guarded_me<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe { calls::guarded_model_exchange(function.name(), function.allowed(), instance, body) }
}

/// [`guarded`], with the version's names for FMU-state messages.
///
/// # Safety
/// Module contract.
unsafe fn guarded_state<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
    body: impl FnOnce(&mut Instance<M>, StateNames) -> Status,
) -> Status {
    let names = function.state_names();
    // SAFETY: forwarded contract.
    unsafe { guarded::<M>(function, instance, |inst| body(inst, names)) }
}

// ---------------------------------------------------------------------------
// Lifetime
// ---------------------------------------------------------------------------

/// Frees the instance if the calling sequence allows it (always, short of a
/// call still running on it, see [`super::boundary::free`]).
///
/// # Safety
/// Module contract; `instance` is not used afterwards.
pub unsafe fn free_instance<M: Model>(function: impl Entry, instance: *mut c_void) {
    // SAFETY: module contract.
    let status = unsafe { guarded::<M>(function, instance, |inst| inst.free()) };
    if status == Status::Ok {
        // SAFETY: module contract; `instance` is not used afterwards.
        unsafe { super::boundary::free::<M>(instance) }
    }
}

/// # Safety
/// Module contract.
pub unsafe fn exit_initialization_mode<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
) -> Status {
    // SAFETY: module contract.
    unsafe { guarded::<M>(function, instance, Instance::exit_initialization_mode) }
}

/// # Safety
/// Module contract.
pub unsafe fn terminate<M: Model>(function: impl Entry, instance: *mut c_void) -> Status {
    // SAFETY: module contract.
    unsafe { guarded::<M>(function, instance, Instance::terminate) }
}

/// # Safety
/// Module contract.
pub unsafe fn reset<M: Model>(function: impl Entry, instance: *mut c_void) -> Status {
    // SAFETY: module contract.
    unsafe { guarded::<M>(function, instance, Instance::reset) }
}

// ---------------------------------------------------------------------------
// FMU state
// ---------------------------------------------------------------------------

/// # Safety
/// Module contract; `state` NULL or valid for reading and writing.
pub unsafe fn get_fmu_state<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: module contract.
    unsafe {
        guarded_state::<M>(function, instance, |inst, names| {
            calls::get_fmu_state(inst, names, state)
        })
    }
}

/// # Safety
/// Module contract (the handle is looked up, never dereferenced).
pub unsafe fn set_fmu_state<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
    state: *mut c_void,
) -> Status {
    // SAFETY: module contract.
    unsafe {
        guarded_state::<M>(function, instance, |inst, names| {
            calls::set_fmu_state(inst, names, state)
        })
    }
}

/// # Safety
/// Module contract; `state` NULL or valid for reading and writing.
pub unsafe fn free_fmu_state<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: module contract.
    unsafe {
        guarded_state::<M>(function, instance, |inst, names| {
            calls::free_fmu_state(inst, names, state)
        })
    }
}

/// # Safety
/// Module contract; `size` NULL or valid for writing.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
    state: *mut c_void,
    size: *mut usize,
) -> Status {
    // SAFETY: module contract.
    unsafe {
        guarded_state::<M>(function, instance, |inst, names| {
            calls::serialized_fmu_state_size(inst, names, state, size)
        })
    }
}

/// # Safety
/// Module contract; `bytes` NULL or `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
    state: *mut c_void,
    bytes: *mut impl Byte,
    size: usize,
) -> Status {
    // SAFETY: module contract; a Byte is one byte (u8 or C char).
    unsafe {
        guarded_state::<M>(function, instance, |inst, names| {
            calls::serialize_fmu_state(inst, names, state, bytes.cast::<u8>(), size)
        })
    }
}

/// # Safety
/// Module contract; `bytes` NULL or `size` readable bytes; `state` NULL or
/// valid for reading and writing.
pub unsafe fn deserialize_fmu_state<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
    bytes: *const impl Byte,
    size: usize,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: module contract; a Byte is one byte (u8 or C char).
    unsafe {
        guarded_state::<M>(function, instance, |inst, names| {
            calls::deserialize_fmu_state(inst, names, bytes.cast::<u8>(), size, state)
        })
    }
}

// ---------------------------------------------------------------------------
// Model exchange (a co-simulation instance answers "not supported")
// ---------------------------------------------------------------------------

/// # Safety
/// Module contract.
pub unsafe fn enter_event_mode<M: Model>(function: impl Entry, instance: *mut c_void) -> Status {
    // SAFETY: module contract.
    unsafe { guarded_me::<M>(function, instance, Instance::enter_event_mode) }
}

/// # Safety
/// Module contract.
pub unsafe fn enter_continuous_time_mode<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
) -> Status {
    // SAFETY: module contract.
    unsafe { guarded_me::<M>(function, instance, Instance::enter_continuous_time_mode) }
}

/// # Safety
/// Module contract.
pub unsafe fn set_time<M: Model>(function: impl Entry, instance: *mut c_void, time: f64) -> Status {
    // SAFETY: module contract.
    unsafe { guarded_me::<M>(function, instance, |inst| inst.set_time(time)) }
}

/// # Safety
/// Module contract; `x` NULL or `nx` elements.
pub unsafe fn set_continuous_states<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
    x: *const f64,
    nx: usize,
) -> Status {
    // SAFETY: module contract.
    unsafe {
        guarded_me::<M>(function, instance, |inst| {
            calls::set_continuous_states(inst, x, nx, "continuous states")
        })
    }
}

/// After an accepted step of the importer's solver: whether to enter event
/// mode; the simulation is never asked to terminate.
///
/// # Safety
/// Module contract; both flags NULL or valid for writing.
pub unsafe fn completed_integrator_step<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
    _no_set_fmu_state_prior_to_current_point: impl Boolean,
    enter_event_mode: *mut impl Boolean,
    terminate_simulation: *mut impl Boolean,
) -> Status {
    // SAFETY: module contract.
    unsafe {
        guarded_me::<M>(function, instance, |inst| {
            // SAFETY: non-NULL flags are valid for writing (contract).
            let (Some(enter), Some(terminate)) =
                (enter_event_mode.as_mut(), terminate_simulation.as_mut())
            else {
                return calls::null_argument(inst, "enterEventMode or terminateSimulation");
            };
            match inst.completed_integrator_step() {
                Ok(event) => {
                    *enter = boolean(event);
                    *terminate = boolean(false);
                    Status::Ok
                }
                Err(status) => status,
            }
        })
    }
}

/// A getter of a model-exchange vector: `n` values written through `out`.
///
/// # Safety
/// Module contract; `out` NULL or `n` writable elements.
unsafe fn vector_getter<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
    out: *mut f64,
    n: usize,
    name: &str,
    get: fn(&mut Instance<M>, &mut [f64]) -> Status,
) -> Status {
    // SAFETY: module contract.
    unsafe {
        guarded_me::<M>(function, instance, |inst| {
            calls::vector_getter(inst, out, n, name, get)
        })
    }
}

/// fmi2GetDerivatives, fmi3GetContinuousStateDerivatives.
///
/// # Safety
/// Module contract; `derivatives` NULL or `nx` elements.
pub unsafe fn get_derivatives<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
    derivatives: *mut f64,
    nx: usize,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        vector_getter::<M>(
            function,
            instance,
            derivatives,
            nx,
            "derivatives",
            Instance::derivatives,
        )
    }
}

/// # Safety
/// Module contract; `indicators` NULL or `ni` elements.
pub unsafe fn get_event_indicators<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
    indicators: *mut f64,
    ni: usize,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        vector_getter::<M>(
            function,
            instance,
            indicators,
            ni,
            "event indicators",
            Instance::event_indicators,
        )
    }
}

/// # Safety
/// Module contract; `x` NULL or `nx` elements.
pub unsafe fn get_continuous_states<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
    x: *mut f64,
    nx: usize,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        vector_getter::<M>(
            function,
            instance,
            x,
            nx,
            "continuous states",
            Instance::continuous_states,
        )
    }
}

/// # Safety
/// Module contract; `nominals` NULL or `nx` elements.
pub unsafe fn get_nominals_of_continuous_states<M: Model>(
    function: impl Entry,
    instance: *mut c_void,
    nominals: *mut f64,
    nx: usize,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        vector_getter::<M>(
            function,
            instance,
            nominals,
            nx,
            "nominals",
            Instance::nominals_of_continuous_states,
        )
    }
}
