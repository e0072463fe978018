//! The states an instance can be in, and sets of them. The Reference FMUs
//! keep one such list for every FMI version (a state some version lacks is
//! never entered by its front end); each front end's calling-sequence table
//! says, per function, the [`Mask`] of states in which it may be called.
use serde::{Deserialize, Serialize};

/// The states of an instance. "Start and end" has no instance and so is not a
/// value here; `StepInProgress`/`StepCanceled` are never entered (no model
/// here answers a step asynchronously) but keep their bits for the tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
    /// Model exchange: discrete states are updated, time does not advance.
    EventMode,
    /// Model exchange: the importer's solver integrates the continuous states.
    ContinuousTimeMode,
}

use State::*;

impl State {
    /// Every state, in declaration order.
    pub const ALL: [State; 11] = [
        Instantiated,
        InitializationMode,
        StepComplete,
        StepInProgress,
        StepFailed,
        StepCanceled,
        Terminated,
        Error,
        Fatal,
        EventMode,
        ContinuousTimeMode,
    ];

    pub const fn bit(self) -> Mask {
        Mask(1 << self as u16)
    }
}

/// A set of states, one bit per [`State`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mask(u16);

impl Mask {
    pub const fn contains(self, state: State) -> bool {
        self.0 & state.bit().0 != 0
    }
    pub const fn or(self, other: Mask) -> Mask {
        Mask(self.0 | other.0)
    }
    pub const fn without(self, state: State) -> Mask {
        Mask(self.0 & !state.bit().0)
    }
}

/// The set of `states` (usable in constants).
pub const fn mask(states: &[State]) -> Mask {
    let mut m = Mask(0);
    let mut i = 0;
    while i < states.len() {
        m = m.or(states[i].bit());
        i += 1;
    }
    m
}

/// Every state an instance can be in short of fatal.
pub const ALIVE: Mask = mask(&State::ALL).without(Fatal);

/// Model exchange after initialisation: where the time may be set and event
/// mode entered (FMI 2.0 section 3.2.3, FMI 3.0 section 3.2; the same in both).
pub const ME_RUNNING: Mask = mask(&[EventMode, ContinuousTimeMode]);
/// Where derivatives, event indicators, states and nominals may be read after
/// initialisation; FMI 2 allows them only there, FMI 3 also in Initialization
/// Mode (`fmi3::states::ME_READABLE`).
pub const ME_QUERY: Mask = mask(&[EventMode, ContinuousTimeMode, Terminated, Error]);

/// From a front end's function table: the enum of its functions on an
/// instance and their calling-sequence rules ([`Function`] and
/// `CALLING_SEQUENCE` in the invoking module, whose `Function::allowed` the
/// guard checks), and `Function` as the shared functions' [`Entry`] (with the
/// invoking module's `STATE_NAMES`). Invoked as
/// `crate::fmiN_function_table!(emit_calling_sequence)`.
///
/// [`Entry`]: crate::core::entries::Entry
#[doc(hidden)]
#[macro_export]
macro_rules! emit_calling_sequence {
    (
        [] without_instance { $($_free:tt)* }
        with_instance { $( $variant:ident [$mask:expr] fn $name:ident $_args:tt -> $_ret:ty => $_target:ident $_call:tt ; )* }
    ) => {
        /// The functions that take an instance, in table order.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Function {
            $($variant,)*
        }

        /// A row of the calling-sequence table.
        pub struct Rule {
            pub function: Function,
            pub name: &'static str,
            pub allowed: Mask,
        }

        /// The calling-sequence table, in [`Function`] order.
        pub static CALLING_SEQUENCE: &[Rule] = &[
            $(Rule { function: Function::$variant, name: stringify!($name), allowed: $mask },)*
        ];

        impl $crate::core::entries::Entry for Function {
            fn name(self) -> &'static str {
                Function::name(self)
            }
            fn allowed(self) -> Mask {
                Function::allowed(self)
            }
            fn state_names(self) -> $crate::core::calls::StateNames {
                STATE_NAMES
            }
        }

        impl Function {
            pub fn rule(self) -> &'static Rule {
                &CALLING_SEQUENCE[self as usize]
            }

            pub fn name(self) -> &'static str {
                self.rule().name
            }

            pub fn allowed(self) -> Mask {
                self.rule().allowed
            }

            pub fn allowed_in(self, state: State) -> bool {
                self.allowed().contains(state)
            }
        }
    };
}
