//! The calling sequences of FMI 2.0 (co-simulation: section 4.2.4 of the
//! standard; model exchange: section 3.2.3): the masks the rows of the function table use, and, generated
//! from that table, the [`Function`] enum and [`CALLING_SEQUENCE`] (for every
//! function, the states in which it may be called). The boundary guard checks
//! it before anything runs.
pub use crate::core::state::{ALIVE, ME_QUERY, ME_RUNNING, Mask, State, mask};
use crate::emit_calling_sequence;

use State::*;

/// Where the standard lets an instance be freed, reset, or its FMU state handled.
pub const SETTLED: Mask = ALIVE.without(StepInProgress);
/// Where variables (and directional derivatives) may be read.
pub const READABLE: Mask = mask(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    EventMode,
    ContinuousTimeMode,
]);
/// Where variables may be written (which ones is the model's business).
pub const WRITABLE: Mask = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    EventMode,
    ContinuousTimeMode,
]);
pub const STATUS_QUERY: Mask = mask(&[StepComplete, StepInProgress, StepFailed, Terminated]);
/// Where the standard allows terminating (either interface).
pub const TERMINABLE: Mask = mask(&[
    StepComplete,
    StepFailed,
    StepCanceled,
    EventMode,
    ContinuousTimeMode,
]);

/// The standard's names in FMU-state messages.
const STATE_NAMES: crate::core::calls::StateNames = crate::core::calls::StateNames {
    state: "FMUstate",
    size_function: "fmi2SerializedFMUstateSize",
};

crate::fmi2_function_table!(emit_calling_sequence);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_rows_are_in_function_order_and_named_after_it() {
        assert_eq!(CALLING_SEQUENCE.len(), 41);
        for (i, rule) in CALLING_SEQUENCE.iter().enumerate() {
            assert_eq!(rule.function as usize, i, "{}", rule.name);
            assert_eq!(rule.name, format!("fmi2{:?}", rule.function));
        }
    }

    #[test]
    fn do_step_is_allowed_only_at_a_communication_point() {
        let allowed: Vec<_> = State::ALL
            .iter()
            .filter(|s| Function::DoStep.allowed_in(**s))
            .collect();
        assert_eq!(allowed, [&StepComplete]);
        assert!(!Function::GetReal.allowed_in(Instantiated));
        assert!(Function::SetReal.allowed_in(Instantiated));
        assert!(!Function::Reset.allowed_in(Fatal));
        assert!(Function::FreeInstance.allowed_in(Fatal));
    }
}
