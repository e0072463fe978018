//! The layout of the gait inputs and of the state vector, each declared once
//! below: the index constants, the inputs' array order (`GaitInputs::to_array`),
//! their names, units, bounds and validation, how each filter starts, and the
//! names, units and descriptions of the states all follow from the two
//! declarations. A new gait input is one row of `gait_inputs!` (and its field
//! of [`GaitInputs`]); a new block of states is one row of `state_blocks!`;
//! then its physics, and what its rate depends on wherever a `match` on
//! [`state::Block`] asks for it (it fails to compile until then). The FMU's
//! variable table and dependencies are derived from these declarations too
//! (src/fmu/variables.rs, src/fmu/exchange.rs).
use super::params::GaitInputs;

/// Where a filter starts (docs/model.md §3): at 0, so that the body starts
/// straight, or at its input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Start {
    Zero,
    Input,
}

/// What a gait input moves, through its filter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Drives {
    /// The body's shape: its filter's value, rate and acceleration enter the
    /// kinematics.
    Shape,
    /// The phase: its filtered value is the phase's rate (the frequency).
    Phase,
    /// The water: its filtered value is a component of the current.
    Water,
}

/// One scalar gait input, in filter order.
#[derive(Clone, Copy)]
pub struct GaitInput {
    /// Its name wherever it is set or refused (the FMU variable, [`crate::ModelError`]).
    pub name: &'static str,
    pub unit: &'static str,
    /// The range a caller may set (the FMU checks it; `GaitInputs::validate`
    /// checks what the model itself needs).
    pub min: f64,
    pub max: f64,
    pub description: &'static str,
    pub start: Start,
    pub drives: Drives,
    pub get: fn(&GaitInputs) -> f64,
    pub set: fn(&mut GaitInputs, f64),
}

impl GaitInput {
    /// The name without its group (`gait.`, `water.`): its filter's states are
    /// named after it.
    pub fn short_name(&self) -> &'static str {
        self.name
            .split_once('.')
            .map_or(self.name, |(_, short)| short)
    }
}

impl std::fmt::Debug for GaitInput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GaitInput")
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

/// Declares the gait inputs, one row each in filter order: the index constant,
/// the name, unit, [min, max], where the filter starts, what it drives, the
/// description, and the field of [`GaitInputs`] it is.
macro_rules! gait_inputs {
    ($($index:ident: $name:literal, $unit:literal, [$min:literal, $max:literal], $start:ident, $drives:ident, $description:literal, $g:ident => $field:expr;)*) => {
        #[allow(non_camel_case_types, clippy::upper_case_acronyms)]
        enum InputRow {
            $($index,)*
        }

        $(pub const $index: usize = InputRow::$index as usize;)*

        /// The number of gait inputs, and so of filters.
        pub const N_FILTERS: usize = [$($index),*].len();

        /// Every gait input, in filter order.
        pub const GAIT_INPUTS: [GaitInput; N_FILTERS] = [$(GaitInput {
            name: $name,
            unit: $unit,
            min: $min,
            max: $max,
            description: $description,
            start: Start::$start,
            drives: Drives::$drives,
            get: |$g: &GaitInputs| $field,
            set: |$g: &mut GaitInputs, v: f64| $field = v,
        }),*];

        /// The inputs' values in filter order.
        pub(crate) fn values(inputs: &GaitInputs) -> [f64; N_FILTERS] {
            [$({
                let $g = inputs;
                $field
            }),*]
        }
    };
}

