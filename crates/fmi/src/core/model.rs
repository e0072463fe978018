//! What the generic FMI layer needs from a model (the counterpart of the
//! Reference FMUs' `model.h`), for any FMI version and interface type:
//!
//! - [`Model`]: values by value reference, initialisation, a serialisable
//!   snapshot, and the model-exchange view (continuous states, derivatives,
//!   event indicators, event update) and directional derivatives, which
//!   answer [`Refusal::NotSupported`] unless the model provides them;
//! - [`CoSimulation`]: a communication step, on top of it.
//!
//! The model knows nothing of the calling sequence; it is told the [`Phase`]
//! in which a value is set and decides which variables may be set then.
use std::path::PathBuf;

use serde::{Serialize, de::DeserializeOwned};

/// Where the importer unpacked the FMU's `resources` folder (from
/// fmuResourceLocation in FMI 2, resourcePath in FMI 3), or why it is not known.
pub type Resources = Result<PathBuf, String>;

/// The types a model exposes through get/set as f64. Strings travel apart
/// ([`Model::get_string`], [`Model::set_strings`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValueType {
    Real,
    Integer,
    Boolean,
}

/// Where a set happens (the only states in which the standard allows one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Instantiated,
    Initialization,
    /// At a communication point of co-simulation, after initialisation.
    StepComplete,
    /// Model exchange's event mode: what a communication point allows, and the
    /// continuous states (the Reference FMUs accept a state set there).
    Event,
    /// Model exchange's continuous-time mode: only continuous inputs and the
    /// continuous states may change.
    ContinuousTime,
}

/// Why a communication step did not complete.
#[derive(Clone, Debug, PartialEq)]
pub enum StepFailure {
    /// The step could not be completed; the model stays at `time` (a good
    /// state) and the importer may roll back: a discard.
    Discard { time: f64, message: String },
    /// The model cannot go on: an error.
    Error(String),
}

/// Why a model-side call other than get/set/step did not succeed.
#[derive(Clone, Debug, PartialEq)]
pub enum Refusal {
    /// The model does not offer this (its modelDescription says so).
    NotSupported(&'static str),
    /// The call was refused; the message names the offending argument.
    Error(String),
}

impl From<String> for Refusal {
    fn from(message: String) -> Self {
        Refusal::Error(message)
    }
}

/// The outcome of an event update (fmi2NewDiscreteStates, fmi3UpdateDiscreteStates).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventUpdate {
    pub discrete_states_need_update: bool,
    pub terminate_simulation: bool,
    pub nominals_of_continuous_states_changed: bool,
    pub values_of_continuous_states_changed: bool,
    pub next_event_time: Option<f64>,
}

pub trait Model {
    /// Everything needed to resume the model exactly (captured with an FMU state).
    type Snapshot: Clone + Serialize + DeserializeOwned;

    /// The GUID (FMI 2) or instantiation token (FMI 3) of the modelDescription.xml.
    fn guid() -> &'static str;

    /// The declared `<LogCategories>` (name, description).
    fn log_categories() -> &'static [(&'static str, &'static str)];

    /// The model as right after instantiation: every start value.
    fn new() -> Self;

    /// Reads values; `values.len() == value_references.len()`. Integers and
    /// booleans travel as f64 (exact for every value they can take).
    fn get(
        &mut self,
        value_type: ValueType,
        value_references: &[u32],
        values: &mut [f64],
    ) -> Result<(), String>;

    /// Writes values, all or none: on error nothing has changed. The message
    /// names the offending variable and value.
    fn set(
        &mut self,
        phase: Phase,
        value_type: ValueType,
        value_references: &[u32],
        values: &[f64],
    ) -> Result<(), String>;

    /// Reads one String variable. A model without String variables keeps the
    /// default, which refuses every value reference.
    fn get_string(&self, value_reference: u32) -> Result<String, String> {
        Err(format!("unknown String value reference {value_reference}"))
    }

