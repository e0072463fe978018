//! The design variables D = {A, alpha, lambda, T} of gait law 1 (paper section 3.2,
//! docs/model.md §3) and their bound box (paper table 1).
use serde::{Deserialize, Serialize};

use eel_physics::GaitInputs;

/// Number of design variables.
pub const DIM: usize = 4;

/// Names of the design variables, in vector order.
pub const NAMES: [&str; DIM] = ["amplitude", "alpha", "wavelength", "period"];

/// One gait of law 1: y = A e^{alpha (X/L - 1)} sin(2 pi (X/lambda - t/T)).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// A, m.
    pub amplitude: f64,
    /// alpha: envelope growth towards the tail.
    pub alpha: f64,
    /// lambda, m.
    pub wavelength: f64,
    /// T, s.
    pub period: f64,
}

impl Design {
    /// The paper's initial gait (table 1).
    pub const PAPER_INITIAL: Design = Design {
        amplitude: 0.08,
        alpha: 3.0,
        wavelength: 1.0,
        period: 0.75,
    };

    pub fn to_array(self) -> [f64; DIM] {
        [self.amplitude, self.alpha, self.wavelength, self.period]
    }

    pub fn from_array(x: [f64; DIM]) -> Self {
        Design {
            amplitude: x[0],
            alpha: x[1],
            wavelength: x[2],
            period: x[3],
        }
    }

    /// The model inputs of this gait: law 1 uses A, alpha, lambda and f = 1/T; the
    /// curvature amplitude and turning term stay 0.
    pub fn gait_inputs(self) -> GaitInputs {
        GaitInputs {
            amplitude: self.amplitude,
            curvature_amplitude: 0.0,
            alpha: self.alpha,
            wavelength: self.wavelength,
            frequency: 1.0 / self.period,
            turn_curvature: 0.0,
            ..GaitInputs::at_rest()
        }
    }

    /// The bit patterns of the four values: equal keys mean identical designs
    /// (used to evaluate each design once).
    pub fn key(self) -> [u64; DIM] {
        self.to_array().map(f64::to_bits)
    }
}

/// Closed box L_i <= D <= L_s of the design variables.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    pub lower: Design,
    pub upper: Design,
}

impl Default for Bounds {
    /// The paper's table 1.
    fn default() -> Self {
        Bounds {
            lower: Design {
                amplitude: 0.05,
                alpha: 2.5,
                wavelength: 0.5,
                period: 0.5,
            },
            upper: Design {
                amplitude: 0.12,
                alpha: 3.5,
                wavelength: 1.5,
                period: 1.0,
            },
        }
    }
}

/// A bound box that cannot be searched.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BoundsError {
    #[error("bounds of {name}: lower {lower} and upper {upper} must be finite with lower < upper")]
    Empty {
        name: &'static str,
        lower: f64,
        upper: f64,
    },
    #[error(
        "bounds of {name}: lower {lower} must be > 0 (a wavelength or period of 0 is meaningless)"
    )]
    NotPositive { name: &'static str, lower: f64 },
    #[error("initial {name} = {value} lies outside its bounds [{lower}, {upper}]")]
    InitialOutside {
        name: &'static str,
        value: f64,
        lower: f64,
        upper: f64,
    },
}

impl Bounds {
    pub fn lower_array(&self) -> [f64; DIM] {
        self.lower.to_array()
    }

    pub fn upper_array(&self) -> [f64; DIM] {
        self.upper.to_array()
    }

    /// Checks the box is non-empty and, for lambda and T, positive.
    pub fn validate(&self) -> Result<(), BoundsError> {
        let (lo, hi) = (self.lower_array(), self.upper_array());
        for i in 0..DIM {
            if !(lo[i].is_finite() && hi[i].is_finite() && lo[i] < hi[i]) {
                return Err(BoundsError::Empty {
                    name: NAMES[i],
                    lower: lo[i],
                    upper: hi[i],
                });
            }
        }
        for i in [2, 3] {
            if lo[i] <= 0.0 {
                return Err(BoundsError::NotPositive {
                    name: NAMES[i],
                    lower: lo[i],
                });
            }
        }
        Ok(())
    }

    /// Checks `design` lies inside the box.
    pub fn check_inside(&self, design: &Design) -> Result<(), BoundsError> {
        let (lo, hi, x) = (self.lower_array(), self.upper_array(), design.to_array());
        for i in 0..DIM {
            if !(x[i] >= lo[i] && x[i] <= hi[i]) {
                return Err(BoundsError::InitialOutside {
                    name: NAMES[i],
                    value: x[i],
                    lower: lo[i],
                    upper: hi[i],
                });
            }
        }
        Ok(())
    }

    pub fn contains(&self, design: &Design) -> bool {
        self.check_inside(design).is_ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_bounds_contain_the_paper_initial_design() {
        let b = Bounds::default();
        b.validate().unwrap();
        assert!(b.contains(&Design::PAPER_INITIAL));
        let g = Design::PAPER_INITIAL.gait_inputs();
        assert_eq!(g.frequency, 1.0 / 0.75);
        assert_eq!(
            Design::from_array(Design::PAPER_INITIAL.to_array()),
            Design::PAPER_INITIAL
        );
    }

    #[test]
    fn empty_or_non_positive_bounds_are_rejected_by_name() {
        let mut b = Bounds::default();
        b.upper.alpha = 2.0;
        assert!(b.validate().unwrap_err().to_string().contains("alpha"));
        let mut b = Bounds::default();
        b.lower.period = 0.0;
        assert!(b.validate().unwrap_err().to_string().contains("period"));
    }
}
