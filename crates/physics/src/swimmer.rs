//! The public face of the model: build a swimmer, set its gait, advance it in
//! time, read its outputs, and snapshot/restore it bit-identically.
use serde::{Deserialize, Serialize};

mod exchange;

pub use exchange::{SAMPLE_LEVEL, Tangent, TangentEvaluation, TangentOf, sample_index};

use super::ModelError;
use super::attitude::{Attitude, Unwrapped};
use super::cycle::{CROSSING_TOLERANCE, Crossing, CycleMetrics, CycleTracker, Point};
use super::dynamics::{Dynamics, Evaluation, State, state};
use super::envelope::Envelope;
use super::gait::{self, N_FILTERS};
use super::geometry::half_axes;
use super::integrator::{self, DenseStep, Dopri5, Landing, OdeSystem, StoredStep};
use super::kinematics::HeadState;
use super::loads;
use super::math::{Mat3, Quat, Real, Vec3};
use super::outputs::{BENDING_STATIONS, Outputs};
use super::params::{GaitInputs, Params, Tunables};

/// Version of the [`Snapshot`] layout (2: the 3-D model; 3: gait laws 3 and 4, 24
/// filters and 67 states; 4: the integrator's remembered error, for its PI step control;
/// 5: the step past the swimmer's time and the landing of the next advance).
pub const SNAPSHOT_VERSION: u32 = 5;

/// The dynamics with the gait inputs held over an integration interval.
struct HeldInputs<'a> {
    dynamics: &'a mut Dynamics,
    targets: [f64; N_FILTERS],
    /// The loads and powers of the latest evaluation, whose buffers the workspace holds.
    latest: Option<Evaluation>,
}

impl OdeSystem<{ state::LEN }> for HeldInputs<'_> {
    fn derivative(&mut self, _t: f64, y: &State, dy: &mut State) {
        self.latest = Some(self.dynamics.evaluate(y, &self.targets, dy));
    }

    /// Frame-independent error sizes (docs/model.md, "Error control"): the head's velocity, its
    /// angular velocity and its quaternion are each measured by their norm, and the
    /// two positions (the head's, the water's displacement) by the body length, so
    /// that a rotated or a translated problem takes the same steps and a swimmer
    /// meets the tolerance at every heading alike. (Scaled component by component,
    /// a swimmer heading along x had its lateral position held to rel_tol |y|, far
    /// tighter than one heading at 45 degrees.)
    fn error_sizes(&self, y0: &State, y1: &State) -> State {
        let mut sizes = integrator::component_sizes(y0, y1);
        let vector = |start: usize, len: usize| integrator::vector_size(y0, y1, start..start + len);
        let length_m = self.dynamics.geom.length;
        let blocks = [
            (state::POSITION, 3, length_m),
            (state::ORIENTATION, 4, vector(state::ORIENTATION, 4)),
            (state::VELOCITY, 3, vector(state::VELOCITY, 3)),
            (
                state::ANGULAR_VELOCITY,
                3,
                vector(state::ANGULAR_VELOCITY, 3),
            ),
            (state::WATER_DISPLACEMENT, 3, length_m),
        ];
        for (start, len, size) in blocks {
            sizes[start..start + len].fill(size);
        }
        sizes
    }
}

impl HeldInputs<'_> {
    fn new(dynamics: &mut Dynamics, targets: [f64; N_FILTERS]) -> HeldInputs<'_> {
        HeldInputs {
            dynamics,
            targets,
            latest: None,
        }
    }

    fn tail_position(&mut self, y: &State) -> Point {
        self.dynamics.tail_position(y, &self.targets).to_array()
    }

    fn record_crossing(&mut self, tracker: &mut CycleTracker, crossing: &Crossing) {
        let tail = self.tail_position(&crossing.state);
        let (geom, resistance) = (&self.dynamics.geom, &self.dynamics.resistance);
        tracker.record(crossing, tail, |v| resistance.towed_drag(geom, v));
    }
}

/// The integrator's last step when it ended past the swimmer's time
/// (docs/model.md, "Communication points"): the swimmer's state is this step's
/// interpolation at its time, and the next advance with the same inputs goes on
/// from the step's end.
#[derive(Clone, Debug, PartialEq)]
struct Pending {
    step: DenseStep<{ state::LEN }>,
    /// dy/dt at the step's end: the next step's first stage.
    derivative: State,
}

