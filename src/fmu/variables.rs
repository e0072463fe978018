//! The variable table of docs/fmu-interface.md §2. Value references are unique across
//! all types. Accessors read and write the model's plain structs, so the table
//! is the only place that connects an FMI name to a model field. The parameters
//! and outputs are rows here; the inputs, the continuous states and their
//! derivatives are generated from the model's declaration of its layout
//! (`crate::model::layout`), with value references from their order there.
use sha2::{Digest, Sha256};
use std::sync::OnceLock;

use serde::{Deserialize, Serialize};

use crate::model::dynamics::state;
use crate::model::layout::{self, GAIT_INPUTS, GaitInput, StateElement};
use crate::model::outputs::{BENDING_STATIONS, Outputs};
use crate::model::params::{GaitInputs, GaitLaw, Params};

use super::exchange::Depends;
// The rows below read "On::Loads": the output depends on the loads.
use super::exchange::Depends as On;
use super::exchange::{FIRST_DERIVATIVE, FIRST_INPUT, FIRST_STATE};

pub const MODEL_IDENTIFIER: &str = "EelSwimmer";
pub const MODEL_NAME: &str = "EelSwimmer";
/// One-line description of the model (the crate description in Cargo.toml).
pub const MODEL_DESCRIPTION: &str = env!("CARGO_PKG_DESCRIPTION");
/// DefaultExperiment: start, stop and step size, s.
pub const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 20.0, 0.01);

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    /// Values are text, read and written apart from the numbers (Access::Text).
    String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    /// The continuous states and their derivatives (model exchange).
    Local,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variability {
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// The String parameters' values (held by the FMU apart from the model's
/// numbers, and saved with its FMU state); every default is the start value.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Texts {
    /// `body.profile`: "" (the parametric body), a shipped profile's name or a CSV path.
    pub body_profile: String,
}

/// What a parameter enters, which is what the initial unknowns depend on it
/// for (`fmu::exchange`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Role {
    /// The right-hand side: the body, the fluid, the hydrodynamics, the gait
    /// law, the number of cells.
    Model,
    /// The right-hand side, and alone among the parameters the filters'
    /// rates: the filters' time constant.
    FilterTimeConstant,
    /// The integrator alone (tolerances, largest step, communication points): no
    /// value at an instant.
    Integrator,
    /// The initial state alone: component k (from 0) of the nose's position.
    InitialPosition(usize),
    /// The initial state alone: the head's attitude (its orientation, and so
    /// the direction of the initial velocity).
    InitialAttitude,
    /// The initial state alone: the speed along the nose direction.
    InitialSpeed,
}

/// How a variable is read and written. Parameters and inputs carry a setter;
/// values are passed as f64 whatever the FMI type (integers and booleans are
/// exact in f64), except Strings, which pass as text.
#[derive(Clone, Copy)]
pub enum Access {
    Parameter {
        get: fn(&Params) -> f64,
        set: fn(&mut Params, f64),
        role: Role,
    },
    Input {
        get: fn(&GaitInputs) -> f64,
        set: fn(&mut GaitInputs, f64),
    },
    Output {
        get: fn(&Outputs) -> f64,
        /// What it depends on, from the structure of the model (`fmu::exchange`).
        depends: Depends,
    },
    /// A String parameter.
    Text {
        get: fn(&Texts) -> &str,
        set: fn(&mut Texts, String),
        role: Role,
    },
    /// Model exchange: continuous state `index` of the state vector.
    State { index: usize },
    /// Model exchange: the time derivative of continuous state `index`.
    Derivative { index: usize },
}

/// One row of the table.
#[derive(Clone, Copy)]
pub struct Variable {
    pub name: &'static str,
    pub value_reference: u32,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// Start value (parameters and inputs); outputs have none (initial = calculated).
    pub start: Option<f64>,
    pub unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: &'static str,
    pub access: Access,
}

impl std::fmt::Debug for Variable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Variable")
            .field("name", &self.name)
            .field("value_reference", &self.value_reference)
            .field("var_type", &self.var_type)
            .finish_non_exhaustive()
    }
}

impl Variable {
    /// What a parameter enters; None for every other row.
    pub fn role(&self) -> Option<Role> {
        match self.access {
            Access::Parameter { role, .. } | Access::Text { role, .. } => Some(role),
            Access::Input { .. }
            | Access::Output { .. }
            | Access::State { .. }
            | Access::Derivative { .. } => None,
        }
    }

    /// Whether `value` lies within the declared min/max (and is finite).
    pub fn in_range(&self, value: f64) -> bool {
        value.is_finite()
            && self.min.is_none_or(|m| value >= m)
            && self.max.is_none_or(|m| value <= m)
    }
}

