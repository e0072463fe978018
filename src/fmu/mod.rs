//! The swimmer as FMI sees it: the one variable table (names, value references,
//! causality, units, bounds, accessors) from which the modelDescription.xml, the
//! getters and setters, the documentation and the tests are all generated.
//! This module knows the model; the generic FMI plumbing (`fmi_core`) does not.
pub mod arrays;
pub mod eel;
pub mod exchange;
mod fmi3;
pub mod profiles;
pub mod variables;

pub use eel::EelFmu;

// The FMI 2.0 C symbols of the shared library, for this model.
fmi_core::export_fmi2!(EelFmu);

// The FMI 3.0 C symbols, in the same library (they are named fmi3..., so they
// cannot clash with the FMI 2 ones): one binary serves both archives.
fmi_core::export_fmi3!(EelFmu);