/// The integrator's step past the swimmer's time, as plain numbers, for a snapshot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StoredPending {
    pub step: StoredStep,
    pub derivative: Vec<f64>,
}

impl Pending {
    fn stored(&self) -> StoredPending {
        StoredPending {
            step: self.step.stored(),
            derivative: self.derivative.to_vec(),
        }
    }

    /// None unless the numbers make a step past `time`, with a finite derivative.
    fn from_stored(s: &StoredPending, time: f64) -> Option<Pending> {
        let step = DenseStep::from_stored(&s.step).filter(|p| p.t0 <= time && time < p.t1)?;
        let derivative: State = s.derivative.as_slice().try_into().ok()?;
        derivative
            .iter()
            .all(|d| d.is_finite())
            .then_some(Pending { step, derivative })
    }
}

/// Everything needed to resume a run exactly (serde-serialisable).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    pub version: u32,
    pub params: Params,
    pub inputs: GaitInputs,
    pub time: f64,
    pub state: Vec<f64>,
    pub integrator: Dopri5,
    pub tracker: CycleTracker,
    pub unwrapped: Unwrapped,
    /// The integrator's step past `time`, if its last advance ended inside one.
    /// A snapshot written before it existed (version 4) still parses, so that its
    /// version, not a missing field, is what refuses it.
    #[serde(default)]
    pub pending: Option<StoredPending>,
    /// Whether the next advance lands exactly on its end time.
    #[serde(default)]
    pub land_exactly: bool,
}

/// Instantaneous diagnostics beyond the outputs, for verification; world frame.
#[derive(Clone, Copy, Debug)]
pub struct Diagnostics {
    pub evaluation: Evaluation,
    /// KE, J.
    pub kinetic_energy: f64,
    /// N(0) from the sweep, N: must equal the nose loads F_rH + F_vH.
    pub internal_force_at_nose: Point,
    /// C(0) from the sweep, N m: must vanish.
    pub moment_at_nose: Point,
    /// P_act from the sweep's internal moments, W: must equal the evaluation's
    /// `power_actuation`, which is the energy balance dKE/dt + P_f - P_g (docs/model.md §3-D 9.4).
    pub internal_power: f64,
    pub head: HeadState,
    /// r'(L): velocity of the tail tip, m/s.
    pub tail_velocity: Point,
    /// t1(L), t2(L): the tail section's tangent and lateral axis.
    pub tail_tangent: Point,
    pub tail_lateral: Point,
}

/// A self-propelled swimmer.
#[derive(Clone, Debug)]
pub struct Swimmer {
    params: Params,
    inputs: GaitInputs,
    dynamics: Dynamics,
    integrator: Dopri5,
    time: f64,
    y: State,
    tracker: CycleTracker,
    unwrapped: Unwrapped,
    outputs: Outputs,
    diagnostics: Diagnostics,
    /// dy/dt at (time, y) with the current inputs: the next step's first stage.
    derivative: State,
    /// The integrator's step past `time`, while the inputs it was taken with hold;
    /// boxed, so that moving the swimmer's state around (every new state in Model
    /// Exchange) does not copy its 3 kB.
    pending: Option<Box<Pending>>,
    /// Whether the next advance ends its last step on its end time ([`Landing::Exact`])
    /// rather than past it: after a change of inputs, parameters or state, since an
    /// importer that changes them at one communication point usually changes them
    /// at the next one, where a step past it would be thrown away.
    land_exactly: bool,
}

impl Swimmer {
    /// A straight swimmer at rest (or at `initial.speed`) at t = 0.
    pub fn new(params: Params, inputs: GaitInputs) -> Result<Self, ModelError> {
        params.validate()?;
        inputs.validate()?;
        let y = initial_state(&params, &inputs);
        let mut dynamics = Dynamics::new(&params);
        let targets = inputs.to_array();
        let tail = dynamics.tail_position(&y, &targets).to_array();
        let s = &params.solver;
        let unwrapped = Unwrapped {
            heading: params.initial.heading,
            roll: params.initial.roll,
        };
        let mut swimmer = Swimmer {
            integrator: Dopri5::new(s.rel_tol, s.abs_tol, s.max_step),
            tracker: CycleTracker::new(0.0, &y, tail),
            unwrapped,
            params,
            inputs,
            time: 0.0,
            y,
            outputs: Outputs::default(),
            diagnostics: Diagnostics {
                evaluation: Evaluation::default(),
                kinetic_energy: 0.0,
                internal_force_at_nose: [0.0; 3],
                moment_at_nose: [0.0; 3],
                internal_power: 0.0,
                head: Dynamics::head_state(&y),
                tail_velocity: [0.0; 3],
                tail_tangent: [0.0; 3],
                tail_lateral: [0.0; 3],
            },
            derivative: [0.0; state::LEN],
            pending: None,
            land_exactly: false,
            dynamics,
        };
        swimmer.refresh();
        Ok(swimmer)
    }

