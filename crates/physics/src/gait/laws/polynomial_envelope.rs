//! Law 3 (docs/model.md §3): the curvature is d2y/dX2 of y = A E(X/L) sin(kX - phi),
//! the envelope a normalised quadratic polynomial E(s) = p(s) / p(1),
//! p = e0 + e1 s + e2 s^2; in the pitch plane K2 = -d2z/dX2 of
//! z = B E(X/L) sin(kX - phi - phi_p) (docs/model.md §3-D 3).
use super::CurvatureLaw;
use crate::gait::{AMPLITUDE, DIVE, ENVELOPE, Filters, PITCH_AMPLITUDE, PITCH_PHASE, Strain, TURN, Wave};
use crate::ModelError;
use crate::jet::Jet;
use crate::math::Real;
use crate::params::GaitInputs;

/// Law 3's normalisation e0 + e1 + e2 = p(1) must be at least this fraction of
/// |e0| + |e1| + |e2|, which bounds |E(s)| <= 1000 along the body (|p(s)| <= sum |e_i|
/// on [0, 1]). Zero would make the law singular, and a sum that changed sign would
/// pass through zero while filtered. The bound survives the filters: each filtered
/// e_i is the same positively weighted average of its past inputs (the critically
/// damped impulse response w^2 t e^{-wt} is positive, all filters share tau), so the
/// filtered sum is that average of past sums, at least the fraction times the average
/// of sum |e_i|, itself at least sum |filtered e_i|. Negating all three gives the same
/// envelope, so requiring a positive sum loses nothing.
pub const MIN_ENVELOPE_NORMALISATION: f64 = 1e-3;

/// One bending plane's wave: the coefficients of sin and cos of the wave's angle are
/// quadratics in s = X/L (constant term first), amplitude and normalisation included.
#[derive(Clone, Copy, Debug)]
struct PolynomialWave<T: Real> {
    sin: [Jet<T>; 3],
    cos: [Jet<T>; 3],
    uniform: Jet<T>,
}

/// a0 + a1 s + a2 s^2, by Horner's rule.
#[inline]
fn quadratic<T: Real>(a: &[Jet<T>; 3], s: f64) -> Jet<T> {
    (a[2] * s + a[1]) * s + a[0]
}

impl<T: Real> PolynomialWave<T> {
    #[inline]
    fn at(&self, s_rel: f64, s: Jet<T>, c: Jet<T>) -> Jet<T> {
        quadratic(&self.sin, s_rel) * s + quadratic(&self.cos, s_rel) * c + self.uniform
    }

    /// The value part of [`Self::at`], by the same operations.
    #[inline]
    fn value_at(&self, s_rel: f64, s: T, c: T) -> T {
        let quadratic = |a: &[Jet<T>; 3]| (a[2].v * s_rel + a[1].v) * s_rel + a[0].v;
        quadratic(&self.sin) * s + quadratic(&self.cos) * c + self.uniform.v
    }

    /// The wave lagging by phi_p: with sin(a - p) = s cos p - c sin p and
    /// cos(a - p) = c cos p + s sin p, its coefficients on the unlagged (s, c).
    #[inline]
    fn lagged(self, sin_lag: Jet<T>, cos_lag: Jet<T>) -> Self {
        let (ps, pc) = (self.sin, self.cos);
        PolynomialWave {
            sin: std::array::from_fn(|k| ps[k] * cos_lag + pc[k] * sin_lag),
            cos: std::array::from_fn(|k| pc[k] * cos_lag - ps[k] * sin_lag),
            uniform: self.uniform,
        }
    }
}

/// The sin and cos coefficients of K = d2y/dX2 for y = a E(X/L) sin(kX - phi),
/// `envelope` = (e0, e1, e2) / p(1): with p' = dp/ds,
/// y'' = (a / p(1)) [(p''/L^2 - k^2 p) sin + 2 k (p'/L) cos].
#[inline]
fn polynomial_law<T: Real>(
    a: Jet<T>,
    envelope: &[Jet<T>; 3],
    wavenumber: Jet<T>,
    per_length: f64,
    uniform: Jet<T>,
) -> PolynomialWave<T> {
    let [e0, e1, e2] = envelope.map(|e| a * e);
    let k2 = wavenumber * wavenumber;
    let two_k_per_length = wavenumber.scale(2.0 * per_length);
    PolynomialWave {
        sin: [
            e2.scale(2.0 * per_length * per_length) - k2 * e0,
            -(k2 * e1),
            -(k2 * e2),
        ],
        cos: [
            two_k_per_length * e1,
            two_k_per_length * e2.scale(2.0),
            Jet::zero(),
        ],
        uniform,
    }
}

/// Both planes' coefficients, quadratics in s = X/L.
#[derive(Clone, Copy, Debug)]
pub struct PolynomialEnvelope<T: Real> {
    /// 1 / L, 1/m.
    per_length: f64,
    /// (e0, e1, e2) / (e0 + e1 + e2), for the deflection.
    envelope: [Jet<T>; 3],
    /// A, m, for the deflection.
    amplitude: Jet<T>,
    yaw: PolynomialWave<T>,
    /// With the lag phi_p folded in, as for laws 1 and 2.
    pitch: PolynomialWave<T>,
}

