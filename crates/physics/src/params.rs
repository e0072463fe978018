//! Model parameters, gait inputs and their validation (docs/model.md §2, 3, 5, 9).
//!
//! Every default is that of docs/model.md. Validation names the offending field and value
//! and never panics.
use serde::{Deserialize, Serialize};

use super::ModelError;
use super::layout::{self, GAIT_INPUTS, N_FILTERS};
use super::profile::BodyProfile;

/// Body dimensions and density (docs/model.md §2). Lengths in m, density in kg/m^3.
///
/// With a [`BodyProfile`] the sections come from its table and the six
/// parametric shape fields (`head_length` to `tail_half_height`) are ignored
/// (docs/model.md §2.4); `length`, `density` and `ballast_offset` still apply.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BodyParams {
    /// L, m.
    pub length: f64,
    /// l_h, m: length of the half-ellipsoid head.
    pub head_length: f64,
    /// a_h, m: in-plane half-width at the end of the head.
    pub head_half_width: f64,
    /// b_h, m: vertical half-height at the end of the head.
    pub head_half_height: f64,
    /// a_t, m: in-plane half-width at the tail tip.
    pub tail_half_width: f64,
    /// b_t, m: vertical half-height at the tail tip.
    pub tail_half_height: f64,
    /// rho_b, kg/m^3.
    pub density: f64,
    /// delta: the sections' mass centres lie this far below the backbone, along -t3, m
    /// (the ballast, docs/model.md §3-D 2).
    pub ballast_offset: f64,
    /// A tabulated body (docs/model.md §2.4); None: the parametric body of docs/model.md §2.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<BodyProfile>,
}

impl Default for BodyParams {
    fn default() -> Self {
        BodyParams {
            length: 1.0,
            head_length: 0.10,
            head_half_width: 0.04,
            head_half_height: 0.06,
            tail_half_width: 0.01,
            tail_half_height: 0.04,
            density: 1000.0,
            ballast_offset: 0.005,
            profile: None,
        }
    }
}

impl BodyParams {
    /// The largest half-height of the body, m.
    pub fn max_half_height(&self) -> f64 {
        match &self.profile {
            Some(p) => p.max_half_height() * self.length,
            None => self.head_half_height.max(self.tail_half_height),
        }
    }

    /// Checks the body's fields; the parametric shape only without a profile
    /// (which replaces it), the table's rules with one.
    pub fn validate(&self) -> Result<(), ModelError> {
        positive("body.length", self.length)?;
        match &self.profile {
            Some(p) => p
                .check()
                .map_err(|e| ModelError::InvalidProfile(e.to_string()))?,
            None => self.validate_parametric_shape()?,
        }
        positive("body.density", self.density)?;
        finite("body.ballast_offset", self.ballast_offset)?;
        require(
            "body.ballast_offset",
            self.ballast_offset,
            self.ballast_offset.abs() < self.max_half_height(),
            "must be smaller than the body's half-height",
        )
    }

    fn validate_parametric_shape(&self) -> Result<(), ModelError> {
        positive("body.head_length", self.head_length)?;
        require(
            "body.head_length",
            self.head_length,
            self.head_length < self.length,
            "must be shorter than body.length",
        )?;
        positive("body.head_half_width", self.head_half_width)?;
        positive("body.head_half_height", self.head_half_height)?;
        positive("body.tail_half_width", self.tail_half_width)?;
        positive("body.tail_half_height", self.tail_half_height)
    }
}

/// The surrounding fluid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FluidParams {
    /// rho, kg/m^3.
    pub density: f64,
    /// nu, m^2/s.
    pub kinematic_viscosity: f64,
    /// g, m/s^2 (gravity is -g e3, docs/model.md §3-D 1).
    pub gravity: f64,
}

impl Default for FluidParams {
    fn default() -> Self {
        FluidParams {
            density: 1000.0,
            kinematic_viscosity: 1e-6,
            gravity: 9.81,
        }
    }
}

