//! EelSwimmer: a self-propelled eel-like swimmer.
//!
//! - [`model`]: the physics of `model-spec.md` (no FMI knowledge).
//! - [`fmu`]: the swimmer as seen through FMI: the one variable table and its binding to the model.
//! - [`fmi2`]: the generic FMI 2.0 co-simulation C API (no fish knowledge).
pub mod fmi2;
pub mod fmu;
pub mod model;
pub mod optimize;

pub use model::{GaitInputs, GaitLaw, ModelError, Outputs, Params, Swimmer};
