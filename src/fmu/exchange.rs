//! Model exchange of the swimmer: the continuous states (the model's state
//! vector, value references 300.., their derivatives 400..), the one event
//! indicator (the phase's distance to the next cycle-sample level), the
//! dependencies of derivatives and outputs on states and inputs (by value
//! reference, for the FMI 2 `<ModelStructure>` and FMI 3 alike) and exact
//! directional derivatives of derivatives, states and every Real output by
//! forward-mode automatic differentiation (one dual-number evaluation of the
//! right-hand side and the outputs per call), served to Model Exchange and to
//! Co-Simulation at the communication point alike.
//!
//! Discrete parts: heading and roll are unwrapped at every accepted step
//! (fmi2CompletedIntegratorStep) and at events; the cycle samples and metrics
//! are taken at the phase events, so the importer's solver locates them.
use crate::model::dynamics::state::{self, Block};
use crate::model::gait::N_FILTERS;
use crate::model::layout::{Drives, GAIT_INPUTS, Start};
use crate::model::outputs::Outputs;
use crate::model::params::GaitInputs;
use crate::model::swimmer::{Tangent, TangentEvaluation, TangentOf};
use crate::model::{Params, Swimmer};

use super::variables::{self, Access, Causality, Role, VarType};

/// The number of continuous states.
pub const STATES: usize = state::LEN;
/// Value reference of continuous state i: FIRST_STATE + i.
pub const FIRST_STATE: u32 = 300;
/// Value reference of the derivative of state i: FIRST_DERIVATIVE + i.
pub const FIRST_DERIVATIVE: u32 = 400;
/// Value reference of gait input k (`GaitInputs::to_array` order): FIRST_INPUT + k.
pub const FIRST_INPUT: u32 = 100;

/// The block of state `i` and `i`'s place in it; the callers pass states only.
fn block_of(i: usize) -> (Block, usize) {
    state::locate(i).unwrap_or_else(|| panic!("state {i} of {STATES}"))
}

/// Nominal magnitude of each state, so that a relative tolerance means
/// something for states that pass through zero: 1 m, 0.1 m/s, 1 rad/s, 10 rad
/// of phase (a few cycles), 1 for the quaternion, filters and energies.
pub fn nominal(i: usize) -> f64 {
    match block_of(i).0 {
        Block::VELOCITY => 0.1,
        Block::PHASE => 10.0,
        Block::POSITION
        | Block::ORIENTATION
        | Block::ANGULAR_VELOCITY
        | Block::FILTER
        | Block::FILTER_RATE
        | Block::ENERGY_FLUID
        | Block::ENERGY_ACTUATION
        | Block::WATER_DISPLACEMENT => 1.0,
    }
}

/// The filters that a gait input declares to drive `what`.
fn filters_driving(what: Drives) -> impl Iterator<Item = usize> {
    (0..N_FILTERS).filter(move |&k| GAIT_INPUTS[k].drives == what)
}

/// The filters of the body's shape: every filter but the frequency (which
/// enters through the phase) and the current (which moves the water, not the
/// body).
fn shape_filters() -> impl Iterator<Item = usize> {
    filters_driving(Drives::Shape)
}

fn states(r: std::ops::Range<usize>) -> impl Iterator<Item = u32> {
    r.map(|j| FIRST_STATE + j as u32)
}

fn state_of(i: usize) -> u32 {
    FIRST_STATE + i as u32
}

fn input_of(k: usize) -> u32 {
    FIRST_INPUT + k as u32
}

/// The shape's value: the shape filters' values and the phase.
fn shape_value() -> impl Iterator<Item = u32> {
    shape_filters()
        .map(|k| state_of(state::FILTER + k))
        .chain([state_of(state::PHASE)])
}

/// Everything that accelerates the body: every state but the position, the
/// energies and the water displacement (the model is invariant under
/// translation and does not feed its integrals back), and the inputs of the
/// shape (the shape's acceleration takes the second derivative of its
/// filters, hence their inputs; the frequency and the current enter through
/// their filtered value and rate alone). The union over all gait laws: a law
/// that ignores some filter still declares it.
fn loads() -> Vec<u32> {
    shape_filters()
        .map(input_of)
        .chain(states(state::ORIENTATION..state::ENERGY_FLUID))
        .collect()
}

