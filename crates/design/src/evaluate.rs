//! Step 2 of the paper's design cycle (section 3.1): simulate a gait until its
//! cycle averages are stabilised (docs/model.md §8: the cycle mean speed
//! changes by less than 0.1 % from one cycle to the next), then read v_bar,
//! eta_f and St of the last cycle.
use serde::{Deserialize, Serialize};

use super::design::Design;
use eel_physics::{GaitLaw, ModelError, Params, StabilityCriterion, StableSwim, Swimmer};

/// How a gait is simulated and when its averages count as stabilised.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EvaluationSettings {
    /// Body, fluid and solver; the gait law is forced to law 1 and `initial.speed`
    /// is replaced by `warm_start_speed`.
    pub params: Params,
    /// Forward speed of the straight body at t = 0, m/s. A fixed value (not the
    /// previous evaluation's speed) so that every design's result is independent
    /// of evaluation order and thread count; 0.6 m/s lies within the speeds of the
    /// paper's box (about 0.4 to 1.3 m/s), which cuts the tens of periods a start
    /// from rest needs to about 10 to 20.
    pub warm_start_speed: f64,
    /// Stabilised when |v_bar(n) - v_bar(n-1)| <= tolerance * v_bar(n) (docs/model.md §8: 0.1 %).
    pub tolerance: f64,
    /// Cycles completed before the test may pass: the first contains the ramp-in of A.
    pub min_cycles: u64,
    /// Cycles after which an unconverged gait is given up (status `not_converged`).
    pub max_cycles: u64,
}

impl Default for EvaluationSettings {
    fn default() -> Self {
        EvaluationSettings {
            params: Params::default(),
            warm_start_speed: 0.6,
            tolerance: 1e-3,
            min_cycles: 3,
            max_cycles: 60,
        }
    }
}

/// Whether an evaluation's averages may be used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Stabilised within `max_cycles`.
    Converged,
    /// Still changing after `max_cycles`; the metrics are those of the last cycle.
    NotConverged,
    /// The model refused the design or the integration failed; see `message`.
    Failed,
}

/// Averages over the last completed cycle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaitMetrics {
    /// v_bar, m/s.
    pub mean_speed: f64,
    /// v_bar / L, body lengths per second.
    pub speed_body_lengths: f64,
    /// eta_f = F_r(v_bar) v_bar / P_bar.
    pub efficiency: f64,
    /// St = f A_pp / v_bar.
    pub strouhal: f64,
    /// P_bar, W.
    pub mean_power: f64,
    /// v_bar relative change over the last two cycles.
    pub last_relative_change: f64,
}

/// The outcome of simulating one design.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    pub design: Design,
    pub status: Status,
    /// The model error of a failed evaluation.
    pub message: Option<String>,
    /// Completed gait cycles.
    pub cycles: u64,
    /// s.
    pub simulated_time: f64,
    /// None when no cycle completed.
    pub metrics: Option<GaitMetrics>,
}

impl Evaluation {
    fn failed(design: Design, error: &ModelError, cycles: u64, time: f64) -> Self {
        Evaluation {
            design,
            status: Status::Failed,
            message: Some(error.to_string()),
            cycles,
            simulated_time: time,
            metrics: None,
        }
    }

    /// The metrics, only if they may be scored.
    pub fn converged_metrics(&self) -> Option<&GaitMetrics> {
        match self.status {
            Status::Converged => self.metrics.as_ref(),
            Status::NotConverged | Status::Failed => None,
        }
    }
}

/// Simulates `design` from a straight body moving at the warm-start speed, one
/// period at a time, until the cycle mean speed is stabilised.
pub fn evaluate(design: Design, settings: &EvaluationSettings) -> Evaluation {
    simulate(design, settings).0
}

/// As [`evaluate`], also handing back the swimmer where it stopped (None when
/// the model refused the design).
pub fn simulate(design: Design, settings: &EvaluationSettings) -> (Evaluation, Option<Swimmer>) {
    if !(design.period > 0.0 && design.period.is_finite()) {
        let e = ModelError::InvalidInput {
            name: "design.period",
            value: design.period,
            reason: "must be finite and > 0",
        };
        return (Evaluation::failed(design, &e, 0, 0.0), None);
    }
    let mut params = settings.params.clone();
    params.gait.law = GaitLaw::LateralDeflection;
    params.initial.speed = settings.warm_start_speed;
    let mut swimmer = match Swimmer::new(params, design.gait_inputs()) {
        Ok(s) => s,
        Err(e) => return (Evaluation::failed(design, &e, 0, 0.0), None),
    };
    let criterion = StabilityCriterion {
        tolerance: settings.tolerance,
        min_cycles: settings.min_cycles,
        max_cycles: settings.max_cycles,
    };
    let evaluation = match swimmer.swim_until_stable(&criterion) {
        Ok(swim) => Evaluation {
            design,
            status: if swim.stable {
                Status::Converged
            } else {
                Status::NotConverged
            },
            message: None,
            cycles: swim.cycles,
            simulated_time: swimmer.time(),
            metrics: Some(GaitMetrics::of(&swim, swimmer.params().body.length)),
        },
        Err(e) => Evaluation::failed(design, &e, swimmer.outputs().cycle_count, swimmer.time()),
    };
    (evaluation, Some(swimmer))
}

impl GaitMetrics {
    fn of(swim: &StableSwim, length: f64) -> Self {
        let c = &swim.last;
        GaitMetrics {
            mean_speed: c.mean_speed,
            speed_body_lengths: c.mean_speed / length,
            efficiency: c.efficiency,
            strouhal: c.strouhal,
            mean_power: c.mean_power,
            last_relative_change: swim.relative_change,
        }
    }
}