    /// Writes String values, all or none, like [`Model::set`].
    fn set_strings(
        &mut self,
        _phase: Phase,
        value_references: &[u32],
        _values: &[&str],
    ) -> Result<(), String> {
        match value_references.first() {
            None => Ok(()),
            Some(vr) => Err(format!("unknown String value reference {vr}")),
        }
    }

    /// Told at instantiation and after every reset where the FMU's resources
    /// are; a model that ships no resources ignores it.
    fn set_resources(&mut self, _resources: &Resources) {}

    /// Leaving initialisation mode: build the model from the values set; on
    /// error the model's message is returned.
    fn exit_initialization(&mut self, start_time: f64) -> Result<(), String>;

    /// Warnings about the state reached by the last successful step (logged
    /// under logStatusWarning; the step then answers a warning). None by default.
    fn take_warnings(&mut self) -> Vec<String> {
        Vec::new()
    }

    fn snapshot(&self) -> Self::Snapshot;

    /// Restores a snapshot, all or nothing.
    fn restore(&mut self, snapshot: &Self::Snapshot) -> Result<(), String>;

    /// The sensitivities `sensitivity[i] = sum_j d unknowns[i] / d knowns[j] * seed[j]`;
    /// `seed.len() == knowns.len()`, `sensitivity.len() == unknowns.len()`.
    fn directional_derivative(
        &mut self,
        _unknowns: &[u32],
        _knowns: &[u32],
        _seed: &[f64],
        _sensitivity: &mut [f64],
    ) -> Result<(), Refusal> {
        Err(Refusal::NotSupported("directional derivatives"))
    }

    // The model-exchange view. A co-simulation-only model keeps the defaults.

    /// Whether the model offers model exchange (instantiation as such is refused otherwise).
    fn provides_model_exchange() -> bool {
        false
    }

    /// The number of continuous states (the length of every state vector below).
    fn continuous_state_count(&self) -> usize {
        0
    }

    /// The number of event indicators.
    fn event_indicator_count(&self) -> usize {
        0
    }

    fn set_time(&mut self, _time: f64) -> Result<(), Refusal> {
        Err(Refusal::NotSupported("model exchange (setting the time)"))
    }

    /// `&mut`: a model may build its state vector on demand (FMI 3 allows
    /// this getter, and the three below, in Initialization Mode).
    fn continuous_states(&mut self, _x: &mut [f64]) -> Result<(), Refusal> {
        Err(Refusal::NotSupported("model exchange (continuous states)"))
    }

    /// All or nothing, like [`Model::set`].
    fn set_continuous_states(&mut self, _x: &[f64]) -> Result<(), Refusal> {
        Err(Refusal::NotSupported("model exchange (continuous states)"))
    }

    fn nominals_of_continuous_states(&mut self, _nominals: &mut [f64]) -> Result<(), Refusal> {
        Err(Refusal::NotSupported("model exchange (nominal values)"))
    }

    fn derivatives(&mut self, _dx: &mut [f64]) -> Result<(), Refusal> {
        Err(Refusal::NotSupported("model exchange (derivatives)"))
    }

    fn event_indicators(&mut self, _z: &mut [f64]) -> Result<(), Refusal> {
        Err(Refusal::NotSupported("model exchange (event indicators)"))
    }

    /// After an accepted step of the importer's solver; answers whether an event
    /// must be handled now (enterEventMode).
    fn completed_integrator_step(&mut self) -> Result<bool, Refusal> {
        Err(Refusal::NotSupported(
            "model exchange (completed integrator step)",
        ))
    }

    /// One iteration of the event update (discrete states, next time event).
    fn update_discrete_states(&mut self) -> Result<EventUpdate, Refusal> {
        Err(Refusal::NotSupported("model exchange (event update)"))
    }
}

/// Co-simulation on top of a [`Model`]: the model integrates itself.
pub trait CoSimulation: Model {
    /// Advances from the communication point `from` to `to` (> from) with
    /// the inputs held; returns messages for the logEvents category.
    fn do_step(&mut self, from: f64, to: f64) -> Result<Vec<String>, StepFailure>;
}