    /// The default body swimming the paper's initial gait.
    pub fn paper_initial() -> Self {
        Self::new(Params::default(), GaitInputs::default()).expect("the defaults are valid")
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn inputs(&self) -> &GaitInputs {
        &self.inputs
    }

    /// s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The integrator, with its step and evaluation counters.
    pub fn integrator(&self) -> &Dopri5 {
        &self.integrator
    }

    /// The raw state vector (layout in `dynamics::state`).
    pub fn state(&self) -> &State {
        &self.y
    }

    /// New gait inputs, held from now until changed; nothing changes on error.
    pub fn set_inputs(&mut self, inputs: GaitInputs) -> Result<(), ModelError> {
        inputs.validate()?;
        self.inputs = inputs;
        self.restart_here();
        Ok(())
    }

    /// After a change of inputs, parameters or state: the integrator goes on from
    /// the swimmer's own (time, y), and lands its next advance exactly.
    fn restart_here(&mut self) {
        self.pending = None;
        self.land_exactly = true;
        self.refresh();
    }

    /// Changes the tunable parameters; nothing changes on error.
    pub fn set_tunables(&mut self, tunables: Tunables) -> Result<(), ModelError> {
        tunables.validate()?;
        self.params.set_tunables(tunables);
        self.dynamics.resistance.cd2 = tunables.cd2;
        self.dynamics.resistance.cp = tunables.cp;
        self.dynamics.time_constant = tunables.time_constant;
        self.restart_here();
        Ok(())
    }

    /// Integrates to `t_end` with the inputs held. A gait cycle (or tail sample)
    /// that ends within [`CROSSING_TOLERANCE`] `* max(|t_end|, t_end - time)` after
    /// `t_end` is counted at `t_end`, with the metrics of the crossing itself. On
    /// error the swimmer stays at the last accepted internal step, whose time the
    /// error reports.
    ///
    /// With `solver.step_past_communication_points`, and unless the inputs,
    /// parameters or state changed since the last advance, the integrator's steps
    /// do not stop at `t_end`: the state there is the last step's interpolation
    /// (docs/model.md, "Communication points"), and the next advance goes on from
    /// that step's end.
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), ModelError> {
        if !t_end.is_finite() {
            return Err(ModelError::InvalidInput {
                name: "time",
                value: t_end,
                reason: "must be finite",
            });
        }
        if t_end < self.time {
            return Err(ModelError::TimeGoesBackwards {
                time: self.time,
                target: t_end,
            });
        }
        if t_end == self.time {
            return Ok(());
        }
        let window = CROSSING_TOLERANCE * t_end.abs().max(t_end - self.time);
        let mut ahead = self.tracker.take_ahead();
        let result = self.integrate_to(t_end, &mut ahead);
        if result.is_ok() {
            let mut sys = HeldInputs::new(&mut self.dynamics, self.inputs.to_array());
            let tracker = &mut self.tracker;
            CycleTracker::for_each_crossing_ahead(
                self.time,
                &self.y,
                &self.derivative,
                window,
                &mut ahead,
                |crossing| sys.record_crossing(tracker, &crossing),
            );
        }
        self.tracker.set_ahead(ahead);
        match result {
            // The evaluation at the final state: its buffers are the outputs'.
            Ok(latest) => {
                self.observe(latest);
                Ok(())
            }
            // The last evaluation was a refused trial: evaluate the kept state afresh.
            Err(e) => {
                self.refresh();
                Err(e)
            }
        }
    }

