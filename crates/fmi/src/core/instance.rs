//! One FMU instance: the model, the FMI-level clock and state, the logger and
//! the FMU states handed out. Only safe code, and no FMI version's C types: a
//! front end turns the importer's pointers into slices and calls these methods.
use std::ffi::CString;
use std::fmt::Display;

use serde::{Deserialize, Serialize};

use super::blob;
use super::logger::{Category, Logger};
use super::model::{
    CoSimulation, EventUpdate, Model, Phase, Refusal, Resources, StepFailure, ValueType,
};
use super::state::{Mask, State};
use super::status::Status;
use super::store::{Handle, Store};

/// Relative tolerance on communication points and the stop time
/// (docs/fmu-interface.md §5).
const TIME_TOLERANCE: f64 = 1e-9;

/// The FMI-level part of the instance state (saved with the FMU state).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    pub state: State,
    /// The current communication point, s (after a discard: the last good time).
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

impl Clock {
    fn instantiated() -> Self {
        Clock {
            state: State::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
        }
    }
}

/// What an FMU state captures: everything but the logger.
#[derive(Clone, Serialize, Deserialize)]
pub struct SavedState<S> {
    pub clock: Clock,
    pub model: S,
}

pub struct Instance<M: Model> {
    pub logger: Logger,
    clock: Clock,
    model: M,
    saved: Store<SavedState<M::Snapshot>>,
    /// The function being executed (its C name), for messages.
    calling: &'static str,
    /// Instantiated for model exchange (else co-simulation).
    model_exchange: bool,
    /// Where the FMU's resources are, given again to the model after a reset.
    resources: Resources,
    /// The strings of the last get_strings: the importer reads them through
    /// the pointers handed out, which must stay valid until the next call on
    /// the instance (FMI 2.0 section 2.1.7, FMI 3.0 section 2.2.6.2).
    returned_strings: Vec<CString>,
}

fn time_tolerance(a: f64, b: f64) -> f64 {
    TIME_TOLERANCE * a.abs().max(b.abs())
}

/// Which interface an instance was made for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    CoSimulation,
    /// Initialisation ends in event mode; the importer's solver integrates the
    /// continuous states.
    ModelExchange,
}

impl<M: Model> Instance<M> {
    /// The one constructor of every instantiation function (FMI 2 Co-Simulation
    /// and Model Exchange, FMI 3 Co-Simulation and Model Exchange), as the
    /// Reference FMUs route each through `createModelInstance`: the model is
    /// told where the FMU's resources are before anything else reaches it.
    pub fn create(logger: Logger, interface: Interface, resources: Resources) -> Self {
        let mut model = M::new();
        model.set_resources(&resources);
        Instance {
            logger,
            clock: Clock::instantiated(),
            model,
            saved: Store::default(),
            calling: "instantiation",
            model_exchange: interface == Interface::ModelExchange,
            resources,
            returned_strings: Vec::new(),
        }
    }

    pub fn is_model_exchange(&self) -> bool {
        self.model_exchange
    }

    pub fn state(&self) -> State {
        self.clock.state
    }

    /// The current communication point (after a discard: the last good time).
    pub fn time(&self) -> f64 {
        self.clock.time
    }

    /// Enters the function named `name` if `allowed` holds the current state
    /// (the one check of the front end's calling-sequence table), logging the
    /// call or the refusal.
    pub fn enter(&mut self, name: &'static str, allowed: Mask) -> Result<(), Status> {
        self.calling = name;
        if !allowed.contains(self.clock.state) {
            return Err(self.reject(format_args!(
                "illegal call sequence: not allowed in state {:?}",
                self.clock.state
            )));
        }
        if self.logger.is_enabled(Category::Calls) {
            self.logger.log(Status::Ok, Category::Calls, name);
        }
        Ok(())
    }

    /// Logs an error of the current function and answers an error.
    pub fn reject(&self, message: impl Display) -> Status {
        self.logger.log(
            Status::Error,
            Category::Error,
            &format!("{}: {message}", self.calling),
        );
        Status::Error
    }