/// What the rate of a state takes, by block.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Rate {
    /// The state is the integral of this one state.
    IntegralOf(usize),
    /// The quaternion turns with w0: the quaternion and w0.
    Turning,
    /// The rate of filter k follows its value, its rate and its input k
    /// (through the filters' time constant).
    Filter(usize),
    /// The head's accelerations and the energies' rates (the powers): [`loads`].
    Loads,
}

/// What the rate of state `i` takes, from the structure of the model: the
/// positions, the phase, the filters and the water displacement are integrals
/// of one state each (the velocity, the filter that drives the phase, the
/// filter's rate, the filters that drive the water); the quaternion turns
/// with w0; the filters' rates follow their filters; the rest are loads.
fn rate(i: usize) -> Rate {
    let (block, j) = block_of(i);
    let nth_driving = |what: Drives| {
        let k = filters_driving(what).nth(j);
        state::FILTER + k.unwrap_or_else(|| panic!("a filter drives {what:?} component {j}"))
    };
    match block {
        Block::POSITION => Rate::IntegralOf(state::VELOCITY + j),
        Block::ORIENTATION => Rate::Turning,
        Block::VELOCITY
        | Block::ANGULAR_VELOCITY
        | Block::ENERGY_FLUID
        | Block::ENERGY_ACTUATION => Rate::Loads,
        Block::PHASE => Rate::IntegralOf(nth_driving(Drives::Phase)),
        Block::FILTER => Rate::IntegralOf(state::FILTER_RATE + j),
        Block::FILTER_RATE => Rate::Filter(j),
        Block::WATER_DISPLACEMENT => Rate::IntegralOf(nth_driving(Drives::Water)),
    }
}

/// What the derivative of state `i` depends on, as value references of states
/// (300..) and inputs (100..), by what its rate takes ([`Rate`]).
pub fn derivative_dependencies(i: usize) -> Vec<u32> {
    match rate(i) {
        Rate::IntegralOf(j) => vec![state_of(j)],
        Rate::Turning => states(state::ORIENTATION..state::VELOCITY)
            .chain(states(state::ANGULAR_VELOCITY..state::PHASE))
            .collect(),
        Rate::Filter(k) => vec![
            input_of(k),
            state_of(state::FILTER + k),
            state_of(state::FILTER_RATE + k),
        ],
        Rate::Loads => loads(),
    }
}

/// What an output depends on, declared with its row of the table
/// (`fmu::variables`), from the structure of `outputs_at`
/// (crates/physics/src/swimmer.rs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Depends {
    /// Changes only at events (the cycle count and metrics): no continuous
    /// known (FMI 2.0.4 section 2.2.8: an empty list).
    Events,
    /// One state alone (a component of the nose's position or velocity, an energy).
    State(usize),
    /// The head's attitude: the quaternion.
    Attitude,
    /// The attitude's rate: the quaternion and w0.
    AttitudeRate,
    /// The horizontal velocity in the horizontal nose direction: the
    /// quaternion and V0's horizontal components.
    HorizontalVelocity,
    /// |V0 - U_c|: V0 and the current's filters.
    SpeedThroughWater,
    /// The position of a point of the body, along the state given (a
    /// component of the nose's position): the head's pose and the shape.
    BodyPoint(usize),
    /// The body's velocities over ground: the head's, and the shape's value
    /// and rate (through the filters' rates and the phase's rate, the filtered
    /// frequency).
    KineticEnergy,
    /// The powers and the internal moments take the accelerations ([`loads`]).
    Loads,
}

