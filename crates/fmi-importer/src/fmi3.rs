//! FMI 3.0, importer side: the function-pointer table generated from
//! `fmi-core`'s FMI 3 function table, and a loader. FMI 3's log callback is
//! not variadic, so a Rust `extern "C" fn` serves as it is.
//!
//! Statuses come back as [`fmi3Status`], a Rust enum: sound for an FMU that
//! returns only the standard's values, as every FMU built with `fmi-core` does.
#![allow(non_snake_case)]

use std::ffi::c_char;

pub use fmi_core::fmi3::types::*;

use crate::emit_function_pointers;

fmi_core::fmi3_function_table!(emit_function_pointers);

/// A loaded FMI 3.0 library (see [`crate::Loaded::load`]).
pub type Library = crate::Loaded<Functions>;

/// A string the FMU passed to the log callback (`""` for NULL), lossily as UTF-8.
///
/// # Safety
/// A non-NULL `s` is NUL-terminated and valid for the call.
pub unsafe fn text(s: *const c_char) -> String {
    // SAFETY: the caller's guarantee.
    unsafe { crate::fmi2::text(s) }
}