/// A unit with its SI base-unit exponents (kg, m, s, A, K, mol, cd, rad).
#[derive(Clone, Copy, Debug)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
}

pub const UNITS: &[Unit] = &[
    Unit {
        name: "m/s2",
        kg: 0,
        m: 1,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "1",
        kg: 0,
        m: 0,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "m",
        kg: 0,
        m: 1,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "s",
        kg: 0,
        m: 0,
        s: 1,
        rad: 0,
    },
    Unit {
        name: "1/m",
        kg: 0,
        m: -1,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "Hz",
        kg: 0,
        m: 0,
        s: -1,
        rad: 0,
    },
    Unit {
        name: "rad",
        kg: 0,
        m: 0,
        s: 0,
        rad: 1,
    },
    Unit {
        name: "rad/s",
        kg: 0,
        m: 0,
        s: -1,
        rad: 1,
    },
    Unit {
        name: "m/s",
        kg: 0,
        m: 1,
        s: -1,
        rad: 0,
    },
    Unit {
        name: "kg/m3",
        kg: 1,
        m: -3,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "m2/s",
        kg: 0,
        m: 2,
        s: -1,
        rad: 0,
    },
    Unit {
        name: "W",
        kg: 1,
        m: 2,
        s: -3,
        rad: 0,
    },
    Unit {
        name: "J",
        kg: 1,
        m: 2,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "N.m",
        kg: 1,
        m: 2,
        s: -2,
        rad: 0,
    },
];

/// Log categories declared in the modelDescription and honoured by the logger.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logStatusWarning",
        "Warnings: the run has left the envelope where results are trustworthy",
    ),
    (
        "logStatusDiscard",
        "Steps the integrator could not complete (fmi2Discard)",
    ),
    (
        "logStatusError",
        "Errors: illegal calls, bad values, failed steps",
    ),
    ("logStatusFatal", "Fatal errors: caught panics"),
    ("logEvents", "Gait cycles completed"),
    ("logCalls", "Every FMI function call"),
];

macro_rules! param {
    ($name:literal, $vr:literal, $role:expr, $ty:ident, $var:ident, $unit:expr, $min:expr, $max:expr, $desc:literal, $p:ident => $field:expr) => {
        Variable {
            name: $name,
            value_reference: $vr,
            var_type: VarType::$ty,
            causality: Causality::Parameter,
            variability: Variability::$var,
            start: None,
            unit: $unit,
            min: $min,
            max: $max,
            description: $desc,
            access: Access::Parameter {
                get: |$p: &Params| $field as f64,
                set: |$p: &mut Params, v: f64| $field = v as _,
                role: $role,
            },
        }
    };
}

/// A Boolean parameter row, fixed: 1 for true, 0 for false through the f64 of the access.
macro_rules! switch {
    ($name:literal, $vr:literal, $role:expr, $desc:literal, $p:ident => $field:expr) => {
        Variable {
            name: $name,
            value_reference: $vr,
            var_type: VarType::Boolean,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            start: None,
            unit: None,
            min: None,
            max: None,
            description: $desc,
            access: Access::Parameter {
                get: |$p: &Params| f64::from(u8::from($field)),
                set: |$p: &mut Params, v: f64| $field = v != 0.0,
                role: $role,
            },
        }
    };
}

macro_rules! output {
    ($name:literal, $vr:literal, $ty:ident, $var:ident, $unit:expr, $desc:literal, $depends:expr, $o:ident => $field:expr) => {
        Variable {
            name: $name,
            value_reference: $vr,
            var_type: VarType::$ty,
            causality: Causality::Output,
            variability: Variability::$var,
            start: None,
            unit: $unit,
            min: None,
            max: None,
            description: $desc,
            access: Access::Output {
                get: |$o: &Outputs| $field as f64,
                depends: $depends,
            },
        }
    };
}

const POS: Option<f64> = Some(1e-9);
const LEN_MAX: Option<f64> = Some(1e3);

fn law_code(p: &Params) -> f64 {
    p.gait.law.code() as f64
}

fn set_law(p: &mut Params, v: f64) {
    // Range-checked by the caller against min/max (the laws' codes) before this runs, so the
    // fallback (keeping the law) is never taken.
    p.gait.law = GaitLaw::from_code(v as i32).unwrap_or(p.gait.law);
}