/// What the output with value reference `vr` depends on (states 300.., inputs
/// 100..), as its row declares ([`Depends`]): None for a value reference that
/// is not an output. Every output but those of [`Depends::Events`] is a
/// function of the state and inputs at the same instant; none depends on the
/// time.
pub fn output_dependencies(vr: u32) -> Option<Vec<u32>> {
    let depends = variables::variables().iter().find_map(|v| match v.access {
        Access::Output { depends, .. } if v.value_reference == vr => Some(depends),
        _ => None,
    })?;
    let orientation = || states(state::ORIENTATION..state::VELOCITY);
    let deps: Vec<u32> = match depends {
        Depends::Events => Vec::new(),
        Depends::State(i) => vec![state_of(i)],
        Depends::Attitude => orientation().collect(),
        Depends::AttitudeRate => orientation()
            .chain(states(state::ANGULAR_VELOCITY..state::PHASE))
            .collect(),
        Depends::HorizontalVelocity => orientation()
            .chain(states(state::VELOCITY..state::VELOCITY + 2))
            .collect(),
        Depends::SpeedThroughWater => states(state::VELOCITY..state::ANGULAR_VELOCITY)
            .chain(filters_driving(Drives::Water).map(|k| state_of(state::FILTER + k)))
            .collect(),
        Depends::BodyPoint(position) => std::iter::once(state_of(position))
            .chain(orientation())
            .chain(shape_value())
            .collect(),
        Depends::KineticEnergy => orientation()
            .chain(states(state::VELOCITY..state::PHASE))
            .chain(shape_value())
            .chain(shape_filters().map(|k| state_of(state::FILTER_RATE + k)))
            .chain(filters_driving(Drives::Phase).map(|k| state_of(state::FILTER + k)))
            .collect(),
        Depends::Loads => loads(),
    };
    Some(deps)
}

/// The parameters whose declared role ([`Role`]) is `wanted`, by value reference.
fn parameters_in(wanted: impl Fn(Role) -> bool) -> Vec<u32> {
    variables::variables()
        .iter()
        .filter(|v| v.role().is_some_and(&wanted))
        .map(|v| v.value_reference)
        .collect()
}

/// The parameters that enter the right-hand side: those of the model (the
/// number of cells and `body.profile` among them) and the filters' time
/// constant; not those that place and launch the body (they enter the
/// initial state only) or steer the integrator (they enter no value at an
/// instant).
fn model_parameters() -> Vec<u32> {
    parameters_in(|role| matches!(role, Role::Model | Role::FilterTimeConstant))
}

/// What the initial value of state `i` depends on (the swimmer's initial
/// state, `initial_state` in crates/physics/src/swimmer.rs), by the
/// parameters' declared roles: the position on its component of the initial
/// position, the orientation on the initial attitude, the velocity on that
/// and the initial speed, each filter that starts at its input on that
/// input; every other state starts at 0.
fn initial_state_dependencies(i: usize) -> Vec<u32> {
    let (block, j) = block_of(i);
    match block {
        Block::POSITION => parameters_in(|role| role == Role::InitialPosition(j)),
        Block::ORIENTATION => parameters_in(|role| role == Role::InitialAttitude),
        Block::VELOCITY => {
            parameters_in(|role| matches!(role, Role::InitialAttitude | Role::InitialSpeed))
        }
        Block::FILTER => match GAIT_INPUTS[j].start {
            Start::Input => vec![input_of(j)],
            Start::Zero => Vec::new(),
        },
        Block::ANGULAR_VELOCITY
        | Block::PHASE
        | Block::FILTER_RATE
        | Block::ENERGY_FLUID
        | Block::ENERGY_ACTUATION
        | Block::WATER_DISPLACEMENT => Vec::new(),
    }
}

/// Dependencies on states and inputs, with each state replaced by what its
/// initial value depends on: the same quantity at initialisation.
fn at_initialisation(deps: Vec<u32>) -> Vec<u32> {
    deps.into_iter()
        .flat_map(|k| match k.checked_sub(FIRST_STATE) {
            Some(i) if (i as usize) < STATES => initial_state_dependencies(i as usize),
            _ => vec![k],
        })
        .collect()
}

