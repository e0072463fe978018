//! The model-exchange view of a swimmer: the importer's solver owns the state
//! vector; the swimmer evaluates its right-hand side, and does at accepted
//! steps and events what its own integrator does after each step (heading and
//! roll unwrapping, cycle samples).
//!
//! Cycle metrics in model exchange: the phase crosses a sample level every
//! 2 pi / [`SAMPLES_PER_CYCLE`] rad; the one event indicator is the distance of
//! the phase to the next level up, so the importer's solver locates each
//! crossing, and the event update records the sample (closing a cycle on
//! every [`SAMPLES_PER_CYCLE`]-th), as the co-simulation integrator does with
//! its dense output.
use num_dual::Dual64;

use super::{Discrete, State, Swimmer, outputs_at, state};
use crate::ModelError;
use crate::attitude::{Attitude, Unwrapped};
use crate::cycle::{Crossing, CycleMetrics, SAMPLES_PER_CYCLE};
use crate::dynamics::{Dynamics, Evaluation};
use crate::gait::N_FILTERS;
use crate::kinematics::Shape;
use crate::math::Real;
use crate::outputs::Outputs;
use crate::params::{GaitInputs, Params};

/// The phase step between two cycle samples, rad.
pub const SAMPLE_LEVEL: f64 = std::f64::consts::TAU / SAMPLES_PER_CYCLE as f64;

/// The phase-level index just at or below `phase` (the last sample passed).
pub fn sample_index(phase: f64) -> i64 {
    libm::floor(phase / SAMPLE_LEVEL) as i64
}

/// The range of the orientation quaternion's norm that a state vector may
/// have. The dynamics take the unit quaternion in its direction (docs/model.md,
/// "Frames and conventions"), so an importer's solver may let the norm drift; a norm
/// near zero has no direction, and one far from 1 means the solver has lost
/// the attitude.
pub const QUATERNION_NORM: std::ops::RangeInclusive<f64> = 0.5..=2.0;

/// Refuses a state vector of the wrong length, with a non-finite element, or
/// whose quaternion has a norm outside [`QUATERNION_NORM`]; the error names
/// the offending element by its index in the state vector.
pub fn check_state(y: &[f64]) -> Result<(), ModelError> {
    if y.len() != state::LEN {
        return Err(ModelError::InvalidInput {
            name: "continuous states (count)",
            value: y.len() as f64,
            reason: "must equal the number of states",
        });
    }
    if let Some(index) = y.iter().position(|v| !v.is_finite()) {
        return Err(ModelError::UnusableState {
            index,
            value: y[index],
            reason: "must be finite",
        });
    }
    let q = &y[state::ORIENTATION..state::ORIENTATION + 4];
    let norm = libm::sqrt(q.iter().map(|c| c * c).sum::<f64>());
    if !QUATERNION_NORM.contains(&norm) {
        let index = state::ORIENTATION
            + (0..4)
                .max_by(|&a, &b| q[a].abs().total_cmp(&q[b].abs()))
                .expect("four components");
        return Err(ModelError::UnusableState {
            index,
            value: y[index],
            reason: "gives the orientation quaternion a norm outside [0.5, 2]: no attitude",
        });
    }
    Ok(())
}

/// The element of `y` that differs from `old` and is the largest in magnitude:
/// the one an importer is told about when the dynamics are not finite at `y`
/// (the first non-finite derivative is often of a state nobody changed).
fn largest_change(old: &State, y: &[f64]) -> Option<usize> {
    (0..state::LEN)
        .filter(|&i| old[i].to_bits() != y[i].to_bits())
        .max_by(|&a, &b| y[a].abs().total_cmp(&y[b].abs()))
}

/// Whether every output is a finite number (what the getters may answer OK with).
fn all_finite(outputs: &Outputs) -> bool {
    let finite = std::cell::Cell::new(true);
    outputs.map(|v| {
        if !v.is_finite() {
            finite.set(false);
        }
    });
    finite.get() && outputs.time.is_finite()
}