/// The parameters' rows, in table order.
static PARAMETERS: &[Variable] = &[
    param!("body.length", 1, Role::Model, Real, Fixed, Some("m"), POS, LEN_MAX, "L: body length", p => p.body.length),
    param!("body.head_length", 2, Role::Model, Real, Fixed, Some("m"), POS, LEN_MAX, "l_h: length of the half-ellipsoid head (< L)", p => p.body.head_length),
    param!("body.head_half_width", 3, Role::Model, Real, Fixed, Some("m"), POS, LEN_MAX, "a_h: in-plane half-width at the end of the head", p => p.body.head_half_width),
    param!("body.head_half_height", 4, Role::Model, Real, Fixed, Some("m"), POS, LEN_MAX, "b_h: vertical half-height at the end of the head", p => p.body.head_half_height),
    param!("body.tail_half_width", 5, Role::Model, Real, Fixed, Some("m"), POS, LEN_MAX, "a_t: in-plane half-width at the tail tip", p => p.body.tail_half_width),
    param!("body.tail_half_height", 6, Role::Model, Real, Fixed, Some("m"), POS, LEN_MAX, "b_t: vertical half-height at the tail tip", p => p.body.tail_half_height),
    param!("body.density", 7, Role::Model, Real, Fixed, Some("kg/m3"), Some(1.0), Some(1e5), "rho_b: body density", p => p.body.density),
    param!("fluid.density", 8, Role::Model, Real, Fixed, Some("kg/m3"), Some(1.0), Some(1e5), "rho: fluid density", p => p.fluid.density),
    param!("fluid.kinematic_viscosity", 9, Role::Model, Real, Fixed, Some("m2/s"), Some(1e-9), Some(1.0), "nu: kinematic viscosity", p => p.fluid.kinematic_viscosity),
    param!("hydro.cd2", 10, Role::Model, Real, Tunable, Some("1"), Some(0.0), Some(100.0), "C_d2: transverse drag coefficient", p => p.hydro.cd2),
    param!("hydro.cp", 11, Role::Model, Real, Tunable, Some("1"), Some(0.0), Some(100.0), "C_p: nose pressure-drag coefficient", p => p.hydro.cp),
    param!("hydro.k_axial", 12, Role::Model, Real, Fixed, Some("1"), Some(0.0), Some(10.0), "k: axial added-mass coefficient of the head", p => p.hydro.k_axial),
    param!("hydro.re_transition", 13, Role::Model, Real, Fixed, Some("1"), Some(1.0), Some(1e12), "Re_tr: laminar/turbulent transition Reynolds number", p => p.hydro.re_transition),
    param!("hydro.cf_laminar", 14, Role::Model, Real, Fixed, Some("1"), Some(0.0), Some(100.0), "Laminar friction law coefficient (Blasius 0.664); 0 switches it off", p => p.hydro.cf_laminar),
    param!("hydro.cf_turbulent", 15, Role::Model, Real, Fixed, Some("1"), Some(0.0), Some(100.0), "Turbulent friction law coefficient (0.0592); 0 switches it off", p => p.hydro.cf_turbulent),
    param!("gait.time_constant", 16, Role::FilterTimeConstant, Real, Tunable, Some("s"), Some(1e-3), Some(100.0), "tau: time constant of the input filters", p => p.gait.time_constant),
    param!("solver.rel_tol", 17, Role::Integrator, Real, Fixed, Some("1"), Some(1e-14), Some(0.1), "Relative tolerance of the integrator", p => p.solver.rel_tol),
    param!("solver.abs_tol", 18, Role::Integrator, Real, Fixed, Some("1"), Some(1e-16), Some(0.1), "Absolute tolerance of the integrator", p => p.solver.abs_tol),
    param!("solver.max_step", 19, Role::Integrator, Real, Fixed, Some("s"), Some(1e-6), Some(10.0), "Largest internal step", p => p.solver.max_step),
    param!("initial.x", 20, Role::InitialPosition(0), Real, Fixed, Some("m"), Some(-1e6), Some(1e6), "Initial nose position x", p => p.initial.x),
    param!("initial.y", 21, Role::InitialPosition(1), Real, Fixed, Some("m"), Some(-1e6), Some(1e6), "Initial nose position y", p => p.initial.y),
    param!("initial.heading", 22, Role::InitialAttitude, Real, Fixed, Some("rad"), Some(-1e3), Some(1e3), "Initial direction the nose points", p => p.initial.heading),
    param!("initial.speed", 23, Role::InitialSpeed, Real, Fixed, Some("m/s"), Some(-100.0), Some(100.0), "Initial speed along the nose direction, over ground, body straight", p => p.initial.speed),
    Variable {
        name: "gait.law",
        value_reference: 24,
        var_type: VarType::Integer,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        start: None,
        unit: None,
        min: Some(GaitLaw::FIRST_CODE as f64),
        max: Some(GaitLaw::LAST_CODE as f64),
        description: GaitLaw::DESCRIPTION,
        access: Access::Parameter {
            get: law_code,
            set: set_law,
            role: Role::Model,
        },
    },
    param!("solver.cells", 25, Role::Model, Integer, Fixed, None, Some(8.0), Some(4000.0), "N: number of cells along the body", p => p.solver.cells),
    switch!("hydro.tail_force", 26, Role::Model, "Lighthill tail force F_rT on/off", p => p.hydro.tail_force),
    param!("fluid.gravity", 27, Role::Model, Real, Fixed, Some("m/s2"), Some(0.0), Some(100.0), "g: gravity is -g e3 (e3 up)", p => p.fluid.gravity),
    param!("body.ballast_offset", 28, Role::Model, Real, Fixed, Some("m"), Some(-1.0), Some(1.0), "delta: the sections' mass centres lie this far below the backbone (ballast; smaller than the half-height)", p => p.body.ballast_offset),
    param!("initial.z", 29, Role::InitialPosition(2), Real, Fixed, Some("m"), Some(-1e6), Some(1e6), "Initial nose height z (e3 up)", p => p.initial.z),
    param!("initial.pitch", 30, Role::InitialAttitude, Real, Fixed, Some("rad"), Some(-std::f64::consts::FRAC_PI_2), Some(std::f64::consts::FRAC_PI_2), "Initial pitch of the nose direction, nose up positive", p => p.initial.pitch),
    param!("initial.roll", 31, Role::InitialAttitude, Real, Fixed, Some("rad"), Some(-1e3), Some(1e3), "Initial roll about the nose direction, right side down positive", p => p.initial.roll),
    Variable {
        name: "body.profile",
        value_reference: 41,
        var_type: VarType::String,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        start: None,
        unit: None,
        min: None,
        max: None,
        description: "Tabulated body: empty for the parametric body (body.head_length to body.tail_half_height); else a shipped profile's name (anguilliform, paper_default: resources/profiles/NAME.csv) or the path of a CSV file with the header s,half_width,half_height (s = X/L from 0 to 1, half-axes as fractions of body.length, linearly interpolated), which replaces the six parametric shape parameters",
        access: Access::Text {
            get: |t: &Texts| t.body_profile.as_str(),
            set: |t: &mut Texts, v: String| t.body_profile = v,
            role: Role::Model,
        },
    },
    switch!("solver.step_past_communication_points", 32, Role::Integrator, "Between changes of inputs, the integrator's steps go past the communication points, whose states are interpolated: 10 ms steps cost about one long step, and the results do not depend on the communication step; false: every step ends on a communication point", p => p.solver.step_past_communication_points),
    param!("hydro.cf_scale", 40, Role::Model, Real, Fixed, Some("1"), Some(0.0), Some(100.0), "Multiplier of the friction law C_f (both regimes), fitted by eel calibrate", p => p.hydro.cf_scale),
];

