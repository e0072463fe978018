//! Gait-cycle averages (docs/model.md §8, §3-D 8): cycles run from one
//! crossing of phi = 2 pi n to the next, located inside the integrator step by
//! the dense output. The tail tip is sampled at fixed phase intervals for the
//! Strouhal number. Speeds, efficiency and Strouhal number describe the motion
//! relative to the water: positions minus the water's own displacement.
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

use super::dynamics::{State, state};
use super::integrator::DenseStep;
use super::math::Vec3;

/// A position or direction, world frame, m.
pub type Point = [f64; 3];

fn sub(a: Point, b: Point) -> Point {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: Point, b: Point) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: Point) -> f64 {
    dot(a, a).sqrt()
}

/// r0 at a state, world frame.
fn head_at(y: &State) -> Point {
    std::array::from_fn(|k| y[state::POSITION + k])
}

/// integral U_c dt at a state: how far the water has moved.
fn water_at(y: &State) -> Point {
    std::array::from_fn(|k| y[state::WATER_DISPLACEMENT + k])
}

/// Tail samples per cycle, at phi = 2 pi (n + j / M).
pub const SAMPLES_PER_CYCLE: i64 = 32;

/// The averages of one completed cycle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CycleMetrics {
    /// s.
    pub start_time: f64,
    pub duration: f64,
    /// v_bar = |chord of r0 relative to the water| / duration, m/s.
    pub mean_speed: f64,
    /// |r0(end) - r0(start)| / duration: the mean speed over ground, m/s.
    pub mean_ground_speed: f64,
    /// P_bar = (E_f(end) - E_f(start)) / duration, W.
    pub mean_power: f64,
    /// (E_act(end) - E_act(start)) / duration, W.
    pub mean_actuation_power: f64,
    /// eta_f = F_r(v_bar) v_bar / P_bar.
    pub efficiency: f64,
    /// St = f A_pp / v_bar with f = 1 / duration.
    pub strouhal: f64,
    /// A_pp: the largest distance between two tail positions (relative to the water)
    /// projected on the plane normal to the mean direction of travel, m.
    pub tail_amplitude: f64,
    /// Unit mean direction of travel through the water over the cycle.
    pub direction: Point,
}

/// Where a cycle started.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct CycleStart {
    time: f64,
    head: Point,
    water: Point,
    energy_fluid: f64,
    energy_actuation: f64,
}

/// A crossing of a sampling level of the phase inside a step.
pub struct Crossing {
    pub time: f64,
    pub state: State,
    /// Whether it is a cycle boundary phi = 2 pi n.
    pub boundary: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CycleTracker {
    start: Option<CycleStart>,
    /// Tail tip positions relative to the water's displacement.
    tail_samples: Vec<Point>,
    completed: u64,
    last: Option<CycleMetrics>,
    /// The farthest sampling level already recorded ahead of the phase (see
    /// [`CycleTracker::for_each_crossing_ahead`]): its next crossing, and that of
    /// every level between it and the phase, is not recorded again.
    #[serde(default)]
    ahead: Option<i64>,
}

const LEVEL: f64 = TAU / SAMPLES_PER_CYCLE as f64;

/// A sampling level crossed less than `CROSSING_TOLERANCE * max(|t|, h)` after the
/// end t of an advance of length h is taken at t: the tolerance within which the
/// FMU treats two times as the same communication point (docs/fmu-interface.md §5.6), so
/// that masters forming t in different roundings (12 * 0.7 = 8.399999999999999 or
/// 0.7 + ... + 0.7 = 8.4) all count a cycle that ends on t at t.
pub const CROSSING_TOLERANCE: f64 = 1e-9;

impl CycleTracker {
    /// A tracker whose first cycle starts at the initial state if phi is on a boundary there.
    pub fn new(t: f64, y: &State, tail: Point) -> Self {
        let mut tracker = CycleTracker {
            start: None,
            tail_samples: Vec::with_capacity(4 * SAMPLES_PER_CYCLE as usize),
            completed: 0,
            last: None,
            ahead: None,
        };
        if (y[state::PHASE] / TAU).fract() == 0.0 {
            tracker.begin(t, y, tail);
        }
        tracker
    }

    pub fn completed(&self) -> u64 {
        self.completed
    }

    pub fn last(&self) -> Option<&CycleMetrics> {
        self.last.as_ref()
    }

    fn begin(&mut self, t: f64, y: &State, tail: Point) {
        self.start = Some(CycleStart {
            time: t,
            head: head_at(y),
            water: water_at(y),
            energy_fluid: y[state::ENERGY_FLUID],
            energy_actuation: y[state::ENERGY_ACTUATION],
        });
        self.tail_samples.clear();
        self.tail_samples.push(sub(tail, water_at(y)));
    }

    /// The levels already recorded ahead of the phase, held apart while an advance
    /// runs (its step callback borrows the tracker); give them back with [`Self::set_ahead`].
    pub fn take_ahead(&mut self) -> Option<i64> {
        self.ahead.take()
    }