/// What the initial unknown with value reference `vr` (a continuous state,
/// its derivative or an output) depends on at initialisation, as value
/// references of inputs and parameters, each once and in order: its
/// dependencies on states and inputs ([`derivative_dependencies`],
/// [`output_dependencies`]) at the initial state, and the parameters of the
/// right-hand side where the value takes the body, the fluid or the filters
/// (the accelerations and powers, the filters' rates, and the outputs that
/// take the shape or the loads). None for any other value reference.
pub fn initial_dependencies(vr: u32) -> Option<Vec<u32>> {
    let index = |first: u32| {
        vr.checked_sub(first)
            .map(|i| i as usize)
            .filter(|&i| i < STATES)
    };
    let mut deps = if let Some(i) = index(FIRST_STATE) {
        initial_state_dependencies(i)
    } else if let Some(i) = index(FIRST_DERIVATIVE) {
        let mut deps = at_initialisation(derivative_dependencies(i));
        match rate(i) {
            Rate::Filter(_) => deps.extend(parameters_in(|role| role == Role::FilterTimeConstant)),
            Rate::Loads => deps.extend(model_parameters()),
            Rate::IntegralOf(_) | Rate::Turning => {}
        }
        deps
    } else {
        let on_states = output_dependencies(vr)?;
        let shape: Vec<u32> = shape_value().chain(shape_filters().map(input_of)).collect();
        let takes_shape = on_states.iter().any(|k| shape.contains(k));
        let mut deps = at_initialisation(on_states);
        if takes_shape {
            deps.extend(model_parameters());
        }
        deps
    };
    deps.sort_unstable();
    deps.dedup();
    Some(deps)
}

/// A known of a directional derivative: a state or an input.
enum Known {
    State(usize),
    /// The input's direction in `GaitInputs::to_array` order, per unit.
    Input([f64; N_FILTERS]),
}