/// The outputs' rows but the station groups' ([`STATION_GROUPS`]), in value-reference order.
static OUTPUTS: &[Variable] = &[
    output!("head.x", 200, Real, Continuous, Some("m"), "Nose position x", On::State(state::POSITION), o => o.head_x),
    output!("head.y", 201, Real, Continuous, Some("m"), "Nose position y", On::State(state::POSITION + 1), o => o.head_y),
    output!("head.heading", 202, Real, Continuous, Some("rad"), "Yaw of the nose direction, unwrapped", On::Attitude, o => o.heading),
    output!("head.vx", 203, Real, Continuous, Some("m/s"), "Nose velocity x over ground, world frame", On::State(state::VELOCITY), o => o.head_vx),
    output!("head.vy", 204, Real, Continuous, Some("m/s"), "Nose velocity y over ground, world frame", On::State(state::VELOCITY + 1), o => o.head_vy),
    output!("head.forward_speed", 205, Real, Continuous, Some("m/s"), "Horizontal nose velocity over ground along the horizontal nose direction", On::HorizontalVelocity, o => o.forward_speed),
    output!("head.lateral_speed", 206, Real, Continuous, Some("m/s"), "Horizontal nose velocity over ground across the horizontal nose direction, positive to the nose's left", On::HorizontalVelocity, o => o.lateral_speed),
    output!("head.yaw_rate", 207, Real, Continuous, Some("rad/s"), "Time derivative of head.heading", On::AttitudeRate, o => o.yaw_rate),
    output!("tail.x", 208, Real, Continuous, Some("m"), "Tail tip position x", On::BodyPoint(state::POSITION), o => o.tail_x),
    output!("tail.y", 209, Real, Continuous, Some("m"), "Tail tip position y", On::BodyPoint(state::POSITION + 1), o => o.tail_y),
    output!("com.x", 210, Real, Continuous, Some("m"), "Centre of mass x", On::BodyPoint(state::POSITION), o => o.com_x),
    output!("com.y", 211, Real, Continuous, Some("m"), "Centre of mass y", On::BodyPoint(state::POSITION + 1), o => o.com_y),
    output!("power.fluid", 212, Real, Continuous, Some("W"), "P_f: power transferred to the fluid", On::Loads, o => o.power_fluid),
    output!("power.actuation", 213, Real, Continuous, Some("W"), "P_act: power delivered by the actuators", On::Loads, o => o.power_actuation),
    output!("energy.fluid", 214, Real, Continuous, Some("J"), "Time integral of P_f since initialisation", On::State(state::ENERGY_FLUID), o => o.energy_fluid),
    output!("energy.actuation", 215, Real, Continuous, Some("J"), "Time integral of P_act since initialisation", On::State(state::ENERGY_ACTUATION), o => o.energy_actuation),
    output!("cycle.count", 216, Integer, Discrete, None, "Completed gait cycles", On::Events, o => o.cycle_count),
    output!("cycle.mean_speed", 217, Real, Discrete, Some("m/s"), "Mean speed through the water over the last completed cycle (0 before)", On::Events, o => o.cycle_mean_speed),
    output!("cycle.mean_power", 218, Real, Discrete, Some("W"), "Mean fluid power over the last completed cycle (0 before)", On::Events, o => o.cycle_mean_power),
    output!("cycle.efficiency", 219, Real, Discrete, Some("1"), "eta_f over the last completed cycle (0 before)", On::Events, o => o.cycle_efficiency),
    output!("cycle.strouhal", 220, Real, Discrete, Some("1"), "Strouhal number over the last completed cycle (0 before)", On::Events, o => o.cycle_strouhal),
    output!("head.z", 230, Real, Continuous, Some("m"), "Nose height z (e3 up)", On::State(state::POSITION + 2), o => o.head_z),
    output!("head.vz", 231, Real, Continuous, Some("m/s"), "Nose velocity z over ground, world frame", On::State(state::VELOCITY + 2), o => o.head_vz),
    output!("head.pitch", 232, Real, Continuous, Some("rad"), "Pitch of the nose direction, asin(n.e3), nose up positive", On::Attitude, o => o.pitch),
    output!("head.roll", 233, Real, Continuous, Some("rad"), "Roll about the nose direction, right side down positive, unwrapped", On::Attitude, o => o.roll),
    output!("head.pitch_rate", 234, Real, Continuous, Some("rad/s"), "Time derivative of head.pitch", On::AttitudeRate, o => o.pitch_rate),
    output!("head.roll_rate", 235, Real, Continuous, Some("rad/s"), "Time derivative of head.roll", On::AttitudeRate, o => o.roll_rate),
    output!("tail.z", 236, Real, Continuous, Some("m"), "Tail tip position z", On::BodyPoint(state::POSITION + 2), o => o.tail_z),
    output!("com.z", 237, Real, Continuous, Some("m"), "Centre of mass z", On::BodyPoint(state::POSITION + 2), o => o.com_z),
    output!("energy.kinetic", 238, Real, Continuous, Some("J"), "KE: kinetic energy of the body, over ground", On::KineticEnergy, o => o.kinetic_energy),
    output!("head.speed_through_water", 239, Real, Continuous, Some("m/s"), "|V0 - U_c|: the nose's speed through the water", On::SpeedThroughWater, o => o.speed_through_water),
    output!("cycle.mean_ground_speed", 240, Real, Discrete, Some("m/s"), "Mean speed over ground over the last completed cycle (0 before)", On::Events, o => o.cycle_mean_ground_speed),
];

