//! FMI 2 model exchange at states the model cannot take, or only just
//! (`common::degenerate`): each vector set through fmi2SetContinuousStates and
//! through fmi2SetReal of the state variables is either refused, naming a
//! state and changing nothing, or accepted, and then no getter answers a
//! non-finite value with fmi2OK.
mod common;

use common::degenerate::{self, Exchange, Reading, Setter, Sweep};
use common::*;
use eelswimmer::fmu::exchange::{FIRST_DERIVATIVE, STATES};
use eelswimmer::fmu::variables::{self, Causality, VarType};
use fmi_importer::fmi2::fmi2EventInfo;
use std::ffi::c_int;

/// Initialised, after the first event iteration, in continuous-time mode.
fn continuous_time() -> Instance {
    Instance::continuous_time_with(&[])
}

fn references(var_type: VarType, causality: Option<Causality>) -> Vec<Vr> {
    variables::variables()
        .iter()
        .filter(|v| v.var_type == var_type && causality.is_none_or(|c| v.causality == c))
        .map(|v| v.value_reference)
        .collect()
}

type VectorGetter = unsafe extern "C" fn(Component, *mut f64, usize) -> Status;

impl Instance {
    /// Runs `call`, returning what it logged.
    fn logged<T>(&self, call: impl FnOnce() -> T) -> (T, Vec<String>) {
        self.log.clear();
        let result = call();
        let messages = self.log.records().iter().map(|r| r.text()).collect();
        (result, messages)
    }

    fn reading(&self, getter: &'static str, call: impl FnOnce() -> (Status, Vec<f64>)) -> Reading {
        let ((status, values), messages) = self.logged(call);
        Reading {
            getter,
            ok: status == OK,
            values,
            messages,
        }
    }

    fn vector(&self, get: VectorGetter, n: usize) -> (Status, Vec<f64>) {
        let mut v = vec![0.0; n];
        (unsafe { get(self.c, v.as_mut_ptr(), n) }, v)
    }

    /// A dense seed: every state and Real input moved at once, every
    /// derivative and Real output asked for.
    fn dense_directional_derivative(&self) -> (Status, Vec<f64>) {
        let mut unknowns: Vec<Vr> = (0..STATES as u32).map(|i| FIRST_DERIVATIVE + i).collect();
        unknowns.extend(references(VarType::Real, Some(Causality::Output)));
        let mut knowns = degenerate::state_references();
        knowns.extend(references(VarType::Real, Some(Causality::Input)));
        let seed = vec![1.0; knowns.len()];
        self.directional_derivative(&unknowns, &knowns, &seed)
    }

    /// fmi2GetFMUstate, then its serialisation (as bytes).
    fn serialised_state(&self) -> (Status, Vec<f64>) {
        let (s, state) = self.get_state();
        if s != OK {
            return (s, Vec::new());
        }
        let (s, bytes) = self.serialize(state);
        assert_eq!(self.free_state(state), OK);
        (s, bytes.iter().map(|&b| f64::from(b)).collect())
    }
}

fn as_reals(status: Status, values: Vec<c_int>) -> (Status, Vec<f64>) {
    (status, values.into_iter().map(f64::from).collect())
}

impl Exchange for Instance {
    fn set(&self, setter: Setter, x: &[f64]) -> (bool, Vec<String>) {
        let (status, messages) = self.logged(|| match setter {
            Setter::Vector => unsafe {
                (api().fmi2SetContinuousStates)(self.c, x.as_ptr(), x.len())
            },
            Setter::StateVariables => self.set_real(&degenerate::state_references(), x),
        });
        (status == OK, messages)
    }

    fn readings(&self) -> Vec<Reading> {
        let api = api();
        vec![
            self.reading("fmi2GetReal", || {
                self.get_real(&references(VarType::Real, None))
            }),
            self.reading("fmi2GetInteger", || {
                let (s, v) = self.get_integer(&references(VarType::Integer, None));
                as_reals(s, v)
            }),
            self.reading("fmi2GetBoolean", || {
                let (s, v) = self.get_boolean(&references(VarType::Boolean, None));
                as_reals(s, v)
            }),
            self.reading("fmi2GetDerivatives", || {
                self.vector(api.fmi2GetDerivatives, STATES)
            }),
            self.reading("fmi2GetEventIndicators", || {
                self.vector(api.fmi2GetEventIndicators, 1)
            }),
            self.reading("fmi2GetContinuousStates", || {
                self.vector(api.fmi2GetContinuousStates, STATES)
            }),
            self.reading("fmi2GetNominalsOfContinuousStates", || {
                self.vector(api.fmi2GetNominalsOfContinuousStates, STATES)
            }),
            self.reading("fmi2GetDirectionalDerivative", || {
                self.dense_directional_derivative()
            }),
            self.reading("fmi2GetFMUstate and fmi2SerializeFMUstate", || {
                self.serialised_state()
            }),
        ]
    }
}

#[test]
fn no_fmi2_getter_answers_a_non_finite_value_with_ok_at_a_degenerate_state() {
    let base = continuous_time()
        .vector(api().fmi2GetContinuousStates, STATES)
        .1;
    let mut sweep = Sweep::default();
    for case in degenerate::degenerate_states(&base) {
        for setter in [Setter::Vector, Setter::StateVariables] {
            sweep.check(&continuous_time(), setter, &base, &case);
        }
    }
    eprintln!("refused {}, accepted {}", sweep.refused, sweep.accepted);
    sweep.assert_clean();
}

/// A phase moved far ahead by the importer: the event update records a
/// sample per level passed, up to a hundred gait cycles' worth; beyond that it
/// refuses, naming the phase, instead of recording without end (a phase of
/// 1e300 is a state the setters accept: the dynamics are finite there).
#[test]
fn an_event_after_a_phase_jump_of_more_than_a_hundred_cycles_is_refused_naming_the_phase() {
    use eelswimmer::model::dynamics::state::PHASE;
    use eelswimmer::model::swimmer::SAMPLE_LEVEL;
    let level_count = 100 * eelswimmer::model::cycle::SAMPLES_PER_CYCLE;
    for (levels, refused) in [(level_count - 1, false), (level_count + 1, true), (0, true)] {
        let inst = continuous_time();
        let mut x = inst.vector(api().fmi2GetContinuousStates, STATES).1;
        x[PHASE] = if levels == 0 {
            1e300
        } else {
            x[PHASE] + (levels as f64 + 0.5) * SAMPLE_LEVEL
        };
        assert!(inst.set(Setter::Vector, &x).0, "phase {}", x[PHASE]);
        assert_eq!(unsafe { (api().fmi2EnterEventMode)(inst.c) }, OK);
        let mut info = fmi2EventInfo::default();
        let (status, messages) =
            inst.logged(|| unsafe { (api().fmi2NewDiscreteStates)(inst.c, &mut info) });
        if refused {
            assert_eq!(status, ERROR, "phase {}", x[PHASE]);
            assert!(
                messages.iter().any(|m| m.contains("state.phase")),
                "{messages:?}"
            );
        } else {
            assert_eq!(status, OK, "phase {}: {messages:?}", x[PHASE]);
        }
    }
}