// The first index of a group of inputs is named after the group (CURRENT,
// ENVELOPE, CONTROL_CURVATURE), so that the group's k-th is GROUP + k.
gait_inputs! {
    AMPLITUDE: "gait.amplitude", "m", [-0.5, 0.5], Zero, Shape, "A: lateral-deflection amplitude (laws 1 and 3)", g => g.amplitude;
    CURVATURE_AMPLITUDE: "gait.curvature_amplitude", "1/m", [-50.0, 50.0], Zero, Shape, "K0: curvature amplitude (law 2)", g => g.curvature_amplitude;
    ALPHA: "gait.alpha", "1", [-10.0, 10.0], Input, Shape, "alpha: exponential envelope growth towards the tail (laws 1 and 2)", g => g.alpha;
    WAVELENGTH: "gait.wavelength", "m", [0.01, 100.0], Input, Shape, "lambda: wavelength (laws 1 to 3)", g => g.wavelength;
    FREQUENCY: "gait.frequency", "Hz", [-10.0, 10.0], Input, Phase, "f = 1/T (laws 1 to 3; under law 4 it only paces the phase and so the cycle outputs); negative: the wave travels head-wards; 0: the shape freezes", g => g.frequency;
    TURN: "gait.turn_curvature", "1/m", [-20.0, 20.0], Zero, Shape, "K_turn: uniform curvature added to the yaw plane (all laws)", g => g.turn_curvature;
    PITCH_AMPLITUDE: "gait.pitch_amplitude", "m", [-0.5, 0.5], Zero, Shape, "B: vertical deflection amplitude (laws 1 and 3, pitch plane)", g => g.pitch_amplitude;
    PITCH_CURVATURE_AMPLITUDE: "gait.pitch_curvature_amplitude", "1/m", [-50.0, 50.0], Zero, Shape, "K0_p: pitch-plane curvature amplitude (law 2)", g => g.pitch_curvature_amplitude;
    PITCH_PHASE: "gait.pitch_phase", "rad", [-1e3, 1e3], Input, Shape, "phi_p: phase lag of the pitch wave behind the yaw wave (laws 1 to 3)", g => g.pitch_phase;
    DIVE: "gait.dive_curvature", "1/m", [-20.0, 20.0], Zero, Shape, "K_dive: uniform pitch-plane curvature, all laws (under law 4 the pitch plane's only curvature); positive dives", g => g.dive_curvature;
    CURRENT: "water.current_x", "m/s", [-10.0, 10.0], Input, Water, "U_c x: the water's velocity, world frame", g => g.current_x;
    CURRENT_Y: "water.current_y", "m/s", [-10.0, 10.0], Input, Water, "U_c y: the water's velocity, world frame", g => g.current_y;
    CURRENT_Z: "water.current_z", "m/s", [-10.0, 10.0], Input, Water, "U_c z: the water's velocity, world frame (e3 up)", g => g.current_z;
    ENVELOPE: "gait.envelope_c0", "1", [-100.0, 100.0], Input, Shape, "e0 of law 3's envelope E(s) = (e0 + e1 s + e2 s^2) / (e0 + e1 + e2), s = X/L; e0 + e1 + e2 must be > 0 and >= 1e-3 (|e0| + |e1| + |e2|)", g => g.envelope_c0;
    ENVELOPE_C1: "gait.envelope_c1", "1", [-100.0, 100.0], Input, Shape, "e1 of law 3's envelope (see gait.envelope_c0)", g => g.envelope_c1;
    ENVELOPE_C2: "gait.envelope_c2", "1", [-100.0, 100.0], Input, Shape, "e2 of law 3's envelope (see gait.envelope_c0)", g => g.envelope_c2;
    CONTROL_CURVATURE: "gait.curvature[1]", "1/m", [-50.0, 50.0], Zero, Shape, "Law 4: yaw-plane curvature at control point 1 (nose), interpolated along the body by a not-a-knot cubic spline", g => g.curvature[0];
    CONTROL_CURVATURE_2: "gait.curvature[2]", "1/m", [-50.0, 50.0], Zero, Shape, "Law 4: yaw-plane curvature at control point 2 (X = 1 L / 7), interpolated along the body by a not-a-knot cubic spline", g => g.curvature[1];
    CONTROL_CURVATURE_3: "gait.curvature[3]", "1/m", [-50.0, 50.0], Zero, Shape, "Law 4: yaw-plane curvature at control point 3 (X = 2 L / 7), interpolated along the body by a not-a-knot cubic spline", g => g.curvature[2];
    CONTROL_CURVATURE_4: "gait.curvature[4]", "1/m", [-50.0, 50.0], Zero, Shape, "Law 4: yaw-plane curvature at control point 4 (X = 3 L / 7), interpolated along the body by a not-a-knot cubic spline", g => g.curvature[3];
    CONTROL_CURVATURE_5: "gait.curvature[5]", "1/m", [-50.0, 50.0], Zero, Shape, "Law 4: yaw-plane curvature at control point 5 (X = 4 L / 7), interpolated along the body by a not-a-knot cubic spline", g => g.curvature[4];
    CONTROL_CURVATURE_6: "gait.curvature[6]", "1/m", [-50.0, 50.0], Zero, Shape, "Law 4: yaw-plane curvature at control point 6 (X = 5 L / 7), interpolated along the body by a not-a-knot cubic spline", g => g.curvature[5];
    CONTROL_CURVATURE_7: "gait.curvature[7]", "1/m", [-50.0, 50.0], Zero, Shape, "Law 4: yaw-plane curvature at control point 7 (X = 6 L / 7), interpolated along the body by a not-a-knot cubic spline", g => g.curvature[6];
    CONTROL_CURVATURE_8: "gait.curvature[8]", "1/m", [-50.0, 50.0], Zero, Shape, "Law 4: yaw-plane curvature at control point 8 (tail tip), interpolated along the body by a not-a-knot cubic spline", g => g.curvature[7];
}