/// Readers of an array of internal moments, one per bending station: the
/// array's type makes the list follow `BENDING_STATIONS`.
macro_rules! per_station {
    ($field:ident) => {{
        fn at<const K: usize>(o: &Outputs) -> f64 {
            o.$field[K]
        }
        [
            at::<0>, at::<1>, at::<2>, at::<3>, at::<4>, at::<5>, at::<6>, at::<7>, at::<8>,
        ]
    }};
}

/// A group of outputs, one per bending station (`name[1]`, `name[2]`, ...,
/// value references `first`, `first + 1`, ...): the internal moments along the body.
pub struct StationGroup {
    pub name: &'static str,
    pub first: u32,
    /// `{}` stands for the station, `X = 0.1 L` (or all the stations, in the
    /// group's description).
    pub description: &'static str,
    /// The group as a whole, with `{}` as in `description`.
    pub group_description: &'static str,
    pub get: [fn(&Outputs) -> f64; BENDING_STATIONS],
}

/// The internal moments at the bending stations.
pub static STATION_GROUPS: [StationGroup; 3] = [
    StationGroup {
        name: "torque.bending",
        first: 221,
        description: "Bending moment C at {}",
        group_description: "Bending moments C at {}",
        get: per_station!(bending),
    },
    StationGroup {
        name: "torque.pitch_bending",
        first: 241,
        description: "Bending moment in the vertical plane C.t2 at {}",
        group_description: "Bending moments in the vertical plane C.t2 at {}",
        get: per_station!(pitch_bending),
    },
    StationGroup {
        name: "torque.torsion",
        first: 250,
        description: "Torsional moment C.t1 at {}",
        group_description: "Torsional moments C.t1 at {}",
        get: per_station!(torsion),
    },
];