    /// Logs a discard of the current function (e.g. a status it does not provide).
    pub fn discard(&self, message: impl Display) -> Status {
        self.logger.log(
            Status::Discard,
            Category::Discard,
            &format!("{}: {message}", self.calling),
        );
        Status::Discard
    }

    /// After a caught panic: the instance can only be freed.
    pub fn fatal(&mut self, message: &str) -> Status {
        self.clock.state = State::Fatal;
        self.logger.log(
            Status::Fatal,
            Category::Fatal,
            &format!("{}: internal error (panic): {message}", self.calling),
        );
        Status::Fatal
    }

    /// For capabilities declared false in the modelDescription.
    pub fn unsupported(&self, what: &str) -> Status {
        self.reject(format_args!("not supported ({what})"))
    }

    fn refused(&self, refusal: Refusal) -> Status {
        match refusal {
            Refusal::NotSupported(what) => self.unsupported(what),
            Refusal::Error(message) => self.reject(message),
        }
    }

    pub fn set_debug_logging(&mut self, logging_on: bool, names: &[&str]) -> Status {
        match self.logger.set_debug_logging(logging_on, names) {
            Ok(()) => Status::Ok,
            Err(e) => self.reject(e),
        }
    }

    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Status {
        if !start_time.is_finite() {
            return self.reject(format_args!("startTime = {start_time} is not finite"));
        }
        if let Some(stop) = stop_time
            && (!stop.is_finite() || stop < start_time)
        {
            return self.reject(format_args!(
                "stopTime = {stop} must be finite and >= startTime = {start_time}"
            ));
        }
        self.clock.start_time = start_time;
        self.clock.time = start_time;
        self.clock.stop_time = stop_time;
        Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.clock.state = State::InitializationMode;
        Status::Ok
    }

    /// A model that cannot be built from the values set leaves the instance in
    /// the error state (the importer resets it or restores an FMU state).
    pub fn exit_initialization_mode(&mut self) -> Status {
        match self.model.exit_initialization(self.clock.start_time) {
            Ok(()) => {
                self.clock.time = self.clock.start_time;
                self.clock.state = if self.model_exchange {
                    State::EventMode
                } else {
                    State::StepComplete
                };
                Status::Ok
            }
            Err(e) => {
                self.clock.state = State::Error;
                self.reject(e)
            }
        }
    }

    pub fn terminate(&mut self) -> Status {
        self.clock.state = State::Terminated;
        Status::Ok
    }

    /// Back to the state right after instantiation; FMU states handed out stay valid.
    pub fn reset(&mut self) -> Status {
        self.clock = Clock::instantiated();
        self.model = M::new();
        self.model.set_resources(&self.resources);
        Status::Ok
    }

    /// Nothing to do: the instance is dropped by the front end.
    pub fn free(&mut self) -> Status {
        Status::Ok
    }

    pub fn get_values(
        &mut self,
        value_type: ValueType,
        value_references: &[u32],
        values: &mut [f64],
    ) -> Status {
        match self.model.get(value_type, value_references, values) {
            Ok(()) => Status::Ok,
            Err(e) => self.reject(e),
        }
    }

    /// The phase a set happens in, from the instance state.
    fn set_phase(&self) -> Result<Phase, Status> {
        match self.clock.state {
            State::Instantiated => Ok(Phase::Instantiated),
            State::InitializationMode => Ok(Phase::Initialization),
            State::StepComplete => Ok(Phase::StepComplete),
            State::EventMode => Ok(Phase::Event),
            State::ContinuousTimeMode => Ok(Phase::ContinuousTime),
            other => Err(self.reject(format_args!("cannot set values in state {other:?}"))),
        }
    }

    pub fn set_values(
        &mut self,
        value_type: ValueType,
        value_references: &[u32],
        values: &[f64],
    ) -> Status {
        let phase = match self.set_phase() {
            Ok(phase) => phase,
            Err(status) => return status,
        };
        match self.model.set(phase, value_type, value_references, values) {
            Ok(()) => Status::Ok,
            Err(e) => self.reject(e),
        }
    }

