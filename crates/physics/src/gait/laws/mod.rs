//! The curvature laws (docs/model.md §3), each a type implementing [`CurvatureLaw`] in
//! a file of its own, and their table (`laws!` below): the code of the FMU's
//! `gait.law`, the name in configuration files, the description, and the type.
//!
//! Adding a law is its file here (the type, its [`CurvatureLaw`] implementation and its
//! tests, at least that its jets' time derivatives match finite differences), one line
//! in the table, and its paragraph in docs/model.md §3. The table makes the
//! [`GaitLaw`] enum, the FMU's description and range of `gait.law`, and [`LawJets`],
//! whose one `match` per operation sends each law to its own monomorphised code, so
//! that the cell loops of every law are inlined as if it were the only one.
use serde::{Deserialize, Serialize};

use super::{Filters, Strain, Wave};
use crate::ModelError;
use crate::math::Real;
use crate::params::GaitInputs;

mod exponential;
#[cfg(test)]
pub(crate) mod testing;

/// One curvature law over the scalar `T`: its time-dependent coefficients at one
/// instant, built once per evaluation from the filters' jets and shared by every cell.
///
/// Only [`Self::new`] and [`Self::strain`] are required. A law that advances along the
/// body by a recurrence overrides [`Self::strain_along`] and then also
/// [`Self::strain_values_along`], by the value parts of the same operations, so that
/// both give the same numbers to the last bit (a test holds every law in the table
/// to that).
pub trait CurvatureLaw<T: Real>: Copy + std::fmt::Debug {
    /// The law's coefficients from the filters' jets and the wave, for a body of
    /// `length` metres.
    fn new(filters: &Filters<'_, T>, wave: &Wave<T>, length: f64) -> Self;

    /// K2, K3 at X = `x` and their two time derivatives, 1/m, the dive and turn
    /// curvatures included: each law adds them inside its own sums, where they cost
    /// nothing more (a law without a pitch wave hands K_dive over as it is), which
    /// one addition after the law's would not.
    fn strain(&self, wave: &Wave<T>, x: f64) -> Strain<T>;

    /// [`Self::strain`] at x0, x0 + h, ..., one per element of `out`.
    #[inline]
    fn strain_along(&self, wave: &Wave<T>, x0: f64, h: f64, out: &mut [Strain<T>]) {
        for (i, k) in out.iter_mut().enumerate() {
            *k = self.strain(wave, x0 + i as f64 * h);
        }
    }

    /// The values of K2 and K3 of [`Self::strain_along`], `cells` of them, handed to
    /// `each` in order.
    #[inline]
    fn strain_values_along(
        &self,
        wave: &Wave<T>,
        x0: f64,
        h: f64,
        cells: usize,
        mut each: impl FnMut(T, T),
    ) {
        for i in 0..cells {
            let k = self.strain(wave, x0 + i as f64 * h);
            each(k.k2.v, k.k3.v);
        }
    }

    /// The checks of the inputs that this law needs beyond each being finite; none
    /// by default.
    #[inline]
    fn validate(_inputs: &GaitInputs) -> Result<(), ModelError> {
        Ok(())
    }

    /// The lateral deflection y(X, t), m, of a law that imposes one; None for a law
    /// that imposes the curvature itself.
    #[inline]
    fn deflection(&self, _wave: &Wave<T>, _x: f64) -> Option<f64> {
        None
    }

    /// The inputs that shape the yaw plane under this law, in words (the CLI's plot
    /// title).
    fn yaw_summary(inputs: &GaitInputs) -> String;

    /// The input that shapes the pitch wave under this law, as (symbol, value, unit);
    /// None when the law has no pitch wave.
    fn pitch_summary(inputs: &GaitInputs) -> Option<(&'static str, f64, &'static str)>;
}

/// The table of laws: for each, its doc, its code, its variant of [`GaitLaw`] (whose
/// snake-case name is the configuration files' name), its file and type, and its
/// description.
macro_rules! laws {
    ($(
        $(#[$doc:meta])*
        $code:literal => $variant:ident($module:ident::$law:ident, $description:literal),
    )+) => {
        $(pub mod $module;)+

        /// Which curvature law drives the body (docs/model.md §3).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
        #[serde(rename_all = "snake_case")]
        pub enum GaitLaw {
            $($(#[$doc])* $variant,)+
        }

        impl GaitLaw {
            /// Every law, in the order of their codes.
            pub const ALL: &'static [GaitLaw] = &[$(GaitLaw::$variant),+];

            /// The FMU's description of `gait.law`: every code with its law.
            pub const DESCRIPTION: &'static str =
                concat!("Curvature law: ", laws!(@list $($code $description),+));

            /// The FMU's integer code.
            pub const fn code(self) -> i32 {
                match self {
                    $(GaitLaw::$variant => $code,)+
                }
            }

            #[inline]
            pub fn from_code(code: i32) -> Result<Self, ModelError> {
                match code {
                    $($code => Ok(GaitLaw::$variant),)+
                    _ => Err(ModelError::InvalidParameter {
                        name: "gait.law",
                        value: code as f64,
                        reason: concat!("must be one of ", laws!(@list $($code $description),+)),
                    }),
                }
            }

            /// The law's description, as in [`Self::DESCRIPTION`].
            #[inline]
            pub fn description(self) -> &'static str {
                match self {
                    $(GaitLaw::$variant => $description,)+
                }
            }

            /// Every law's [`CurvatureLaw::validate`], in the order of their codes.
            pub fn validate_inputs(inputs: &GaitInputs) -> Result<(), ModelError> {
                $(<$module::$law<f64> as CurvatureLaw<f64>>::validate(inputs)?;)+
                Ok(())
            }

            /// See [`CurvatureLaw::yaw_summary`].
            #[inline]
            pub fn yaw_summary(self, inputs: &GaitInputs) -> String {
                match self {
                    $(GaitLaw::$variant => {
                        <$module::$law<f64> as CurvatureLaw<f64>>::yaw_summary(inputs)
                    })+
                }
            }

            /// See [`CurvatureLaw::pitch_summary`].
            #[inline]
            pub fn pitch_summary(
                self,
                inputs: &GaitInputs,
            ) -> Option<(&'static str, f64, &'static str)> {
                match self {
                    $(GaitLaw::$variant => {
                        <$module::$law<f64> as CurvatureLaw<f64>>::pitch_summary(inputs)
                    })+
                }
            }
        }

        /// The coefficients of the law in force, one variant per law.
        #[derive(Clone, Copy, Debug)]
        pub enum LawJets<T: Real> {
            $($variant($module::$law<T>),)+
        }

        // Each operation is one function per scalar whose arms have their law's code
        // inlined, the cell loops included: not #[inline] themselves, so that they are
        // compiled once, out of line, as the single functions that served every law
        // before (docs/speed-baseline.md counts the instructions).
        impl<T: Real> LawJets<T> {
            pub fn new(law: GaitLaw, filters: &Filters<'_, T>, wave: &Wave<T>, length: f64) -> Self {
                match law {
                    $(GaitLaw::$variant => LawJets::$variant(CurvatureLaw::new(filters, wave, length)),)+
                }
            }

            pub fn strain(&self, wave: &Wave<T>, x: f64) -> Strain<T> {
                match self {
                    $(LawJets::$variant(law) => law.strain(wave, x),)+
                }
            }

            pub fn strain_along(&self, wave: &Wave<T>, x0: f64, h: f64, out: &mut [Strain<T>]) {
                match self {
                    $(LawJets::$variant(law) => law.strain_along(wave, x0, h, out),)+
                }
            }

            pub fn strain_values_along(
                &self,
                wave: &Wave<T>,
                x0: f64,
                h: f64,
                cells: usize,
                each: impl FnMut(T, T),
            ) {
                match self {
                    $(LawJets::$variant(law) => law.strain_values_along(wave, x0, h, cells, each),)+
                }
            }

            pub fn deflection(&self, wave: &Wave<T>, x: f64) -> Option<f64> {
                match self {
                    $(LawJets::$variant(law) => law.deflection(wave, x),)+
                }
            }
        }
    };
    (@list $code:literal $description:literal $(, $codes:literal $descriptions:literal)*) => {
        concat!($code, " ", $description $(, ", ", $codes, " ", $descriptions)*)
    };
}

laws! {
    /// Law 1: kappa = d2y/dX2 of Tytell's lateral deflection y = A e^{alpha(X/L-1)} sin(kX - phi).
    1 => LateralDeflection(lateral_deflection::LateralDeflection, "lateral deflection (Tytell)"),
    /// Law 2: kappa = K0 e^{alpha(X/L-1)} sin(kX - phi).
    2 => CurvatureWave(curvature_wave::CurvatureWave, "curvature wave"),
    /// Law 3: kappa = d2y/dX2 of y = A E(X/L) sin(kX - phi), with the polynomial envelope
    /// E(s) = (e0 + e1 s + e2 s^2) / (e0 + e1 + e2).
    3 => PolynomialEnvelope(polynomial_envelope::PolynomialEnvelope, "polynomial envelope (deflection A E(X/L) sin)"),
    /// Law 4: kappa is the not-a-knot cubic spline through the curvatures at eight
    /// control points X = (i - 1) L / 7.
    4 => ControlPoints(control_points::ControlPoints, "curvature at eight control points (not-a-knot cubic spline)"),
}

impl GaitLaw {
    /// The smallest and the largest code, the FMU's range of `gait.law`.
    pub const FIRST_CODE: i32 = 1;
    pub const LAST_CODE: i32 = GaitLaw::ALL.len() as i32;
}

// The codes are 1, 2, ... in the table's order, so that the FMU's range check of
// `gait.law` (FIRST_CODE..=LAST_CODE) admits exactly the codes of a law.
const _: () = {
    let mut i = 0;
    while i < GaitLaw::ALL.len() {
        assert!(GaitLaw::ALL[i].code() == GaitLaw::FIRST_CODE + i as i32);
        i += 1;
    }
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_code_names_its_law_and_no_other_code_does() {
        for &law in GaitLaw::ALL {
            assert_eq!(GaitLaw::from_code(law.code()).unwrap(), law);
            let entry = format!("{} {}", law.code(), law.description());
            assert!(GaitLaw::DESCRIPTION.contains(&entry), "{entry}");
        }
        for code in [GaitLaw::FIRST_CODE - 1, GaitLaw::LAST_CODE + 1] {
            let err = GaitLaw::from_code(code).unwrap_err().to_string();
            assert!(
                err.contains("gait.law") && err.contains("1 lateral deflection"),
                "{err}"
            );
        }
    }

    #[test]
    fn the_description_lists_the_laws_in_order() {
        assert_eq!(
            GaitLaw::DESCRIPTION,
            "Curvature law: 1 lateral deflection (Tytell), 2 curvature wave, 3 polynomial \
             envelope (deflection A E(X/L) sin), 4 curvature at eight control points \
             (not-a-knot cubic spline)"
        );
    }
}
