//! Adaptive Dormand-Prince 5(4) integration with dense output (docs/model.md §9).
//!
//! Steps end exactly on the requested time; failure (step-size underflow,
//! non-finite state, runaway step count) is an error value with the state left
//! at the last accepted step. No randomness and no dependence on anything but
//! the inputs: the same calls give bit-identical results. Generic over the
//! state's length N; it knows nothing of the model's layout.
use std::ops::Range;

use serde::{Deserialize, Serialize};

use super::ModelError;

// Dormand & Prince (1980) coefficients; dense output of Hairer's DOPRI5.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Something whose state evolves by dy/dt = f(t, y).
pub trait OdeSystem<const N: usize> {
    fn derivative(&mut self, t: f64, y: &[f64; N], dy: &mut [f64; N]);

    /// The size that each component's relative tolerance is relative to, over a
    /// step from y0 to y1: by default the component's own larger magnitude
    /// ([`component_sizes`], Hairer's scaling). A system whose state holds vectors
    /// can measure each as a whole ([`vector_size`]), so that its error, and with it
    /// the step sequence, is the same in whatever frame the vector is written.
    fn error_sizes(&self, y0: &[f64; N], y1: &[f64; N]) -> [f64; N] {
        component_sizes(y0, y1)
    }
}

/// max(|y0_i|, |y1_i|) for every component.
pub fn component_sizes<const N: usize>(y0: &[f64; N], y1: &[f64; N]) -> [f64; N] {
    std::array::from_fn(|i| y0[i].abs().max(y1[i].abs()))
}

/// The larger Euclidean norm of the block `components` of y0 and y1: the size of a
/// vector (or a quaternion) that the state holds as those components.
pub fn vector_size<const N: usize>(y0: &[f64; N], y1: &[f64; N], components: Range<usize>) -> f64 {
    let norm = |y: &[f64; N]| {
        y[components.clone()]
            .iter()
            .map(|v| v * v)
            .sum::<f64>()
            .sqrt()
    };
    norm(y0).max(norm(y1))
}

/// One accepted step with its continuous extension (4th order).
#[derive(Clone, Debug, PartialEq)]
pub struct DenseStep<const N: usize> {
    pub t0: f64,
    pub t1: f64,
    pub y1: [f64; N],
    coeffs: [[f64; N]; 5],
}

/// A [`DenseStep`] as plain numbers, for a snapshot: t0, t1, then y1 and the five
/// coefficient rows, N values each.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StoredStep {
    pub t0: f64,
    pub t1: f64,
    pub rows: Vec<f64>,
}

/// Where an advance's last step ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Landing {
    /// On the end time: the last step is cut short to land there.
    Exact,
    /// At or past the end time: every step takes the size the error control chose,
    /// and the caller interpolates the last one at the end time (as CVODE's
    /// `CV_NORMAL` does), so that the steps do not depend on where the caller stops.
    Beyond,
}

impl<const N: usize> DenseStep<N> {
    pub fn stored(&self) -> StoredStep {
        let rows = std::iter::once(&self.y1).chain(&self.coeffs);
        StoredStep {
            t0: self.t0,
            t1: self.t1,
            rows: rows.flatten().copied().collect(),
        }
    }

    /// The step of [`Self::stored`]; None unless it has 6 N finite values and
    /// t0 <= t1, both finite.
    pub fn from_stored(s: &StoredStep) -> Option<Self> {
        let usable = s.rows.len() == 6 * N
            && s.rows.iter().all(|v| v.is_finite())
            && s.t0.is_finite()
            && s.t1.is_finite()
            && s.t0 <= s.t1;
        if !usable {
            return None;
        }
        let row = |r: usize| -> [f64; N] { std::array::from_fn(|i| s.rows[r * N + i]) };
        Some(DenseStep {
            t0: s.t0,
            t1: s.t1,
            y1: row(0),
            coeffs: std::array::from_fn(|r| row(r + 1)),
        })
    }

    /// Component i at t0, as the step started from it.
    pub fn start_component(&self, i: usize) -> f64 {
        self.coeffs[0][i]
    }

    /// The interpolated state at t in [t0, t1].
    pub fn state_at(&self, t: f64) -> [f64; N] {
        std::array::from_fn(|i| self.component_at(i, t))
    }