    /// Reads String values, all or none: the strings are kept by the instance
    /// (until the next get_strings) and returned for the front end to hand
    /// out as C pointers.
    pub fn get_strings(&mut self, value_references: &[u32]) -> Result<&[CString], Status> {
        let mut strings = Vec::with_capacity(value_references.len());
        for &vr in value_references {
            let value = self.model.get_string(vr).map_err(|e| self.reject(e))?;
            let c_string = CString::new(value).map_err(|_| {
                self.reject(format_args!(
                    "the String value of value reference {vr} holds a NUL character"
                ))
            })?;
            strings.push(c_string);
        }
        self.returned_strings = strings;
        Ok(&self.returned_strings)
    }

    /// Writes String values, all or none (the front end has checked that each
    /// is valid UTF-8).
    pub fn set_strings(&mut self, value_references: &[u32], values: &[&str]) -> Status {
        let phase = match self.set_phase() {
            Ok(phase) => phase,
            Err(status) => return status,
        };
        match self.model.set_strings(phase, value_references, values) {
            Ok(()) => Status::Ok,
            Err(e) => self.reject(e),
        }
    }

    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Status {
        match self
            .model
            .directional_derivative(unknowns, knowns, seed, sensitivity)
        {
            Ok(()) => Status::Ok,
            Err(refusal) => self.refused(refusal),
        }
    }

    fn capture(&self) -> SavedState<M::Snapshot> {
        SavedState {
            clock: self.clock.clone(),
            model: self.model.snapshot(),
        }
    }

    /// Stores `saved` under `existing` (a handle of ours) or a new handle.
    fn store(
        &mut self,
        existing: Option<Handle>,
        saved: SavedState<M::Snapshot>,
    ) -> Result<Handle, Status> {
        let stored = match existing {
            None => self.saved.insert(saved),
            Some(handle) => self.saved.replace(handle, saved).map(|()| handle),
        };
        stored.map_err(|e| self.reject(e))
    }

    pub fn get_fmu_state(&mut self, existing: Option<Handle>) -> Result<Handle, Status> {
        let saved = self.capture();
        self.store(existing, saved)
    }

    /// Everything or nothing: the model restores atomically, then the clock.
    pub fn set_fmu_state(&mut self, handle: Handle) -> Status {
        let saved = match self.saved.get(handle) {
            Ok(s) => s.clone(),
            Err(e) => return self.reject(e),
        };
        if let Err(e) = self.model.restore(&saved.model) {
            return self.reject(e);
        }
        self.clock = saved.clock;
        Status::Ok
    }

    pub fn free_fmu_state(&mut self, handle: Handle) -> Status {
        match self.saved.remove(handle) {
            Ok(_) => Status::Ok,
            Err(e) => self.reject(e),
        }
    }

    pub fn serialize_fmu_state(&self, handle: Handle) -> Result<Vec<u8>, Status> {
        let saved = self.saved.get(handle).map_err(|e| self.reject(e))?;
        blob::encode(M::guid(), saved).map_err(|e| self.reject(e))
    }

    pub fn deserialize_fmu_state(
        &mut self,
        bytes: &[u8],
        existing: Option<Handle>,
    ) -> Result<Handle, Status> {
        let saved: SavedState<M::Snapshot> =
            blob::decode(M::guid(), bytes).map_err(|e| self.reject(e))?;
        self.store(existing, saved)
    }
}

/// Model exchange (FMI 2.0 section 3, FMI 3.0 section 3).
impl<M: Model> Instance<M> {
    fn answer(&self, result: Result<(), Refusal>) -> Status {
        match result {
            Ok(()) => Status::Ok,
            Err(refusal) => self.refused(refusal),
        }
    }

    /// Refuses a state or derivative array whose length is not the model's.
    fn check_count(&self, what: &str, n: usize, expected: usize) -> Result<(), Status> {
        if n == expected {
            return Ok(());
        }
        Err(self.reject(format_args!("{what} = {n}, but the model has {expected}")))
    }

    pub fn continuous_state_count(&self) -> usize {
        self.model.continuous_state_count()
    }

    pub fn event_indicator_count(&self) -> usize {
        self.model.event_indicator_count()
    }