/// How many filters start at 0.
pub const ZERO_STARTS: usize = {
    let mut n = 0;
    let mut k = 0;
    while k < N_FILTERS {
        if matches!(GAIT_INPUTS[k].start, Start::Zero) {
            n += 1;
        }
        k += 1;
    }
    n
};

/// The filters that start at 0 (docs/model.md §3); every other starts at its input.
pub const START_AT_ZERO: [usize; ZERO_STARTS] = {
    let mut zero = [0; ZERO_STARTS];
    let (mut n, mut k) = (0, 0);
    while k < N_FILTERS {
        if matches!(GAIT_INPUTS[k].start, Start::Zero) {
            zero[n] = k;
            n += 1;
        }
        k += 1;
    }
    zero
};

/// The elements of a block of states.
#[derive(Clone, Copy, Debug)]
pub enum Elements {
    /// One state, named as the block.
    One,
    /// A vector `name[1]`, `name[2]`, ...; each label stands for its element in
    /// the description.
    Components(&'static [&'static str]),
    /// One state per gait input, in filter order, `name.SHORT` with the input's
    /// [`GaitInput::short_name`], which stands for it in the description.
    PerInput,
}

impl Elements {
    /// How many states the block holds.
    pub const fn count(&self) -> usize {
        match self {
            Elements::One => 1,
            Elements::Components(labels) => labels.len(),
            Elements::PerInput => N_FILTERS,
        }
    }
}

/// The unit of a block's states.
#[derive(Clone, Copy, Debug)]
pub enum Unit {
    Of(&'static str),
    /// Each state has the unit of its gait input.
    OfInput,
    Undeclared,
}

/// One block of the state vector.
#[derive(Clone, Copy, Debug)]
pub struct StateBlock {
    pub name: &'static str,
    pub elements: Elements,
    pub unit: Unit,
    /// `{}` stands for the element's label.
    pub description: &'static str,
}

/// One state, as the layout names it.
#[derive(Clone, Debug, PartialEq)]
pub struct StateElement {
    pub name: String,
    pub unit: Option<&'static str>,
    pub description: String,
}

impl StateBlock {
    /// Its states, in order.
    pub fn elements(&self) -> Vec<StateElement> {
        let element = |name: String, label: &str, unit: Option<&'static str>| StateElement {
            name,
            unit,
            description: self.description.replace("{}", label),
        };
        let unit = match self.unit {
            Unit::Of(unit) => Some(unit),
            Unit::OfInput | Unit::Undeclared => None,
        };
        match self.elements {
            Elements::One => vec![element(self.name.to_owned(), "", unit)],
            Elements::Components(labels) => labels
                .iter()
                .enumerate()
                .map(|(i, label)| element(format!("{}[{}]", self.name, i + 1), label, unit))
                .collect(),
            Elements::PerInput => GAIT_INPUTS
                .iter()
                .map(|input| {
                    let short = input.short_name();
                    let unit = match self.unit {
                        Unit::OfInput => Some(input.unit),
                        _ => unit,
                    };
                    element(format!("{}.{short}", self.name), short, unit)
                })
                .collect(),
        }
    }
}

