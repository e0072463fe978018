//! The swimmer behind the generic FMI layer (the Reference FMUs' `model.c`):
//! every get and set goes through the variable table; the swimmer is built at
//! fmi2ExitInitializationMode from the parameters set.
use serde::{Deserialize, Serialize};

use super::variables::{self, Access, Texts, VarType, Variability, Variable};
use super::{exchange, profiles};
use crate::fmi2::core::model::{EventUpdate, Refusal, Resources};
use crate::fmi2::{CoSimulation, Model, Phase, StepFailure, ValueType};
use crate::model::swimmer::{Tangent, sample_index};
use crate::model::{GaitInputs, ModelError, Params, Snapshot, Swimmer};

/// The FMU's model: the values set so far and, once initialised, the swimmer.
pub struct EelFmu {
    params: Params,
    /// The String parameters (`body.profile`); the table it names is loaded
    /// into `params` when the swimmer is built.
    texts: Texts,
    /// Where the FMU's resources are (the shipped profiles).
    resources: Resources,
    inputs: GaitInputs,
    /// FMI time of swimmer time 0 (fmi2SetupExperiment's startTime).
    start_time: f64,
    /// Before initialisation a preview built on demand for output getters
    /// (initial values of the calculated outputs); afterwards the swimmer.
    swimmer: Option<Swimmer>,
    initialized: bool,
    /// Whether the last communication point was outside the envelope
    /// (docs/limits.md): the warning is logged on leaving it, once.
    outside_envelope: bool,
    /// Warnings of the last step, for the logStatusWarning category.
    warnings: Vec<String>,
    /// Model exchange: the index of the last cycle-sample level of the phase
    /// passed (a discrete state, see `exchange`).
    sample_level: i64,
    /// The dual-number dynamics for directional derivatives, built on first use.
    tangent: Option<Tangent>,
}

/// What an FMU state holds of the model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EelSnapshot {
    params: Params,
    #[serde(default)]
    texts: Texts,
    inputs: GaitInputs,
    start_time: f64,
    /// Present once initialised.
    swimmer: Option<Snapshot>,
    sample_level: i64,
}

fn var_type(value_type: ValueType) -> VarType {
    match value_type {
        ValueType::Real => VarType::Real,
        ValueType::Integer => VarType::Integer,
        ValueType::Boolean => VarType::Boolean,
    }
}

fn lookup_text(vr: u32) -> Result<&'static Variable, String> {
    variables::find(VarType::String, vr)
        .ok_or_else(|| format!("unknown String value reference {vr}"))
}

fn lookup(value_type: ValueType, vr: u32) -> Result<&'static Variable, String> {
    variables::find(var_type(value_type), vr)
        .ok_or_else(|| format!("unknown {value_type:?} value reference {vr}"))
}

/// Whether `v` may be set in `phase` (FMI 2.0 section 4.2.4; docs/importers.md,
/// "States set with fmi2SetReal"): fixed parameters until initialisation ends, tunables
/// and inputs at any time a set is allowed at all, and in model exchange's
/// event and continuous-time modes the continuous states, as the Reference
/// FMUs accept them there and importers such as CasADi set them
/// (docs/importers.md).
fn settable(v: &Variable, phase: Phase) -> Result<(), &'static str> {
    match (v.access, v.variability, phase) {
        (Access::Output { .. }, ..) => Err("is an output and cannot be set"),
        (Access::Derivative { .. }, ..) => Err("is a state derivative and cannot be set"),
        (Access::State { .. }, _, Phase::Event | Phase::ContinuousTime) => Ok(()),
        (Access::State { .. }, ..) => Err(
            "is a continuous state: it can be set in model exchange's event and continuous-time modes only, once the model is initialised",
        ),
        (_, Variability::Fixed, Phase::StepComplete | Phase::Event | Phase::ContinuousTime) => {
            Err("is a fixed parameter and cannot be set after initialisation")
        }
        (Access::Parameter { .. }, _, Phase::ContinuousTime) => {
            Err("is a tunable parameter and can be set in event mode only (model exchange)")
        }
        _ => Ok(()),
    }
}

/// A model error as the importer reads it: a state refused by its index is
/// named by its variable.
fn describe(e: ModelError) -> String {
    match e {
        ModelError::UnusableState {
            index,
            value,
            reason,
        } => format!("{} = {value} refused: {reason}", state_name(index)),
        e => e.to_string(),
    }
}