/// The outputs' parts that are constant between events: their values do not
/// matter to a tangent (the branch of an unwrapped angle is a constant offset).
fn constant_parts() -> Discrete {
    Discrete {
        time: 0.0,
        unwrapped: Unwrapped {
            heading: 0.0,
            roll: 0.0,
        },
        cycle: CycleMetrics::default(),
        completed: 0,
    }
}

/// Forward-mode derivatives of the right-hand side: the dynamics over dual
/// numbers, kept for the parameters it was built with.
pub struct Tangent {
    params: Params,
    dynamics: Dynamics<Dual64>,
    /// The plain shape, for seeds that leave it unchanged.
    shape: Shape<f64>,
}

/// Whether a seed moves the shape: it depends on the phase, the filters (values and
/// rates) and the inputs only (`Dynamics::integrate_shape`).
fn moves_shape(seed_y: &State, seed_u: &[f64; N_FILTERS]) -> bool {
    let shape_states = &seed_y[state::PHASE..state::FILTER_RATE + N_FILTERS];
    shape_states.iter().chain(seed_u).any(|&s| s != 0.0)
}

/// The tangent of one evaluation: d(dy/dt), d(evaluation) and d(outputs) along a seed.
pub struct TangentEvaluation {
    pub derivative: State,
    pub evaluation: Evaluation<f64>,
    /// The directional derivative of every output (0 for the cycle metrics,
    /// which change only at events); None when they were not asked for.
    pub outputs: Option<Outputs>,
}

/// What a directional derivative is asked for besides the state derivative's
/// tangent: the outputs' tangents cost about a tenth of a dual evaluation, which a
/// Jacobian of the derivatives alone (a linearisation's A and B) need not pay.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TangentOf {
    Derivatives,
    DerivativesAndOutputs,
}

impl Tangent {
    pub fn new(params: &Params) -> Self {
        let dynamics = Dynamics::new(params);
        Tangent {
            params: params.clone(),
            shape: Shape::with_cells(dynamics.geom.cells),
            dynamics,
        }
    }

    /// Whether it was built with `params` (tunables included).
    pub fn is_for(&self, params: &Params) -> bool {
        &self.params == params
    }

    /// One dual evaluation at (y, u) seeded with (dy, du): the exact directional
    /// derivative of the right-hand side, of the loads and powers and of the outputs.
    /// A seed that moves neither the phase, nor a filter, nor an input leaves the
    /// shape as it is: the shape is then computed over f64 and taken as constant.
    pub fn directional(
        &mut self,
        y: &State,
        u: &[f64; N_FILTERS],
        seed_y: &State,
        seed_u: &[f64; N_FILTERS],
        wanted: TangentOf,
    ) -> TangentEvaluation {
        let yd: State<Dual64> = std::array::from_fn(|i| Dual64::new(y[i], seed_y[i]));
        let ud: [Dual64; N_FILTERS] = std::array::from_fn(|i| Dual64::new(u[i], seed_u[i]));
        let mut dyd = [Dual64::cst(0.0); state::LEN];
        let e = if moves_shape(seed_y, seed_u) {
            self.dynamics.evaluate(&yd, &ud, &mut dyd)
        } else {
            self.dynamics.integrate_shape(y, u, &mut self.shape);
            self.dynamics
                .evaluate_on_shape(&yd, &ud, &self.shape, &mut dyd)
        };
        let outputs = (wanted == TangentOf::DerivativesAndOutputs).then(|| {
            // The outputs' bending moments are the sweep's.
            self.dynamics.internal_loads();
            let head = Dynamics::head_state(&yd);
            let kinetic_energy = self.dynamics.kinetic_energy();
            outputs_at(
                &self.dynamics,
                &yd,
                &head,
                &e,
                kinetic_energy,
                &constant_parts(),
            )
            .tangent()
        });
        let v3 = |v: crate::math::Vec3<Dual64>| crate::math::Vec3::new(v.x.eps, v.y.eps, v.z.eps);
        TangentEvaluation {
            outputs,
            derivative: std::array::from_fn(|i| dyd[i].eps),
            evaluation: Evaluation {
                head_acceleration: v3(e.head_acceleration),
                head_angular_acceleration: v3(e.head_angular_acceleration),
                power_fluid: e.power_fluid.eps,
                power_actuation: e.power_actuation.eps,
                power_gravity: e.power_gravity.eps,
                kinetic_energy_rate: e.kinetic_energy_rate.eps,
                tail_force: v3(e.tail_force),
                nose_force: v3(e.nose_force),
            },
        }
    }
}

