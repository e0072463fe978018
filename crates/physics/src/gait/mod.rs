//! The imposed strain (docs/model.md §3, §3-D 3): input filters, phase, and the
//! curvature law in both bending planes plus the uniform turn and dive curvatures,
//! each written once over [`Jet`] so that K, dK/dt and d2K/dt2 are exact.
//!
//! Each law is a type of its own in `laws/`, listed in the table of `laws/mod.rs`;
//! this module holds what they share: the filters' jets, the wave's angle, and
//! [`GaitJets`], the coefficients of the law in force at one instant.
use std::f64::consts::TAU;

use super::jet::Jet;
use super::math::Real;
use super::params::GaitLaw;

// The filtered inputs, in the order of `GaitInputs::to_array`, and the filters
// that start at 0 so that the body starts straight: declared in `crate::layout`.
use super::layout::START_AT_ZERO;
pub use super::layout::{
    ALPHA, AMPLITUDE, CONTROL_CURVATURE, CURRENT, CURVATURE_AMPLITUDE, DIVE, ENVELOPE, FREQUENCY,
    N_FILTERS, PITCH_AMPLITUDE, PITCH_CURVATURE_AMPLITUDE, PITCH_PHASE, TURN, WAVELENGTH,
};

/// The critically damped filter of docs/model.md §3: p'' = w^2 (p_in - p) - 2 w p', w = 1/tau.
#[inline]
pub fn filter_acceleration<T: Real>(target: T, value: T, rate: T, time_constant: f64) -> T {
    let w = 1.0 / time_constant;
    (target - value) * (w * w) - rate * (2.0 * w)
}

/// Starting values of the filters.
pub fn initial_filter_values(inputs: &[f64; N_FILTERS]) -> [f64; N_FILTERS] {
    let mut v = *inputs;
    for i in START_AT_ZERO {
        v[i] = 0.0;
    }
    v
}

pub mod laws;

use laws::LawJets;

/// The strain of one section: K3 (bending in the (t1, t2) plane, the 2-D
/// curvature) and K2 (bending in the (t1, t3) plane); K1, torsion, is 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Strain<T: Real = f64> {
    pub k2: Jet<T>,
    pub k3: Jet<T>,
}

impl<T: Real> Default for Strain<T> {
    fn default() -> Self {
        Strain {
            k2: Jet::zero(),
            k3: Jet::zero(),
        }
    }
}

/// The filters at one instant, from which a law takes the jets of its inputs.
#[derive(Clone, Copy, Debug)]
pub struct Filters<'a, T: Real> {
    values: &'a [T; N_FILTERS],
    rates: &'a [T; N_FILTERS],
    targets: &'a [T; N_FILTERS],
    time_constant: f64,
}

impl<T: Real> Filters<'_, T> {
    /// Filter `i`'s value, rate and acceleration (the filter's own law, docs/model.md §3).
    #[inline]
    pub fn jet(&self, i: usize) -> Jet<T> {
        let (value, rate) = (self.values[i], self.rates[i]);
        let acceleration = filter_acceleration(self.targets[i], value, rate, self.time_constant);
        Jet::new(value, rate, acceleration)
    }
}

/// The travelling wave's angle kX - phi, shared by the laws that have a wave.
#[derive(Clone, Copy, Debug)]
pub struct Wave<T: Real> {
    /// k = 2 pi / lambda, 1/m.
    pub wavenumber: Jet<T>,
    /// phi, rad.
    pub phase: Jet<T>,
}

impl<T: Real> Wave<T> {
    /// kX - phi, rad.
    #[inline]
    pub fn angle(&self, x: f64) -> Jet<T> {
        self.wavenumber * x - self.phase
    }

    /// The value of [`Self::angle`], rad.
    #[inline]
    pub fn angle_value(&self, x: f64) -> T {
        self.wavenumber.v * x - self.phase.v
    }
}

/// The gait's time-dependent coefficients, shared by every cell at one instant:
/// the wave and the law's own (each law in its file under `laws/`).
#[derive(Clone, Copy, Debug)]
pub struct GaitJets<T: Real = f64> {
    wave: Wave<T>,
    law: LawJets<T>,
}

impl<T: Real> GaitJets<T> {
    /// The jets of the filtered inputs and of phi, with dphi/dt = 2 pi f (docs/model.md §3).
    pub fn new(
        law: GaitLaw,
        length: f64,
        values: &[T; N_FILTERS],
        rates: &[T; N_FILTERS],
        targets: &[T; N_FILTERS],
        time_constant: f64,
        phase: T,
    ) -> Self {
        let filters = Filters {
            values,
            rates,
            targets,
            time_constant,
        };
        let wavenumber = filters.jet(WAVELENGTH).recip().scale(TAU);
        let f = filters.jet(FREQUENCY);
        let phase = Jet::new(phase, f.v * TAU, f.d * TAU);
        let wave = Wave { wavenumber, phase };
        GaitJets {
            wave,
            law: LawJets::new(law, &filters, &wave, length),
        }
    }

    /// K(X, t) and its two time derivatives, 1/m.
    #[inline]
    pub fn strain(&self, x: f64) -> Strain<T> {
        self.law.strain(&self.wave, x)
    }

    /// K at the evenly spaced abscissae x0, x0 + h, ... (one per element of `out`).
    ///
    /// Same law as [`Self::strain`], but a law may advance from one abscissa to the
    /// next by exact recurrences (laws 1 and 2: exp(a(x+h)) = exp(ax) exp(ah), and the
    /// angle-addition formulas for the wave), so that the whole body costs a few
    /// transcendental jets instead of a few per cell; the recurrences drift by about
    /// one ulp per cell.
    pub fn strain_along(&self, x0: f64, h: f64, out: &mut [Strain<T>]) {
        self.law.strain_along(&self.wave, x0, h, out);
    }

