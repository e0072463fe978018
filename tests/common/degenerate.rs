//! State vectors a model-exchange importer's solver may hand the FMU that the
//! model cannot take, or only just: a quaternion without attitude, huge
//! velocities, positions and filter states, non-finite elements. Shared by the
//! FMI 2 sweep (`tests/me_degenerate_states.rs`) and the FMI 3 one
//! (`tests/fmi3.rs`), so that both front ends meet the same vectors.
use eelswimmer::fmu::exchange::{FIRST_STATE, STATES};
use eelswimmer::fmu::variables::{self, Access};
use eelswimmer::model::dynamics::state;
use eelswimmer::model::gait::N_FILTERS;

/// One degenerate state vector, with what was done to the base to get it.
pub struct Degenerate {
    pub name: String,
    pub x: Vec<f64>,
}

/// The quaternion's norms to try: zero, both sides of each end of the range
/// the setters accept, and far outside it.
const QUATERNION_NORMS: [f64; 7] = [0.0, 0.3, 0.49, 0.51, 1.9, 2.1, 1e3];

/// Speeds (m/s) and rates (rad/s) from large to the largest a double holds
/// squared and beyond: the loads grow with their squares and cubes.
const MAGNITUDES: [f64; 10] = [
    1e3,
    1e6,
    1e10,
    1e50,
    1e100,
    1e150,
    1e155,
    1e200,
    1e300,
    f64::MAX,
];

const EXTREMES: [f64; 4] = [1e300, -1e300, 1e10, -1e10];

fn with(base: &[f64], name: String, change: impl FnOnce(&mut [f64])) -> Degenerate {
    let mut x = base.to_vec();
    change(&mut x);
    Degenerate { name, x }
}

fn scaled_quaternion(base: &[f64], norm: f64) -> Degenerate {
    with(base, format!("quaternion of norm {norm:e}"), |x| {
        let q = &mut x[state::ORIENTATION..state::ORIENTATION + 4];
        let now = q.iter().map(|c| c * c).sum::<f64>().sqrt();
        q.iter_mut().for_each(|c| *c *= norm / now);
    })
}

fn block(base: &[f64], what: &str, at: usize, len: usize, value: f64) -> Degenerate {
    with(base, format!("{what} = {value:e}"), |x| {
        x[at..at + len].fill(value)
    })
}

/// Every degenerate vector built from `base` (a state the model takes).
pub fn degenerate_states(base: &[f64]) -> Vec<Degenerate> {
    assert_eq!(base.len(), STATES);
    let mut cases: Vec<Degenerate> = QUATERNION_NORMS
        .iter()
        .map(|&n| scaled_quaternion(base, n))
        .collect();
    for m in MAGNITUDES {
        for sign in [1.0, -1.0] {
            cases.push(block(base, "velocity", state::VELOCITY, 3, sign * m));
            cases.push(block(
                base,
                "angular velocity",
                state::ANGULAR_VELOCITY,
                3,
                sign * m,
            ));
        }
        for k in 0..3 {
            cases.push(block(
                base,
                &format!("head v[{k}]"),
                state::VELOCITY + k,
                1,
                m,
            ));
            cases.push(block(
                base,
                &format!("head w[{k}]"),
                state::ANGULAR_VELOCITY + k,
                1,
                m,
            ));
        }
    }
    for value in EXTREMES {
        cases.push(block(base, "position", state::POSITION, 3, value));
        cases.push(block(base, "phase", state::PHASE, 1, value));
        cases.push(block(base, "every filter", state::FILTER, N_FILTERS, value));
        cases.push(block(
            base,
            "every filter rate",
            state::FILTER_RATE,
            N_FILTERS,
            value,
        ));
        cases.push(block(base, "energies", state::ENERGY_FLUID, 2, value));
        cases.push(block(
            base,
            "water displacement",
            state::WATER_DISPLACEMENT,
            3,
            value,
        ));
    }
    for k in 0..N_FILTERS {
        for value in [1e300, -1e300] {
            cases.push(block(
                base,
                &format!("filter {k}"),
                state::FILTER + k,
                1,
                value,
            ));
            cases.push(block(
                base,
                &format!("filter rate {k}"),
                state::FILTER_RATE + k,
                1,
                value,
            ));
        }
    }
    for i in 0..STATES {
        for value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            cases.push(block(base, &format!("state {i}"), i, 1, value));
        }
    }
    cases
}

