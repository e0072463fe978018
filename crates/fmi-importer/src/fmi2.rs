//! FMI 2.0, importer side.
//!
//! Statuses come back as [`fmi2Status`], a Rust enum: sound for an FMU that
//! returns only the standard's values, as every FMU built with `fmi-core` does;
//! not a binding for arbitrary third-party FMUs.
#![allow(non_snake_case)]

use std::ffi::{CStr, c_char, c_void};

pub use fmi_core::fmi2::types::*;

use crate::emit_function_pointers;

fmi_core::fmi2_function_table!(emit_function_pointers);

/// A loaded FMI 2.0 library (see [`crate::Loaded::load`]).
pub type Library = crate::Loaded<Functions>;

/// An `fmi2CallbackLogger` with the five fixed parameters only: stable Rust
/// cannot define a C variadic function.
pub type FixedLogger =
    extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);

/// `logger` as the standard's variadic `fmi2CallbackLogger`. An FMU built with
/// fmi-core passes every message, fully escaped (`%%`, `##`), as the format
/// string and no variadic arguments, so the fixed parameters are all there is.
#[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
pub fn variadic_logger(logger: FixedLogger) -> fmi2CallbackLogger {
    // SAFETY: on x86-64 (System V and Windows) and AArch64 a variadic call
    // passes the fixed arguments exactly as a plain call with those parameters
    // does, and a callee that reads only them never looks at the rest.
    unsafe { std::mem::transmute::<FixedLogger, fmi2CallbackLogger>(logger) }
}

/// Callbacks with `logger` (if any) and `environment`, no memory functions.
#[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
pub fn callbacks(logger: Option<FixedLogger>, environment: *mut c_void) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: logger.map(variadic_logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: environment,
    }
}

/// A string the FMU passed to the logger (`""` for NULL), lossily as UTF-8.
///
/// # Safety
/// A non-NULL `s` is NUL-terminated and valid for the call.
pub unsafe fn text(s: *const c_char) -> String {
    if s.is_null() {
        return String::new();
    }
    // SAFETY: the caller's guarantee.
    unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned()
}

/// A logged message as the importer reads it: `%%` -> `%`, `##` -> `#`.
pub fn unescape(message: &str) -> String {
    message.replace("%%", "%").replace("##", "#")
}