    /// One component at t, without building the whole state.
    pub fn component_at(&self, i: usize, t: f64) -> f64 {
        let h = self.t1 - self.t0;
        let th = if h > 0.0 {
            ((t - self.t0) / h).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let th1 = 1.0 - th;
        let [r1, r2, r3, r4, r5] = &self.coeffs;
        r1[i] + th * (r2[i] + th1 * (r3[i] + th * (r4[i] + th1 * r5[i])))
    }
}

/// Tolerances, the step size carried from one call to the next, and counters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Dopri5 {
    pub rel_tol: f64,
    pub abs_tol: f64,
    /// s.
    pub max_step: f64,
    /// The step the controller proposes next, s.
    pub next_step: f64,
    pub accepted_steps: u64,
    pub rejected_steps: u64,
    pub evaluations: u64,
    /// The error norm of the last accepted step (at least [`MIN_PREVIOUS_ERROR`]),
    /// which the step-size controller's PI term reads. A snapshot written before it
    /// existed (version 3) still parses, so that its version, not a missing field, is
    /// what refuses it.
    #[serde(default = "no_previous_error")]
    pub previous_error: f64,
}

/// Steps are refused below this fraction of the time scale.
const MIN_STEP_FRACTION: f64 = 1e-12;
/// Work budget of one `advance` (docs/limits.md): trial steps allowed for any
/// span, plus a rate per simulated second. A resolved gait needs about 100
/// steps/s at rel_tol 1e-6 (200 at f = 10 Hz); unresolved shapes (one cell per
/// wavelength, alpha = -10) need 5e4 to 1e5 and would grind for minutes, so
/// they fail fast with `TooManySteps` instead.
const BUDGET_BASE_STEPS: f64 = 100.0;
const BUDGET_STEPS_PER_SECOND: f64 = 2_000.0;
/// The rel_tol at which `BUDGET_STEPS_PER_SECOND` applies; a 5th-order method
/// needs (tol_ref / rel_tol)^(1/5) times more steps at a tighter tolerance.
const BUDGET_REFERENCE_TOL: f64 = 1e-6;
const SAFETY: f64 = 0.9;
const MAX_GROWTH: f64 = 5.0;
const MIN_SHRINK: f64 = 0.2;
/// The step-size controller of Hairer's DOPRI5 (Hairer, Norsett & Wanner, Solving
/// ODEs I, section II.4, "stabilized step size control"; Gustafsson's PI control):
/// h_new = h SAFETY / (err^(1/5 - 3 BETA / 4) err_prev^(-BETA)), with DOPRI5's
/// BETA. With BETA = 0 it is the elementary controller h SAFETY err^(-1/5). The
/// memory of the previous error damps the steps' oscillation where the local
/// error changes quickly along the gait cycle (a 3-D gait's roll and pitch):
/// the elementary controller had 15 % of the helix's trial steps rejected over
/// 100 s, this one 4.7 %.
const BETA: f64 = 0.04;
const ERROR_EXPONENT: f64 = 0.2 - 0.75 * BETA;
/// DOPRI5's floor of the remembered error, also its value before the first step.
const MIN_PREVIOUS_ERROR: f64 = 1e-4;

fn no_previous_error() -> f64 {
    MIN_PREVIOUS_ERROR
}

impl Dopri5 {
    pub fn new(rel_tol: f64, abs_tol: f64, max_step: f64) -> Self {
        Dopri5 {
            rel_tol,
            abs_tol,
            max_step,
            next_step: (1e-3f64).min(max_step),
            accepted_steps: 0,
            rejected_steps: 0,
            evaluations: 0,
            previous_error: MIN_PREVIOUS_ERROR,
        }
    }

    /// Trial steps (accepted or rejected) allowed to cover `span` seconds: the
    /// fixed allowance plus the rate of [`BUDGET_STEPS_PER_SECOND`], scaled up
    /// for tolerances tighter than [`BUDGET_REFERENCE_TOL`] and never below ten
    /// steps per `max_step`; and never more than the long-span limit
    /// 100 000 + 10 span / max_step.
    fn step_budget(&self, span: f64) -> usize {
        let tolerance_factor = libm::pow(BUDGET_REFERENCE_TOL / self.rel_tol, 0.2).max(1.0);
        let rate = (BUDGET_STEPS_PER_SECOND * tolerance_factor).max(10.0 / self.max_step);
        let per_second = BUDGET_BASE_STEPS + span * rate;
        let long_span = 100_000.0 + (10.0 * span / self.max_step).min(1e8);
        per_second.min(long_span) as usize
    }

