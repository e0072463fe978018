//! The variable table of fmu-interface.md. Value references are unique across
//! all types. Accessors read and write the model's plain structs, so the table
//! is the only place that connects an FMI name to a model field.
use sha2::{Digest, Sha256};
use std::sync::OnceLock;

use serde::{Deserialize, Serialize};

use crate::model::outputs::Outputs;
use crate::model::params::{GaitInputs, GaitLaw, Params};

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

/// How a variable is read and written. Parameters and inputs carry a setter;
/// values are passed as f64 whatever the FMI type (integers and booleans are
/// exact in f64), except Strings, which pass as text.
#[derive(Clone, Copy)]
pub enum Access {
    Parameter {
        get: fn(&Params) -> f64,
        set: fn(&mut Params, f64),
    },
    Input {
        get: fn(&GaitInputs) -> f64,
        set: fn(&mut GaitInputs, f64),
    },
    Output {
        get: fn(&Outputs) -> f64,
    },
    /// A String parameter.
    Text {
        get: fn(&Texts) -> &str,
        set: fn(&mut Texts, String),
    },
    /// Model exchange: continuous state `index` of the state vector.
    State {
        index: usize,
    },
    /// Model exchange: the time derivative of continuous state `index`.
    Derivative {
        index: usize,
    },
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
    ($name:literal, $vr:literal, $ty:ident, $var:ident, $unit:expr, $min:expr, $max:expr, $desc:literal, $p:ident => $field:expr) => {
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
            },
        }
    };
}

macro_rules! input {
    ($name:literal, $vr:literal, $unit:literal, $min:expr, $max:expr, $desc:literal, $g:ident => $field:expr) => {
        Variable {
            name: $name,
            value_reference: $vr,
            var_type: VarType::Real,
            causality: Causality::Input,
            variability: Variability::Continuous,
            start: None,
            unit: Some($unit),
            min: Some($min),
            max: Some($max),
            description: $desc,
            access: Access::Input {
                get: |$g: &GaitInputs| $field,
                set: |$g: &mut GaitInputs, v: f64| $field = v,
            },
        }
    };
}

macro_rules! output {
    ($name:literal, $vr:literal, $ty:ident, $var:ident, $unit:expr, $desc:literal, $o:ident => $field:expr) => {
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
            },
        }
    };
}

macro_rules! state {
    ($name:literal, $vr:literal, $index:literal, $unit:expr, $desc:literal) => {
        Variable {
            name: $name,
            value_reference: $vr,
            var_type: VarType::Real,
            causality: Causality::Local,
            variability: Variability::Continuous,
            start: None,
            unit: $unit,
            min: None,
            max: None,
            description: $desc,
            access: Access::State { index: $index },
        }
    };
}

