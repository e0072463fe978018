//! The swimmer as FMI sees it: the one variable table (names, value references,
//! causality, units, bounds, accessors) from which the modelDescription.xml, the
//! getters and setters, the documentation and the tests are all generated.
//! This module knows the model; the generic C plumbing in `fmi2` does not.
pub mod variables;
