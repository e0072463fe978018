//! The FMI 3.0 front end over [`crate::core`] (the counterpart of the Reference
//! FMUs' `fmi3Functions.c`): co-simulation without event mode, and model
//! exchange for a model that provides it, beside the FMI 2 front end, built the
//! same way and sharing its version-neutral half ([`crate::core::calls`]).
//!
//! - [`types`]: the C types of the standard's headers.
//! - [`functions`]: THE table of FMI 3.0 functions, from which [`states`], the
//!   exported symbols ([`export_fmi3!`](crate::export_fmi3)) and the importer's
//!   binding (crate `fmi-importer`) are generated.
//! - [`states`]: the calling-sequence masks and the generated [`Function`] table.
//! - [`api`]: the functions, generic over the model, that turn pointers into
//!   slices and call the instance through the boundary guard.
//! - [`logger`]: the `fmi3LogMessageCallback` sink.
//!
//! What FMI 3 adds over the core is array variables: a model tells through
//! [`Arrays`] which value references name arrays and of which scalar value
//! references their elements are made, and get/set expand them before the
//! core sees the call (so the model's get/set stay scalar, for both versions).
pub mod api;
mod export;
pub mod functions;
pub mod logger;
pub mod states;
pub mod types;

pub use states::Function;

/// What FMI 3 knows of a model's variables beyond FMI 2: array variables and
/// the independent variable (which FMI 3 requires a modelDescription to declare).
pub trait Arrays {
    /// The scalar value references of the elements of the array variable
    /// `value_reference`, in row-major order; `None` for a scalar.
    fn array_elements(value_reference: u32) -> Option<&'static [u32]>;

    /// The value reference of the independent variable (time, a Float64): the
    /// front end answers it with the instance time; it cannot be set.
    fn independent_variable() -> u32;

    /// The value references of the Float64 variables that FMI 3 requires for
    /// the event indicators (`<EventIndicator>` names a variable), in the
    /// order of [`Model::event_indicators`](crate::Model::event_indicators):
    /// the front end answers them from that vector. None by default.
    fn event_indicator_variables() -> &'static [u32] {
        &[]
    }
}