    /// Moves (time, y, derivative) to `t_end`, through what is left of a pending step
    /// and then the integrator's steps, recording the crossings on the way; the
    /// evaluation at the new state, whose buffers the workspace holds.
    fn integrate_to(
        &mut self,
        t_end: f64,
        ahead: &mut Option<i64>,
    ) -> Result<Evaluation, ModelError> {
        if let Some(pending) = self.pending.take() {
            let step = &pending.step;
            let to_phase = if t_end < step.t1 {
                step.component_at(state::PHASE, t_end)
            } else {
                step.y1[state::PHASE]
            };
            let mut sys = HeldInputs::new(&mut self.dynamics, self.inputs.to_array());
            let tracker = &mut self.tracker;
            CycleTracker::for_each_crossing(step, (self.y[state::PHASE], to_phase), ahead, |c| {
                sys.record_crossing(tracker, &c)
            });
            if t_end < step.t1 {
                let y = step.state_at(t_end);
                self.pending = Some(pending);
                return Ok(self.move_to(t_end, y));
            }
            (self.time, self.y, self.derivative) = (step.t1, step.y1, pending.derivative);
            self.unwrap_attitude();
            if t_end == self.time {
                return Ok(self.evaluate_here());
            }
        }
        let landing = if self.land_exactly || !self.params.solver.step_past_communication_points {
            Landing::Exact
        } else {
            Landing::Beyond
        };
        self.land_exactly = false;
        let mut sys = HeldInputs::new(&mut self.dynamics, self.inputs.to_array());
        let (tracker, unwrapped) = (&mut self.tracker, &mut self.unwrapped);
        let mut phase0 = self.y[state::PHASE];
        let (time, y, k1) = (&mut self.time, &mut self.y, &mut self.derivative);
        let past_end =
            self.integrator
                .advance(&mut sys, time, y, k1, t_end, landing, |sys, step| {
                    let to_phase = if step.t1 > t_end {
                        step.component_at(state::PHASE, t_end)
                    } else {
                        *unwrapped =
                            Attitude::of(&Dynamics::head_state(&step.y1)).unwrap(*unwrapped);
                        step.y1[state::PHASE]
                    };
                    CycleTracker::for_each_crossing(step, (phase0, to_phase), ahead, |c| {
                        sys.record_crossing(tracker, &c)
                    });
                    phase0 = step.y1[state::PHASE];
                })?;
        let latest = sys.latest;
        match past_end {
            Some(step) => {
                let y = step.state_at(t_end);
                self.pending = Some(Box::new(Pending {
                    step,
                    derivative: self.derivative,
                }));
                Ok(self.move_to(t_end, y))
            }
            // An advance over a span evaluates at least once; should it not, the
            // state is evaluated afresh rather than trusted.
            None => Ok(latest.unwrap_or_else(|| self.evaluate_here())),
        }
    }

    /// The swimmer at (t, y) inside the pending step, evaluated there.
    fn move_to(&mut self, t: f64, y: State) -> Evaluation {
        (self.time, self.y) = (t, y);
        self.unwrap_attitude();
        self.evaluate_here()
    }

    /// Heading and roll unwrapped against the attitude at the current state.
    fn unwrap_attitude(&mut self) {
        self.unwrapped = Attitude::of(&Dynamics::head_state(&self.y)).unwrap(self.unwrapped);
    }

    /// The derivative at the current state, and the evaluation whose buffers the
    /// workspace then holds.
    fn evaluate_here(&mut self) -> Evaluation {
        let targets = self.inputs.to_array();
        self.dynamics
            .evaluate(&self.y, &targets, &mut self.derivative)
    }

