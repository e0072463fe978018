//! What every FMI front end shares (the counterpart of the Reference FMUs'
//! `model.h` and the version-independent half of `fmiXFunctions.c`).
//!
//! - [`model`]: the traits a model implements.
//! - [`status`]: the status of a call, as every FMI version knows it.
//! - [`state`]: the states of an instance and sets of them (masks); which
//!   function is allowed in which state is the front end's table.
//! - [`logger`]: log categories and their switches, over a front end's sink.
//! - [`instance`]: one instance: model, clock, logger, FMU states (safe code).
//! - [`store`]: the FMU states handed out, under handles that are never reused.
//! - [`blob`]: the serialised FMU state format.
//! - [`resources`]: the FMU's resources folder as the importer names it.
//! - [`boundary`]: the C-boundary guard: instance pointers, panics, re-entry.
//! - [`calls`]: the bodies of the C functions that FMI 2 and FMI 3 share
//!   (guard and mask check, FMU states, model-exchange vectors).
//! - [`entries`]: the C functions whose signatures FMI 2 and FMI 3 share,
//!   written once for both tables.
//! - `exports`: the emitter of the `extern "C"` symbols from a function table.
pub mod blob;
pub mod boundary;
pub mod calls;
pub mod entries;
mod exports;
pub mod instance;
pub mod logger;
pub mod model;
pub mod resources;
pub mod state;
pub mod status;
pub mod store;
