//! Model exchange of the swimmer: the continuous states (the model's state
//! vector, value references 300.., their derivatives 400..), the one event
//! indicator (the phase's distance to the next cycle-sample level) and exact
//! directional derivatives by forward-mode automatic differentiation (one
//! dual-number evaluation of the right-hand side per call).
//!
//! Discrete parts: heading and roll are unwrapped at every accepted step
//! (fmi2CompletedIntegratorStep) and at events; the cycle samples and metrics
//! are taken at the phase events, so the importer's solver locates them.
use crate::model::dynamics::state;
use crate::model::gait::N_FILTERS;
use crate::model::params::GaitInputs;
use crate::model::swimmer::{Tangent, TangentEvaluation};
use crate::model::{Params, Swimmer};

use super::variables::{self, Access, Causality, VarType};

/// The number of continuous states.
pub const STATES: usize = state::LEN;
/// Value reference of continuous state i: FIRST_STATE + i.
pub const FIRST_STATE: u32 = 300;
/// Value reference of the derivative of state i: FIRST_DERIVATIVE + i.
pub const FIRST_DERIVATIVE: u32 = 400;

/// Nominal magnitude of each state, so that a relative tolerance means
/// something for states that pass through zero: 1 m, 0.1 m/s, 1 rad/s, 10 rad
/// of phase (a few cycles), 1 for the quaternion, filters and energies.
pub fn nominal(i: usize) -> f64 {
    match i {
        state::VELOCITY..state::ANGULAR_VELOCITY => 0.1,
        state::PHASE => 10.0,
        _ => 1.0,
    }
}

/// Value reference of the first Real input (`GaitInputs::to_array` order from here).
const FIRST_INPUT: u32 = 100;

/// What the derivative of state `i` depends on, as value references of states
/// (300..) and inputs (100..123), from the structure of the model: positions,
/// the filters and the water displacement are integrals of one state each; the
/// quaternion turns with w0; the phase advances with the filtered frequency;
/// the filters' rates follow their own value, rate and input; the head's
/// accelerations and the powers depend on everything but the position, the
/// energies and the water displacement (the model is invariant under
/// translation and does not feed the integrals back), and on the inputs of the
/// shape only (the shape's acceleration takes the second derivative of its
/// filters, hence their inputs; the frequency and the current enter through
/// their filtered value and rate alone). The union over all gait laws: a law
/// that ignores some filter still declares it.
pub fn derivative_dependencies(i: usize) -> Vec<u32> {
    let st = |r: std::ops::Range<usize>| r.map(|j| FIRST_STATE + j as u32).collect::<Vec<_>>();
    let frequency = 4;
    let current = 10;
    let shape_inputs = || {
        (0..N_FILTERS)
            .filter(|&k| k != frequency && !(current..current + 3).contains(&k))
            .map(|k| FIRST_INPUT + k as u32)
            .collect::<Vec<_>>()
    };
    match i {
        state::POSITION..state::ORIENTATION => {
            st(i - state::POSITION + state::VELOCITY..i - state::POSITION + state::VELOCITY + 1)
        }
        state::ORIENTATION..state::VELOCITY => {
            let mut d = st(state::ORIENTATION..state::VELOCITY);
            d.extend(st(state::ANGULAR_VELOCITY..state::PHASE));
            d
        }
        state::PHASE => st(state::FILTER + frequency..state::FILTER + frequency + 1),
        _ if (state::FILTER..state::FILTER_RATE).contains(&i) => {
            st(i + N_FILTERS..i + N_FILTERS + 1)
        }
        _ if (state::FILTER_RATE..state::ENERGY_FLUID).contains(&i) => {
            let k = i - state::FILTER_RATE;
            vec![
                FIRST_INPUT + k as u32,
                FIRST_STATE + (state::FILTER + k) as u32,
                FIRST_STATE + i as u32,
            ]
        }
        _ if i >= state::WATER_DISPLACEMENT => {
            let k = state::FILTER + current + (i - state::WATER_DISPLACEMENT);
            st(k..k + 1)
        }
        // Accelerations and powers.
        _ => {
            let mut d = shape_inputs();
            d.extend(st(state::ORIENTATION..state::ENERGY_FLUID));
            d
        }
    }
}

/// A known of a directional derivative: a state or an input.
enum Known {
    State(usize),
    /// The input's direction in `GaitInputs::to_array` order, per unit.
    Input([f64; N_FILTERS]),
}

/// An unknown: a derivative, a state-valued output or a power.
#[derive(Clone, Copy)]
enum Unknown {
    Derivative(usize),
    State(usize),
    PowerFluid,
    PowerActuation,
}