/// The value references of the continuous states, in state-vector order.
pub fn state_references() -> Vec<u32> {
    (0..STATES as u32).map(|i| FIRST_STATE + i).collect()
}

/// The names of the states that `x` changes from `before`.
pub fn changed_state_names(before: &[f64], x: &[f64]) -> Vec<&'static str> {
    (0..STATES)
        .filter(|&i| before[i].to_bits() != x[i].to_bits())
        .map(state_name)
        .collect()
}

/// The variable name of continuous state `index`.
pub fn state_name(index: usize) -> &'static str {
    variables::variables()
        .iter()
        .find(|v| matches!(v.access, Access::State { index: i } if i == index))
        .unwrap_or_else(|| panic!("no variable for state {index}"))
        .name
}

/// The first non-finite value of a getter's answer, if any.
pub fn first_non_finite(values: &[f64]) -> Option<(usize, f64)> {
    values
        .iter()
        .copied()
        .enumerate()
        .find(|(_, v)| !v.is_finite())
}

/// What one getter answered: whether it said OK, the values it gave (Integers
/// and Booleans as f64, an FMU state as its serialised bytes), and the
/// messages it logged.
pub struct Reading {
    pub getter: &'static str,
    pub ok: bool,
    pub values: Vec<f64>,
    pub messages: Vec<String>,
}

/// How a degenerate vector reaches the FMU.
#[derive(Clone, Copy, Debug)]
pub enum Setter {
    /// fmi2SetContinuousStates / fmi3SetContinuousStates.
    Vector,
    /// fmi2SetReal / fmi3SetFloat64 on the state variables' value references.
    StateVariables,
}

/// A model-exchange instance in continuous-time mode, seen through one front end.
pub trait Exchange {
    /// Sets `x`; whether the setter said OK, and the messages it logged.
    fn set(&self, setter: Setter, x: &[f64]) -> (bool, Vec<String>);
    /// Every getter once, in a fixed order.
    fn readings(&self) -> Vec<Reading>;
}

/// How the sweep went: vectors refused and accepted, and every broken rule.
#[derive(Default)]
pub struct Sweep {
    pub refused: usize,
    pub accepted: usize,
    pub failures: Vec<String>,
}

fn same(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

impl Sweep {
    /// Sets `case` on `fmu` (whose state is `before`) and checks the rule: a
    /// refusal names a changed state and changes no getter's answer; after an
    /// acceptance every getter answers OK with finite values, or not OK with
    /// a message.
    pub fn check(
        &mut self,
        fmu: &impl Exchange,
        setter: Setter,
        before: &[f64],
        case: &Degenerate,
    ) {
        let context = format!("{} set by {setter:?}", case.name);
        let earlier = fmu.readings();
        let (ok, messages) = fmu.set(setter, &case.x);
        let later = fmu.readings();
        if !ok {
            self.refused += 1;
            let names = changed_state_names(before, &case.x);
            if !messages.iter().any(|m| names.iter().any(|n| m.contains(n))) {
                self.failures.push(format!(
                    "{context}: refused without naming a changed state {names:?}: {messages:?}"
                ));
            }
            for (e, l) in earlier.iter().zip(&later) {
                if e.ok != l.ok || !same(&e.values, &l.values) {
                    self.failures.push(format!(
                        "{context}: refused, but {} changed its answer",
                        l.getter
                    ));
                }
            }
            return;
        }
        self.accepted += 1;
        for r in &later {
            match (r.ok, first_non_finite(&r.values)) {
                (true, Some((i, v))) => self.failures.push(format!(
                    "{context}: {} answered OK with element {i} = {v}",
                    r.getter
                )),
                (false, _) if r.messages.is_empty() => self
                    .failures
                    .push(format!("{context}: {} failed without a message", r.getter)),
                _ => {}
            }
        }
    }

    /// Panics with every broken rule; and unless both refusals and
    /// acceptances were seen, as the vectors are built to give both.
    pub fn assert_clean(&self) {
        assert!(
            self.failures.is_empty(),
            "{} broken rules:\n{}",
            self.failures.len(),
            self.failures.join("\n")
        );
        assert!(
            self.refused > 0 && self.accepted > 0,
            "refused {}, accepted {}",
            self.refused,
            self.accepted
        );
    }
}