macro_rules! derivative {
    ($name:literal, $vr:literal, $index:literal, $desc:literal) => {
        Variable {
            name: $name,
            value_reference: $vr,
            var_type: VarType::Real,
            causality: Causality::Local,
            variability: Variability::Continuous,
            start: None,
            unit: None,
            min: None,
            max: None,
            description: $desc,
            access: Access::Derivative { index: $index },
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

fn tail_force(p: &Params) -> f64 {
    if p.hydro.tail_force { 1.0 } else { 0.0 }
}

fn set_tail_force(p: &mut Params, v: f64) {
    p.hydro.tail_force = v != 0.0;
}

/// The table itself: parameters, inputs, outputs.
static TABLE: &[Variable] = &[
    param!("body.length", 1, Real, Fixed, Some("m"), POS, LEN_MAX, "L: body length", p => p.body.length),
    param!("body.head_length", 2, Real, Fixed, Some("m"), POS, LEN_MAX, "l_h: length of the half-ellipsoid head (< L)", p => p.body.head_length),
    param!("body.head_half_width", 3, Real, Fixed, Some("m"), POS, LEN_MAX, "a_h: in-plane half-width at the end of the head", p => p.body.head_half_width),
    param!("body.head_half_height", 4, Real, Fixed, Some("m"), POS, LEN_MAX, "b_h: vertical half-height at the end of the head", p => p.body.head_half_height),
    param!("body.tail_half_width", 5, Real, Fixed, Some("m"), POS, LEN_MAX, "a_t: in-plane half-width at the tail tip", p => p.body.tail_half_width),
    param!("body.tail_half_height", 6, Real, Fixed, Some("m"), POS, LEN_MAX, "b_t: vertical half-height at the tail tip", p => p.body.tail_half_height),
    param!("body.density", 7, Real, Fixed, Some("kg/m3"), Some(1.0), Some(1e5), "rho_b: body density", p => p.body.density),
    param!("fluid.density", 8, Real, Fixed, Some("kg/m3"), Some(1.0), Some(1e5), "rho: fluid density", p => p.fluid.density),
    param!("fluid.kinematic_viscosity", 9, Real, Fixed, Some("m2/s"), Some(1e-9), Some(1.0), "nu: kinematic viscosity", p => p.fluid.kinematic_viscosity),
    param!("hydro.cd2", 10, Real, Tunable, Some("1"), Some(0.0), Some(100.0), "C_d2: transverse drag coefficient", p => p.hydro.cd2),
    param!("hydro.cp", 11, Real, Tunable, Some("1"), Some(0.0), Some(100.0), "C_p: nose pressure-drag coefficient", p => p.hydro.cp),
    param!("hydro.k_axial", 12, Real, Fixed, Some("1"), Some(0.0), Some(10.0), "k: axial added-mass coefficient of the head", p => p.hydro.k_axial),
    param!("hydro.re_transition", 13, Real, Fixed, Some("1"), Some(1.0), Some(1e12), "Re_tr: laminar/turbulent transition Reynolds number", p => p.hydro.re_transition),
    param!("hydro.cf_laminar", 14, Real, Fixed, Some("1"), Some(0.0), Some(100.0), "Laminar friction law coefficient (Blasius 0.664); 0 switches it off", p => p.hydro.cf_laminar),
    param!("hydro.cf_turbulent", 15, Real, Fixed, Some("1"), Some(0.0), Some(100.0), "Turbulent friction law coefficient (0.0592); 0 switches it off", p => p.hydro.cf_turbulent),
    param!("gait.time_constant", 16, Real, Tunable, Some("s"), Some(1e-3), Some(100.0), "tau: time constant of the input filters", p => p.gait.time_constant),
    param!("solver.rel_tol", 17, Real, Fixed, Some("1"), Some(1e-14), Some(0.1), "Relative tolerance of the integrator", p => p.solver.rel_tol),
    param!("solver.abs_tol", 18, Real, Fixed, Some("1"), Some(1e-16), Some(0.1), "Absolute tolerance of the integrator", p => p.solver.abs_tol),
    param!("solver.max_step", 19, Real, Fixed, Some("s"), Some(1e-6), Some(10.0), "Largest internal step", p => p.solver.max_step),
    param!("initial.x", 20, Real, Fixed, Some("m"), Some(-1e6), Some(1e6), "Initial nose position x", p => p.initial.x),
    param!("initial.y", 21, Real, Fixed, Some("m"), Some(-1e6), Some(1e6), "Initial nose position y", p => p.initial.y),
    param!("initial.heading", 22, Real, Fixed, Some("rad"), Some(-1e3), Some(1e3), "Initial direction the nose points", p => p.initial.heading),
    param!("initial.speed", 23, Real, Fixed, Some("m/s"), Some(-100.0), Some(100.0), "Initial speed along the nose direction, over ground, body straight", p => p.initial.speed),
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
        },
    },
    param!("solver.cells", 25, Integer, Fixed, None, Some(8.0), Some(4000.0), "N: number of cells along the body", p => p.solver.cells),
    Variable {
        name: "hydro.tail_force",
        value_reference: 26,
        var_type: VarType::Boolean,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        start: None,
        unit: None,
        min: None,
        max: None,
        description: "Lighthill tail force F_rT on/off",
        access: Access::Parameter {
            get: tail_force,
            set: set_tail_force,
        },
    },
    param!("fluid.gravity", 27, Real, Fixed, Some("m/s2"), Some(0.0), Some(100.0), "g: gravity is -g e3 (e3 up)", p => p.fluid.gravity),
    param!("body.ballast_offset", 28, Real, Fixed, Some("m"), Some(-1.0), Some(1.0), "delta: the sections' mass centres lie this far below the backbone (ballast; smaller than the half-height)", p => p.body.ballast_offset),
    param!("initial.z", 29, Real, Fixed, Some("m"), Some(-1e6), Some(1e6), "Initial nose height z (e3 up)", p => p.initial.z),
    param!("initial.pitch", 30, Real, Fixed, Some("rad"), Some(-std::f64::consts::FRAC_PI_2), Some(std::f64::consts::FRAC_PI_2), "Initial pitch of the nose direction, nose up positive", p => p.initial.pitch),
    param!("initial.roll", 31, Real, Fixed, Some("rad"), Some(-1e3), Some(1e3), "Initial roll about the nose direction, right side down positive", p => p.initial.roll),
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
        },
    },
    param!("hydro.cf_scale", 40, Real, Fixed, Some("1"), Some(0.0), Some(100.0), "Multiplier of the friction law C_f (both regimes), fitted by eel calibrate", p => p.hydro.cf_scale),
    input!("gait.amplitude", 100, "m", -0.5, 0.5, "A: lateral-deflection amplitude (laws 1 and 3)", g => g.amplitude),
    input!("gait.curvature_amplitude", 101, "1/m", -50.0, 50.0, "K0: curvature amplitude (law 2)", g => g.curvature_amplitude),
    input!("gait.alpha", 102, "1", -10.0, 10.0, "alpha: exponential envelope growth towards the tail (laws 1 and 2)", g => g.alpha),
    input!("gait.wavelength", 103, "m", 0.01, 100.0, "lambda: wavelength (laws 1 to 3)", g => g.wavelength),
    input!("gait.frequency", 104, "Hz", -10.0, 10.0, "f = 1/T (laws 1 to 3; under law 4 it only paces the phase and so the cycle outputs); negative: the wave travels head-wards; 0: the shape freezes", g => g.frequency),
    input!("gait.turn_curvature", 105, "1/m", -20.0, 20.0, "K_turn: uniform curvature added to the yaw plane (all laws)", g => g.turn_curvature),
    input!("gait.pitch_amplitude", 106, "m", -0.5, 0.5, "B: vertical deflection amplitude (laws 1 and 3, pitch plane)", g => g.pitch_amplitude),
    input!("gait.pitch_curvature_amplitude", 107, "1/m", -50.0, 50.0, "K0_p: pitch-plane curvature amplitude (law 2)", g => g.pitch_curvature_amplitude),
    input!("gait.pitch_phase", 108, "rad", -1e3, 1e3, "phi_p: phase lag of the pitch wave behind the yaw wave (laws 1 to 3)", g => g.pitch_phase),
    input!("gait.dive_curvature", 109, "1/m", -20.0, 20.0, "K_dive: uniform pitch-plane curvature, all laws (under law 4 the pitch plane's only curvature); positive dives", g => g.dive_curvature),
    input!("water.current_x", 110, "m/s", -10.0, 10.0, "U_c x: the water's velocity, world frame", g => g.current_x),
    input!("water.current_y", 111, "m/s", -10.0, 10.0, "U_c y: the water's velocity, world frame", g => g.current_y),
    input!("water.current_z", 112, "m/s", -10.0, 10.0, "U_c z: the water's velocity, world frame (e3 up)", g => g.current_z),
    input!("gait.envelope_c0", 113, "1", -100.0, 100.0, "e0 of law 3's envelope E(s) = (e0 + e1 s + e2 s^2) / (e0 + e1 + e2), s = X/L; e0 + e1 + e2 must be > 0 and >= 1e-3 (|e0| + |e1| + |e2|)", g => g.envelope_c0),
    input!("gait.envelope_c1", 114, "1", -100.0, 100.0, "e1 of law 3's envelope (see gait.envelope_c0)", g => g.envelope_c1),
    input!("gait.envelope_c2", 115, "1", -100.0, 100.0, "e2 of law 3's envelope (see gait.envelope_c0)", g => g.envelope_c2),
    input!("gait.curvature[1]", 116, "1/m", -50.0, 50.0, "Law 4: yaw-plane curvature at control point 1 (nose), interpolated along the body by a not-a-knot cubic spline", g => g.curvature[0]),
    input!("gait.curvature[2]", 117, "1/m", -50.0, 50.0, "Law 4: yaw-plane curvature at control point 2 (X = 1 L / 7), interpolated along the body by a not-a-knot cubic spline", g => g.curvature[1]),
    input!("gait.curvature[3]", 118, "1/m", -50.0, 50.0, "Law 4: yaw-plane curvature at control point 3 (X = 2 L / 7), interpolated along the body by a not-a-knot cubic spline", g => g.curvature[2]),
    input!("gait.curvature[4]", 119, "1/m", -50.0, 50.0, "Law 4: yaw-plane curvature at control point 4 (X = 3 L / 7), interpolated along the body by a not-a-knot cubic spline", g => g.curvature[3]),
    input!("gait.curvature[5]", 120, "1/m", -50.0, 50.0, "Law 4: yaw-plane curvature at control point 5 (X = 4 L / 7), interpolated along the body by a not-a-knot cubic spline", g => g.curvature[4]),
    input!("gait.curvature[6]", 121, "1/m", -50.0, 50.0, "Law 4: yaw-plane curvature at control point 6 (X = 5 L / 7), interpolated along the body by a not-a-knot cubic spline", g => g.curvature[5]),
    input!("gait.curvature[7]", 122, "1/m", -50.0, 50.0, "Law 4: yaw-plane curvature at control point 7 (X = 6 L / 7), interpolated along the body by a not-a-knot cubic spline", g => g.curvature[6]),
    input!("gait.curvature[8]", 123, "1/m", -50.0, 50.0, "Law 4: yaw-plane curvature at control point 8 (tail tip), interpolated along the body by a not-a-knot cubic spline", g => g.curvature[7]),
    output!("head.x", 200, Real, Continuous, Some("m"), "Nose position x", o => o.head_x),
    output!("head.y", 201, Real, Continuous, Some("m"), "Nose position y", o => o.head_y),
    output!("head.heading", 202, Real, Continuous, Some("rad"), "Yaw of the nose direction, unwrapped", o => o.heading),
    output!("head.vx", 203, Real, Continuous, Some("m/s"), "Nose velocity x over ground, world frame", o => o.head_vx),
    output!("head.vy", 204, Real, Continuous, Some("m/s"), "Nose velocity y over ground, world frame", o => o.head_vy),
    output!("head.forward_speed", 205, Real, Continuous, Some("m/s"), "Horizontal nose velocity over ground along the horizontal nose direction", o => o.forward_speed),
    output!("head.lateral_speed", 206, Real, Continuous, Some("m/s"), "Horizontal nose velocity over ground across the horizontal nose direction, positive to the nose's left", o => o.lateral_speed),
    output!("head.yaw_rate", 207, Real, Continuous, Some("rad/s"), "Time derivative of head.heading", o => o.yaw_rate),
    output!("tail.x", 208, Real, Continuous, Some("m"), "Tail tip position x", o => o.tail_x),
    output!("tail.y", 209, Real, Continuous, Some("m"), "Tail tip position y", o => o.tail_y),
    output!("com.x", 210, Real, Continuous, Some("m"), "Centre of mass x", o => o.com_x),
    output!("com.y", 211, Real, Continuous, Some("m"), "Centre of mass y", o => o.com_y),
    output!("power.fluid", 212, Real, Continuous, Some("W"), "P_f: power transferred to the fluid", o => o.power_fluid),
    output!("power.actuation", 213, Real, Continuous, Some("W"), "P_act: power delivered by the actuators", o => o.power_actuation),
    output!("energy.fluid", 214, Real, Continuous, Some("J"), "Time integral of P_f since initialisation", o => o.energy_fluid),
    output!("energy.actuation", 215, Real, Continuous, Some("J"), "Time integral of P_act since initialisation", o => o.energy_actuation),
    output!("cycle.count", 216, Integer, Discrete, None, "Completed gait cycles", o => o.cycle_count),
    output!("cycle.mean_speed", 217, Real, Discrete, Some("m/s"), "Mean speed through the water over the last completed cycle (0 before)", o => o.cycle_mean_speed),
    output!("cycle.mean_power", 218, Real, Discrete, Some("W"), "Mean fluid power over the last completed cycle (0 before)", o => o.cycle_mean_power),
    output!("cycle.efficiency", 219, Real, Discrete, Some("1"), "eta_f over the last completed cycle (0 before)", o => o.cycle_efficiency),
    output!("cycle.strouhal", 220, Real, Discrete, Some("1"), "Strouhal number over the last completed cycle (0 before)", o => o.cycle_strouhal),
    output!("torque.bending[1]", 221, Real, Continuous, Some("N.m"), "Bending moment C at X = 0.1 L", o => o.bending[0]),
    output!("torque.bending[2]", 222, Real, Continuous, Some("N.m"), "Bending moment C at X = 0.2 L", o => o.bending[1]),
    output!("torque.bending[3]", 223, Real, Continuous, Some("N.m"), "Bending moment C at X = 0.3 L", o => o.bending[2]),
    output!("torque.bending[4]", 224, Real, Continuous, Some("N.m"), "Bending moment C at X = 0.4 L", o => o.bending[3]),
    output!("torque.bending[5]", 225, Real, Continuous, Some("N.m"), "Bending moment C at X = 0.5 L", o => o.bending[4]),
    output!("torque.bending[6]", 226, Real, Continuous, Some("N.m"), "Bending moment C at X = 0.6 L", o => o.bending[5]),
    output!("torque.bending[7]", 227, Real, Continuous, Some("N.m"), "Bending moment C at X = 0.7 L", o => o.bending[6]),
    output!("torque.bending[8]", 228, Real, Continuous, Some("N.m"), "Bending moment C at X = 0.8 L", o => o.bending[7]),
    output!("torque.bending[9]", 229, Real, Continuous, Some("N.m"), "Bending moment C at X = 0.9 L", o => o.bending[8]),
    output!("head.z", 230, Real, Continuous, Some("m"), "Nose height z (e3 up)", o => o.head_z),
    output!("head.vz", 231, Real, Continuous, Some("m/s"), "Nose velocity z over ground, world frame", o => o.head_vz),
    output!("head.pitch", 232, Real, Continuous, Some("rad"), "Pitch of the nose direction, asin(n.e3), nose up positive", o => o.pitch),
    output!("head.roll", 233, Real, Continuous, Some("rad"), "Roll about the nose direction, right side down positive, unwrapped", o => o.roll),
    output!("head.pitch_rate", 234, Real, Continuous, Some("rad/s"), "Time derivative of head.pitch", o => o.pitch_rate),
    output!("head.roll_rate", 235, Real, Continuous, Some("rad/s"), "Time derivative of head.roll", o => o.roll_rate),
    output!("tail.z", 236, Real, Continuous, Some("m"), "Tail tip position z", o => o.tail_z),
    output!("com.z", 237, Real, Continuous, Some("m"), "Centre of mass z", o => o.com_z),
    output!("energy.kinetic", 238, Real, Continuous, Some("J"), "KE: kinetic energy of the body, over ground", o => o.kinetic_energy),
    output!("head.speed_through_water", 239, Real, Continuous, Some("m/s"), "|V0 - U_c|: the nose's speed through the water", o => o.speed_through_water),
    output!("cycle.mean_ground_speed", 240, Real, Discrete, Some("m/s"), "Mean speed over ground over the last completed cycle (0 before)", o => o.cycle_mean_ground_speed),
    output!("torque.pitch_bending[1]", 241, Real, Continuous, Some("N.m"), "Bending moment in the vertical plane C.t2 at X = 0.1 L", o => o.pitch_bending[0]),
    output!("torque.pitch_bending[2]", 242, Real, Continuous, Some("N.m"), "Bending moment in the vertical plane C.t2 at X = 0.2 L", o => o.pitch_bending[1]),
    output!("torque.pitch_bending[3]", 243, Real, Continuous, Some("N.m"), "Bending moment in the vertical plane C.t2 at X = 0.3 L", o => o.pitch_bending[2]),
    output!("torque.pitch_bending[4]", 244, Real, Continuous, Some("N.m"), "Bending moment in the vertical plane C.t2 at X = 0.4 L", o => o.pitch_bending[3]),
    output!("torque.pitch_bending[5]", 245, Real, Continuous, Some("N.m"), "Bending moment in the vertical plane C.t2 at X = 0.5 L", o => o.pitch_bending[4]),
    output!("torque.pitch_bending[6]", 246, Real, Continuous, Some("N.m"), "Bending moment in the vertical plane C.t2 at X = 0.6 L", o => o.pitch_bending[5]),
    output!("torque.pitch_bending[7]", 247, Real, Continuous, Some("N.m"), "Bending moment in the vertical plane C.t2 at X = 0.7 L", o => o.pitch_bending[6]),
    output!("torque.pitch_bending[8]", 248, Real, Continuous, Some("N.m"), "Bending moment in the vertical plane C.t2 at X = 0.8 L", o => o.pitch_bending[7]),
    output!("torque.pitch_bending[9]", 249, Real, Continuous, Some("N.m"), "Bending moment in the vertical plane C.t2 at X = 0.9 L", o => o.pitch_bending[8]),
    output!("torque.torsion[1]", 250, Real, Continuous, Some("N.m"), "Torsional moment C.t1 at X = 0.1 L", o => o.torsion[0]),
    output!("torque.torsion[2]", 251, Real, Continuous, Some("N.m"), "Torsional moment C.t1 at X = 0.2 L", o => o.torsion[1]),
    output!("torque.torsion[3]", 252, Real, Continuous, Some("N.m"), "Torsional moment C.t1 at X = 0.3 L", o => o.torsion[2]),
    output!("torque.torsion[4]", 253, Real, Continuous, Some("N.m"), "Torsional moment C.t1 at X = 0.4 L", o => o.torsion[3]),
    output!("torque.torsion[5]", 254, Real, Continuous, Some("N.m"), "Torsional moment C.t1 at X = 0.5 L", o => o.torsion[4]),
    output!("torque.torsion[6]", 255, Real, Continuous, Some("N.m"), "Torsional moment C.t1 at X = 0.6 L", o => o.torsion[5]),
    output!("torque.torsion[7]", 256, Real, Continuous, Some("N.m"), "Torsional moment C.t1 at X = 0.7 L", o => o.torsion[6]),
    output!("torque.torsion[8]", 257, Real, Continuous, Some("N.m"), "Torsional moment C.t1 at X = 0.8 L", o => o.torsion[7]),
    output!("torque.torsion[9]", 258, Real, Continuous, Some("N.m"), "Torsional moment C.t1 at X = 0.9 L", o => o.torsion[8]),
    // Model exchange: the continuous states (300 + index in `dynamics::state`)
    // and their derivatives (400 + index); see `fmu::exchange`.
    state!(
        "state.head.r[1]",
        300,
        0,
        Some("m"),
        "r0: nose position, world frame, component 1"
    ),
    state!(
        "state.head.r[2]",
        301,
        1,
        Some("m"),
        "r0: nose position, world frame, component 2"
    ),
    state!(
        "state.head.r[3]",
        302,
        2,
        Some("m"),
        "r0: nose position, world frame, component 3"
    ),
    state!(
        "state.head.q[1]",
        303,
        3,
        Some("1"),
        "Head orientation quaternion, component w (not necessarily of unit norm)"
    ),
    state!(
        "state.head.q[2]",
        304,
        4,
        Some("1"),
        "Head orientation quaternion, component x (not necessarily of unit norm)"
    ),
    state!(
        "state.head.q[3]",
        305,
        5,
        Some("1"),
        "Head orientation quaternion, component y (not necessarily of unit norm)"
    ),
    state!(
        "state.head.q[4]",
        306,
        6,
        Some("1"),
        "Head orientation quaternion, component z (not necessarily of unit norm)"
    ),
    state!(
        "state.head.v[1]",
        307,
        7,
        Some("m/s"),
        "V0: nose velocity over ground, world frame, component 1"
    ),
    state!(
        "state.head.v[2]",
        308,
        8,
        Some("m/s"),
        "V0: nose velocity over ground, world frame, component 2"
    ),
    state!(
        "state.head.v[3]",
        309,
        9,
        Some("m/s"),
        "V0: nose velocity over ground, world frame, component 3"
    ),
    state!(
        "state.head.w[1]",
        310,
        10,
        Some("rad/s"),
        "w0: head angular velocity, world frame, component 1"
    ),
    state!(
        "state.head.w[2]",
        311,
        11,
        Some("rad/s"),
        "w0: head angular velocity, world frame, component 2"
    ),
    state!(
        "state.head.w[3]",
        312,
        12,
        Some("rad/s"),
        "w0: head angular velocity, world frame, component 3"
    ),
    state!("state.phase", 313, 13, Some("rad"), "phi: wave phase"),
    state!(
        "state.filter.amplitude",
        314,
        14,
        Some("m"),
        "Filtered gait input amplitude"
    ),
    state!(
        "state.filter.curvature_amplitude",
        315,
        15,
        Some("1/m"),
        "Filtered gait input curvature_amplitude"
    ),
    state!(
        "state.filter.alpha",
        316,
        16,
        Some("1"),
        "Filtered gait input alpha"
    ),
    state!(
        "state.filter.wavelength",
        317,
        17,
        Some("m"),
        "Filtered gait input wavelength"
    ),
    state!(
        "state.filter.frequency",
        318,
        18,
        Some("Hz"),
        "Filtered gait input frequency"
    ),
    state!(
        "state.filter.turn_curvature",
        319,
        19,
        Some("1/m"),
        "Filtered gait input turn_curvature"
    ),
    state!(
        "state.filter.pitch_amplitude",
        320,
        20,
        Some("m"),
        "Filtered gait input pitch_amplitude"
    ),
    state!(
        "state.filter.pitch_curvature_amplitude",
        321,
        21,
        Some("1/m"),
        "Filtered gait input pitch_curvature_amplitude"
    ),
    state!(
        "state.filter.pitch_phase",
        322,
        22,
        Some("rad"),
        "Filtered gait input pitch_phase"
    ),
    state!(
        "state.filter.dive_curvature",
        323,
        23,
        Some("1/m"),
        "Filtered gait input dive_curvature"
    ),
    state!(
        "state.filter.current_x",
        324,
        24,
        Some("m/s"),
        "Filtered gait input current_x"
    ),
    state!(
        "state.filter.current_y",
        325,
        25,
        Some("m/s"),
        "Filtered gait input current_y"
    ),
    state!(
        "state.filter.current_z",
        326,
        26,
        Some("m/s"),
        "Filtered gait input current_z"
    ),
    state!(
        "state.filter.envelope_c0",
        327,
        27,
        Some("1"),
        "Filtered gait input envelope_c0"
    ),
    state!(
        "state.filter.envelope_c1",
        328,
        28,
        Some("1"),
        "Filtered gait input envelope_c1"
    ),
    state!(
        "state.filter.envelope_c2",
        329,
        29,
        Some("1"),
        "Filtered gait input envelope_c2"
    ),
    state!(
        "state.filter.curvature[1]",
        330,
        30,
        Some("1/m"),
        "Filtered gait input curvature[1]"
    ),
    state!(
        "state.filter.curvature[2]",
        331,
        31,
        Some("1/m"),
        "Filtered gait input curvature[2]"
    ),
    state!(
        "state.filter.curvature[3]",
        332,
        32,
        Some("1/m"),
        "Filtered gait input curvature[3]"
    ),
    state!(
        "state.filter.curvature[4]",
        333,
        33,
        Some("1/m"),
        "Filtered gait input curvature[4]"
    ),
    state!(
        "state.filter.curvature[5]",
        334,
        34,
        Some("1/m"),
        "Filtered gait input curvature[5]"
    ),
    state!(
        "state.filter.curvature[6]",
        335,
        35,
        Some("1/m"),
        "Filtered gait input curvature[6]"
    ),
    state!(
        "state.filter.curvature[7]",
        336,
        36,
        Some("1/m"),
        "Filtered gait input curvature[7]"
    ),
    state!(
        "state.filter.curvature[8]",
        337,
        37,
        Some("1/m"),
        "Filtered gait input curvature[8]"
    ),
    state!(
        "state.filter_rate.amplitude",
        338,
        38,
        None,
        "Rate of the filtered gait input amplitude"
    ),
    state!(
        "state.filter_rate.curvature_amplitude",
        339,
        39,
        None,
        "Rate of the filtered gait input curvature_amplitude"
    ),
    state!(
        "state.filter_rate.alpha",
        340,
        40,
        None,
        "Rate of the filtered gait input alpha"
    ),
    state!(
        "state.filter_rate.wavelength",
        341,
        41,
        None,
        "Rate of the filtered gait input wavelength"
    ),
    state!(
        "state.filter_rate.frequency",
        342,
        42,
        None,
        "Rate of the filtered gait input frequency"
    ),
    state!(
        "state.filter_rate.turn_curvature",
        343,
        43,
        None,
        "Rate of the filtered gait input turn_curvature"
    ),
    state!(
        "state.filter_rate.pitch_amplitude",
        344,
        44,
        None,
        "Rate of the filtered gait input pitch_amplitude"
    ),
    state!(
        "state.filter_rate.pitch_curvature_amplitude",
        345,
        45,
        None,
        "Rate of the filtered gait input pitch_curvature_amplitude"
    ),
    state!(
        "state.filter_rate.pitch_phase",
        346,
        46,
        None,
        "Rate of the filtered gait input pitch_phase"
    ),
    state!(
        "state.filter_rate.dive_curvature",
        347,
        47,
        None,
        "Rate of the filtered gait input dive_curvature"
    ),
    state!(
        "state.filter_rate.current_x",
        348,
        48,
        None,
        "Rate of the filtered gait input current_x"
    ),
    state!(
        "state.filter_rate.current_y",
        349,
        49,
        None,
        "Rate of the filtered gait input current_y"
    ),
    state!(
        "state.filter_rate.current_z",
        350,
        50,
        None,
        "Rate of the filtered gait input current_z"
    ),
    state!(
        "state.filter_rate.envelope_c0",
        351,
        51,
        None,
        "Rate of the filtered gait input envelope_c0"
    ),
    state!(
        "state.filter_rate.envelope_c1",
        352,
        52,
        None,
        "Rate of the filtered gait input envelope_c1"
    ),
    state!(
        "state.filter_rate.envelope_c2",
        353,
        53,
        None,
        "Rate of the filtered gait input envelope_c2"
    ),
    state!(
        "state.filter_rate.curvature[1]",
        354,
        54,
        None,
        "Rate of the filtered gait input curvature[1]"
    ),
    state!(
        "state.filter_rate.curvature[2]",
        355,
        55,
        None,
        "Rate of the filtered gait input curvature[2]"
    ),
    state!(
        "state.filter_rate.curvature[3]",
        356,
        56,
        None,
        "Rate of the filtered gait input curvature[3]"
    ),
    state!(
        "state.filter_rate.curvature[4]",
        357,
        57,
        None,
        "Rate of the filtered gait input curvature[4]"
    ),
    state!(
        "state.filter_rate.curvature[5]",
        358,
        58,
        None,
        "Rate of the filtered gait input curvature[5]"
    ),
    state!(
        "state.filter_rate.curvature[6]",
        359,
        59,
        None,
        "Rate of the filtered gait input curvature[6]"
    ),
    state!(
        "state.filter_rate.curvature[7]",
        360,
        60,
        None,
        "Rate of the filtered gait input curvature[7]"
    ),
    state!(
        "state.filter_rate.curvature[8]",
        361,
        61,
        None,
        "Rate of the filtered gait input curvature[8]"
    ),
    state!(
        "state.energy.fluid",
        362,
        62,
        Some("J"),
        "E_f: time integral of P_f"
    ),
    state!(
        "state.energy.actuation",
        363,
        63,
        Some("J"),
        "E_act: time integral of P_act"
    ),
    state!(
        "state.water[1]",
        364,
        64,
        Some("m"),
        "Time integral of the current: water displacement, component 1"
    ),
    state!(
        "state.water[2]",
        365,
        65,
        Some("m"),
        "Time integral of the current: water displacement, component 2"
    ),
    state!(
        "state.water[3]",
        366,
        66,
        Some("m"),
        "Time integral of the current: water displacement, component 3"
    ),
    derivative!(
        "der(state.head.r[1])",
        400,
        0,
        "Time derivative of state.head.r[1]"
    ),
    derivative!(
        "der(state.head.r[2])",
        401,
        1,
        "Time derivative of state.head.r[2]"
    ),
    derivative!(
        "der(state.head.r[3])",
        402,
        2,
        "Time derivative of state.head.r[3]"
    ),
    derivative!(
        "der(state.head.q[1])",
        403,
        3,
        "Time derivative of state.head.q[1]"
    ),
    derivative!(
        "der(state.head.q[2])",
        404,
        4,
        "Time derivative of state.head.q[2]"
    ),
    derivative!(
        "der(state.head.q[3])",
        405,
        5,
        "Time derivative of state.head.q[3]"
    ),
    derivative!(
        "der(state.head.q[4])",
        406,
        6,
        "Time derivative of state.head.q[4]"
    ),
    derivative!(
        "der(state.head.v[1])",
        407,
        7,
        "Time derivative of state.head.v[1]"
    ),
    derivative!(
        "der(state.head.v[2])",
        408,
        8,
        "Time derivative of state.head.v[2]"
    ),
    derivative!(
        "der(state.head.v[3])",
        409,
        9,
        "Time derivative of state.head.v[3]"
    ),
    derivative!(
        "der(state.head.w[1])",
        410,
        10,
        "Time derivative of state.head.w[1]"
    ),
    derivative!(
        "der(state.head.w[2])",
        411,
        11,
        "Time derivative of state.head.w[2]"
    ),
    derivative!(
        "der(state.head.w[3])",
        412,
        12,
        "Time derivative of state.head.w[3]"
    ),
    derivative!(
        "der(state.phase)",
        413,
        13,
        "Time derivative of state.phase"
    ),
    derivative!(
        "der(state.filter.amplitude)",
        414,
        14,
        "Time derivative of state.filter.amplitude"
    ),
    derivative!(
        "der(state.filter.curvature_amplitude)",
        415,
        15,
        "Time derivative of state.filter.curvature_amplitude"
    ),
    derivative!(
        "der(state.filter.alpha)",
        416,
        16,
        "Time derivative of state.filter.alpha"
    ),
    derivative!(
        "der(state.filter.wavelength)",
        417,
        17,
        "Time derivative of state.filter.wavelength"
    ),
    derivative!(
        "der(state.filter.frequency)",
        418,
        18,
        "Time derivative of state.filter.frequency"
    ),
    derivative!(
        "der(state.filter.turn_curvature)",
        419,
        19,
        "Time derivative of state.filter.turn_curvature"
    ),
    derivative!(
        "der(state.filter.pitch_amplitude)",
        420,
        20,
        "Time derivative of state.filter.pitch_amplitude"
    ),
    derivative!(
        "der(state.filter.pitch_curvature_amplitude)",
        421,
        21,
        "Time derivative of state.filter.pitch_curvature_amplitude"
    ),
    derivative!(
        "der(state.filter.pitch_phase)",
        422,
        22,
        "Time derivative of state.filter.pitch_phase"
    ),
    derivative!(
        "der(state.filter.dive_curvature)",
        423,
        23,
        "Time derivative of state.filter.dive_curvature"
    ),
    derivative!(
        "der(state.filter.current_x)",
        424,
        24,
        "Time derivative of state.filter.current_x"
    ),
    derivative!(
        "der(state.filter.current_y)",
        425,
        25,
        "Time derivative of state.filter.current_y"
    ),
    derivative!(
        "der(state.filter.current_z)",
        426,
        26,
        "Time derivative of state.filter.current_z"
    ),
    derivative!(
        "der(state.filter.envelope_c0)",
        427,
        27,
        "Time derivative of state.filter.envelope_c0"
    ),
    derivative!(
        "der(state.filter.envelope_c1)",
        428,
        28,
        "Time derivative of state.filter.envelope_c1"
    ),
    derivative!(
        "der(state.filter.envelope_c2)",
        429,
        29,
        "Time derivative of state.filter.envelope_c2"
    ),
    derivative!(
        "der(state.filter.curvature[1])",
        430,
        30,
        "Time derivative of state.filter.curvature[1]"
    ),
    derivative!(
        "der(state.filter.curvature[2])",
        431,
        31,
        "Time derivative of state.filter.curvature[2]"
    ),
    derivative!(
        "der(state.filter.curvature[3])",
        432,
        32,
        "Time derivative of state.filter.curvature[3]"
    ),
    derivative!(
        "der(state.filter.curvature[4])",
        433,
        33,
        "Time derivative of state.filter.curvature[4]"
    ),
    derivative!(
        "der(state.filter.curvature[5])",
        434,
        34,
        "Time derivative of state.filter.curvature[5]"
    ),
    derivative!(
        "der(state.filter.curvature[6])",
        435,
        35,
        "Time derivative of state.filter.curvature[6]"
    ),
    derivative!(
        "der(state.filter.curvature[7])",
        436,
        36,
        "Time derivative of state.filter.curvature[7]"
    ),
    derivative!(
        "der(state.filter.curvature[8])",
        437,
        37,
        "Time derivative of state.filter.curvature[8]"
    ),
    derivative!(
        "der(state.filter_rate.amplitude)",
        438,
        38,
        "Time derivative of state.filter_rate.amplitude"
    ),
    derivative!(
        "der(state.filter_rate.curvature_amplitude)",
        439,
        39,
        "Time derivative of state.filter_rate.curvature_amplitude"
    ),
    derivative!(
        "der(state.filter_rate.alpha)",
        440,
        40,
        "Time derivative of state.filter_rate.alpha"
    ),
    derivative!(
        "der(state.filter_rate.wavelength)",
        441,
        41,
        "Time derivative of state.filter_rate.wavelength"
    ),
    derivative!(
        "der(state.filter_rate.frequency)",
        442,
        42,
        "Time derivative of state.filter_rate.frequency"
    ),
    derivative!(
        "der(state.filter_rate.turn_curvature)",
        443,
        43,
        "Time derivative of state.filter_rate.turn_curvature"
    ),
    derivative!(
        "der(state.filter_rate.pitch_amplitude)",
        444,
        44,
        "Time derivative of state.filter_rate.pitch_amplitude"
    ),
    derivative!(
        "der(state.filter_rate.pitch_curvature_amplitude)",
        445,
        45,
        "Time derivative of state.filter_rate.pitch_curvature_amplitude"
    ),
    derivative!(
        "der(state.filter_rate.pitch_phase)",
        446,
        46,
        "Time derivative of state.filter_rate.pitch_phase"
    ),
    derivative!(
        "der(state.filter_rate.dive_curvature)",
        447,
        47,
        "Time derivative of state.filter_rate.dive_curvature"
    ),
    derivative!(
        "der(state.filter_rate.current_x)",
        448,
        48,
        "Time derivative of state.filter_rate.current_x"
    ),
    derivative!(
        "der(state.filter_rate.current_y)",
        449,
        49,
        "Time derivative of state.filter_rate.current_y"
    ),
    derivative!(
        "der(state.filter_rate.current_z)",
        450,
        50,
        "Time derivative of state.filter_rate.current_z"
    ),
    derivative!(
        "der(state.filter_rate.envelope_c0)",
        451,
        51,
        "Time derivative of state.filter_rate.envelope_c0"
    ),
    derivative!(
        "der(state.filter_rate.envelope_c1)",
        452,
        52,
        "Time derivative of state.filter_rate.envelope_c1"
    ),
    derivative!(
        "der(state.filter_rate.envelope_c2)",
        453,
        53,
        "Time derivative of state.filter_rate.envelope_c2"
    ),
    derivative!(
        "der(state.filter_rate.curvature[1])",
        454,
        54,
        "Time derivative of state.filter_rate.curvature[1]"
    ),
    derivative!(
        "der(state.filter_rate.curvature[2])",
        455,
        55,
        "Time derivative of state.filter_rate.curvature[2]"
    ),
    derivative!(
        "der(state.filter_rate.curvature[3])",
        456,
        56,
        "Time derivative of state.filter_rate.curvature[3]"
    ),
    derivative!(
        "der(state.filter_rate.curvature[4])",
        457,
        57,
        "Time derivative of state.filter_rate.curvature[4]"
    ),
    derivative!(
        "der(state.filter_rate.curvature[5])",
        458,
        58,
        "Time derivative of state.filter_rate.curvature[5]"
    ),
    derivative!(
        "der(state.filter_rate.curvature[6])",
        459,
        59,
        "Time derivative of state.filter_rate.curvature[6]"
    ),
    derivative!(
        "der(state.filter_rate.curvature[7])",
        460,
        60,
        "Time derivative of state.filter_rate.curvature[7]"
    ),
    derivative!(
        "der(state.filter_rate.curvature[8])",
        461,
        61,
        "Time derivative of state.filter_rate.curvature[8]"
    ),
    derivative!(
        "der(state.energy.fluid)",
        462,
        62,
        "Time derivative of state.energy.fluid"
    ),
    derivative!(
        "der(state.energy.actuation)",
        463,
        63,
        "Time derivative of state.energy.actuation"
    ),
    derivative!(
        "der(state.water[1])",
        464,
        64,
        "Time derivative of state.water[1]"
    ),
    derivative!(
        "der(state.water[2])",
        465,
        65,
        "Time derivative of state.water[2]"
    ),
    derivative!(
        "der(state.water[3])",
        466,
        66,
        "Time derivative of state.water[3]"
    ),
];