/// The name of continuous state `index` in the variable table.
fn state_name(index: usize) -> &'static str {
    variables::variables()
        .iter()
        .find(|v| matches!(v.access, Access::State { index: i } if i == index))
        .map_or("a continuous state", |v| v.name)
}

fn check_value(v: &Variable, value: f64) -> Result<(), String> {
    if v.var_type == VarType::Boolean || v.in_range(value) {
        return Ok(());
    }
    if !value.is_finite() {
        return Err(format!("{} = {value}: not a finite number", v.name));
    }
    let bound = |b: Option<f64>| b.map_or("unbounded".to_string(), |x| x.to_string());
    Err(format!(
        "{} = {value} is outside its range [{}, {}]",
        v.name,
        bound(v.min),
        bound(v.max)
    ))
}

/// Every parameter and input within its declared bounds (for restored states).
fn check_table(params: &Params, inputs: &GaitInputs) -> Result<(), String> {
    for v in variables::variables() {
        let value = match v.access {
            Access::Parameter { get, .. } => get(params),
            Access::Input { get, .. } => get(inputs),
            Access::Output { .. }
            | Access::Text { .. }
            | Access::State { .. }
            | Access::Derivative { .. } => continue,
        };
        check_value(v, value)?;
    }
    Ok(())
}

/// A directional derivative is answered only where it is finite: at a state
/// the setters accept the tangent may still overflow (huge filter rates), and
/// the importer is told which unknown instead of given a NaN with OK.
fn refuse_non_finite(unknowns: &[u32], sensitivity: &[f64]) -> Result<(), String> {
    let Some((&vr, &value)) = unknowns
        .iter()
        .zip(sensitivity)
        .find(|(_, d)| !d.is_finite())
    else {
        return Ok(());
    };
    let name = variables::find(VarType::Real, vr).map_or("an unknown", |v| v.name);
    Err(format!(
        "the directional derivative of {name} (value reference {vr}) is {value} at this state: not finite"
    ))
}

fn is_integration_failure(e: &ModelError) -> bool {
    matches!(
        e,
        ModelError::StepSizeUnderflow { .. }
            | ModelError::NonFiniteState { .. }
            | ModelError::TooManySteps { .. }
    )
}

const PHASE: usize = crate::model::dynamics::state::PHASE;

/// The most cycle-sample levels one event records: a hundred gait cycles.
const MAX_SAMPLES_PER_EVENT: i64 = 100 * crate::model::cycle::SAMPLES_PER_CYCLE;

impl EelFmu {
    /// The parameters with the table `body.profile` names loaded (docs/model.md
    /// §2 with the tabulated bodies of §2.4); the message names what is wrong.
    fn resolved_params(&self) -> Result<Params, String> {
        let mut params = self.params.clone();
        params.body.profile = profiles::resolve(&self.texts.body_profile, &self.resources)?;
        Ok(params)
    }

    fn initialised(&self) -> Result<&Swimmer, Refusal> {
        self.swimmer
            .as_ref()
            .filter(|_| self.initialized)
            .ok_or_else(|| Refusal::Error("the model is not initialised".into()))
    }

    fn initialised_mut(&mut self) -> Result<&mut Swimmer, Refusal> {
        self.swimmer
            .as_mut()
            .filter(|_| self.initialized)
            .ok_or_else(|| Refusal::Error("the model is not initialised".into()))
    }

    /// The swimmer whose state vector the model-exchange getters read: once
    /// initialised the running one; in Initialization Mode (where FMI 3 allows
    /// those getters) the preview built from the values set so far, the very
    /// state `exit_initialization` starts from (and the one fmi3GetFloat64
    /// answers for the state variables).
    fn swimmer_for_states(&mut self) -> Result<&Swimmer, Refusal> {
        if self.initialized {
            return self.initialised();
        }
        self.swimmer_for_outputs().map_err(Refusal::Error)
    }

    /// The swimmer, building the pre-initialisation preview if needed.
    fn swimmer_for_outputs(&mut self) -> Result<&Swimmer, String> {
        if self.swimmer.is_none() {
            let params = self
                .resolved_params()
                .map_err(|e| format!("outputs cannot be computed: {e}"))?;
            let preview = Swimmer::new(params, self.inputs)
                .map_err(|e| format!("outputs cannot be computed: {e}"))?;
            self.swimmer = Some(preview);
        }
        Ok(self.swimmer.as_ref().expect("just built"))
    }