    /// The values of K2 and K3 alone (1/m) at the abscissae x0, x0 + h, ..., `cells` of
    /// them, handed to `each` in order: [`Self::strain_along`] without the time
    /// derivatives, for the shape alone (the cycle tracker's tail samples). Each value
    /// takes exactly the operations of the jet's value part, so both give the same
    /// numbers to the last bit.
    pub fn strain_values_along(&self, x0: f64, h: f64, cells: usize, each: impl FnMut(T, T)) {
        self.law.strain_values_along(&self.wave, x0, h, cells, each);
    }

    /// Lateral deflection y(X, t) of laws 1 and 3 (m), for comparison with the imposed
    /// shape; None under the laws that impose the curvature itself.
    pub fn deflection(&self, x: f64) -> Option<f64> {
        self.law.deflection(&self.wave, x)
    }
}

#[cfg(test)]
mod tests {
    use super::laws::testing::*;
    use super::*;

    #[test]
    fn recurrence_along_the_body_matches_direct_evaluation() {
        let moving: [f64; N_FILTERS] = std::array::from_fn(|i| 0.1 * (i as f64) - 0.4);
        // The wavelength's and alpha's filters at rest on their inputs: constant steps.
        let mut settled = moving;
        (settled[WAVELENGTH], settled[ALPHA]) = (0.0, 0.0);
        let mut yaw_only = both_planes();
        (
            yaw_only[PITCH_AMPLITUDE],
            yaw_only[PITCH_CURVATURE_AMPLITUDE],
        ) = (0.0, 0.0);
        let mut yaw_only_rates = settled;
        yaw_only_rates[PITCH_AMPLITUDE..=PITCH_CURVATURE_AMPLITUDE].fill(0.0);
        let cases = [
            (both_planes(), moving),
            (both_planes(), settled),
            (yaw_only, yaw_only_rates),
        ];
        for (law, (values, rates)) in GaitLaw::ALL
            .iter()
            .flat_map(|&law| cases.map(|case| (law, case)))
        {
            let g = GaitJets::new(law, 1.0, &values, &rates, &values, 0.1, 0.7);
            let n = 4000;
            let h = 1.0 / n as f64;
            let mut along = vec![Strain::default(); n];
            g.strain_along(0.5 * h, h, &mut along);
            for (i, k) in along.iter().enumerate() {
                let direct = g.strain((i as f64 + 0.5) * h);
                for (a, b) in [(k.k3, direct.k3), (k.k2, direct.k2)] {
                    for (a, b) in [(a.v, b.v), (a.d, b.d), (a.dd, b.dd)] {
                        assert!(
                            (a - b).abs() < 1e-11 * (1.0 + b.abs()),
                            "{law:?} cell {i}: {a} vs {b}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn values_along_the_body_are_the_jets_values_to_the_bit() {
        let values = both_planes();
        let rates: [f64; N_FILTERS] = std::array::from_fn(|i| 0.1 * (i as f64) - 0.4);
        for &law in GaitLaw::ALL {
            let g = jets(law, &values, &rates);
            let (n, h) = (97, 1.0 / 97.0);
            let mut along = vec![Strain::default(); n];
            g.strain_along(0.5 * h, h, &mut along);
            let mut cell = along.iter();
            g.strain_values_along(0.5 * h, h, n, |k2, k3| {
                let jets = cell.next().expect("no more values than cells");
                assert_eq!((k2, k3), (jets.k2.v, jets.k3.v), "{law:?}");
            });
            assert!(cell.next().is_none(), "{law:?}: one value per cell");
        }
    }

    #[test]
    fn time_derivatives_of_every_law_match_finite_differences() {
        for &law in GaitLaw::ALL {
            assert_time_derivatives_match_finite_differences(law);
        }
    }

    #[test]
    fn a_settled_filter_has_the_frequency_as_phase_rate() {
        let mut values = [0.0; N_FILTERS];
        values[CURVATURE_AMPLITUDE] = 1.0;
        values[WAVELENGTH] = 0.5;
        values[FREQUENCY] = 2.0;
        values[TURN] = 0.3;
        let g = GaitJets::new(
            GaitLaw::CurvatureWave,
            1.0,
            &values,
            &[0.0; N_FILTERS],
            &values,
            0.1,
            0.0,
        );
        assert!((g.wave.phase.d - TAU * 2.0).abs() < 1e-12);
        let k = g.strain(0.25).k3;
        // K0 sin(kX - phi) + K_turn with k = 4 pi: sin(pi) = 0.
        assert!((k.v - 0.3).abs() < 1e-12);
        // d/dt of sin(kX - phi) = -cos(kX - phi) * 2 pi f.
        assert!((k.d - (-(std::f64::consts::PI).cos() * TAU * 2.0)).abs() < 1e-9);
        assert_eq!(g.strain(0.25).k2, Jet::zero());
    }

    #[test]
    fn filter_is_critically_damped() {
        // Step response from rest: p(t) = 1 - (1 + t/tau) e^{-t/tau}; integrate by small Euler steps.
        let (mut p, mut dp, dt, tau) = (0.0, 0.0, 1e-5, 0.1);
        for _ in 0..(0.3 / dt) as usize {
            let a = filter_acceleration(1.0, p, dp, tau);
            p += dt * dp;
            dp += dt * a;
        }
        let exact = 1.0 - (1.0 + 3.0) * (-3.0f64).exp();
        assert!((p - exact).abs() < 1e-3, "{p} vs {exact}");
    }
}
