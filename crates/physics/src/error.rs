//! The model's typed errors: each names what went wrong and the value involved.
use thiserror::Error;

#[derive(Clone, Debug, PartialEq, Error)]
pub enum ModelError {
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        name: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// A tabulated body profile that breaks the table's rules (the message
    /// names the table, the line where known, and the problem).
    #[error("invalid parameter body.profile: {0}")]
    InvalidProfile(String),
    #[error("invalid input {name} = {value}: {reason}")]
    InvalidInput {
        name: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// Inputs that a curvature law refuses together (its
    /// [`CurvatureLaw::validate`](crate::gait::laws::CurvatureLaw::validate)); the
    /// message names the inputs, their values and the rule.
    #[error("invalid inputs {0}")]
    InvalidLawInputs(String),
    #[error("cannot advance to t = {target} s: it is before the current time {time} s")]
    TimeGoesBackwards { time: f64, target: f64 },
    #[error(
        "integrator step size underflow at t = {time} s (step {step} s); the state is kept at t = {time} s"
    )]
    StepSizeUnderflow { time: f64, step: f64 },
    #[error("non-finite state at t = {time} s; the state is kept at t = {time} s")]
    NonFiniteState { time: f64 },
    /// A state vector set by the importer (model exchange) that the model
    /// cannot take; `index` is the element's position in the state vector.
    #[error("continuous state {index} = {value}: {reason}")]
    UnusableState {
        index: usize,
        value: f64,
        reason: &'static str,
    },
    #[error(
        "more than {steps} internal steps in one advance from t = {time} s (the work budget, docs/limits.md): the gait is probably unresolved (a wavelength of a few cells, or a shape that folds the body); the state is kept at t = {time} s"
    )]
    TooManySteps { time: f64, steps: usize },
    #[error("snapshot does not fit this swimmer: {reason}")]
    IncompatibleSnapshot { reason: String },
}
