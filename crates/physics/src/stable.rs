//! Swimming until the gait's averages are stabilised (docs/model.md §8: the cycle
//! mean speed changes by less than 0.1 % from one cycle to the next).
use serde::{Deserialize, Serialize};

use super::ModelError;
use super::cycle::CycleMetrics;
use super::swimmer::Swimmer;

/// When a swim counts as stabilised.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StabilityCriterion {
    /// Stable when |v_bar(n) - v_bar(n-1)| <= tolerance v_bar(n) (docs/model.md §8: 1e-3).
    pub tolerance: f64,
    /// Cycles to complete before the test may pass (the first holds the gait's ramp-in).
    pub min_cycles: u64,
    /// Cycles after which the swim stops unstabilised.
    pub max_cycles: u64,
}

impl Default for StabilityCriterion {
    fn default() -> Self {
        StabilityCriterion {
            tolerance: 1e-3,
            min_cycles: 3,
            max_cycles: 200,
        }
    }
}

/// Where a swim until stable stopped.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StableSwim {
    /// Whether the criterion was met (else `max_cycles` ran out).
    pub stable: bool,
    /// The last completed cycle.
    pub last: CycleMetrics,
    /// Relative change of the mean speed over the last two cycles (infinite after one).
    pub relative_change: f64,
    /// Cycles completed since the swimmer started.
    pub cycles: u64,
}

impl Swimmer {
    /// Advances half a period at a time, so that no call can close two cycles,
    /// until `criterion` is met or `criterion.max_cycles` cycles have completed.
    /// Needs a non-zero frequency; integration errors are passed on, the swimmer
    /// then at its last good step.
    pub fn swim_until_stable(
        &mut self,
        criterion: &StabilityCriterion,
    ) -> Result<StableSwim, ModelError> {
        let frequency = self.inputs().frequency;
        if frequency == 0.0 {
            return Err(ModelError::InvalidInput {
                name: "gait.frequency",
                value: frequency,
                reason: "must be non-zero for gait cycles to complete",
            });
        }
        let half_period = 0.5 / frequency.abs();
        let mut previous: Option<f64> = None;
        let mut seen = self.outputs().cycle_count;
        loop {
            self.advance_by(half_period)?;
            let cycles = self.outputs().cycle_count;
            if cycles == seen {
                continue;
            }
            seen = cycles;
            let Some(last) = self.last_cycle().copied() else {
                continue;
            };
            let v = last.mean_speed;
            let relative_change = previous.map_or(f64::INFINITY, |p| ((v - p) / v).abs());
            previous = Some(v);
            let stable =
                v > 0.0 && relative_change <= criterion.tolerance && cycles >= criterion.min_cycles;
            if stable || cycles >= criterion.max_cycles {
                return Ok(StableSwim {
                    stable,
                    last,
                    relative_change,
                    cycles,
                });
            }
        }
    }
}