    pub fn set_ahead(&mut self, ahead: Option<i64>) {
        self.ahead = ahead;
    }

    /// Calls `f` for every sampling level the phase crosses in this step between
    /// the phases `from` and `to` (the step's own, or a part of it), in time order,
    /// except those already recorded ahead (`ahead`, updated).
    pub fn for_each_crossing(
        step: &DenseStep<{ state::LEN }>,
        (from, to): (f64, f64),
        ahead: &mut Option<i64>,
        mut f: impl FnMut(Crossing),
    ) {
        let levels = levels_between(from, to, ahead);
        for l in levels {
            let time = locate(step, l as f64 * LEVEL);
            f(Crossing {
                time,
                state: step.state_at(time),
                boundary: is_boundary(l),
            });
        }
    }

    /// Calls `f`, in time order, for every sampling level the phase will cross
    /// within `window` s after (t1, y1), where its derivative is `dy1`, and marks
    /// them in `ahead` so that the following steps skip them. Each crossing is
    /// placed where it happens, at t1 + (level - phi1) / phi'(t1), with the state
    /// continued to first order (the error, O(window^2), is far below rounding).
    pub fn for_each_crossing_ahead(
        t1: f64,
        y1: &State,
        dy1: &State,
        window: f64,
        ahead: &mut Option<i64>,
        mut f: impl FnMut(Crossing),
    ) {
        let (phase1, rate) = (y1[state::PHASE], dy1[state::PHASE]);
        let reach = phase1 + rate * window;
        let before = *ahead;
        let levels = levels_between(phase1, reach, ahead);
        *ahead = match (levels.clone().last(), before) {
            (Some(l), _) => Some(l),
            (None, kept) => kept,
        };
        for l in levels {
            let dt = (l as f64 * LEVEL - phase1) / rate;
            f(Crossing {
                time: t1 + dt,
                state: std::array::from_fn(|i| y1[i] + dt * dy1[i]),
                boundary: is_boundary(l),
            });
        }
    }

    /// Records a crossing with the tail tip position there; closes a cycle on a boundary.
    /// `towed_drag` is F_r(v) of docs/model.md §8.
    /// `tail` is the tail tip's world position.
    pub fn record(&mut self, c: &Crossing, tail: Point, towed_drag: impl Fn(f64) -> f64) {
        let relative = sub(tail, water_at(&c.state));
        if !c.boundary {
            if self.start.is_some() {
                self.tail_samples.push(relative);
            }
            return;
        }
        if let Some(start) = self.start {
            self.tail_samples.push(relative);
            let metrics = self.close(start, c, towed_drag);
            if let Some(m) = metrics {
                self.completed += 1;
                self.last = Some(m);
            }
        }
        self.begin(c.time, &c.state, tail);
    }

    fn close(
        &self,
        start: CycleStart,
        end: &Crossing,
        towed_drag: impl Fn(f64) -> f64,
    ) -> Option<CycleMetrics> {
        let duration = end.time - start.time;
        if duration <= 0.0 {
            return None;
        }
        let head = head_at(&end.state);
        let ground = sub(head, start.head);
        let travel = sub(ground, sub(water_at(&end.state), start.water));
        let distance = norm(travel);
        let mean_speed = distance / duration;
        let mean_power = (end.state[state::ENERGY_FLUID] - start.energy_fluid) / duration;
        let mean_actuation_power =
            (end.state[state::ENERGY_ACTUATION] - start.energy_actuation) / duration;
        let efficiency = if mean_power > 0.0 {
            towed_drag(mean_speed) * mean_speed / mean_power
        } else {
            0.0
        };
        let direction = if distance > 0.0 {
            travel.map(|v| v / distance)
        } else {
            [0.0; 3]
        };
        let tail_amplitude = tail_excursion(&self.tail_samples, direction);
        let strouhal = if mean_speed > 0.0 {
            tail_amplitude / (duration * mean_speed)
        } else {
            0.0
        };
        Some(CycleMetrics {
            start_time: start.time,
            duration,
            mean_speed,
            mean_ground_speed: norm(ground) / duration,
            mean_power,
            mean_actuation_power,
            efficiency,
            strouhal,
            tail_amplitude,
            direction,
        })
    }
}

/// Whether level index `l` is a cycle boundary phi = 2 pi n.
fn is_boundary(l: i64) -> bool {
    l.rem_euclid(SAMPLES_PER_CYCLE) == 0
}

/// The level indices the phase crosses going from `phase0` to `phase1`, in the
/// order it crosses them (phase0 excluded, phase1 included), less those recorded
/// ahead. `ahead` lies on the side the phase moves to; it is cleared once passed.
fn levels_between(phase0: f64, phase1: f64, ahead: &mut Option<i64>) -> LevelRange {
    if phase1 >= phase0 {
        let (mut first, last) = (
            (phase0 / LEVEL).floor() as i64 + 1,
            (phase1 / LEVEL).floor() as i64,
        );
        if let Some(a) = *ahead
            && a >= first
        {
            first = a + 1;
            if a <= last {
                *ahead = None;
            }
        }
        LevelRange {
            next: first,
            last,
            step: 1,
        }
    } else {
        let (mut first, last) = (
            (phase0 / LEVEL).ceil() as i64 - 1,
            (phase1 / LEVEL).ceil() as i64,
        );
        if let Some(a) = *ahead
            && a <= first
        {
            first = a - 1;
            if a >= last {
                *ahead = None;
            }
        }
        LevelRange {
            next: first,
            last,
            step: -1,
        }
    }
}

/// Level indices from `next` to `last` inclusive, by `step` (+1 or -1); empty if
/// `last` lies behind `next`.
#[derive(Clone)]
struct LevelRange {
    next: i64,
    last: i64,
    step: i64,
}

impl Iterator for LevelRange {
    type Item = i64;