/// Station k (from 0) as a fraction of the body length: the stations split
/// the body into `BENDING_STATIONS + 1` equal parts.
fn station_fraction(k: usize) -> f64 {
    (k + 1) as f64 / (BENDING_STATIONS + 1) as f64
}

impl StationGroup {
    /// The value references of its rows, station by station.
    pub fn value_references(&self) -> impl Iterator<Item = u32> + '_ {
        (0..BENDING_STATIONS).map(|k| self.first + k as u32)
    }

    /// Its description as a whole: every station, `X = 0.1 L, 0.2 L, ..., 0.9 L`.
    pub fn whole_description(&self) -> String {
        let x = |k: usize| format!("{} L", station_fraction(k));
        let all = format!("X = {}, {}, ..., {}", x(0), x(1), x(BENDING_STATIONS - 1));
        self.group_description.replace("{}", &all)
    }

    /// Its rows, station by station.
    fn rows(&self) -> impl Iterator<Item = Variable> + '_ {
        self.value_references()
            .zip(self.get)
            .enumerate()
            .map(|(k, (value_reference, get))| Variable {
                name: kept(format!("{}[{}]", self.name, k + 1)),
                value_reference,
                var_type: VarType::Real,
                causality: Causality::Output,
                variability: Variability::Continuous,
                start: None,
                unit: Some("N.m"),
                min: None,
                max: None,
                description: kept(
                    self.description
                        .replace("{}", &format!("X = {} L", station_fraction(k))),
                ),
                access: Access::Output {
                    get,
                    depends: On::Loads,
                },
            })
    }
}

/// The outputs: the rows above and the station groups', in value-reference order.
fn outputs() -> Vec<Variable> {
    let mut rows: Vec<Variable> = OUTPUTS
        .iter()
        .copied()
        .chain(STATION_GROUPS.iter().flat_map(StationGroup::rows))
        .collect();
    rows.sort_by_key(|v| v.value_reference);
    rows
}

/// The row of gait input `k` (filter order): value reference FIRST_INPUT + k.
fn input_row(k: usize, input: &GaitInput) -> Variable {
    Variable {
        name: input.name,
        value_reference: FIRST_INPUT + k as u32,
        var_type: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        start: None,
        unit: Some(input.unit),
        min: Some(input.min),
        max: Some(input.max),
        description: input.description,
        access: Access::Input {
            get: input.get,
            set: input.set,
        },
    }
}

/// Text built once for the table, which lives as long as the process.
fn kept(text: String) -> &'static str {
    Box::leak(text.into_boxed_str())
}

/// The row of continuous state `index`: value reference FIRST_STATE + index.
fn state_row(index: usize, state: &StateElement) -> Variable {
    Variable {
        name: kept(format!("state.{}", state.name)),
        value_reference: FIRST_STATE + index as u32,
        var_type: VarType::Real,
        causality: Causality::Local,
        variability: Variability::Continuous,
        start: None,
        unit: state.unit,
        min: None,
        max: None,
        description: kept(state.description.clone()),
        access: Access::State { index },
    }
}

/// The row of the derivative of state `index`: value reference FIRST_DERIVATIVE + index.
fn derivative_row(index: usize, state: &StateElement) -> Variable {
    Variable {
        name: kept(format!("der(state.{})", state.name)),
        value_reference: FIRST_DERIVATIVE + index as u32,
        var_type: VarType::Real,
        causality: Causality::Local,
        variability: Variability::Continuous,
        start: None,
        unit: None,
        min: None,
        max: None,
        description: kept(format!("Time derivative of state.{}", state.name)),
        access: Access::Derivative { index },
    }
}

/// The whole table: parameters, inputs, outputs, states, derivatives.
fn table() -> Vec<Variable> {
    let states: Vec<StateElement> = layout::states().collect();
    let inputs = GAIT_INPUTS.iter().enumerate().map(|(k, u)| input_row(k, u));
    let state_rows = states.iter().enumerate().map(|(i, y)| state_row(i, y));
    let derivative_rows = states.iter().enumerate().map(|(i, y)| derivative_row(i, y));
    PARAMETERS
        .iter()
        .copied()
        .chain(inputs)
        .chain(outputs())
        .chain(state_rows)
        .chain(derivative_rows)
        .collect()
}

