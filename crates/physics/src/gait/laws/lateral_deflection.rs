//! Law 1 (docs/model.md §3): the curvature is d2y/dX2 of Tytell's lateral deflection
//! y = A e^{alpha(X/L-1)} sin(kX - phi), and in the pitch plane K2 = -d2z/dX2 of
//! z = B e^{alpha(X/L-1)} sin(kX - phi - phi_p) (docs/model.md §3-D 3).
use super::CurvatureLaw;
use super::exponential::{self, ExponentialWaves};
use crate::gait::{AMPLITUDE, Filters, PITCH_AMPLITUDE, Strain, Wave};
use crate::jet::Jet;
use crate::math::Real;
use crate::params::GaitInputs;

#[derive(Clone, Copy, Debug)]
pub struct LateralDeflection<T: Real> {
    waves: ExponentialWaves<T>,
    /// A, m, for the deflection.
    amplitude: Jet<T>,
}

impl<T: Real> CurvatureLaw<T> for LateralDeflection<T> {
    #[inline]
    fn new(filters: &Filters<'_, T>, wave: &Wave<T>, length: f64) -> Self {
        let (alpha, alpha_per_length) = exponential::growth(filters, length);
        let wavenumber = wave.wavenumber;
        // K = d2y/dX2 = A e^{..} [((alpha/L)^2 - k^2) sin + 2 (alpha/L) k cos].
        let law_one = |a: Jet<T>| {
            let c_sin = alpha_per_length * alpha_per_length - wavenumber * wavenumber;
            let c_cos = (alpha_per_length * wavenumber).scale(2.0);
            (a * c_sin, a * c_cos)
        };
        // K2 = -d2z/dX2 (docs/model.md §3-D 3).
        let (ps, pc) = law_one(filters.jet(PITCH_AMPLITUDE));
        LateralDeflection {
            waves: ExponentialWaves::new(
                filters,
                (alpha, alpha_per_length),
                law_one(filters.jet(AMPLITUDE)),
                (-ps, -pc),
            ),
            amplitude: filters.jet(AMPLITUDE),
        }
    }

    #[inline]
    fn strain(&self, wave: &Wave<T>, x: f64) -> Strain<T> {
        self.waves.strain(wave, x)
    }

    #[inline]
    fn strain_along(&self, wave: &Wave<T>, x0: f64, h: f64, out: &mut [Strain<T>]) {
        self.waves.strain_along(wave, x0, h, out);
    }

    #[inline]
    fn strain_values_along(
        &self,
        wave: &Wave<T>,
        x0: f64,
        h: f64,
        cells: usize,
        each: impl FnMut(T, T),
    ) {
        self.waves.strain_values_along(wave, x0, h, cells, each);
    }

    #[inline]
    fn deflection(&self, wave: &Wave<T>, x: f64) -> Option<f64> {
        let waves = &self.waves;
        let envelope = (waves.alpha_per_length.v.re() * x - waves.alpha.v.re()).exp();
        let sin = (wave.wavenumber.v.re() * x - wave.phase.v.re()).sin();
        Some(self.amplitude.v.re() * envelope * sin)
    }

    #[inline]
    fn yaw_summary(inputs: &GaitInputs) -> String {
        format!("A = {} m", inputs.amplitude)
    }

    #[inline]
    fn pitch_summary(inputs: &GaitInputs) -> Option<(&'static str, f64, &'static str)> {
        Some(("B", inputs.pitch_amplitude, "m"))
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::*;
    use crate::gait::*;
    use std::f64::consts::TAU;

    /// z(X) of the pitch plane: B e^{alpha(X/L-1)} sin(kX - phi - phi_p).
    fn vertical_deflection(v: &[f64; N_FILTERS], x: f64) -> f64 {
        let k = TAU / v[WAVELENGTH];
        v[PITCH_AMPLITUDE] * (v[ALPHA] * (x - 1.0)).exp() * (k * x - 0.7 - v[PITCH_PHASE]).sin()
    }

    #[test]
    fn law_one_is_the_second_derivative_of_the_deflection_in_both_planes() {
        let v = both_planes();
        let g = jets(GaitLaw::LateralDeflection, &v, &[0.0; N_FILTERS]);
        let h = 1e-4;
        for &x in &[0.1, 0.5, 0.93] {
            let y = |x| g.deflection(x).unwrap();
            let fd = (y(x + h) - 2.0 * y(x) + y(x - h)) / (h * h);
            let k = g.strain(x).k3.v - v[TURN];
            assert!((k - fd).abs() < 1e-5 * (1.0 + k.abs()), "{k} vs {fd}");
            let z = |x| vertical_deflection(&v, x);
            let fd = -(z(x + h) - 2.0 * z(x) + z(x - h)) / (h * h);
            let k = g.strain(x).k2.v - v[DIVE];
            assert!((k - fd).abs() < 1e-5 * (1.0 + k.abs()), "{k} vs {fd}");
        }
    }

    #[test]
    fn time_derivatives_match_finite_differences() {
        assert_time_derivatives_match_finite_differences(GaitLaw::LateralDeflection);
    }
}