fn input_direction(inputs: &GaitInputs, set: fn(&mut GaitInputs, f64)) -> [f64; N_FILTERS] {
    let (mut zero, mut one) = (*inputs, *inputs);
    set(&mut zero, 0.0);
    set(&mut one, 1.0);
    let (a, b) = (zero.to_array(), one.to_array());
    std::array::from_fn(|k| b[k] - a[k])
}

fn known(vr: u32, inputs: &GaitInputs) -> Result<Known, String> {
    if (FIRST_STATE..FIRST_STATE + STATES as u32).contains(&vr) {
        return Ok(Known::State((vr - FIRST_STATE) as usize));
    }
    match variables::find(VarType::Real, vr).map(|v| (v.causality, v.access)) {
        Some((Causality::Input, Access::Input { set, .. })) => {
            Ok(Known::Input(input_direction(inputs, set)))
        }
        _ => Err(format!(
            "value reference {vr} is not a known of a directional derivative (a continuous state or a Real input)"
        )),
    }
}

fn unknown(vr: u32) -> Result<Unknown, String> {
    if (FIRST_DERIVATIVE..FIRST_DERIVATIVE + STATES as u32).contains(&vr) {
        return Ok(Unknown::Derivative((vr - FIRST_DERIVATIVE) as usize));
    }
    if (FIRST_STATE..FIRST_STATE + STATES as u32).contains(&vr) {
        return Ok(Unknown::State((vr - FIRST_STATE) as usize));
    }
    let name = variables::find(VarType::Real, vr).map(|v| v.name);
    match name {
        Some("head.x") => Ok(Unknown::State(state::POSITION)),
        Some("head.y") => Ok(Unknown::State(state::POSITION + 1)),
        Some("head.z") => Ok(Unknown::State(state::POSITION + 2)),
        Some("head.vx") => Ok(Unknown::State(state::VELOCITY)),
        Some("head.vy") => Ok(Unknown::State(state::VELOCITY + 1)),
        Some("head.vz") => Ok(Unknown::State(state::VELOCITY + 2)),
        Some("energy.fluid") => Ok(Unknown::State(state::ENERGY_FLUID)),
        Some("energy.actuation") => Ok(Unknown::State(state::ENERGY_ACTUATION)),
        Some("power.fluid") => Ok(Unknown::PowerFluid),
        Some("power.actuation") => Ok(Unknown::PowerActuation),
        Some(other) => Err(format!(
            "the directional derivative of {other} (value reference {vr}) is not provided: only derivatives, states, head.x/y/z, head.vx/vy/vz, energy.* and power.fluid/actuation"
        )),
        None => Err(format!("unknown Real value reference {vr}")),
    }
}

/// The directional derivative of `unknowns` along `seed` over `knowns` at the
/// swimmer's current state and inputs: one dual evaluation.
pub fn directional_derivative(
    tangent: &mut Option<Tangent>,
    params: &Params,
    swimmer: &Swimmer,
    unknowns: &[u32],
    knowns: &[u32],
    seed: &[f64],
    sensitivity: &mut [f64],
) -> Result<(), String> {
    let inputs = swimmer.inputs();
    let unknowns = unknowns
        .iter()
        .map(|&vr| unknown(vr))
        .collect::<Result<Vec<_>, _>>()?;
    let mut seed_y = [0.0; STATES];
    let mut seed_u = [0.0; N_FILTERS];
    for (&vr, &s) in knowns.iter().zip(seed) {
        if !s.is_finite() {
            return Err(format!(
                "dvKnown = {s} (value reference {vr}) is not finite"
            ));
        }
        match known(vr, inputs)? {
            Known::State(i) => seed_y[i] += s,
            Known::Input(direction) => {
                for (u, d) in seed_u.iter_mut().zip(direction) {
                    *u += s * d;
                }
            }
        }
    }
    let tangent = match tangent {
        Some(t) if t.is_for(params) => t,
        slot => slot.insert(Tangent::new(params)),
    };
    let TangentEvaluation {
        derivative,
        evaluation,
    } = tangent.directional(swimmer.state(), &inputs.to_array(), &seed_y, &seed_u);
    for (out, u) in sensitivity.iter_mut().zip(unknowns) {
        *out = match u {
            Unknown::Derivative(i) => derivative[i],
            Unknown::State(i) => seed_y[i],
            Unknown::PowerFluid => evaluation.power_fluid,
            Unknown::PowerActuation => evaluation.power_actuation,
        };
    }
    Ok(())
}
