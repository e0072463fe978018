//! The calling sequences of FMI 3.0: co-simulation without event mode
//! (section 4.2 of the standard) and model exchange (section 3.2): the masks
//! the rows of the function table use, and, generated from that table, the
//! [`Function`] enum and [`CALLING_SEQUENCE`].
//!
//! The core's states stand for FMI 3's: `StepComplete` is Step Mode;
//! `StepFailed` is Step Mode after a discarded step (values may be read, the
//! FMU state restored or the instance terminated, but no step made);
//! `EventMode` and `ContinuousTimeMode` are model exchange's (a co-simulation
//! instance never enters them). Configuration Mode and the scheduled-execution
//! states are never entered: their functions are refused as not supported.
pub use crate::core::state::{ALIVE, ME_QUERY, ME_RUNNING, Mask, State, mask};
use crate::emit_calling_sequence;

use State::*;

/// Where the standard lets an instance be freed, reset, or its FMU state handled.
pub const SETTLED: Mask = ALIVE.without(StepInProgress);
/// Where variables (and directional derivatives) may be read: not in
/// Instantiated (FMI 3 allows no get before initialisation).
pub const READABLE: Mask = mask(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    EventMode,
    ContinuousTimeMode,
]);
/// Where variables may be written (which ones is the model's business: in
/// continuous-time mode only continuous inputs).
pub const WRITABLE: Mask = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    EventMode,
    ContinuousTimeMode,
]);
/// Where the standard allows terminating (either interface).
pub const TERMINABLE: Mask = mask(&[StepComplete, StepFailed, EventMode, ContinuousTimeMode]);
/// Where FMI 3 lets the state vector, its derivatives, its nominals and the
/// event indicators be read: Initialization Mode, Event Mode, Continuous-Time
/// Mode and Terminated (FMI 3.0 section 3.2; the masks of the Reference FMUs'
/// `fmi3Functions.c`), and Error as every getter here ([`READABLE`]). In
/// Initialization Mode they answer the state as set so far: the model's
/// business (`Model::continuous_states`).
pub const ME_READABLE: Mask = ME_QUERY.or(InitializationMode.bit());
/// The numbers of states and event indicators: known from instantiation on.
pub const ME_COUNT: Mask = ALIVE;
/// Functions of capabilities this FMU lacks: accepted in any live state and
/// answered "not supported", which says more than "illegal call sequence".
pub const UNSUPPORTED: Mask = ALIVE;

/// The standard's names in FMU-state messages.
const STATE_NAMES: crate::core::calls::StateNames = crate::core::calls::StateNames {
    state: "FMUState",
    size_function: "fmi3SerializedFMUStateSize",
};

crate::fmi3_function_table!(emit_calling_sequence);

#[cfg(test)]
mod tests {
    use super::*;

    /// The states in which the calling sequence allows `f`, in `State::ALL`'s order.
    fn allowed(f: Function) -> Vec<State> {
        State::ALL
            .iter()
            .copied()
            .filter(|s| f.allowed_in(*s))
            .collect()
    }

    #[test]
    fn table_rows_are_in_function_order_and_named_after_it() {
        // fmi3Functions.h: 75 functions, 71 of them on an instance.
        assert_eq!(CALLING_SEQUENCE.len(), 71);
        for (i, rule) in CALLING_SEQUENCE.iter().enumerate() {
            assert_eq!(rule.function as usize, i, "{}", rule.name);
            assert_eq!(rule.name, format!("fmi3{:?}", rule.function));
        }
    }

    #[test]
    fn the_co_simulation_state_machine() {
        assert_eq!(allowed(Function::DoStep), [StepComplete]);
        assert_eq!(allowed(Function::EnterInitializationMode), [Instantiated]);
        assert_eq!(
            allowed(Function::ExitInitializationMode),
            [InitializationMode]
        );
        assert_eq!(
            allowed(Function::Terminate),
            [StepComplete, StepFailed, EventMode, ContinuousTimeMode]
        );
        assert!(!Function::GetFloat64.allowed_in(Instantiated));
        assert!(Function::SetFloat64.allowed_in(Instantiated));
        assert!(!Function::SetFloat64.allowed_in(Terminated));
        assert!(!Function::Reset.allowed_in(Fatal));
        assert!(Function::FreeInstance.allowed_in(Fatal));
    }

    #[test]
    fn the_model_exchange_state_machine() {
        assert_eq!(allowed(Function::EnterContinuousTimeMode), [EventMode]);
        assert_eq!(allowed(Function::UpdateDiscreteStates), [EventMode]);
        assert_eq!(
            allowed(Function::EnterEventMode),
            [EventMode, ContinuousTimeMode]
        );
        assert_eq!(allowed(Function::SetTime), [EventMode, ContinuousTimeMode]);
        assert_eq!(
            allowed(Function::CompletedIntegratorStep),
            [ContinuousTimeMode]
        );
        assert_eq!(allowed(Function::SetContinuousStates), [ContinuousTimeMode]);
        for f in [
            Function::GetContinuousStateDerivatives,
            Function::GetEventIndicators,
            Function::GetContinuousStates,
            Function::GetNominalsOfContinuousStates,
        ] {
            assert_eq!(
                allowed(f),
                [
                    InitializationMode,
                    Terminated,
                    Error,
                    EventMode,
                    ContinuousTimeMode
                ],
                "{f:?}"
            );
        }
        assert!(!Function::DoStep.allowed_in(EventMode));
        assert!(Function::GetFloat64.allowed_in(ContinuousTimeMode));
        assert!(Function::GetDirectionalDerivative.allowed_in(EventMode));
        assert!(Function::GetNumberOfContinuousStates.allowed_in(Instantiated));
    }
}