    /// Advances by `dt` seconds.
    pub fn advance_by(&mut self, dt: f64) -> Result<(), ModelError> {
        self.advance_to(self.time + dt)
    }

    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }

    pub fn diagnostics(&self) -> &Diagnostics {
        &self.diagnostics
    }

    /// The body's and the fluid's linear impulse integral (mu r' + p) dX, N s, and
    /// their angular impulse integral [r x (mu r' + p) + R J R^T w + I_a w1 t1] dX
    /// about the origin, N m s, world frame (docs/model.md §3-D 9.3), at the current
    /// state: from the workspace, which holds the evaluation there. Computed when
    /// asked rather than at every step, since only the verification reads them.
    pub fn impulse(&self) -> (Point, Point) {
        let (p, l) = self.dynamics.impulse(&self.diagnostics.head);
        (p.to_array(), l.to_array())
    }

    /// Resolution indicators of the current shape and speed (docs/limits.md).
    pub fn envelope(&self) -> Envelope {
        Envelope::measure(
            &self.dynamics.geom,
            &self.params.body,
            &self.dynamics.work.shape,
            &self.inputs,
            self.outputs.cycle_mean_speed,
        )
    }

    /// The last completed gait cycle.
    pub fn last_cycle(&self) -> Option<&CycleMetrics> {
        self.tracker.last()
    }

    /// F_r(v): drag of the straight body towed at v m/s (docs/model.md §8), N.
    pub fn towed_drag(&self, speed: f64) -> f64 {
        self.dynamics
            .resistance
            .towed_drag(&self.dynamics.geom, speed)
    }

    /// Body mass, kg.
    pub fn body_mass(&self) -> f64 {
        self.dynamics.geom.mass
    }

    /// M_a1, kg.
    pub fn head_added_mass(&self) -> f64 {
        self.dynamics.geom.ma1_head
    }

    /// m_a2(L), kg/m.
    pub fn tail_added_mass(&self) -> f64 {
        self.dynamics.geom.ma2_tail
    }

    /// (C . t1, C . t2, C . t3): torsion and bending moments (N m) at each abscissa of
    /// `stations` (m from the nose).
    pub fn internal_moments(&self, stations: &[f64]) -> Vec<Point> {
        let w = &self.dynamics.work;
        stations
            .iter()
            .map(|&x| {
                loads::moment_components_at(
                    &self.dynamics.geom,
                    &w.shape.node_frame,
                    &w.internal_moment,
                    x,
                )
                .to_array()
            })
            .collect()
    }

    /// Bending moment C . t3 (N m, the 2-D C) at each abscissa of `stations` (m from the nose).
    pub fn bending_moments(&self, stations: &[f64]) -> Vec<f64> {
        self.internal_moments(stations)
            .into_iter()
            .map(|m| m[2])
            .collect()
    }

    /// Backbone node positions in the world frame, nose first, m.
    pub fn backbone(&self) -> Vec<Point> {
        let head = &self.diagnostics.head;
        self.dynamics
            .work
            .shape
            .xi
            .iter()
            .map(|&xi| (head.r0 + head.to_world(xi)).to_array())
            .collect()
    }

    /// The body's outline seen from above: the edges at +- a t2 of every node
    /// (left edge nose to tail, then right edge back), world frame, m.
    pub fn outline(&self) -> Vec<Point> {
        self.outline_along(1, |(a, _)| a)
    }

    /// The body's outline seen from the side: the edges at +- b t3 of every node
    /// (lower edge nose to tail, then upper edge back), world frame, m.
    pub fn side_outline(&self) -> Vec<Point> {
        self.outline_along(2, |(_, b)| b)
    }

    /// The edges at +- half-axis times the section axis `t_index` (1: t2, 2: t3).
    fn outline_along(&self, t_index: usize, half_axis: fn((f64, f64)) -> f64) -> Vec<Point> {
        let head = &self.diagnostics.head;
        let shape = &self.dynamics.work.shape;
        let h = self.dynamics.geom.h;
        let edge = |i: usize, side: f64| {
            let extent = half_axis(half_axes(&self.params.body, i as f64 * h));
            let axis = head.to_world(shape.node_frame[i].c[t_index]);
            (head.r0 + head.to_world(shape.xi[i]) + axis * (side * extent)).to_array()
        };
        let n = shape.xi.len();
        let first = (0..n).map(|i| edge(i, -1.0));
        let second: Vec<Point> = (0..n).map(|i| edge(i, 1.0)).collect();
        first.chain(second.into_iter().rev()).collect()
    }

    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            version: SNAPSHOT_VERSION,
            params: self.params.clone(),
            inputs: self.inputs,
            time: self.time,
            state: self.y.to_vec(),
            integrator: self.integrator.clone(),
            tracker: self.tracker.clone(),
            unwrapped: self.unwrapped,
            pending: self.pending.as_ref().map(|p| p.stored()),
            land_exactly: self.land_exactly,
        }
    }

    /// A swimmer resumed from a snapshot; it continues bit-identically.
    pub fn from_snapshot(snapshot: &Snapshot) -> Result<Self, ModelError> {
        let mut s = Swimmer::new(snapshot.params.clone(), snapshot.inputs)?;
        s.restore(snapshot)?;
        Ok(s)
    }

    /// Restores a snapshot taken of a swimmer with the same parameters; nothing changes on error.
    pub fn restore(&mut self, snapshot: &Snapshot) -> Result<(), ModelError> {
        let incompatible = |reason: String| Err(ModelError::IncompatibleSnapshot { reason });
        if snapshot.version != SNAPSHOT_VERSION {
            return incompatible(format!(
                "version {} (expected {SNAPSHOT_VERSION})",
                snapshot.version
            ));
        }
        if snapshot.state.len() != state::LEN {
            return incompatible(format!(
                "{} state values (expected {})",
                snapshot.state.len(),
                state::LEN
            ));
        }
        let finite = snapshot.time.is_finite()
            && snapshot.state.iter().all(|v| v.is_finite())
            && snapshot.unwrapped.heading.is_finite()
            && snapshot.unwrapped.roll.is_finite();
        if !finite {
            return incompatible("non-finite values".into());
        }
        if snapshot.params != self.params {
            // Tunables may differ; anything else needs a new swimmer.
            let mut p = snapshot.params.clone();
            p.set_tunables(self.params.tunables());
            if p != self.params {
                return incompatible("different fixed parameters".into());
            }
        }
        let pending = match &snapshot.pending {
            Some(stored) => match Pending::from_stored(stored, snapshot.time) {
                Some(p) => Some(Box::new(p)),
                None => return incompatible("an unusable step past its time".into()),
            },
            None => None,
        };
        snapshot.inputs.validate()?;
        snapshot.params.tunables().validate()?;
        self.set_tunables(snapshot.params.tunables())?;
        self.inputs = snapshot.inputs;
        self.time = snapshot.time;
        self.y.copy_from_slice(&snapshot.state);
        self.integrator = snapshot.integrator.clone();
        self.tracker = snapshot.tracker.clone();
        self.unwrapped = snapshot.unwrapped;
        self.refresh();
        self.pending = pending;
        self.land_exactly = snapshot.land_exactly;
        Ok(())
    }

    /// Recomputes the derivative, outputs and diagnostics at the current state.
    fn refresh(&mut self) {
        let evaluation = self.evaluate_here();
        self.observe(evaluation);
    }

    /// Outputs and diagnostics from an evaluation at the current state, whose
    /// buffers the workspace still holds.
    fn observe(&mut self, evaluation: Evaluation) {
        let head = Dynamics::head_state(&self.y);
        let internal_power = self.dynamics.internal_loads();
        let w = &self.dynamics.work;
        let n = self.dynamics.geom.cells;
        let tail_frame = head.frame.mul_mat(&w.shape.node_frame[n]);
        self.diagnostics = Diagnostics {
            evaluation,
            kinetic_energy: self.dynamics.kinetic_energy(),
            internal_force_at_nose: head.to_world(w.internal_force[0]).to_array(),
            moment_at_nose: head.to_world(w.internal_moment[0]).to_array(),
            internal_power,
            head,
            tail_velocity: head.to_world(w.nodes[n].vel).to_array(),
            tail_tangent: tail_frame.c[0].to_array(),
            tail_lateral: tail_frame.c[1].to_array(),
        };
        self.outputs = self.compute_outputs(&head, &evaluation);
    }

    fn compute_outputs(&self, head: &HeadState, e: &Evaluation) -> Outputs {
        let discrete = Discrete {
            time: self.time,
            unwrapped: self.unwrapped,
            cycle: self.tracker.last().copied().unwrap_or_default(),
            completed: self.tracker.completed(),
        };
        outputs_at(
            &self.dynamics,
            &self.y,
            head,
            e,
            self.diagnostics.kinetic_energy,
            &discrete,
        )
    }
}

