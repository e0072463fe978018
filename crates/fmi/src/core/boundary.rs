//! The C boundary every front end shares: an instance handed to the importer as
//! an opaque pointer, the one guard around every call on it (re-entry refused,
//! panics caught), and the conversions of the importer's arrays and strings.
//!
//! Safety contract of every `unsafe fn` here (the standard's own, for FMI 2 and
//! FMI 3 alike): an instance pointer is NULL or one returned by [`into_raw`]
//! and not yet given to [`free`]; array arguments point to at least the given
//! number of elements (or are NULL); strings are NUL-terminated.
use std::cell::UnsafeCell;
use std::ffi::{CStr, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};

use super::instance::Instance;
use super::model::Model;
use super::status::Status;

/// What the importer's instance pointer points to.
struct Slot<M: Model> {
    /// Set while a call executes on the instance. A second call meanwhile comes
    /// from the importer's logger callback (re-entry) or from another thread
    /// (which the standard forbids); either would alias the instance mutably.
    busy: AtomicBool,
    instance: UnsafeCell<Instance<M>>,
}

/// The instance as an opaque pointer for the importer.
pub fn into_raw<M: Model>(instance: Instance<M>) -> *mut c_void {
    let slot = Slot {
        busy: AtomicBool::new(false),
        instance: UnsafeCell::new(instance),
    };
    Box::into_raw(Box::new(slot)).cast()
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// The one entry guard: NULL instance -> error; a call while another runs on
/// the same instance -> error, unlogged (logging would call the importer's
/// logger again, which is where such calls come from); a panic in `body` ->
/// fatal, logged.
///
/// # Safety
/// Module contract for `instance`.
pub unsafe fn guarded<M: Model>(
    instance: *mut c_void,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> Status {
    // SAFETY: by the module contract a non-NULL pointer came from `into_raw::<M>`
    // and is alive; only shared references to the slot are made, and the
    // instance inside is reached through its UnsafeCell.
    let Some(slot) = (unsafe { instance.cast::<Slot<M>>().as_ref() }) else {
        return Status::Error;
    };
    if slot.busy.swap(true, Ordering::Acquire) {
        return Status::Error;
    }
    // SAFETY: `busy` was false and is now ours: no other reference to the
    // instance exists until we clear it below.
    let instance = unsafe { &mut *slot.instance.get() };
    let outcome = catch_unwind(AssertUnwindSafe(|| body(instance)));
    let status = outcome.unwrap_or_else(|payload| instance.fatal(&panic_message(&*payload)));
    slot.busy.store(false, Ordering::Release);
    status
}

/// Frees an instance. Ignored while a call runs on it (from the logger
/// callback): freeing then would pull the instance from under that call.
///
/// # Safety
/// Module contract; the pointer is not used afterwards (unless ignored).
pub unsafe fn free<M: Model>(instance: *mut c_void) {
    // SAFETY: as in `guarded`.
    let Some(slot) = (unsafe { instance.cast::<Slot<M>>().as_ref() }) else {
        return;
    };
    if slot.busy.swap(true, Ordering::Acquire) {
        return;
    }
    // SAFETY: the pointer came from Box::into_raw in `into_raw::<M>`, the
    // importer hands it back once, and no call runs on it (`busy` was false).
    // Dropping only frees Rust memory; a panic in a destructor is caught so it
    // cannot cross the C boundary.
    let _ = catch_unwind(|| drop(unsafe { Box::from_raw(instance.cast::<Slot<M>>()) }));
}

/// A slice of `n` elements at `ptr`; `None` for NULL with n > 0.
///
/// # Safety
/// A non-NULL `ptr` points to `n` initialised, aligned elements that nobody
/// mutates during the borrow.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: caller's guarantee.
        Some(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// # Safety
/// As [`slice`], for exclusive access.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: caller's guarantee.
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

/// # Safety
/// A non-NULL `s` is NUL-terminated and lives for the call.
pub unsafe fn string<'a>(s: *const c_char) -> Option<std::borrow::Cow<'a, str>> {
    // SAFETY: caller's guarantee.
    (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy())
}

/// The importer's String values as UTF-8, all or none: a NULL pointer or
/// bytes that are not UTF-8 are refused, naming the element and its value
/// reference.
///
/// # Safety
/// Each non-NULL pointer of `values` is NUL-terminated and lives for the call.
pub unsafe fn utf8_strings<'a>(
    values: &[*const c_char],
    value_references: &[u32],
) -> Result<Vec<&'a str>, String> {
    values
        .iter()
        .zip(value_references)
        .enumerate()
        .map(|(i, (&p, vr))| {
            if p.is_null() {
                return Err(format!("value[{i}] (value reference {vr}) is NULL"));
            }
            // SAFETY: caller's guarantee.
            unsafe { CStr::from_ptr(p) }
                .to_str()
                .map_err(|e| format!("value[{i}] (value reference {vr}) is not valid UTF-8: {e}"))
        })
        .collect()
}