    fn next(&mut self) -> Option<i64> {
        if (self.last - self.next) * self.step < 0 {
            return None;
        }
        let l = self.next;
        self.next += self.step;
        Some(l)
    }
}

/// The time in the step where phi reaches `level`, by the Illinois variant of regula falsi.
fn locate(step: &DenseStep<{ state::LEN }>, level: f64) -> f64 {
    let (mut a, mut b) = (step.t0, step.t1);
    let (mut fa, mut fb) = (
        step.start_component(state::PHASE) - level,
        step.y1[state::PHASE] - level,
    );
    if fb == 0.0 {
        return b;
    }
    let mut side = 0;
    for _ in 0..60 {
        let t = if fb != fa {
            b - fb * (b - a) / (fb - fa)
        } else {
            0.5 * (a + b)
        };
        let t = if t > a.min(b) && t < a.max(b) {
            t
        } else {
            0.5 * (a + b)
        };
        let ft = step.component_at(state::PHASE, t) - level;
        if ft == 0.0 || (b - a).abs() <= 1e-15 * b.abs().max(1.0) {
            return t;
        }
        if (ft > 0.0) == (fb > 0.0) {
            b = t;
            fb = ft;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = t;
            fa = ft;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    0.5 * (a + b)
}

/// A_pp of docs/model.md §3-D 8: the samples projected on the plane normal to
/// `direction`, their largest pairwise distance found, and the peak-to-peak
/// extent along that pair's direction refined by [`peak_to_peak`]. In the plane
/// the projections lie on one line and this is the 2-D measure.
fn tail_excursion(samples: &[Point], direction: Point) -> f64 {
    if samples.len() < 2 {
        return 0.0;
    }
    let d = Vec3::new(direction[0], direction[1], direction[2]);
    let side = Vec3::<f64>::e3().cross(d);
    let n1 = if side.norm() > 1e-9 {
        side * (1.0 / side.norm())
    } else {
        // Travel along the vertical: any horizontal axis spans the normal plane.
        Vec3::e1()
    };
    let n2 = d.cross(n1);
    let project = |p: &Point| {
        let v = Vec3::new(p[0], p[1], p[2]);
        [v.dot(n1), v.dot(n2)]
    };
    let q: Vec<[f64; 2]> = samples.iter().map(project).collect();
    let (mut best, mut axis) = (-1.0, [1.0, 0.0]);
    for (i, a) in q.iter().enumerate() {
        for b in &q[i + 1..] {
            let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
            let dist = dx * dx + dy * dy;
            if dist > best {
                best = dist;
                axis = [dx, dy];
            }
        }
    }
    let len = best.sqrt();
    if len == 0.0 {
        return 0.0;
    }
    let along: Vec<f64> = q
        .iter()
        .map(|p| (p[0] * axis[0] + p[1] * axis[1]) / len)
        .collect();
    peak_to_peak(&along)
}

/// Peak-to-peak extent of evenly phased samples, each extreme refined by a
/// parabola through it and its neighbours.
fn peak_to_peak(s: &[f64]) -> f64 {
    if s.len() < 2 {
        return 0.0;
    }
    let refine = |i: usize| -> f64 {
        if i == 0 || i + 1 >= s.len() {
            return s[i];
        }
        let (a, b, c) = (s[i - 1], s[i], s[i + 1]);
        let curv = a - 2.0 * b + c;
        if curv == 0.0 {
            b
        } else {
            b - (c - a) * (c - a) / (8.0 * curv)
        }
    };
    let argmax = (0..s.len()).fold(0, |m, i| if s[i] > s[m] { i } else { m });
    let argmin = (0..s.len()).fold(0, |m, i| if s[i] < s[m] { i } else { m });
    refine(argmax) - refine(argmin)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parabolic_refinement_recovers_a_sampled_cosine_peak() {
        let n = 33;
        let samples: Vec<Point> = (0..n)
            .map(|j| [0.0, (TAU * j as f64 / 32.0 + 0.37).cos(), 0.0])
            .collect();
        let app = tail_excursion(&samples, [1.0, 0.0, 0.0]);
        assert!((app - 2.0).abs() < 2e-3, "{app}");
    }
}