/// Fluid-load coefficients and switches (docs/model.md §5).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HydroParams {
    /// C_d2: transverse drag coefficient.
    pub cd2: f64,
    /// C_p: nose pressure-drag coefficient.
    pub cp: f64,
    /// k: axial added-mass coefficient of the head (Lamb).
    pub k_axial: f64,
    /// Re_tr: laminar/turbulent transition of the local Reynolds number.
    pub re_transition: f64,
    /// Blasius coefficient of C_f = c Re_X^(-1/2) (0.664); 0 switches friction off below Re_tr.
    pub cf_laminar: f64,
    /// Turbulent coefficient of C_f = c Re_X^(-1/5) (0.0592); 0 switches friction off above Re_tr.
    pub cf_turbulent: f64,
    /// Multiplier of the whole friction law C_f (both regimes), fitted by `eel calibrate`; 1 is the law as written.
    pub cf_scale: f64,
    /// The Lighthill tail force F_rT on/off.
    pub tail_force: bool,
}

impl Default for HydroParams {
    fn default() -> Self {
        HydroParams {
            cd2: 1.98,
            cp: 0.036,
            k_axial: 0.32,
            re_transition: 5e5,
            cf_laminar: 0.664,
            cf_turbulent: 0.0592,
            cf_scale: 1.0,
            tail_force: true,
        }
    }
}

/// Which curvature law drives the body: the table of laws is in `gait/laws/mod.rs`.
pub use super::gait::laws::GaitLaw;
pub use super::gait::laws::control_points::CONTROL_POINTS;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GaitParams {
    pub law: GaitLaw,
    /// tau, s: time constant of the critically damped input filters.
    pub time_constant: f64,
}

impl Default for GaitParams {
    fn default() -> Self {
        GaitParams {
            law: GaitLaw::LateralDeflection,
            time_constant: 0.1,
        }
    }
}

/// Discretisation and integrator settings (docs/model.md §9).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SolverParams {
    /// N: number of cells along the body.
    pub cells: usize,
    pub rel_tol: f64,
    pub abs_tol: f64,
    /// Largest internal step, s.
    pub max_step: f64,
    /// Whether, between changes of inputs, parameters or state, the integrator's
    /// steps go past the communication points, the state there being interpolated
    /// (docs/model.md, "Communication points"); off, every step ends on them.
    pub step_past_communication_points: bool,
}

impl Default for SolverParams {
    fn default() -> Self {
        SolverParams {
            cells: 100,
            rel_tol: 1e-6,
            abs_tol: 1e-9,
            max_step: 0.05,
            step_past_communication_points: false,
        }
    }
}

/// Initial pose and speed; the body starts straight.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct InitialParams {
    /// Nose position, m (z up).
    pub x: f64,
    pub y: f64,
    pub z: f64,
    /// Yaw of the nose direction, rad from e1.
    pub heading: f64,
    /// Pitch (nose up positive) and roll (right side down positive), rad (docs/model.md §3-D 1).
    pub pitch: f64,
    pub roll: f64,
    /// Speed along the nose direction, over ground, m/s.
    pub speed: f64,
}

/// Everything fixed for a run (a few fields are tunable, see [`Tunables`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    pub body: BodyParams,
    pub fluid: FluidParams,
    pub hydro: HydroParams,
    pub gait: GaitParams,
    pub solver: SolverParams,
    pub initial: InitialParams,
}

/// The parameters that may change during a run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tunables {
    pub cd2: f64,
    pub cp: f64,
    pub time_constant: f64,
}

/// Smallest and largest number of cells accepted.
pub const CELLS_RANGE: (usize, usize) = (8, 4000);

fn require(
    name: &'static str,
    value: f64,
    ok: bool,
    reason: &'static str,
) -> Result<(), ModelError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(ModelError::InvalidParameter {
            name,
            value,
            reason,
        })
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), ModelError> {
    require(name, value, value > 0.0, "must be finite and > 0")
}

fn non_negative(name: &'static str, value: f64) -> Result<(), ModelError> {
    require(name, value, value >= 0.0, "must be finite and >= 0")
}