/// An unknown: a derivative, a state or an output.
#[derive(Clone, Copy)]
enum Unknown {
    Derivative(usize),
    State(usize),
    Output(fn(&Outputs) -> f64),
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
    match variables::find(VarType::Real, vr) {
        Some(v) => match v.access {
            Access::Output { get, .. } => Ok(Unknown::Output(get)),
            _ => Err(format!(
                "{} (value reference {vr}) is not an unknown of a directional derivative (a derivative, a continuous state or a Real output)",
                v.name
            )),
        },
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
    let wanted = if unknowns.iter().any(|u| matches!(u, Unknown::Output(_))) {
        TangentOf::DerivativesAndOutputs
    } else {
        TangentOf::Derivatives
    };
    let TangentEvaluation {
        derivative,
        outputs,
        ..
    } = tangent.directional(
        swimmer.state(),
        &inputs.to_array(),
        &seed_y,
        &seed_u,
        wanted,
    );
    for (out, u) in sensitivity.iter_mut().zip(unknowns) {
        *out = match u {
            Unknown::Derivative(i) => derivative[i],
            Unknown::State(i) => seed_y[i],
            Unknown::Output(get) => outputs
                .as_ref()
                .map(get)
                .ok_or("the outputs' tangents were not computed")?,
        };
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The value reference of parameter `name` of the table.
    fn parameter(name: &str) -> u32 {
        variables::variables()
            .iter()
            .find(|v| v.name == name && v.causality == Causality::Parameter)
            .unwrap_or_else(|| panic!("{name} is a parameter of the table"))
            .value_reference
    }

    /// Every initial unknown's value, in table order: states, derivatives, Real outputs.
    fn initial_unknowns(params: &Params, inputs: &GaitInputs) -> Vec<(u32, f64)> {
        let swimmer = Swimmer::new(params.clone(), *inputs).expect("a valid swimmer");
        let mut values = Vec::new();
        for i in 0..STATES {
            values.push((state_of(i), swimmer.state()[i]));
            values.push((FIRST_DERIVATIVE + i as u32, swimmer.derivative()[i]));
        }
        for v in variables::variables() {
            if let Access::Output { get, .. } = v.access {
                values.push((v.value_reference, get(swimmer.outputs())));
            }
        }
        values
    }

    /// A base point with every state and input away from the special values
    /// at which a dependency could vanish by accident: pitched and rolled,
    /// moving, bending in both planes.
    fn three_dimensional_base() -> (Params, GaitInputs) {
        let mut params = Params::default();
        params.initial.pitch = 0.1;
        params.initial.roll = 0.2;
        params.initial.speed = 0.3;
        let mut inputs = GaitInputs::default();
        for v in variables::variables() {
            if let Access::Input { get, set } = v.access {
                let value = get(&inputs);
                let max = v.max.unwrap_or(f64::INFINITY);
                set(&mut inputs, (value + 0.01 * (1.0 + value.abs())).min(max));
            }
        }
        (params, inputs)
    }

    /// A changed value of a known within its declared range.
    fn nudged(v: &variables::Variable, value: f64) -> f64 {
        if v.var_type != VarType::Real {
            let max = v.max.unwrap_or(1.0);
            return if value + 1.0 <= max {
                value + 1.0
            } else {
                value - 1.0
            };
        }
        let up = value + 1e-3 * (1.0 + value.abs());
        if v.max.is_some_and(|m| up > m) {
            value - 1e-3 * (1.0 + value.abs())
        } else {
            up
        }
    }

    /// Perturbing any known (a parameter or an input) changes only initial
    /// unknowns that declare it: no dependency is missing, at the planar
    /// defaults and at a three-dimensional point.
    #[test]
    fn initial_dependencies_cover_every_known_that_moves_an_initial_unknown() {
        let mut checked = 0;
        for (params, inputs) in [
            (Params::default(), GaitInputs::default()),
            three_dimensional_base(),
        ] {
            let base = initial_unknowns(&params, &inputs);
            for v in variables::variables() {
                let (mut p, mut u) = (params.clone(), inputs);
                match v.access {
                    Access::Parameter { get, set, .. } => {
                        let value = nudged(v, get(&p));
                        set(&mut p, value)
                    }
                    Access::Input { get, set } => {
                        let value = nudged(v, get(&u));
                        set(&mut u, value)
                    }
                    _ => continue,
                }
                if Swimmer::new(p.clone(), u).is_err() {
                    continue;
                }
                for ((vr, before), (_, after)) in base.iter().zip(initial_unknowns(&p, &u)) {
                    if before.to_bits() != after.to_bits() && !(before.is_nan() && after.is_nan()) {
                        let deps = initial_dependencies(*vr).expect("an initial unknown");
                        assert!(
                            deps.contains(&v.value_reference),
                            "{} moves initial unknown {vr} ({before} -> {after}), which does not declare it: {deps:?}",
                            v.name
                        );
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 1000, "only {checked} moved unknowns were checked");
    }

    /// Every state's rate is stated by its block: the phase advances with
    /// the filtered frequency, the water moves with the filtered current, the
    /// position with the velocity, and the head's accelerations take the loads.
    #[test]
    fn each_state_rate_follows_its_block() {
        use crate::model::gait::{CURRENT, FREQUENCY};
        let rates: Vec<Rate> = (0..STATES).map(rate).collect();
        assert_eq!(
            rates[state::PHASE],
            Rate::IntegralOf(state::FILTER + FREQUENCY)
        );
        for c in 0..3 {
            assert_eq!(
                rates[state::WATER_DISPLACEMENT + c],
                Rate::IntegralOf(state::FILTER + CURRENT + c)
            );
            assert_eq!(
                rates[state::POSITION + c],
                Rate::IntegralOf(state::VELOCITY + c)
            );
            assert_eq!(rates[state::ANGULAR_VELOCITY + c], Rate::Loads);
        }
        assert_eq!(rates[state::FILTER_RATE + 2], Rate::Filter(2));
        assert_eq!(nominal(state::VELOCITY + 2), 0.1);
        assert_eq!(nominal(state::PHASE), 10.0);
    }

    /// The initial state takes its pose from `initial.*`, the filters that do
    /// not start at zero from their inputs, and nothing else.
    #[test]
    fn initial_states_depend_on_the_pose_and_the_starting_filters_only() {
        assert_eq!(
            initial_dependencies(state_of(state::POSITION + 2)),
            Some(vec![parameter("initial.z")])
        );
        assert_eq!(initial_dependencies(state_of(state::PHASE)), Some(vec![]));
        let frequency = state_of(state::FILTER + crate::model::gait::FREQUENCY);
        assert_eq!(
            initial_dependencies(frequency),
            Some(vec![input_of(crate::model::gait::FREQUENCY)])
        );
        let acceleration = FIRST_DERIVATIVE + state::VELOCITY as u32;
        let deps = initial_dependencies(acceleration).expect("a derivative");
        assert!(deps.contains(&parameter("body.length")));
        assert!(!deps.contains(&parameter("solver.rel_tol")));
        assert_eq!(
            initial_dependencies(7),
            None,
            "a parameter is no initial unknown"
        );
    }
}