impl Swimmer {
    /// The time derivative of the state at the current time and state.
    pub fn derivative(&self) -> &State {
        &self.derivative
    }

    /// The latest evaluation's loads and powers (at the current state).
    pub fn evaluation(&self) -> &Evaluation {
        &self.diagnostics.evaluation
    }

    /// Sets the time without changing the state (the model is autonomous).
    pub fn set_time(&mut self, time: f64) -> Result<(), ModelError> {
        if !time.is_finite() {
            return Err(ModelError::InvalidInput {
                name: "time",
                value: time,
                reason: "must be finite",
            });
        }
        self.time = time;
        self.outputs.time = time;
        // A step past the old time says nothing of the state at the new one.
        self.pending = None;
        self.land_exactly = true;
        Ok(())
    }

    /// Sets the state vector (model exchange) and evaluates the right-hand
    /// side there; nothing changes on error.
    pub fn set_state(&mut self, y: &[f64]) -> Result<(), ModelError> {
        let inputs = self.inputs;
        self.set_inputs_and_state(inputs, y)
    }

    /// New inputs and a new state vector at once, with one evaluation of the
    /// right-hand side (an importer that sets both before reading the
    /// derivatives pays for one). A state the dynamics cannot take (see
    /// [`check_state`]), or at which the derivative or an output is not
    /// finite, is refused; nothing changes on error.
    pub fn set_inputs_and_state(
        &mut self,
        inputs: GaitInputs,
        y: &[f64],
    ) -> Result<(), ModelError> {
        inputs.validate()?;
        check_state(y)?;
        let unchanged = y
            .iter()
            .zip(&self.y)
            .all(|(a, b)| a.to_bits() == b.to_bits());
        if unchanged && inputs == self.inputs {
            return Ok(());
        }
        let (old_y, old_inputs) = (self.y, self.inputs);
        let (old_pending, old_landing) = (self.pending.take(), self.land_exactly);
        self.y.copy_from_slice(y);
        self.inputs = inputs;
        self.restart_here();
        let non_finite_derivative = self.derivative.iter().position(|d| !d.is_finite());
        if non_finite_derivative.is_none() && all_finite(&self.outputs) {
            return Ok(());
        }
        self.y = old_y;
        self.inputs = old_inputs;
        self.refresh();
        (self.pending, self.land_exactly) = (old_pending, old_landing);
        let (index, reason) = match (largest_change(&old_y, y), non_finite_derivative) {
            (Some(index), _) => (
                index,
                "the dynamics or the outputs are not finite there (of the elements changed, this is the largest)",
            ),
            (None, Some(first)) => (
                first,
                "the dynamics are not finite there with these inputs (the derivative of this state is not a number)",
            ),
            (None, None) => (
                largest_change(&[0.0; state::LEN], y).unwrap_or(0),
                "the outputs are not finite there with these inputs (this is the state's largest element)",
            ),
        };
        Err(ModelError::UnusableState {
            index,
            value: y[index],
            reason,
        })
    }

    /// After an accepted step of the importer's solver: heading and roll are
    /// unwrapped against the attitude there, as after each internal step in
    /// co-simulation.
    pub fn complete_step(&mut self) {
        self.unwrapped = Attitude::of(&Dynamics::head_state(&self.y)).unwrap(self.unwrapped);
        self.observe(self.diagnostics.evaluation);
    }

    /// The event indicator of the next cycle sample: phase minus the next level up
    /// after `passed` (the index of the last level passed).
    pub fn sample_indicator(&self, passed: i64) -> f64 {
        self.y[state::PHASE] - (passed + 1) as f64 * SAMPLE_LEVEL
    }