impl<T: Real> CurvatureLaw<T> for PolynomialEnvelope<T> {
    /// y with A in the yaw plane, z with B in the pitch plane, K2 = -d2z/dX2
    /// (docs/model.md §3-D 3), both sharing the normalised envelope.
    #[inline]
    fn new(filters: &Filters<'_, T>, wave: &Wave<T>, length: f64) -> Self {
        let jet = |i| filters.jet(i);
        let wavenumber = wave.wavenumber;
        let per_length = 1.0 / length;
        let coefficients: [Jet<T>; 3] = std::array::from_fn(|i| jet(ENVELOPE + i));
        // 1 / p(1): a jet, since e0, e1, e2 are filtered; > 0 by GaitInputs::validate.
        let normalisation = (coefficients[0] + coefficients[1] + coefficients[2]).recip();
        let envelope = coefficients.map(|e| e * normalisation);
        let yaw = polynomial_law(jet(AMPLITUDE), &envelope, wavenumber, per_length, jet(TURN));
        let pitch = polynomial_law(
            -jet(PITCH_AMPLITUDE),
            &envelope,
            wavenumber,
            per_length,
            jet(DIVE),
        );
        let (sl, cl) = jet(PITCH_PHASE).sin_cos();
        PolynomialEnvelope {
            per_length,
            envelope,
            amplitude: jet(AMPLITUDE),
            yaw,
            pitch: pitch.lagged(sl, cl),
        }
    }

    #[inline]
    fn strain(&self, wave: &Wave<T>, x: f64) -> Strain<T> {
        let (s, c) = wave.angle(x).sin_cos();
        Strain {
            k3: self.yaw.at(x * self.per_length, s, c),
            k2: self.pitch.at(x * self.per_length, s, c),
        }
    }

    /// The wave advances by the angle-addition formulas; the quadratics are evaluated
    /// at each cell, a few jet multiply-adds without drift.
    #[inline]
    fn strain_along(&self, wave: &Wave<T>, x0: f64, h: f64, out: &mut [Strain<T>]) {
        let (mut s, mut c) = wave.angle(x0).sin_cos();
        let (sh, ch) = (wave.wavenumber * h).sin_cos();
        for (i, k) in out.iter_mut().enumerate() {
            let s_rel = (x0 + i as f64 * h) * self.per_length;
            *k = Strain {
                k3: self.yaw.at(s_rel, s, c),
                k2: self.pitch.at(s_rel, s, c),
            };
            (s, c) = (s * ch + c * sh, c * ch - s * sh);
        }
    }

    #[inline]
    fn strain_values_along(
        &self,
        wave: &Wave<T>,
        x0: f64,
        h: f64,
        cells: usize,
        mut each: impl FnMut(T, T),
    ) {
        let (mut s, mut c) = wave.angle_value(x0).sin_cos();
        let (sh, ch) = (wave.wavenumber.v * h).sin_cos();
        for i in 0..cells {
            let s_rel = (x0 + i as f64 * h) * self.per_length;
            each(
                self.pitch.value_at(s_rel, s, c),
                self.yaw.value_at(s_rel, s, c),
            );
            (s, c) = (s * ch + c * sh, c * ch - s * sh);
        }
    }

    /// The normalisation: see [`MIN_ENVELOPE_NORMALISATION`]. Checked whatever the
    /// law in use (`GaitInputs::validate`), so that a switch of law can never meet a
    /// singular envelope.
    fn validate(inputs: &GaitInputs) -> Result<(), ModelError> {
        let (e0, e1, e2) = (inputs.envelope_c0, inputs.envelope_c1, inputs.envelope_c2);
        let sum = e0 + e1 + e2;
        if sum >= MIN_ENVELOPE_NORMALISATION * (e0.abs() + e1.abs() + e2.abs()) && sum > 0.0 {
            Ok(())
        } else {
            Err(ModelError::InvalidLawInputs(format!(
                "gait.envelope_c0 = {e0}, gait.envelope_c1 = {e1}, gait.envelope_c2 = {e2}: \
                 their sum (law 3's normalisation E(1)) must be > 0 and at least 1e-3 \
                 (|c0| + |c1| + |c2|); negate all three for the same envelope"
            )))
        }
    }

    #[inline]
    fn deflection(&self, wave: &Wave<T>, x: f64) -> Option<f64> {
        let e = self.envelope.map(|e| e.v.re());
        let s = x * self.per_length;
        let envelope = (e[2] * s + e[1]) * s + e[0];
        let sin = (wave.wavenumber.v.re() * x - wave.phase.v.re()).sin();
        Some(self.amplitude.v.re() * envelope * sin)
    }

