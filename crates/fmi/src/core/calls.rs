//! The version-neutral half of the C functions (the Reference FMUs share it
//! between `fmi2Functions.c` and `fmi3Functions.c` the same way): what happens
//! after the boundary guard and the calling-sequence check, when the
//! importer's pointers are the same C types in FMI 2 and FMI 3 (`void*` FMU
//! states, `double` arrays, `size_t` counts, bytes). Each front end keeps its
//! own signatures, its own argument names in messages and the conversions that
//! differ (its boolean type, FMI 3's array variables); it calls these inside
//! its guard.
//!
//! Safety contract of every `unsafe fn` here (the standard's own, for both
//! versions): array arguments are NULL or point to at least the given number
//! of elements; out-pointers are NULL or valid for writing (and reading, where
//! the standard passes a value in).
use std::ffi::{c_char, c_void};
use std::num::NonZeroUsize;

use super::boundary::{self, slice, slice_mut, string};
use super::instance::Instance;
use super::model::Model;
use super::state::{ALIVE, Mask};
use super::status::Status;
use super::store::Handle;

/// The standard's names of an FMU state in messages: `FMUstate` (FMI 2) or
/// `FMUState` (FMI 3), and the size function of the serialisation.
#[derive(Clone, Copy)]
pub struct StateNames {
    pub state: &'static str,
    pub size_function: &'static str,
}

/// The guard every front end wraps its calls in: the boundary (NULL, re-entry,
/// panics), then the calling-sequence check of the function `name`, then the body.
///
/// # Safety
/// The boundary's contract for `instance`.
pub unsafe fn guarded<M: Model>(
    name: &'static str,
    allowed: Mask,
    instance: *mut c_void,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe { boundary::guarded::<M>(instance, |inst| entered(inst, name, allowed, body)) }
}

/// The body, if the calling sequence lets the function `name` in (`allowed`).
fn entered<M: Model>(
    inst: &mut Instance<M>,
    name: &'static str,
    allowed: Mask,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> Status {
    match inst.enter(name, allowed) {
        Ok(()) => body(inst),
        Err(status) => status,
    }
}

/// [`guarded`] for the model-exchange functions: a co-simulation instance
/// answers "not supported" in any live state (which says more than "illegal
/// call sequence"); a model-exchange instance goes through the mask.
///
/// # Safety
/// The boundary's contract for `instance`.
pub unsafe fn guarded_model_exchange<M: Model>(
    name: &'static str,
    allowed: Mask,
    instance: *mut c_void,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        boundary::guarded::<M>(instance, |inst| {
            if !inst.is_model_exchange() {
                return entered(inst, name, ALIVE, |inst| {
                    inst.unsupported("model exchange; this instance is co-simulation")
                });
            }
            entered(inst, name, allowed, body)
        })
    }
}

pub fn null_argument<M: Model>(instance: &Instance<M>, name: &str) -> Status {
    instance.reject(format_args!("{name} is NULL"))
}

/// The importer's FMU-state pointer as a handle (NULL: none).
fn handle(state: *mut c_void) -> Option<Handle> {
    NonZeroUsize::new(state.addr())
}

/// A handle as the importer's opaque pointer: a number, never dereferenced.
fn pointer(handle: Handle) -> *mut c_void {
    std::ptr::without_provenance_mut(handle.get())
}

/// The body of fmiXSetDebugLogging.
///
/// # Safety
/// Module contract; `categories` NULL or `n_categories` NULL-or-NUL-terminated strings.
pub unsafe fn set_debug_logging<M: Model>(
    inst: &mut Instance<M>,
    logging_on: bool,
    n_categories: usize,
    categories: *const *const c_char,
) -> Status {
    // SAFETY: `categories` holds `n_categories` strings (module contract).
    let Some(list) = (unsafe { slice(categories, n_categories) }) else {
        return null_argument(inst, "categories");
    };
    let mut names = Vec::with_capacity(list.len());
    for &p in list {
        // SAFETY: each entry is NULL or NUL-terminated (module contract).
        match unsafe { string(p) } {
            Some(s) => names.push(s),
            None => return null_argument(inst, "a category name"),
        }
    }
    let names: Vec<&str> = names.iter().map(|s| s.as_ref()).collect();
    inst.set_debug_logging(logging_on, &names)
}

/// fmiXGetFMUState: a new handle, or the state saved again under the importer's.
///
/// # Safety
/// Module contract for `state`.
pub unsafe fn get_fmu_state<M: Model>(
    inst: &mut Instance<M>,
    names: StateNames,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe { fill_state_slot(inst, names, state, Instance::get_fmu_state) }
}

/// Fills the importer's FMU-state slot with the handle `make` answers, given
/// the handle the slot holds (`None` for a NULL one: a new state is wanted).
///
/// # Safety
/// A non-NULL `state` is valid for reads and writes.
unsafe fn fill_state_slot<M: Model>(
    inst: &mut Instance<M>,
    names: StateNames,
    state: *mut *mut c_void,
    make: impl FnOnce(&mut Instance<M>, Option<Handle>) -> Result<Handle, Status>,
) -> Status {
    // SAFETY: a non-NULL `state` is valid for reads and writes (contract).
    let Some(slot) = (unsafe { state.as_mut() }) else {
        return null_argument(inst, names.state);
    };
    match make(inst, handle(*slot)) {
        Ok(h) => {
            *slot = pointer(h);
            Status::Ok
        }
        Err(status) => status,
    }
}