    /// Scaled RMS norm of the local error estimate, each component's scale being
    /// abs_tol + rel_tol size_i for the system's error sizes; infinite when
    /// anything is not finite.
    fn error_norm<const N: usize>(&self, sizes: &[f64; N], y1: &[f64; N], err: &[f64; N]) -> f64 {
        let mut sum = 0.0;
        for i in 0..N {
            let sc = self.abs_tol + self.rel_tol * sizes[i];
            let e = err[i] / sc;
            sum += e * e;
        }
        let norm = (sum / N as f64).sqrt();
        if norm.is_finite() && y1.iter().all(|v| v.is_finite()) {
            norm
        } else {
            f64::INFINITY
        }
    }

    /// The factor on h after a step accepted with error norm `norm` (the PI
    /// controller of [`BETA`]), which it then remembers.
    fn accepted_step_factor(&mut self, norm: f64) -> f64 {
        let proportional = libm::pow(norm, ERROR_EXPONENT);
        let integral = libm::pow(self.previous_error, BETA);
        self.previous_error = norm.max(MIN_PREVIOUS_ERROR);
        (SAFETY * integral / proportional).clamp(MIN_SHRINK, MAX_GROWTH)
    }

    /// Integrates from *t to t_end, or past it ([`Landing::Beyond`]), calling
    /// `on_step` after every accepted step.
    /// `derivative` must be f(*t, *y) (the caller usually has it already); it is
    /// updated along with *t and *y. In a successful advance the last call of
    /// `sys.derivative` is the one at the final (t, y).
    /// On error, *t, *y and `derivative` hold the last accepted step. Returns the last
    /// step if it ended past t_end ([`Landing::Beyond`]), for the caller to interpolate.
    #[allow(clippy::too_many_arguments)]
    pub fn advance<const N: usize, S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        t: &mut f64,
        y: &mut [f64; N],
        derivative: &mut [f64; N],
        t_end: f64,
        landing: Landing,
        mut on_step: impl FnMut(&mut S, &DenseStep<N>),
    ) -> Result<Option<DenseStep<N>>, ModelError> {
        if t_end < *t {
            return Err(ModelError::TimeGoesBackwards {
                time: *t,
                target: t_end,
            });
        }
        let span = t_end - *t;
        if span == 0.0 {
            return Ok(None);
        }
        let step_limit = self.step_budget(span);
        let k1 = derivative;
        let mut steps = 0usize;
        let mut h = self.next_step.min(self.max_step);
        let mut rejected_last = false;
        let mut past_end = None;
        while *t < t_end {
            steps += 1;
            if steps > step_limit {
                return Err(ModelError::TooManySteps {
                    time: *t,
                    steps: step_limit,
                });
            }
            let remaining = t_end - *t;
            let reaches = h >= remaining * (1.0 - 1e-12) || *t + h >= t_end;
            // Past the end, a step within round-off of it lands on it all the same.
            let last = reaches && (landing == Landing::Exact || h <= remaining * (1.0 + 1e-12));
            let h_try = if last { remaining } else { h };
            let min_step = MIN_STEP_FRACTION * t.abs().max(span).max(1.0);
            if h_try < min_step && !last {
                return Err(ModelError::StepSizeUnderflow {
                    time: *t,
                    step: h_try,
                });
            }
            let trial = self.trial(sys, *t, y, k1, h_try);
            let norm = self.error_norm(&sys.error_sizes(y, &trial.y1), &trial.y1, &trial.error);
            if norm <= 1.0 {
                let t1 = if last { t_end } else { *t + h_try };
                let dense = DenseStep::new(*t, t1, y, &trial, h_try);
                *t = t1;
                *y = trial.y1;
                *k1 = trial.k[6];
                self.accepted_steps += 1;
                on_step(sys, &dense);
                if t1 > t_end {
                    past_end = Some(dense);
                }
                let factor = self.accepted_step_factor(norm);
                let factor = if rejected_last {
                    factor.min(1.0)
                } else {
                    factor
                };
                let proposed = (h_try * factor).min(self.max_step);
                // A step cut short to land on t_end says nothing about the step size: keep h.
                h = if last && h_try < h {
                    h.max(proposed)
                } else {
                    proposed
                };
                rejected_last = false;
            } else {
                self.rejected_steps += 1;
                let factor = if norm.is_finite() {
                    (SAFETY / libm::pow(norm, ERROR_EXPONENT)).clamp(MIN_SHRINK, 1.0)
                } else {
                    MIN_SHRINK
                };
                h = h_try * factor;
                rejected_last = true;
                if h < min_step {
                    return Err(if norm.is_finite() {
                        ModelError::StepSizeUnderflow { time: *t, step: h }
                    } else {
                        ModelError::NonFiniteState { time: *t }
                    });
                }
            }
        }
        self.next_step = h.min(self.max_step);
        Ok(past_end)
    }

    /// One Dormand-Prince step: the 5th-order solution, all seven stages (FSAL) and the error.
    fn trial<const N: usize, S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64; N],
        k1: &[f64; N],
        h: f64,
    ) -> Trial<N> {
        let mut k = [[0.0; N]; 7];
        k[0] = *k1;
        let mut stage = |k: &mut [[f64; N]; 7], s: usize, c: f64, ys: &[f64; N]| {
            sys.derivative(t + c * h, ys, &mut k[s]);
        };
        // Each stage's weights as an array of its own length, so that every sum has a
        // fixed number of terms (unrolled whatever the caller's size).
        let ys = stage_state(y, h, [A21], &k);
        stage(&mut k, 1, C2, &ys);
        let ys = stage_state(y, h, [A31, A32], &k);
        stage(&mut k, 2, C3, &ys);
        let ys = stage_state(y, h, [A41, A42, A43], &k);
        stage(&mut k, 3, C4, &ys);
        let ys = stage_state(y, h, [A51, A52, A53, A54], &k);
        stage(&mut k, 4, C5, &ys);
        let ys = stage_state(y, h, [A61, A62, A63, A64, A65], &k);
        stage(&mut k, 5, 1.0, &ys);
        let y1 = stage_state(y, h, [A71, 0.0, A73, A74, A75, A76], &k);
        stage(&mut k, 6, 1.0, &y1);
        self.evaluations += 6;
        let error = std::array::from_fn(|i| {
            h * (E1 * k[0][i]
                + E3 * k[2][i]
                + E4 * k[3][i]
                + E5 * k[4][i]
                + E6 * k[5][i]
                + E7 * k[6][i])
        });
        Trial { y1, k, error }
    }
}