fn finite(name: &'static str, value: f64) -> Result<(), ModelError> {
    require(name, value, true, "must be finite")
}

impl Tunables {
    pub fn validate(&self) -> Result<(), ModelError> {
        non_negative("hydro.cd2", self.cd2)?;
        non_negative("hydro.cp", self.cp)?;
        positive("gait.time_constant", self.time_constant)
    }
}

impl Params {
    pub fn tunables(&self) -> Tunables {
        Tunables {
            cd2: self.hydro.cd2,
            cp: self.hydro.cp,
            time_constant: self.gait.time_constant,
        }
    }

    pub fn set_tunables(&mut self, t: Tunables) {
        self.hydro.cd2 = t.cd2;
        self.hydro.cp = t.cp;
        self.gait.time_constant = t.time_constant;
    }

    /// Checks every field; the first offence is reported with its name and value.
    pub fn validate(&self) -> Result<(), ModelError> {
        self.body.validate()?;
        positive("fluid.density", self.fluid.density)?;
        positive("fluid.kinematic_viscosity", self.fluid.kinematic_viscosity)?;
        non_negative("fluid.gravity", self.fluid.gravity)?;
        let h = &self.hydro;
        non_negative("hydro.k_axial", h.k_axial)?;
        positive("hydro.re_transition", h.re_transition)?;
        non_negative("hydro.cf_laminar", h.cf_laminar)?;
        non_negative("hydro.cf_turbulent", h.cf_turbulent)?;
        non_negative("hydro.cf_scale", h.cf_scale)?;
        self.tunables().validate()?;
        let s = &self.solver;
        let cells = s.cells as f64;
        require(
            "solver.cells",
            cells,
            (CELLS_RANGE.0..=CELLS_RANGE.1).contains(&s.cells),
            "must be between 8 and 4000",
        )?;
        require(
            "solver.rel_tol",
            s.rel_tol,
            s.rel_tol > 0.0 && s.rel_tol < 1.0,
            "must lie in (0, 1)",
        )?;
        require(
            "solver.abs_tol",
            s.abs_tol,
            s.abs_tol > 0.0 && s.abs_tol < 1.0,
            "must lie in (0, 1)",
        )?;
        positive("solver.max_step", s.max_step)?;
        finite("initial.x", self.initial.x)?;
        finite("initial.y", self.initial.y)?;
        finite("initial.z", self.initial.z)?;
        finite("initial.heading", self.initial.heading)?;
        finite("initial.pitch", self.initial.pitch)?;
        finite("initial.roll", self.initial.roll)?;
        finite("initial.speed", self.initial.speed)
    }
}

/// The gait inputs (docs/model.md §3), held between calls to `advance_to`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GaitInputs {
    /// A, m (law 1).
    pub amplitude: f64,
    /// K0, 1/m (law 2).
    pub curvature_amplitude: f64,
    /// alpha: envelope growth towards the tail (both laws).
    pub alpha: f64,
    /// lambda, m.
    pub wavelength: f64,
    /// f = 1/T, Hz; negative: the wave travels head-wards.
    pub frequency: f64,
    /// K_turn, 1/m: uniform curvature added to the wave.
    pub turn_curvature: f64,
    /// B, m: vertical deflection amplitude (law 1, docs/model.md §3-D 3).
    pub pitch_amplitude: f64,
    /// K0_p, 1/m: pitch-plane curvature amplitude (law 2).
    pub pitch_curvature_amplitude: f64,
    /// phi_p, rad: phase lag of the pitch wave behind the yaw wave.
    pub pitch_phase: f64,
    /// K_dive, 1/m: uniform pitch-plane curvature; > 0 dives.
    pub dive_curvature: f64,
    /// U_c: the water's velocity, world frame, m/s.
    pub current_x: f64,
    pub current_y: f64,
    pub current_z: f64,
    /// e0, e1, e2: law 3's envelope E(s) = (e0 + e1 s + e2 s^2) / (e0 + e1 + e2), s = X/L;
    /// dimensionless. Their sum must stay positive (see
    /// [`MIN_ENVELOPE_NORMALISATION`](crate::gait::laws::polynomial_envelope::MIN_ENVELOPE_NORMALISATION)).
    pub envelope_c0: f64,
    pub envelope_c1: f64,
    pub envelope_c2: f64,
    /// Law 4's curvatures at the control points X = (i - 1) L / 7, i = 1..8, 1/m.
    pub curvature: [f64; CONTROL_POINTS],
}