    /// Warns once when the run leaves the envelope, again only after it has
    /// re-entered and left it again (docs/limits.md).
    fn check_envelope(&mut self) {
        let Some(swimmer) = self.swimmer.as_ref() else {
            return;
        };
        let violations = swimmer.envelope().violations();
        if !violations.is_empty() && !self.outside_envelope {
            self.warnings.push(format!(
                "at t = {} s the run left the envelope where results are trustworthy (docs/limits.md): {}",
                swimmer.time() + self.start_time,
                violations.join("; ")
            ));
        }
        self.outside_envelope = !violations.is_empty();
    }

    fn cycle_message(&self, swimmer: &Swimmer) -> Option<String> {
        let cycle = swimmer.last_cycle()?;
        Some(format!(
            "gait cycle {} completed at t = {} s: mean speed {} m/s, mean fluid power {} W, efficiency {}, Strouhal {}",
            swimmer.outputs().cycle_count,
            swimmer.time() + self.start_time,
            cycle.mean_speed,
            cycle.mean_power,
            cycle.efficiency,
            cycle.strouhal
        ))
    }
}

impl Model for EelFmu {
    type Snapshot = EelSnapshot;

    fn guid() -> &'static str {
        variables::guid()
    }

    fn log_categories() -> &'static [(&'static str, &'static str)] {
        variables::LOG_CATEGORIES
    }

    fn new() -> Self {
        EelFmu {
            params: Params::default(),
            texts: Texts::default(),
            resources: Err("not told where the FMU's resources are".into()),
            inputs: GaitInputs::default(),
            start_time: 0.0,
            swimmer: None,
            initialized: false,
            outside_envelope: false,
            warnings: Vec::new(),
            sample_level: 0,
            tangent: None,
        }
    }

    fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warnings)
    }

    fn get(
        &mut self,
        value_type: ValueType,
        value_references: &[u32],
        values: &mut [f64],
    ) -> Result<(), String> {
        let rows = value_references
            .iter()
            .map(|&vr| lookup(value_type, vr))
            .collect::<Result<Vec<_>, _>>()?;
        let needs_outputs = rows.iter().any(|v| {
            matches!(
                v.access,
                Access::Output { .. } | Access::State { .. } | Access::Derivative { .. }
            )
        });
        if needs_outputs {
            self.swimmer_for_outputs()?;
        }
        for (out, v) in values.iter_mut().zip(rows) {
            *out = match v.access {
                Access::Parameter { get, .. } => get(&self.params),
                Access::Input { get, .. } => get(&self.inputs),
                Access::Output { get, .. } => get(self.swimmer.as_ref().expect("built").outputs()),
                Access::State { index } => self.swimmer.as_ref().expect("built").state()[index],
                Access::Derivative { index } => {
                    self.swimmer.as_ref().expect("built").derivative()[index]
                }
                Access::Text { .. } => unreachable!("lookup finds String rows for get_string only"),
            };
        }
        Ok(())
    }

    fn set(
        &mut self,
        phase: Phase,
        value_type: ValueType,
        value_references: &[u32],
        values: &[f64],
    ) -> Result<(), String> {
        // Validate and apply on copies; commit only if every value is accepted.
        let mut params = self.params.clone();
        let mut inputs = self.inputs;
        let mut states: Option<[f64; exchange::STATES]> = None;
        for (&vr, &value) in value_references.iter().zip(values) {
            let v = lookup(value_type, vr)?;
            settable(v, phase)
                .map_err(|why| format!("{} = {value} refused: {} {why}", v.name, v.name))?;
            check_value(v, value)?;
            match v.access {
                Access::Parameter { set, .. } => set(&mut params, value),
                Access::Input { set, .. } => set(&mut inputs, value),
                Access::State { index } => {
                    let swimmer = self.swimmer.as_ref().filter(|_| self.initialized);
                    let current = swimmer.ok_or("the model is not initialised")?.state();
                    states.get_or_insert(*current)[index] = value;
                }
                Access::Output { .. } | Access::Derivative { .. } => {
                    unreachable!("outputs and derivatives are not settable")
                }
                Access::Text { .. } => {
                    unreachable!("lookup finds String rows for set_strings only")
                }
            }
        }
        if self.initialized {
            let swimmer = self.swimmer.as_mut().expect("initialised");
            inputs.validate().map_err(|e| e.to_string())?;
            params.tunables().validate().map_err(|e| e.to_string())?;
            if let Some(y) = states {
                swimmer.set_inputs_and_state(inputs, &y).map_err(describe)?;
            } else if inputs != self.inputs {
                swimmer.set_inputs(inputs).map_err(|e| e.to_string())?;
            }
            if params.tunables() != self.params.tunables() {
                swimmer
                    .set_tunables(params.tunables())
                    .map_err(|e| e.to_string())?;
            }
        } else {
            self.swimmer = None;
        }
        self.params = params;
        self.inputs = inputs;
        Ok(())
    }

    fn get_string(&self, value_reference: u32) -> Result<String, String> {
        let v = lookup_text(value_reference)?;
        match v.access {
            Access::Text { get, .. } => Ok(get(&self.texts).to_owned()),
            _ => unreachable!("lookup_text finds String rows only"),
        }
    }

    fn set_strings(
        &mut self,
        phase: Phase,
        value_references: &[u32],
        values: &[&str],
    ) -> Result<(), String> {
        let mut texts = self.texts.clone();
        for (&vr, &value) in value_references.iter().zip(values) {
            let v = lookup_text(vr)?;
            settable(v, phase)
                .map_err(|why| format!("{} = '{value}' refused: {} {why}", v.name, v.name))?;
            match v.access {
                Access::Text { set, .. } => set(&mut texts, value.to_owned()),
                _ => unreachable!("lookup_text finds String rows only"),
            }
        }
        if texts != self.texts {
            // Fixed parameters only: before initialisation, the preview is stale.
            self.swimmer = None;
        }
        self.texts = texts;
        Ok(())
    }

    fn set_resources(&mut self, resources: &Resources) {
        self.resources = resources.clone();
    }

    fn exit_initialization(&mut self, start_time: f64) -> Result<(), String> {
        let params = self.resolved_params()?;
        let swimmer = Swimmer::new(params.clone(), self.inputs).map_err(|e| e.to_string())?;
        self.params = params;
        self.swimmer = Some(swimmer);
        self.start_time = start_time;
        self.initialized = true;
        self.outside_envelope = false;
        self.sample_level = sample_index(self.swimmer.as_ref().expect("built").state()[PHASE]);
        Ok(())
    }

    fn snapshot(&self) -> EelSnapshot {
        EelSnapshot {
            params: self.params.clone(),
            texts: self.texts.clone(),
            inputs: self.inputs,
            start_time: self.start_time,
            swimmer: self
                .swimmer
                .as_ref()
                .filter(|_| self.initialized)
                .map(Swimmer::snapshot),
            sample_level: self.sample_level,
        }
    }

    fn restore(&mut self, s: &EelSnapshot) -> Result<(), String> {
        check_table(&s.params, &s.inputs)?;
        if !s.start_time.is_finite() {
            return Err(format!("start time {} is not finite", s.start_time));
        }
        let swimmer = match &s.swimmer {
            Some(snap) => {
                if snap.params != s.params || snap.inputs != s.inputs {
                    return Err("inconsistent FMU state: the swimmer's parameters differ".into());
                }
                Some(Swimmer::from_snapshot(snap).map_err(|e| e.to_string())?)
            }
            None => None,
        };
        self.initialized = swimmer.is_some();
        self.outside_envelope = swimmer
            .as_ref()
            .is_some_and(|s| !s.envelope().violations().is_empty());
        self.warnings.clear();
        self.swimmer = swimmer;
        self.params = s.params.clone();
        self.texts = s.texts.clone();
        self.inputs = s.inputs;
        self.start_time = s.start_time;
        self.sample_level = s.sample_level;
        Ok(())
    }

    fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Result<(), Refusal> {
        if unknowns.is_empty() {
            return Ok(());
        }
        // Before initialisation: at the start values (the initial unknowns).
        self.swimmer_for_outputs()?;
        let swimmer = self.swimmer.as_ref().expect("built");
        exchange::directional_derivative(
            &mut self.tangent,
            &self.params,
            swimmer,
            unknowns,
            knowns,
            seed,
            sensitivity,
        )
        .map_err(Refusal::Error)?;
        refuse_non_finite(unknowns, sensitivity).map_err(Refusal::Error)
    }

    fn provides_model_exchange() -> bool {
        true
    }

    fn continuous_state_count(&self) -> usize {
        exchange::STATES
    }

    fn event_indicator_count(&self) -> usize {
        1
    }

    fn set_time(&mut self, time: f64) -> Result<(), Refusal> {
        let start = self.start_time;
        self.initialised_mut()?
            .set_time(time - start)
            .map_err(|e| Refusal::Error(e.to_string()))
    }

    fn continuous_states(&mut self, x: &mut [f64]) -> Result<(), Refusal> {
        x.copy_from_slice(self.swimmer_for_states()?.state());
        Ok(())
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), Refusal> {
        self.initialised_mut()?
            .set_state(x)
            .map_err(|e| Refusal::Error(describe(e)))
    }

    fn nominals_of_continuous_states(&mut self, nominals: &mut [f64]) -> Result<(), Refusal> {
        for (i, n) in nominals.iter_mut().enumerate() {
            *n = exchange::nominal(i);
        }
        Ok(())
    }

    fn derivatives(&mut self, dx: &mut [f64]) -> Result<(), Refusal> {
        dx.copy_from_slice(self.swimmer_for_states()?.derivative());
        Ok(())
    }

    fn event_indicators(&mut self, z: &mut [f64]) -> Result<(), Refusal> {
        let initialized = self.initialized;
        let level = self.sample_level;
        let swimmer = self.swimmer_for_states()?;
        // Before initialisation no sample is recorded yet: the level is the
        // one exit_initialization will start from.
        let level = if initialized {
            level
        } else {
            sample_index(swimmer.state()[PHASE])
        };
        z[0] = swimmer.sample_indicator(level);
        Ok(())
    }

    fn completed_integrator_step(&mut self) -> Result<bool, Refusal> {
        self.initialised_mut()?.complete_step();
        self.check_envelope();
        Ok(false)
    }

    /// Records every cycle sample the phase has reached (one per event, unless
    /// the solver stepped over several levels at once). A phase that an
    /// importer moved further than [`MAX_SAMPLES_PER_EVENT`] levels is refused
    /// before any is recorded: no solver steps over a hundred gait cycles, and
    /// recording a sample per level of such a jump would not end.
    fn update_discrete_states(&mut self) -> Result<EventUpdate, Refusal> {
        let mut level = self.sample_level;
        let swimmer = self.initialised_mut()?;
        let phase = swimmer.state()[PHASE];
        let passed = sample_index(phase).saturating_sub(level);
        if passed > MAX_SAMPLES_PER_EVENT {
            return Err(Refusal::Error(format!(
                "{} = {phase} refused: it passed {passed} cycle-sample levels since the last event, more than the {MAX_SAMPLES_PER_EVENT} of a hundred gait cycles",
                state_name(PHASE)
            )));
        }
        while swimmer.sample_indicator(level) >= 0.0 {
            level += 1;
            swimmer.record_sample(level);
        }
        self.sample_level = level;
        Ok(EventUpdate::default())
    }
}