/// y + h (a_1 k_1 + ... + a_J k_J), the terms summed in stage order.
#[inline(always)]
fn stage_state<const N: usize, const J: usize>(
    y: &[f64; N],
    h: f64,
    a: [f64; J],
    k: &[[f64; N]; 7],
) -> [f64; N] {
    std::array::from_fn(|i| y[i] + h * a.iter().zip(k).map(|(aj, kj)| aj * kj[i]).sum::<f64>())
}

/// The result of one attempted step.
struct Trial<const N: usize> {
    y1: [f64; N],
    k: [[f64; N]; 7],
    error: [f64; N],
}

impl<const N: usize> DenseStep<N> {
    fn new(t0: f64, t1: f64, y0: &[f64; N], trial: &Trial<N>, h: f64) -> Self {
        let k = &trial.k;
        let y1 = trial.y1;
        let mut coeffs = [[0.0; N]; 5];
        for i in 0..N {
            let diff = y1[i] - y0[i];
            let bspl = h * k[0][i] - diff;
            coeffs[0][i] = y0[i];
            coeffs[1][i] = diff;
            coeffs[2][i] = bspl;
            coeffs[3][i] = diff - h * k[6][i] - bspl;
            coeffs[4][i] = h
                * (D1 * k[0][i]
                    + D3 * k[2][i]
                    + D4 * k[3][i]
                    + D5 * k[4][i]
                    + D6 * k[5][i]
                    + D7 * k[6][i]);
        }
        DenseStep { t0, t1, y1, coeffs }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Any length will do: the integrator knows nothing of the model's layout.
    const LEN: usize = 7;
    type State = [f64; LEN];

    /// y_i' = -(i + 1) y_i + (a NaN beyond `poison_after`, to test failure).
    struct Decay {
        poison_after: f64,
    }

    impl OdeSystem<LEN> for Decay {
        fn derivative(&mut self, t: f64, y: &State, dy: &mut State) {
            for (i, (d, v)) in dy.iter_mut().zip(y).enumerate() {
                *d = -((i % 4) as f64 + 1.0) * v;
            }
            if t > self.poison_after {
                dy[0] = f64::NAN;
            }
        }
    }

    /// The decay from y = 1 at t = 0 with its first stage, and an integrator at
    /// rel_tol 1e-9 (max step 0.5 s).
    fn decay_start() -> (Decay, Dopri5, f64, State, State) {
        let mut ode = Decay {
            poison_after: f64::INFINITY,
        };
        let (t, y, mut k1) = (0.0, [1.0; LEN], [0.0; LEN]);
        ode.derivative(t, &y, &mut k1);
        (ode, Dopri5::new(1e-9, 1e-12, 0.5), t, y, k1)
    }

    #[test]
    fn a_stored_step_is_the_same_step() {
        let (mut ode, mut integ, mut t, mut y, mut k1) = decay_start();
        let mut last = None;
        integ
            .advance(
                &mut ode,
                &mut t,
                &mut y,
                &mut k1,
                0.3,
                Landing::Beyond,
                |_, s| last = Some(s.clone()),
            )
            .unwrap();
        let step = last.unwrap();
        assert_eq!(DenseStep::from_stored(&step.stored()), Some(step.clone()));
        let mut bad = step.stored();
        bad.rows.pop();
        assert_eq!(DenseStep::<LEN>::from_stored(&bad), None);
        bad = step.stored();
        bad.rows[3] = f64::NAN;
        assert_eq!(DenseStep::<LEN>::from_stored(&bad), None);
    }

    #[test]
    fn solves_linear_decay_to_tolerance_and_lands_exactly_on_the_end_time() {
        let (mut ode, mut integ, mut t, mut y, mut k1) = decay_start();
        let end = 1.2345678;
        let mut worst_dense: f64 = 0.0;
        integ
            .advance(
                &mut ode,
                &mut t,
                &mut y,
                &mut k1,
                end,
                Landing::Exact,
                |_, step| {
                    let tm = 0.5 * (step.t0 + step.t1);
                    let exact = (-tm).exp();
                    worst_dense = worst_dense.max((step.component_at(0, tm) - exact).abs());
                },
            )
            .unwrap();
        assert_eq!(t, end);
        for (i, yi) in y.iter().enumerate() {
            let exact = (-((i % 4) as f64 + 1.0) * end).exp();
            assert!(
                (yi - exact).abs() < 1e-8 * exact.max(1e-3),
                "{i}: {yi} vs {exact}"
            );
        }
        // The continuous extension is 4th order: well inside 1e-7 at these steps.
        assert!(worst_dense < 1e-7, "{worst_dense}");
    }

    /// Past the end, the steps are those of one run to the last end: stopping on
    /// the way changes nothing, and the state at each stop is the last step's
    /// interpolation there; exactly, each stop cuts a step short.
    #[test]
    fn landing_beyond_takes_the_steps_of_one_run_whatever_the_stops() {
        let run = |ends: &[f64], landing: Landing| {
            let (mut ode, mut integ, mut t, mut y, mut k1) = decay_start();
            let (mut steps, mut at_ends) = (Vec::new(), Vec::new());
            let mut last: Option<DenseStep<LEN>> = None;
            for &end in ends {
                if let Some(step) = last.as_ref().filter(|s| s.t1 >= end) {
                    at_ends.push(step.state_at(end));
                    continue;
                }
                integ
                    .advance(
                        &mut ode,
                        &mut t,
                        &mut y,
                        &mut k1,
                        end,
                        landing,
                        |_, step| {
                            steps.push(step.t1);
                            last = Some(step.clone());
                        },
                    )
                    .unwrap();
                assert!(t >= end);
                let step = last.as_ref().unwrap();
                at_ends.push(step.state_at(end));
            }
            (steps, at_ends)
        };
        let stops: Vec<f64> = (1..=100).map(|i| i as f64 * 0.01).collect();
        let (once, _) = run(&[1.0], Landing::Beyond);
        let (stopping, at_stops) = run(&stops, Landing::Beyond);
        assert_eq!(once, stopping);
        assert!(stopping.len() < stops.len(), "{} steps", stopping.len());
        for (end, y) in stops.iter().zip(&at_stops) {
            let exact = (-end).exp();
            assert!((y[0] - exact).abs() < 1e-8, "{end}: {} vs {exact}", y[0]);
        }
        let (exact_stops, _) = run(&stops, Landing::Exact);
        assert!(exact_stops.len() >= stops.len());
        // A step within round-off of the end lands on it in either mode.
        let (near, _) = run(&[once[0] * (1.0 - 1e-13)], Landing::Beyond);
        assert_eq!(near.last(), Some(&(once[0] * (1.0 - 1e-13))));
    }

    /// A decaying rotation in the plane, dy/dt = A y with A commuting with every
    /// rotation, so that a rotated start gives the rotated solution; `AS_VECTOR` says
    /// whether the error control measures y as one vector.
    struct Spiral<const AS_VECTOR: bool>;

    impl<const AS_VECTOR: bool> OdeSystem<2> for Spiral<AS_VECTOR> {
        fn derivative(&mut self, _t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
            *dy = [-0.1 * y[0] - 7.0 * y[1], 7.0 * y[0] - 0.1 * y[1]];
        }

        fn error_sizes(&self, y0: &[f64; 2], y1: &[f64; 2]) -> [f64; 2] {
            if AS_VECTOR {
                [vector_size(y0, y1, 0..2); 2]
            } else {
                component_sizes(y0, y1)
            }
        }
    }

    /// Integrates the spiral from the unit vector at `angle` to t = 3 s: the end
    /// state turned back by `angle`, and the accepted and rejected steps.
    fn spiral_from<const AS_VECTOR: bool>(angle: f64) -> ([f64; 2], u64, u64) {
        let mut integ = Dopri5::new(1e-8, 1e-11, 1.0);
        let (mut t, mut y) = (0.0, [angle.cos(), angle.sin()]);
        let mut k1 = [0.0; 2];
        Spiral::<AS_VECTOR>.derivative(t, &y, &mut k1);
        integ
            .advance(
                &mut Spiral::<AS_VECTOR>,
                &mut t,
                &mut y,
                &mut k1,
                3.0,
                Landing::Exact,
                |_, _| {},
            )
            .unwrap();
        let (c, s) = (angle.cos(), angle.sin());
        let back = [c * y[0] + s * y[1], -s * y[0] + c * y[1]];
        (back, integ.accepted_steps, integ.rejected_steps)
    }

    #[test]
    fn a_vector_measured_by_its_norm_takes_the_same_steps_in_any_frame() {
        let (reference, accepted, rejected) = spiral_from::<true>(0.0);
        for angle in [0.3, 1.0, 2.2] {
            let (turned, a, r) = spiral_from::<true>(angle);
            assert_eq!((a, r), (accepted, rejected), "at {angle} rad");
            let gap = (turned[0] - reference[0]).hypot(turned[1] - reference[1]);
            assert!(gap < 1e-13, "{gap} at {angle} rad");
        }
        // Scaled component by component, the steps depend on the frame.
        let plain = [0.0, 0.3, 1.0, 2.2].map(spiral_from::<false>);
        assert!(
            plain
                .iter()
                .any(|run| (run.1, run.2) != (plain[0].1, plain[0].2))
        );
    }

    #[test]
    fn reports_a_non_finite_state_and_keeps_the_last_good_step() {
        let mut ode = Decay { poison_after: 0.3 };
        let mut integ = Dopri5::new(1e-6, 1e-9, 0.05);
        let (mut t, mut y) = (0.0, [1.0; LEN]);
        let mut k1 = [0.0; LEN];
        ode.derivative(t, &y, &mut k1);
        let err = integ
            .advance(
                &mut ode,
                &mut t,
                &mut y,
                &mut k1,
                1.0,
                Landing::Exact,
                |_, _| {},
            )
            .unwrap_err();
        assert!(
            matches!(err, ModelError::NonFiniteState { time } if time == t),
            "{err:?}"
        );
        assert!(t > 0.2 && t <= 0.3, "{t}");
        assert!(y.iter().all(|v| v.is_finite()));
        assert!((y[0] - (-t).exp()).abs() < 1e-6);
    }

    #[test]
    fn refuses_to_go_backwards() {
        let mut ode = Decay {
            poison_after: f64::INFINITY,
        };
        let mut integ = Dopri5::new(1e-6, 1e-9, 0.05);
        let (mut t, mut y) = (1.0, [1.0; LEN]);
        assert!(matches!(
            integ.advance(
                &mut ode,
                &mut t,
                &mut y,
                &mut [0.0; LEN],
                0.5,
                Landing::Exact,
                |_, _| {}
            ),
            Err(ModelError::TimeGoesBackwards { .. })
        ));
        assert_eq!((t, y), (1.0, [1.0; LEN]));
    }
}
