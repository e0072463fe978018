//! Law 2 (docs/model.md §3): the curvature itself is the wave,
//! K3 = K0 e^{alpha(X/L-1)} sin(kX - phi), and in the pitch plane
//! K2 = K0_p e^{alpha(X/L-1)} sin(kX - phi - phi_p).
use super::CurvatureLaw;
use super::exponential::{self, ExponentialWaves};
use crate::gait::{CURVATURE_AMPLITUDE, Filters, PITCH_CURVATURE_AMPLITUDE, Strain, Wave};
use crate::jet::Jet;
use crate::math::Real;
use crate::params::GaitInputs;

#[derive(Clone, Copy, Debug)]
pub struct CurvatureWave<T: Real> {
    waves: ExponentialWaves<T>,
}

impl<T: Real> CurvatureLaw<T> for CurvatureWave<T> {
    #[inline]
    fn new(filters: &Filters<'_, T>, _wave: &Wave<T>, length: f64) -> Self {
        CurvatureWave {
            waves: ExponentialWaves::new(
                filters,
                exponential::growth(filters, length),
                (filters.jet(CURVATURE_AMPLITUDE), Jet::zero()),
                (filters.jet(PITCH_CURVATURE_AMPLITUDE), Jet::zero()),
            ),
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
    fn yaw_summary(inputs: &GaitInputs) -> String {
        format!("K0 = {} 1/m", inputs.curvature_amplitude)
    }

    #[inline]
    fn pitch_summary(inputs: &GaitInputs) -> Option<(&'static str, f64, &'static str)> {
        Some(("K0_pitch", inputs.pitch_curvature_amplitude, "1/m"))
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::*;
    use crate::gait::*;
    use std::f64::consts::TAU;

    #[test]
    fn law_two_is_the_curvature_wave_in_both_planes() {
        let v = both_planes();
        let g = jets(GaitLaw::CurvatureWave, &v, &[0.0; N_FILTERS]);
        let k = TAU / v[WAVELENGTH];
        for &x in &[0.0, 0.1, 0.5, 0.93, 1.0] {
            let envelope = (v[ALPHA] * (x - 1.0)).exp();
            let yaw = v[CURVATURE_AMPLITUDE] * envelope * (k * x - 0.7).sin() + v[TURN];
            let pitch = v[PITCH_CURVATURE_AMPLITUDE] * envelope * (k * x - 0.7 - v[PITCH_PHASE]).sin()
                + v[DIVE];
            let strain = g.strain(x);
            assert!(close(strain.k3.v, yaw, 1e-13), "K3 at {x}: {} vs {yaw}", strain.k3.v);
            assert!(close(strain.k2.v, pitch, 1e-13), "K2 at {x}: {} vs {pitch}", strain.k2.v);
        }
        assert_eq!(g.deflection(0.5), None);
    }

    #[test]
    fn time_derivatives_match_finite_differences() {
        assert_time_derivatives_match_finite_differences(GaitLaw::CurvatureWave);
    }
}