impl CoSimulation for EelFmu {
    fn do_step(&mut self, _from: f64, to: f64) -> Result<Vec<String>, StepFailure> {
        let Some(swimmer) = self.swimmer.as_mut().filter(|_| self.initialized) else {
            return Err(StepFailure::Error("the model is not initialised".into()));
        };
        let cycles_before = swimmer.outputs().cycle_count;
        let result = swimmer.advance_to(to - self.start_time);
        let swimmer = self.swimmer.as_ref().expect("initialised");
        let mut events = Vec::new();
        if swimmer.outputs().cycle_count != cycles_before {
            events.extend(self.cycle_message(swimmer));
        }
        match result {
            Ok(()) => {
                self.check_envelope();
                Ok(events)
            }
            Err(e) if is_integration_failure(&e) => Err(StepFailure::Discard {
                time: swimmer.time() + self.start_time,
                message: e.to_string(),
            }),
            Err(e) => Err(StepFailure::Error(e.to_string())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi2::core::logger::Category;

    #[test]
    fn every_category_the_fmi_layer_writes_is_declared() {
        for c in Category::ALL {
            assert!(
                variables::LOG_CATEGORIES
                    .iter()
                    .any(|(n, _)| *n == c.name()),
                "{} not in LOG_CATEGORIES",
                c.name()
            );
        }
    }

    #[test]
    fn a_refused_batch_changes_nothing_even_after_valid_entries() {
        let mut m = EelFmu::new();
        let amplitude = variables::variables()
            .iter()
            .find(|v| v.name == "gait.amplitude")
            .unwrap()
            .value_reference;
        let e = m
            .set(
                Phase::Instantiated,
                ValueType::Real,
                &[1, amplitude],
                &[2.0, 9.0],
            )
            .unwrap_err();
        assert!(e.contains("gait.amplitude") && e.contains('9'), "{e}");
        assert_eq!(m.params, Params::default());
        assert_eq!(m.inputs, GaitInputs::default());
    }
}