/// Every variable, in table order.
pub fn variables() -> &'static [Variable] {
    static TABLE: OnceLock<Vec<Variable>> = OnceLock::new();
    TABLE.get_or_init(table)
}

/// The start value of a variable: the model's default parameters and inputs.
pub fn start_value(v: &Variable) -> Option<f64> {
    match v.access {
        Access::Parameter { get, .. } => Some(get(&Params::default())),
        Access::Input { get, .. } => Some(get(&GaitInputs::default())),
        Access::Output { .. }
        | Access::Text { .. }
        | Access::State { .. }
        | Access::Derivative { .. } => v.start,
    }
}

/// The start value of a String variable (None for every other type).
pub fn start_text(v: &Variable) -> Option<String> {
    match v.access {
        Access::Text { get, .. } => Some(get(&Texts::default()).to_owned()),
        _ => None,
    }
}

/// The row of a value reference of a given type.
pub fn find(var_type: VarType, value_reference: u32) -> Option<&'static Variable> {
    variables()
        .iter()
        .find(|v| v.var_type == var_type && v.value_reference == value_reference)
}

/// A GUID derived from the content of the table (change the interface, the GUID changes).
pub fn guid() -> &'static str {
    static GUID: OnceLock<String> = OnceLock::new();
    GUID.get_or_init(|| guid_of(variables()))
}