/// Declares the state vector, one block per row in order: the index constant
/// of its first state, then the block.
macro_rules! state_blocks {
    ($($(#[$doc:meta])* $index:ident: $name:literal, $elements:expr, $unit:expr, $description:literal;)*) => {
        /// Layout of the state vector.
        pub mod state {
            use super::{Elements::*, StateBlock, Unit::*, NUMBERED};

            /// The blocks, named as their index constants: a `match` on it
            /// must state something of every block, so a new block is not
            /// forgotten (what its rate depends on, for one).
            #[allow(non_camel_case_types, clippy::upper_case_acronyms)]
            #[derive(Clone, Copy, Debug, PartialEq, Eq)]
            pub enum Block {
                $($index,)*
            }

            /// Every block's name, in order (`BLOCKS[k]` is `ORDER[k]`).
            pub const ORDER: &[Block] = &[$(Block::$index),*];

            /// Every block, in order.
            pub const BLOCKS: &[StateBlock] = &[$(StateBlock {
                name: $name,
                elements: $elements,
                unit: $unit,
                description: $description,
            }),*];

            /// The index of block `k`'s first state.
            const fn offset(k: usize) -> usize {
                let (mut at, mut i) = (0, 0);
                while i < k {
                    at += BLOCKS[i].elements.count();
                    i += 1;
                }
                at
            }

            $(
                $(#[$doc])*
                pub const $index: usize = offset(Block::$index as usize);
            )*

            /// The number of states.
            pub const LEN: usize = offset(BLOCKS.len());

            /// The block that holds state `i`, and `i`'s place within it;
            /// None past the last state.
            pub const fn locate(i: usize) -> Option<(Block, usize)> {
                if i >= LEN {
                    return None;
                }
                let mut k = BLOCKS.len() - 1;
                while offset(k) > i {
                    k -= 1;
                }
                Some((ORDER[k], i - offset(k)))
            }
        }
    };
}

/// The labels of a vector's components, numbered from 1, in descriptions.
const NUMBERED: [&str; 3] = ["1", "2", "3"];

state_blocks! {
    /// r0, world frame, m.
    POSITION: "head.r", Components(&NUMBERED), Of("m"), "r0: nose position, world frame, component {}";
    /// The head's orientation R0 as a quaternion (w, x, y, z), not necessarily of unit norm.
    ORIENTATION: "head.q", Components(&["w", "x", "y", "z"]), Of("1"), "Head orientation quaternion, component {} (not necessarily of unit norm)";
    /// V0 = dr0/dt, world frame, m/s.
    VELOCITY: "head.v", Components(&NUMBERED), Of("m/s"), "V0: nose velocity over ground, world frame, component {}";
    /// w0, world frame, rad/s.
    ANGULAR_VELOCITY: "head.w", Components(&NUMBERED), Of("rad/s"), "w0: head angular velocity, world frame, component {}";
    /// Wave phase phi, rad.
    PHASE: "phase", One, Of("rad"), "phi: wave phase";
    /// Filter values, in filter order (`GaitInputs::to_array`).
    FILTER: "filter", PerInput, OfInput, "Filtered gait input {}";
    /// Filter rates.
    FILTER_RATE: "filter_rate", PerInput, Undeclared, "Rate of the filtered gait input {}";
    /// E_f = integral P_f dt, J.
    ENERGY_FLUID: "energy.fluid", One, Of("J"), "E_f: time integral of P_f";
    /// E_act = integral P_act dt, J.
    ENERGY_ACTUATION: "energy.actuation", One, Of("J"), "E_act: time integral of P_act";
    /// integral U_c dt: how far the water has moved, world frame, m.
    WATER_DISPLACEMENT: "water", Components(&NUMBERED), Of("m"), "Time integral of the current: water displacement, component {}";
}

/// Every state, in the order of the state vector.
pub fn states() -> impl Iterator<Item = StateElement> {
    state::BLOCKS.iter().flat_map(StateBlock::elements)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every number in a serialised value, in order.
    fn numbers(value: &serde_json::Value, out: &mut Vec<f64>) {
        match value {
            serde_json::Value::Number(n) => out.push(n.as_f64().expect("a float")),
            serde_json::Value::Array(items) => items.iter().for_each(|v| numbers(v, out)),
            serde_json::Value::Object(fields) => fields.values().for_each(|v| numbers(v, out)),
            _ => {}
        }
    }

    /// Each declared input is its own field of `GaitInputs`, and every field
    /// is declared: setting input k to k + 1 gives every serialised number a
    /// distinct value 1..=N_FILTERS, in filter order as `to_array`.
    #[test]
    fn the_declaration_covers_every_field_of_the_gait_inputs_once() {
        let mut inputs = GaitInputs::default();
        for (k, input) in GAIT_INPUTS.iter().enumerate() {
            (input.set)(&mut inputs, (k + 1) as f64);
        }
        let mut serialised = Vec::new();
        numbers(&serde_json::to_value(inputs).unwrap(), &mut serialised);
        serialised.sort_by(f64::total_cmp);
        let expected: Vec<f64> = (1..=N_FILTERS).map(|k| k as f64).collect();
        assert_eq!(serialised, expected);
        assert_eq!(inputs.to_array().to_vec(), expected);
        for (k, input) in GAIT_INPUTS.iter().enumerate() {
            assert_eq!((input.get)(&inputs), (k + 1) as f64, "{}", input.name);
        }
    }

    #[test]
    fn the_index_constants_follow_the_declaration() {
        assert_eq!(GAIT_INPUTS[FREQUENCY].name, "gait.frequency");
        assert_eq!(GAIT_INPUTS[CURRENT + 2].name, "water.current_z");
        assert_eq!(
            GAIT_INPUTS[CONTROL_CURVATURE + 7].short_name(),
            "curvature[8]"
        );
        assert_eq!(START_AT_ZERO.len(), ZERO_STARTS);
        assert!(START_AT_ZERO.contains(&AMPLITUDE) && !START_AT_ZERO.contains(&FREQUENCY));
        let names: Vec<String> = states().map(|s| s.name).collect();
        assert_eq!(names.len(), state::LEN);
        assert_eq!(names[state::ORIENTATION + 3], "head.q[4]");
        assert_eq!(names[state::FILTER_RATE + CURRENT], "filter_rate.current_x");
        assert_eq!(names[state::WATER_DISPLACEMENT], "water[1]");
        assert_eq!(state::FILTER_RATE - state::FILTER, N_FILTERS);
    }

    /// Every state lies in one declared block, at its place there, and the
    /// names of the blocks are in declaration order.
    #[test]
    fn each_state_is_located_in_its_block() {
        assert_eq!(state::ORDER.len(), state::BLOCKS.len());
        let mut i = 0;
        for (&block, declared) in state::ORDER.iter().zip(state::BLOCKS) {
            for j in 0..declared.elements.count() {
                assert_eq!(state::locate(i), Some((block, j)), "state {i}");
                i += 1;
            }
        }
        assert_eq!(i, state::LEN);
        assert_eq!(state::locate(state::LEN), None);
        assert_eq!(
            state::locate(state::FILTER_RATE + CURRENT),
            Some((state::Block::FILTER_RATE, CURRENT))
        );
    }

    #[test]
    fn each_input_defaults_within_its_range() {
        let defaults = GaitInputs::default();
        for input in &GAIT_INPUTS {
            let value = (input.get)(&defaults);
            assert!(input.min < input.max, "{}", input.name);
            assert!(
                (input.min..=input.max).contains(&value),
                "{} = {value}",
                input.name
            );
        }
    }
}