    #[inline]
    fn yaw_summary(inputs: &GaitInputs) -> String {
        format!(
            "A = {} m, envelope ({}, {}, {})",
            inputs.amplitude, inputs.envelope_c0, inputs.envelope_c1, inputs.envelope_c2
        )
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
    use crate::jet::Jet;
    use std::f64::consts::TAU;

    /// E(s) written out, independently of the jets.
    fn polynomial_envelope(v: &[f64; N_FILTERS], s: f64) -> f64 {
        let e = &v[ENVELOPE..ENVELOPE + 3];
        (e[0] + e[1] * s + e[2] * s * s) / (e[0] + e[1] + e[2])
    }

    #[test]
    fn law_three_is_the_second_derivative_of_the_deflection_in_both_planes() {
        let v = both_planes();
        let g = jets(GaitLaw::PolynomialEnvelope, &v, &[0.0; N_FILTERS]);
        let k = TAU / v[WAVELENGTH];
        let y = |x: f64| v[AMPLITUDE] * polynomial_envelope(&v, x) * (k * x - 0.7).sin();
        let z = |x: f64| {
            v[PITCH_AMPLITUDE] * polynomial_envelope(&v, x) * (k * x - 0.7 - v[PITCH_PHASE]).sin()
        };
        for &x in &[0.0, 0.1, 0.5, 0.93, 1.0] {
            assert!(close(g.deflection(x).unwrap(), y(x), 1e-14));
            let strain = g.strain(x);
            let (k3, fd) = (strain.k3.v - v[TURN], second_difference(y, x));
            assert!(close(k3, fd, 1e-6), "K3 at {x}: {k3} vs {fd}");
            let (k2, fd) = (strain.k2.v - v[DIVE], -second_difference(z, x));
            assert!(close(k2, fd, 1e-6), "K2 at {x}: {k2} vs {fd}");
        }
    }

    #[test]
    fn law_three_with_carlings_linear_envelope() {
        // Carling et al. 1998: y = 0.125 L (s + 0.03125) / 1.03125 sin(kX - phi), lambda = L.
        let mut v = [0.0; N_FILTERS];
        v[AMPLITUDE] = 0.125;
        v[WAVELENGTH] = 1.0;
        v[FREQUENCY] = 1.0;
        v[ENVELOPE] = 0.03125;
        v[ENVELOPE + 1] = 1.0;
        let g = jets(GaitLaw::PolynomialEnvelope, &v, &[0.0; N_FILTERS]);
        let y = |x: f64| 0.125 * (x + 0.03125) / 1.03125 * (TAU * x - 0.7).sin();
        for i in 0..=20 {
            let x = i as f64 / 20.0;
            assert!(close(g.deflection(x).unwrap(), y(x), 1e-14), "y at {x}");
            let (k, fd) = (g.strain(x).k3.v, second_difference(y, x));
            assert!(close(k, fd, 1e-6), "K3 at {x}: {k} vs {fd}");
            assert_eq!(g.strain(x).k2, Jet::zero());
        }
        // The envelope grows linearly from 0.03125 / 1.03125 at the nose to 1 at the tail.
        let envelope = |x: f64| g.deflection(x).unwrap() / (0.125 * (TAU * x - 0.7).sin());
        assert!(close(envelope(0.0), 0.03125 / 1.03125, 1e-14));
        assert!(close(envelope(1.0), 1.0, 1e-14));
    }

    #[test]
    fn law_three_with_a_constant_envelope_is_law_one_without_growth() {
        let mut v = both_planes();
        v[ALPHA] = 0.0;
        (v[ENVELOPE], v[ENVELOPE + 1], v[ENVELOPE + 2]) = (1.0, 0.0, 0.0);
        // Moving filters, but for the envelope's, which are at rest at (1, 0, 0).
        let mut rates: [f64; N_FILTERS] = std::array::from_fn(|i| 0.1 * (i as f64) - 0.4);
        rates[ENVELOPE..ENVELOPE + 3].fill(0.0);
        rates[ALPHA] = 0.0;
        let targets: [f64; N_FILTERS] = std::array::from_fn(|i| v[i] + 0.05 * i as f64);
        let mut targets = targets;
        targets[ENVELOPE..ENVELOPE + 3].copy_from_slice(&[1.0, 0.0, 0.0]);
        targets[ALPHA] = 0.0;
        let at = |law| GaitJets::new(law, 0.8, &v, &rates, &targets, 0.1, 0.7);
        let (one, three) = (
            at(GaitLaw::LateralDeflection),
            at(GaitLaw::PolynomialEnvelope),
        );
        for i in 0..=16 {
            let x = 0.05 * i as f64;
            let (a, b) = (three.strain(x), one.strain(x));
            for (a, b) in [(a.k3, b.k3), (a.k2, b.k2)] {
                for (a, b) in [(a.v, b.v), (a.d, b.d), (a.dd, b.dd)] {
                    assert!(close(a, b, 1e-13), "X = {x}: {a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn time_derivatives_match_finite_differences() {
        assert_time_derivatives_match_finite_differences(GaitLaw::PolynomialEnvelope);
    }
}