impl Default for GaitInputs {
    /// The paper's initial gait (table 1): A = 0.08 m, alpha = 3, lambda = 1 m, T = 0.75 s.
    fn default() -> Self {
        GaitInputs {
            amplitude: 0.08,
            curvature_amplitude: 0.0,
            alpha: 3.0,
            wavelength: 1.0,
            frequency: 1.0 / 0.75,
            turn_curvature: 0.0,
            pitch_amplitude: 0.0,
            pitch_curvature_amplitude: 0.0,
            pitch_phase: 0.0,
            dive_curvature: 0.0,
            current_x: 0.0,
            current_y: 0.0,
            current_z: 0.0,
            envelope_c0: 1.0,
            envelope_c1: 0.0,
            envelope_c2: 0.0,
            curvature: [0.0; CONTROL_POINTS],
        }
    }
}

impl GaitInputs {
    /// The paper's optimised gait (table 1): A = 0.06 m, alpha = 3.4, lambda = 0.52 m, T = 0.65 s.
    pub fn paper_optimised() -> Self {
        GaitInputs {
            amplitude: 0.06,
            alpha: 3.4,
            wavelength: 0.52,
            frequency: 1.0 / 0.65,
            ..Self::default()
        }
    }

    /// All inputs off: the body stays straight.
    pub fn at_rest() -> Self {
        GaitInputs {
            amplitude: 0.0,
            curvature_amplitude: 0.0,
            turn_curvature: 0.0,
            ..Self::default()
        }
    }

    /// The values as an array in filter order (the declaration of
    /// [`crate::layout`]): A, K0, alpha, lambda, f, K_turn, B, K0_p, phi_p,
    /// K_dive, U_c (x, y, z), e0, e1, e2, the eight control-point curvatures.
    pub fn to_array(&self) -> [f64; N_FILTERS] {
        layout::values(self)
    }

    /// The water's velocity, world frame, m/s.
    pub fn current(&self) -> [f64; 3] {
        [self.current_x, self.current_y, self.current_z]
    }

    pub fn validate(&self) -> Result<(), ModelError> {
        for input in &GAIT_INPUTS {
            let value = (input.get)(self);
            if !value.is_finite() {
                return Err(ModelError::InvalidInput {
                    name: input.name,
                    value,
                    reason: "must be finite",
                });
            }
        }
        if self.wavelength <= 0.0 {
            return Err(ModelError::InvalidInput {
                name: "gait.wavelength",
                value: self.wavelength,
                reason: "must be > 0",
            });
        }
        // Every law's checks, not only the law in use: GaitInputs does not know
        // which law is in use, and a switch of law must never meet inputs that
        // law refuses (a singular envelope, say).
        GaitLaw::validate_inputs(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_errors_name_the_field() {
        Params::default().validate().unwrap();
        let mut p = Params::default();
        p.body.head_length = 2.0;
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("body.head_length") && e.contains('2'), "{e}");
        let mut p = Params::default();
        p.solver.cells = 3;
        assert!(
            p.validate()
                .unwrap_err()
                .to_string()
                .contains("solver.cells")
        );
        let mut p = Params::default();
        p.fluid.density = f64::NAN;
        assert!(
            p.validate()
                .unwrap_err()
                .to_string()
                .contains("fluid.density")
        );
        let mut p = Params::default();
        p.hydro.cf_scale = -1.0;
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("hydro.cf_scale") && e.contains("-1"), "{e}");
        let g = GaitInputs {
            wavelength: 0.0,
            ..GaitInputs::default()
        };
        assert!(
            g.validate()
                .unwrap_err()
                .to_string()
                .contains("gait.wavelength")
        );
    }
}