/// fmiXSetFMUState (the handle is looked up, never dereferenced).
pub fn set_fmu_state<M: Model>(
    inst: &mut Instance<M>,
    names: StateNames,
    state: *mut c_void,
) -> Status {
    match handle(state) {
        Some(h) => inst.set_fmu_state(h),
        None => null_argument(inst, names.state),
    }
}

/// fmiXFreeFMUState: freeing NULL is a no-op, as free(NULL) is.
///
/// # Safety
/// Module contract for `state`.
pub unsafe fn free_fmu_state<M: Model>(
    inst: &mut Instance<M>,
    names: StateNames,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: a non-NULL `state` is valid for reads and writes (contract).
    let Some(slot) = (unsafe { state.as_mut() }) else {
        return null_argument(inst, names.state);
    };
    let Some(h) = handle(*slot) else {
        return Status::Ok;
    };
    let status = inst.free_fmu_state(h);
    if status == Status::Ok {
        *slot = std::ptr::null_mut();
    }
    status
}

/// fmiXSerializedFMUStateSize.
///
/// # Safety
/// Module contract for `size`.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    inst: &mut Instance<M>,
    names: StateNames,
    state: *mut c_void,
    size: *mut usize,
) -> Status {
    // SAFETY: a non-NULL `size` is valid for writing (contract).
    let Some(out) = (unsafe { size.as_mut() }) else {
        return null_argument(inst, "size");
    };
    let Some(h) = handle(state) else {
        return null_argument(inst, names.state);
    };
    match inst.serialize_fmu_state(h) {
        Ok(bytes) => {
            *out = bytes.len();
            Status::Ok
        }
        Err(status) => status,
    }
}

/// fmiXSerializeFMUState: `size` must be what the size function answered.
///
/// # Safety
/// Module contract; `bytes` NULL or `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    inst: &mut Instance<M>,
    names: StateNames,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Status {
    let Some(h) = handle(state) else {
        return null_argument(inst, names.state);
    };
    let serialized = match inst.serialize_fmu_state(h) {
        Ok(b) => b,
        Err(status) => return status,
    };
    if size != serialized.len() {
        return inst.reject(format_args!(
            "size = {size}, but the state needs {} bytes ({})",
            serialized.len(),
            names.size_function
        ));
    }
    // SAFETY: `bytes` holds `size` writable bytes (contract).
    let Some(out) = (unsafe { slice_mut(bytes, size) }) else {
        return null_argument(inst, "serializedState");
    };
    out.copy_from_slice(&serialized);
    Status::Ok
}

/// fmiXDeserializeFMUState: into a new handle, or over the importer's.
///
/// # Safety
/// Module contract; `bytes` NULL or `size` readable bytes; `state` NULL or
/// valid for reading and writing.
pub unsafe fn deserialize_fmu_state<M: Model>(
    inst: &mut Instance<M>,
    names: StateNames,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: `bytes` holds `size` readable bytes (contract).
    let Some(input) = (unsafe { slice(bytes, size) }) else {
        return null_argument(inst, "serializedState");
    };
    // SAFETY: forwarded contract.
    unsafe {
        fill_state_slot(inst, names, state, |inst, existing| {
            inst.deserialize_fmu_state(input, existing)
        })
    }
}

/// fmiXSetContinuousStates.
///
/// # Safety
/// Module contract; `x` NULL or `nx` elements.
pub unsafe fn set_continuous_states<M: Model>(
    inst: &mut Instance<M>,
    x: *const f64,
    nx: usize,
    name: &str,
) -> Status {
    // SAFETY: `nx` elements (contract).
    let Some(values) = (unsafe { slice(x, nx) }) else {
        return null_argument(inst, name);
    };
    inst.set_continuous_states(values)
}

/// A getter of a model-exchange vector (states, derivatives, nominals, event
/// indicators): `n` values written through `out` by `get`.
///
/// # Safety
/// Module contract; `out` NULL or `n` writable elements.
pub unsafe fn vector_getter<M: Model>(
    inst: &mut Instance<M>,
    out: *mut f64,
    n: usize,
    name: &str,
    get: fn(&mut Instance<M>, &mut [f64]) -> Status,
) -> Status {
    // SAFETY: `n` writable elements (contract).
    let Some(values) = (unsafe { slice_mut(out, n) }) else {
        return null_argument(inst, name);
    };
    get(inst, values)
}

/// Writes `value` through an out-pointer (NULL refused, naming `name`).
///
/// # Safety
/// Module contract for `out`.
pub unsafe fn write_out<M: Model, T>(
    inst: &Instance<M>,
    out: *mut T,
    name: &str,
    value: T,
) -> Status {
    // SAFETY: a non-NULL `out` is valid for writing (contract).
    match unsafe { out.as_mut() } {
        Some(slot) => {
            *slot = value;
            Status::Ok
        }
        None => null_argument(inst, name),
    }
}