    pub fn enter_event_mode(&mut self) -> Status {
        self.clock.state = State::EventMode;
        Status::Ok
    }

    pub fn enter_continuous_time_mode(&mut self) -> Status {
        self.clock.state = State::ContinuousTimeMode;
        Status::Ok
    }

    pub fn new_discrete_states(&mut self) -> Result<EventUpdate, Status> {
        self.model
            .update_discrete_states()
            .map_err(|r| self.refused(r))
    }

    /// Answers whether the model asks for event mode.
    pub fn completed_integrator_step(&mut self) -> Result<bool, Status> {
        self.model
            .completed_integrator_step()
            .map_err(|r| self.refused(r))
    }

    pub fn set_time(&mut self, time: f64) -> Status {
        if !time.is_finite() {
            return self.reject(format_args!("time = {time} is not finite"));
        }
        let result = self.model.set_time(time);
        if result.is_ok() {
            self.clock.time = time;
        }
        self.answer(result)
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        if let Err(s) = self.check_count("nx", x.len(), self.model.continuous_state_count()) {
            return s;
        }
        let result = self.model.set_continuous_states(x);
        self.answer(result)
    }

    pub fn continuous_states(&mut self, x: &mut [f64]) -> Status {
        if let Err(s) = self.check_count("nx", x.len(), self.model.continuous_state_count()) {
            return s;
        }
        let result = self.model.continuous_states(x);
        self.answer(result)
    }

    pub fn nominals_of_continuous_states(&mut self, x: &mut [f64]) -> Status {
        if let Err(s) = self.check_count("nx", x.len(), self.model.continuous_state_count()) {
            return s;
        }
        let result = self.model.nominals_of_continuous_states(x);
        self.answer(result)
    }

    pub fn derivatives(&mut self, dx: &mut [f64]) -> Status {
        if let Err(s) = self.check_count("nx", dx.len(), self.model.continuous_state_count()) {
            return s;
        }
        let result = self.model.derivatives(dx);
        self.answer(result)
    }

    pub fn event_indicators(&mut self, z: &mut [f64]) -> Status {
        if let Err(s) = self.check_count("ni", z.len(), self.model.event_indicator_count()) {
            return s;
        }
        let result = self.model.event_indicators(z);
        self.answer(result)
    }
}

impl<M: CoSimulation> Instance<M> {
    pub fn do_step(&mut self, current: f64, step: f64) -> Status {
        let now = self.clock.time;
        if !(step.is_finite() && step > 0.0) {
            return self.reject(format_args!(
                "communicationStepSize = {step} must be finite and > 0"
            ));
        }
        if !current.is_finite() || (current - now).abs() > time_tolerance(now, step) {
            return self.reject(format_args!(
                "currentCommunicationPoint = {current} differs from the instance time {now}"
            ));
        }
        // Snapped: the step starts exactly at the instance time.
        let target = now + step;
        if let Some(stop) = self.clock.stop_time
            && target > stop + time_tolerance(stop, step)
        {
            return self.reject(format_args!(
                "a step of {step} from {now} would pass stopTime = {stop}"
            ));
        }
        match self.model.do_step(now, target) {
            Ok(events) => {
                self.clock.time = target;
                for e in events {
                    self.logger.log(Status::Ok, Category::Events, &e);
                }
                self.report_warnings()
            }
            Err(StepFailure::Discard { time, message }) => {
                self.clock.time = time;
                self.clock.state = State::StepFailed;
                self.discard(format_args!(
                    "step from {now} to {target} not completed, the instance is at t = {time}: {message}"
                ))
            }
            Err(StepFailure::Error(message)) => {
                self.clock.state = State::Error;
                self.reject(message)
            }
        }
    }

    /// Logs the model's warnings about the step just made: a warning if any.
    fn report_warnings(&mut self) -> Status {
        let warnings = self.model.take_warnings();
        for w in &warnings {
            self.logger.log(
                Status::Warning,
                Category::Warning,
                &format!("{}: {w}", self.calling),
            );
        }
        if warnings.is_empty() {
            Status::Ok
        } else {
            Status::Warning
        }
    }
}