/// Every variable, in table order.
pub fn variables() -> &'static [Variable] {
    TABLE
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
    TABLE
        .iter()
        .find(|v| v.var_type == var_type && v.value_reference == value_reference)
}

/// A GUID derived from the content of the table (change the interface, the GUID changes).
pub fn guid() -> &'static str {
    static GUID: OnceLock<String> = OnceLock::new();
    GUID.get_or_init(|| guid_of(TABLE))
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
        let names: HashSet<_> = TABLE.iter().map(|v| v.name).collect();
        let vrs: HashSet<_> = TABLE.iter().map(|v| v.value_reference).collect();
        assert_eq!(names.len(), TABLE.len());
        assert_eq!(vrs.len(), TABLE.len());
    }

    #[test]
    fn start_values_lie_within_bounds_and_accessors_round_trip() {
        for v in TABLE {
            if let Some(s) = start_value(v) {
                assert!(
                    v.var_type == VarType::Boolean || v.in_range(s),
                    "{} start {s}",
                    v.name
                );
            }
            if let Access::Parameter { get, set } = v.access {
                let mut p = Params::default();
                let x = get(&p);
                set(&mut p, x);
                assert_eq!(p, Params::default(), "{}", v.name);
            }
        }
        let f = TABLE.iter().find(|v| v.name == "gait.frequency").unwrap();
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
}