/// The GUID of any variable table (the published one is `guid_of(variables())`);
/// lets tools prove that changing a row changes the GUID.
pub fn guid_of(table: &[Variable]) -> String {
    let mut hash = Sha256::new();
    hash.update(MODEL_IDENTIFIER.as_bytes());
    for v in table {
        let row = format!(
            "{}|{}|{:?}|{:?}|{:?}|{:?}{}|{:?}|{:?}|{:?}|{}\n",
            v.name,
            v.value_reference,
            v.var_type,
            v.causality,
            v.variability,
            start_value(v).map(f64::to_bits),
            start_text(v).map(|t| format!("{t:?}")).unwrap_or_default(),
            v.unit,
            v.min.map(f64::to_bits),
            v.max.map(f64::to_bits),
            v.description
        );
        hash.update(row.as_bytes());
    }
    let d = hash.finalize();
    let h = |r: std::ops::Range<usize>| d[r].iter().map(|b| format!("{b:02x}")).collect::<String>();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        h(0..4),
        h(4..6),
        h(6..8),
        h(8..10),
        h(10..16)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn names_and_value_references_are_unique() {
        let names: HashSet<_> = variables().iter().map(|v| v.name).collect();
        let vrs: HashSet<_> = variables().iter().map(|v| v.value_reference).collect();
        assert_eq!(names.len(), variables().len());
        assert_eq!(vrs.len(), variables().len());
    }

    #[test]
    fn start_values_lie_within_bounds_and_accessors_round_trip() {
        for v in variables() {
            if let Some(s) = start_value(v) {
                assert!(
                    v.var_type == VarType::Boolean || v.in_range(s),
                    "{} start {s}",
                    v.name
                );
            }
            if let Access::Parameter { get, set, .. } = v.access {
                let mut p = Params::default();
                let x = get(&p);
                set(&mut p, x);
                assert_eq!(p, Params::default(), "{}", v.name);
            }
        }
        let f = variables()
            .iter()
            .find(|v| v.name == "gait.frequency")
            .unwrap();
        assert_eq!(start_value(f), Some(1.0 / 0.75));
    }

    #[test]
    fn guid_is_the_hash_of_the_table_recomputed_and_braced() {
        // The cached value is the one the table gives now, not a stale or fixed one.
        assert_eq!(guid(), guid_of(variables()));
        let groups: Vec<&str> = guid()
            .strip_prefix('{')
            .and_then(|g| g.strip_suffix('}'))
            .expect("braced")
            .split('-')
            .collect();
        assert_eq!(
            groups.iter().map(|g| g.len()).collect::<Vec<_>>(),
            [8, 4, 4, 4, 12]
        );
        assert!(
            groups
                .concat()
                .bytes()
                .all(|b| b.is_ascii_hexdigit() && !b.is_ascii_uppercase())
        );
        let mut changed = variables().to_vec();
        changed[0].description = "another description";
        assert_ne!(guid_of(&changed), guid());
    }

    /// Every declared gait input has its row, value reference FIRST_INPUT plus
    /// its index, with the declared name, unit, bounds and accessors; and no
    /// other row is an input.
    #[test]
    fn every_declared_input_is_a_row_at_its_index() {
        let inputs: Vec<&Variable> = variables()
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .collect();
        assert_eq!(inputs.len(), GAIT_INPUTS.len());
        let mut values = GaitInputs::default();
        for (k, input) in GAIT_INPUTS.iter().enumerate() {
            let row = find(VarType::Real, FIRST_INPUT + k as u32)
                .unwrap_or_else(|| panic!("{} has no row", input.name));
            assert_eq!(
                (row.name, row.unit, row.min, row.max, row.description),
                (
                    input.name,
                    Some(input.unit),
                    Some(input.min),
                    Some(input.max),
                    input.description
                )
            );
            let Access::Input { get, set } = row.access else {
                panic!("{} is not an input", row.name);
            };
            set(&mut values, 0.5 + k as f64);
            assert_eq!(get(&values), 0.5 + k as f64, "{}", row.name);
            assert_eq!(values.to_array()[k], 0.5 + k as f64, "{}", row.name);
        }
    }

    /// State i is the row FIRST_STATE + i and its derivative FIRST_DERIVATIVE
    /// + i, named after the declaration's i-th state.
    #[test]
    fn every_declared_state_and_its_derivative_is_a_row_at_its_index() {
        let states: Vec<StateElement> = layout::states().collect();
        assert_eq!(states.len(), state::LEN);
        for (i, declared) in states.iter().enumerate() {
            let row = find(VarType::Real, FIRST_STATE + i as u32).expect("a state row");
            assert_eq!(row.name, format!("state.{}", declared.name));
            assert_eq!(
                (row.unit, row.description),
                (declared.unit, declared.description.as_str())
            );
            assert!(matches!(row.access, Access::State { index } if index == i));
            let row = find(VarType::Real, FIRST_DERIVATIVE + i as u32).expect("a derivative row");
            assert_eq!(row.name, format!("der(state.{})", declared.name));
            assert!(matches!(row.access, Access::Derivative { index } if index == i));
        }
        let locals = variables()
            .iter()
            .filter(|v| v.causality == Causality::Local)
            .count();
        assert_eq!(locals, 2 * state::LEN);
        let q4 = find(VarType::Real, FIRST_STATE + state::ORIENTATION as u32 + 3).unwrap();
        assert_eq!(q4.name, "state.head.q[4]");
        let rate = FIRST_STATE + (state::FILTER_RATE + layout::CONTROL_CURVATURE) as u32;
        assert_eq!(
            find(VarType::Real, rate).unwrap().name,
            "state.filter_rate.curvature[1]"
        );
    }

    /// Every role the initial dependencies are derived from is declared by
    /// the parameters it stands for: one per component of the initial
    /// position, the initial speed and the filters' time constant, three for
    /// the attitude (heading, pitch, roll); and every parameter has a role.
    #[test]
    fn each_role_is_declared_by_its_parameters() {
        let count = |role: Role| {
            variables()
                .iter()
                .filter(|v| v.role() == Some(role))
                .count()
        };
        for k in 0..3 {
            assert_eq!(count(Role::InitialPosition(k)), 1, "component {k}");
        }
        assert_eq!(count(Role::InitialAttitude), 3);
        assert_eq!(count(Role::InitialSpeed), 1);
        assert_eq!(count(Role::FilterTimeConstant), 1);
        assert_eq!(count(Role::Integrator), 4);
        for v in variables() {
            assert_eq!(
                v.role().is_some(),
                v.causality == Causality::Parameter,
                "{}",
                v.name
            );
        }
    }

    /// Each station group's row k reads station k of its array of moments,
    /// at the value reference `first + k`, named `name[k + 1]`.
    #[test]
    fn each_station_row_reads_its_station() {
        let mut o = Outputs::default();
        for k in 0..BENDING_STATIONS {
            o.bending[k] = 1.0 + k as f64;
            o.pitch_bending[k] = 100.0 + k as f64;
            o.torsion[k] = 200.0 + k as f64;
        }
        for (group, base) in STATION_GROUPS.iter().zip([1.0, 100.0, 200.0]) {
            for k in 0..BENDING_STATIONS {
                let row = find(VarType::Real, group.first + k as u32).expect("a station row");
                assert_eq!(row.name, format!("{}[{}]", group.name, k + 1));
                let Access::Output { get, depends } = row.access else {
                    panic!("{} is not an output", row.name);
                };
                assert_eq!((get(&o), depends), (base + k as f64, On::Loads));
            }
        }
        let row = find(VarType::Real, 223).unwrap();
        assert_eq!(row.description, "Bending moment C at X = 0.3 L");
    }

    /// The outputs that change only at events are the discrete ones.
    #[test]
    fn the_discrete_outputs_depend_on_events_alone() {
        for v in variables() {
            if let Access::Output { depends, .. } = v.access {
                assert_eq!(
                    depends == On::Events,
                    v.variability == Variability::Discrete,
                    "{}",
                    v.name
                );
            }
        }
    }
}
