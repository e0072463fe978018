//! Shared by the robustness tests (and, for `driver`, by the fuzz target).
pub mod capi;
pub mod driver;