/// What the outputs take from outside the state: the time, the branches of the
/// unwrapped angles and the last completed cycle (constant between events).
pub(crate) struct Discrete {
    pub time: f64,
    pub unwrapped: Unwrapped,
    pub cycle: CycleMetrics,
    pub completed: u64,
}

/// The outputs at state `y` from the dynamics' evaluation `e` there, whose
/// buffers its workspace still holds (docs/fmu-interface.md §2.4, docs/model.md §3-D
/// 10), over any scalar: with dual numbers, their directional derivatives.
pub(crate) fn outputs_at<T: Real>(
    dynamics: &Dynamics<T>,
    y: &State<T>,
    head: &HeadState<T>,
    e: &Evaluation<T>,
    kinetic_energy: T,
    discrete: &Discrete,
) -> Outputs<T> {
    let g = &dynamics.geom;
    let w = &dynamics.work;
    let tail = head.r0 + head.to_world(w.shape.xi[g.cells]);
    let com = head.r0 + dynamics.centre_of_mass_offset(head);
    let attitude = Attitude::of(head);
    let (heading, roll) = attitude.unwrapped_angles(discrete.unwrapped);
    let (forward, lateral) = horizontal_components(head.v0, &head.frame);
    let current = Vec3::from_slice(&y[state::FILTER + gait::CURRENT..][..3]);
    let cycle = &discrete.cycle;
    let moments: [Vec3<T>; BENDING_STATIONS] = std::array::from_fn(|i| {
        let x = (i + 1) as f64 * g.length / (BENDING_STATIONS + 1) as f64;
        loads::moment_components_at(g, &w.shape.node_frame, &w.internal_moment, x)
    });
    Outputs {
        time: discrete.time,
        head_x: head.r0.x,
        head_y: head.r0.y,
        head_z: head.r0.z,
        heading,
        pitch: attitude.pitch,
        roll,
        head_vx: head.v0.x,
        head_vy: head.v0.y,
        head_vz: head.v0.z,
        forward_speed: forward,
        lateral_speed: lateral,
        speed_through_water: (head.v0 - current).norm(),
        yaw_rate: attitude.yaw_rate,
        pitch_rate: attitude.pitch_rate,
        roll_rate: attitude.roll_rate,
        tail_x: tail.x,
        tail_y: tail.y,
        tail_z: tail.z,
        com_x: com.x,
        com_y: com.y,
        com_z: com.z,
        power_fluid: e.power_fluid,
        power_actuation: e.power_actuation,
        energy_fluid: y[state::ENERGY_FLUID],
        energy_actuation: y[state::ENERGY_ACTUATION],
        kinetic_energy,
        cycle_count: discrete.completed,
        cycle_mean_speed: T::cst(cycle.mean_speed),
        cycle_mean_ground_speed: T::cst(cycle.mean_ground_speed),
        cycle_mean_power: T::cst(cycle.mean_power),
        cycle_efficiency: T::cst(cycle.efficiency),
        cycle_strouhal: T::cst(cycle.strouhal),
        bending: moments.map(|m| m.z),
        pitch_bending: moments.map(|m| m.y),
        torsion: moments.map(|m| m.x),
    }
}