    /// At an event where the phase reached level `level`: records the cycle
    /// sample there (closing a cycle at a boundary) and refreshes the outputs.
    pub fn record_sample(&mut self, level: i64) {
        let crossing = Crossing {
            time: self.time,
            state: self.y,
            boundary: level.rem_euclid(SAMPLES_PER_CYCLE) == 0,
        };
        let targets = self.inputs.to_array();
        let tail = self.dynamics.tail_position(&self.y, &targets).to_array();
        let (geom, resistance) = (&self.dynamics.geom, &self.dynamics.resistance);
        self.tracker
            .record(&crossing, tail, |v| resistance.towed_drag(geom, v));
        self.complete_step();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A seed on the head's states only takes the shape over f64; its derivative is
    /// that of the whole dual evaluation to rounding (the dual shape's values differ
    /// from the plain ones by num-dual's division, a times 1/b).
    #[test]
    fn a_seed_that_leaves_the_shape_gives_the_whole_dual_evaluations_derivative() {
        let params = Params::default();
        let inputs = GaitInputs {
            pitch_amplitude: 0.08,
            pitch_phase: 1.0,
            current_x: 0.1,
            ..GaitInputs::default()
        };
        let mut swimmer = Swimmer::new(params.clone(), inputs).unwrap();
        swimmer.advance_to(1.7).unwrap();
        let (y, u) = (*swimmer.state(), inputs.to_array());
        let mut seed = [0.0; state::LEN];
        for (k, i) in (state::POSITION..state::PHASE)
            .chain(state::ENERGY_FLUID..state::LEN)
            .enumerate()
        {
            seed[i] = 0.3 + 0.1 * k as f64;
        }
        assert!(!moves_shape(&seed, &[0.0; N_FILTERS]));
        let lean = Tangent::new(&params).directional(
            &y,
            &u,
            &seed,
            &[0.0; N_FILTERS],
            TangentOf::Derivatives,
        );
        let mut whole = Dynamics::<Dual64>::new(&params);
        let yd: State<Dual64> = std::array::from_fn(|i| Dual64::new(y[i], seed[i]));
        let ud: [Dual64; N_FILTERS] = std::array::from_fn(|i| Dual64::cst(u[i]));
        let mut dyd = [Dual64::cst(0.0); state::LEN];
        let e = whole.evaluate(&yd, &ud, &mut dyd);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-11 * b.abs().max(1e-6);
        for (i, (a, b)) in lean.derivative.iter().zip(&dyd).enumerate() {
            assert!(close(*a, b.eps), "state {i}: {a} vs {}", b.eps);
        }
        assert!(close(
            lean.evaluation.power_actuation,
            e.power_actuation.eps
        ));
        assert!(close(lean.evaluation.power_fluid, e.power_fluid.eps));
        assert!(lean.derivative.iter().any(|d| *d != 0.0));
    }

    #[test]
    fn a_tangent_without_the_outputs_has_the_same_derivative_bit_for_bit() {
        let params = Params::default();
        let inputs = crate::params::GaitInputs {
            pitch_amplitude: 0.05,
            ..Default::default()
        };
        let mut swimmer = Swimmer::new(params.clone(), inputs).unwrap();
        swimmer.advance_to(0.9).unwrap();
        let (y, u) = (*swimmer.state(), inputs.to_array());
        let seed: State = std::array::from_fn(|i| 0.5 + 0.01 * i as f64);
        let seed_u = [0.2; N_FILTERS];
        let mut tangent = Tangent::new(&params);
        let both = tangent.directional(&y, &u, &seed, &seed_u, TangentOf::DerivativesAndOutputs);
        let lean = tangent.directional(&y, &u, &seed, &seed_u, TangentOf::Derivatives);
        assert!(lean.outputs.is_none() && both.outputs.is_some());
        let bits = |s: &State| s.map(f64::to_bits);
        assert_eq!(bits(&lean.derivative), bits(&both.derivative));
        assert!(lean.derivative.iter().any(|d| *d != 0.0));
    }
}
