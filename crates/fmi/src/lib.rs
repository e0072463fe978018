//! Generic FMI plumbing for a model written in Rust; it knows nothing of fish.
//! Laid out like the Modelica Reference FMUs, where `model.h` sits behind both
//! `fmi2Functions.c` and `fmi3Functions.c`:
//!
//! - [`core`]: what every FMI version shares: the model-side traits
//!   ([`Model`], [`CoSimulation`]), the instance with its state machine states,
//!   status, logger, FMU-state store and serialised blob, and the C-boundary
//!   guard (panics, re-entrant calls). No FMI 2 type appears there.
//! - [`fmi2`]: the FMI 2.0 front end: the C types of its headers, the
//!   calling-sequence masks, the functions that turn the importer's pointers into
//!   slices, and ONE table of its entry points ([`fmi2_function_table!`]) from
//!   which both the exported symbols ([`export_fmi2!`]) and the calling-sequence
//!   table are generated (and, in crate `fmi-importer`, the importer's binding).
//!
//! - [`fmi3`]: the FMI 3.0 front end (Co-Simulation and Model Exchange),
//!   built the same way beside `fmi2` over the same `core`
//!   ([`fmi3_function_table!`], [`export_fmi3!`]); it adds array variables
//!   and the event-indicator variables ([`fmi3::Arrays`]). What the two front
//!   ends would repeat is in `core` once: the functions of identical C
//!   signatures (`core::entries`), the bodies after the guard (`core::calls`),
//!   the calling-sequence and export emitters.
//!
//! Why this shape:
//! - One [`State`](core::state::State) list in `core` and one mask table per
//!   front end, as the Reference FMUs do: the states are shared, the rules of
//!   which function may be called when are each version's.
//! - [`Model`] carries everything an interface type needs (values, snapshot,
//!   directional derivatives, the model-exchange view with "not supported"
//!   defaults); [`CoSimulation`] adds only the step, so a model-exchange front
//!   end needs no second model trait and a co-simulation-only model
//!   implements nothing it does not have.
//! - The table of entry points is a `macro_rules!` handing its rows to an
//!   emitter named by the caller: the rows are written once and expanded into
//!   the exported symbols, the calling-sequence table and the importer's
//!   function pointers, so none of them can drift from the others.
//!
//! Decisions (docs/fmu-interface.md §5):
//! - A refused call (illegal call sequence, NULL argument, bad value, bad step)
//!   returns an error and changes nothing, the instance's state included, so the
//!   importer may correct the call. A failure that leaves no usable model
//!   (exit from initialisation with inconsistent parameters) enters the error
//!   state, left by a reset or by restoring an FMU state.
//! - Errors and fatal errors are logged even when debug logging is off (unless
//!   their categories are switched off by name); the other categories follow
//!   `loggingOn` and the debug-logging call.
//! - FMU states are owned by their instance (freed with it) and looked up by a
//!   handle that is never reused (a process-wide counter, not an address), so a
//!   foreign, freed or stale handle is refused instead of dereferenced or
//!   silently taken for a newer state. They hold the FMI-level state
//!   (calling-sequence state, time, start and stop time) and the model's
//!   snapshot, not the logging switches.
//! - A reset restores the model and the clock; the logging switches stay as the
//!   importer last set them.
//! - A call on an instance that is already executing a call (from within the
//!   importer's logger callback, or from a second thread against the standard)
//!   is refused with an error and changes nothing; it is not logged, because
//!   logging it would call that logger again and could recurse without end.
//! - The setup's tolerance is ignored: the model's own tolerance parameters
//!   govern its integrator. noSetFMUStatePriorToCurrentPoint is ignored.

// Panics are caught at the C boundary and answered with a fatal status; that
// needs unwinding. Built with panic = "abort", a panic would kill the importer's
// whole process instead, so such a build is refused here.
#[cfg(panic = "abort")]
compile_error!(
    "fmi-core must be built with panic = \"unwind\": a panic in the model is caught at the C \
     boundary and reported as a fatal status; with panic = \"abort\" it would abort the importer"
);

pub mod core;
pub mod fmi2;
pub mod fmi3;

pub use self::core::model::{
    CoSimulation, EventUpdate, Model, Phase, Refusal, StepFailure, ValueType,
};
pub use self::core::status::Status;
