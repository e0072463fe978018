//! What the laws' tests share: a gait with every input set, and the check of a law's
//! time derivatives against finite differences along the filters' own trajectories.
use std::f64::consts::TAU;

use super::control_points::CONTROL_POINTS;
use crate::gait::*;
use crate::jet::Jet;

/// The filter inputs of a gait with both planes active, under every law.
pub fn both_planes() -> [f64; N_FILTERS] {
    let mut v = [0.0; N_FILTERS];
    v[AMPLITUDE] = 0.08;
    v[CURVATURE_AMPLITUDE] = 2.0;
    v[ALPHA] = 3.0;
    v[WAVELENGTH] = 0.7;
    v[FREQUENCY] = 1.3;
    v[TURN] = 0.2;
    v[PITCH_AMPLITUDE] = -0.05;
    v[PITCH_CURVATURE_AMPLITUDE] = 1.5;
    v[PITCH_PHASE] = 0.9;
    v[DIVE] = -0.3;
    v[ENVELOPE] = 0.2;
    v[ENVELOPE + 1] = -0.5;
    v[ENVELOPE + 2] = 1.7;
    for i in 0..CONTROL_POINTS {
        v[CONTROL_CURVATURE + i] = 3.0 * (1.3 * i as f64).sin() - 0.4;
    }
    v
}

/// The jets of `law` on a body of unit length at phase 0.7, the filters on the way
/// to zero inputs.
pub fn jets(law: GaitLaw, values: &[f64; N_FILTERS], rates: &[f64; N_FILTERS]) -> GaitJets {
    GaitJets::new(law, 1.0, values, rates, &[0.0; N_FILTERS], 0.1, 0.7)
}

/// Central second differences in X of y(X).
pub fn second_difference(y: impl Fn(f64) -> f64, x: f64) -> f64 {
    let h = 1e-4;
    (y(x + h) - 2.0 * y(x) + y(x - h)) / (h * h)
}

pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

/// The jets at time t along the filters' quadratic path from (values, rates) with
/// the accelerations of `targets`, the phase integrating the filtered frequency.
fn jets_at(law: GaitLaw, v: &[f64; N_FILTERS], r: &[f64; N_FILTERS], t: f64) -> GaitJets {
    let tau = 0.1;
    let targets: [f64; N_FILTERS] = std::array::from_fn(|i| v[i] * 1.01 + 0.005);
    let a: [f64; N_FILTERS] =
        std::array::from_fn(|i| filter_acceleration(targets[i], v[i], r[i], tau));
    let values = std::array::from_fn(|i| v[i] + r[i] * t + 0.5 * a[i] * t * t);
    let rates = std::array::from_fn(|i| r[i] + a[i] * t);
    let f = FREQUENCY;
    let phase = 0.7 + TAU * (v[f] * t + 0.5 * r[f] * t * t + a[f] * t * t * t / 6.0);
    // The accelerations stay those of t = 0: targets moved with the path.
    let targets = std::array::from_fn(|i| values[i] + (a[i] + 2.0 * rates[i] / tau) * tau * tau);
    GaitJets::new(law, 1.0, &values, &rates, &targets, tau, phase)
}

/// dK/dt and d2K/dt2 of `law`'s jets, in both planes along the body, against central
/// differences of K along the filters' trajectories, every filter moving.
pub fn assert_time_derivatives_match_finite_differences(law: GaitLaw) {
    let v = both_planes();
    let r: [f64; N_FILTERS] = std::array::from_fn(|i| 0.3 * ((i as f64) * 0.7).cos());
    let g = jets_at(law, &v, &r, 0.0);
    for &x in &[0.0, 0.2, 0.55, 0.97, 1.0] {
        let k = |t: f64, plane: fn(&Strain) -> Jet| plane(&jets_at(law, &v, &r, t).strain(x)).v;
        for plane in [|s: &Strain| s.k3, |s: &Strain| s.k2] {
            let jet = plane(&g.strain(x));
            // Central differences err by about h^2 K''' / 6: the filters move fast.
            let h = 5e-5;
            let d = (k(h, plane) - k(-h, plane)) / (2.0 * h);
            assert!(
                close(jet.d, d, 1e-6),
                "{law:?} X = {x}: dK/dt {} vs {d}",
                jet.d
            );
            let dd = (k(h, plane) - 2.0 * k(0.0, plane) + k(-h, plane)) / (h * h);
            assert!(
                close(jet.dd, dd, 1e-5),
                "{law:?} X = {x}: d2K/dt2 {} vs {dd}",
                jet.dd
            );
            assert!(jet.is_finite());
        }
    }
}