/// The head velocity's components along the horizontal nose direction and
/// across it (to the nose's left), m/s (docs/model.md §3-D 10).
fn horizontal_components<T: Real>(v: Vec3<T>, frame: &Mat3<T>) -> (T, T) {
    let nose = -frame.c[0];
    let norm = nose.x.hypot(nose.y);
    if norm.re() == 0.0 {
        return (T::zero(), T::zero());
    }
    let (cx, sx) = (nose.x / norm, nose.y / norm);
    (v.x * cx + v.y * sx, -v.x * sx + v.y * cx)
}

/// Straight body, nose at `initial.(x, y, z)` with the attitude of
/// `initial.(heading, pitch, roll)`, moving along the nose direction at
/// `initial.speed` over ground; filters as docs/model.md §3 says.
fn initial_state(params: &Params, inputs: &GaitInputs) -> State {
    let ini = &params.initial;
    let mut y = [0.0; state::LEN];
    y[state::POSITION..state::POSITION + 3].copy_from_slice(&[ini.x, ini.y, ini.z]);
    // The nose frame (-t1, -t2, t3) = Rz(yaw) Ry(-pitch) Rx(roll); R0 = that times diag(-1, -1, 1),
    // a half turn about the nose frame's third axis.
    let q = Quat::from_axis_angle([0.0, 0.0, 1.0], ini.heading)
        .compose(Quat::from_axis_angle([0.0, 1.0, 0.0], -ini.pitch))
        .compose(Quat::from_axis_angle([1.0, 0.0, 0.0], ini.roll))
        .compose(Quat::new(0.0, 0.0, 0.0, 1.0));
    y[state::ORIENTATION..state::ORIENTATION + 4].copy_from_slice(&q.to_array());
    let nose = -q.to_matrix().c[0];
    y[state::VELOCITY..state::VELOCITY + 3].copy_from_slice(&(nose * ini.speed).to_array());
    let filters = gait::initial_filter_values(&inputs.to_array());
    y[state::FILTER..state::FILTER + N_FILTERS].copy_from_slice(&filters);
    y
}
