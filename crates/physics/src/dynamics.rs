//! Whole-body Newton-Euler dynamics (docs/model.md §3-D 6) and the right-hand side
//! of the state equations, with the internal loads and powers (sections 7, 8)
//! evaluated alongside. O(N) per evaluation; buffers are sized once.
//!
//! The balance is assembled in head-frame components: the unknowns are
//! q'' = (R0^T dV0/dt, R0^T dw0/dt), and every vector of the loop below is in the
//! basis R0, so no cell is rotated into the world; only the solution is.
use std::f64::consts::TAU;

use super::fluid::{self, Friction, Resistance};
use super::gait::{self, GaitJets, N_FILTERS};
use super::geometry::Geometry;
use super::kinematics::{
    CellKinematics, HeadState, PointKinematics, Shape, TailTip, body_kinematics,
};
use super::loads;
use super::math::known::{
    Axis, C, Cross, Dot, Flat, Forms, FrameRef, I, InPlane, Kind, NearPlane, Normal, O, Plane,
    Scalar, Scalar3, Space, Stores, Vector,
};
use super::math::{Quat, Real, Vec3, solve_spd6};
use super::params::{GaitLaw, Params};

mod in_plane;

/// Layout of the state vector, declared in [`crate::layout`].
pub use super::layout::state;

pub type State<T = f64> = [T; state::LEN];

/// Everything one evaluation yields besides the state derivative.
#[derive(Clone, Copy, Debug)]
pub struct Evaluation<T: Real = f64> {
    /// dV0/dt and dw0/dt, world frame.
    pub head_acceleration: Vec3<T>,
    pub head_angular_acceleration: Vec3<T>,
    /// P_f: power given to the water by all fluid loads, W (docs/model.md §3-D 8).
    pub power_fluid: T,
    /// P_act, W: from the energy balance dKE/dt + P_f - P_g, which the discrete
    /// model satisfies to round-off (docs/model.md §3-D 8, 9.4), so that the right-hand
    /// side needs no sweep of the internal loads; [`Dynamics::internal_loads`] gives
    /// the same power from the internal moments.
    pub power_actuation: T,
    /// P_g: power of gravity, buoyancy and the ballast on the body, W.
    pub power_gravity: T,
    /// dKE/dt, W.
    pub kinetic_energy_rate: T,
    /// F_rT and F_rH + F_vH, world frame, N.
    pub tail_force: Vec3<T>,
    pub nose_force: Vec3<T>,
}

impl<T: Real> Default for Evaluation<T> {
    fn default() -> Self {
        let (z, zero) = (Vec3::zero(), T::zero());
        Evaluation {
            head_acceleration: z,
            head_angular_acceleration: z,
            power_fluid: zero,
            power_actuation: zero,
            power_gravity: zero,
            kinetic_energy_rate: zero,
            tail_force: z,
            nose_force: z,
        }
    }
}

/// Scratch space of one evaluation, reused; vectors in head-frame components.
#[derive(Clone, Debug)]
pub struct Workspace<T: Real = f64> {
    pub shape: Shape<T>,
    pub cells: Vec<CellKinematics<T>>,
    pub nodes: Vec<PointKinematics<T>>,
    /// Each segment's loads, from the assembly to the net loads.
    loads: Vec<CellLoads<T>>,
    /// mu r'' - f and d(R J R^T w)/dt - c per cell, N/m and N m/m.
    net_load: Vec<Vec3<T>>,
    spin_load: Vec<Vec3<T>>,
    /// N and C at the nodes (C about r(X)), N and N m, of the evaluation that
    /// [`Dynamics::internal_loads`] last swept (not refreshed by an evaluation).
    pub internal_force: Vec<Vec3<T>>,
    pub internal_moment: Vec<Vec3<T>>,
    /// F_rT of the last evaluation, head-frame components, N: the sweep's start.
    tail_force: Vec3<T>,
    /// The kinds of the kinematics above: of a body that stays in its plane
    /// (`in_plane`: every w along e3), of the tangent of such a body out of it
    /// ([`NearPlane`]: every value out of the plane is zero), or general.
    forms: Forms,
}

impl<T: Real> Workspace<T> {
    pub fn with_cells(n: usize) -> Self {
        let z = Vec3::zero();
        Workspace {
            shape: Shape::with_cells(n),
            cells: vec![CellKinematics::default(); n],
            nodes: vec![PointKinematics::default(); n + 1],
            loads: vec![CellLoads::default(); n],
            net_load: vec![z; n],
            spin_load: vec![z; n],
            internal_force: vec![z; n + 1],
            internal_moment: vec![z; n + 1],
            tail_force: z,
            forms: Forms::Space,
        }
    }
}

/// One segment's loads, head-frame components.
#[derive(Clone, Copy, Debug)]
struct CellLoads<T: Real> {
    /// Lineic fluid force and couple without their q''-dependent parts, N/m and N m/m.
    fluid_force: Vec3<T>,
    fluid_couple: Vec3<T>,
    /// Gravity and buoyancy, and the ballast's couple, N/m and N m/m.
    body_force: Vec3<T>,
    body_couple: Vec3<T>,
    /// R J R^T w, N m s/m.
    spin_momentum: Vec3<T>,
}

impl<T: Real> Default for CellLoads<T> {
    fn default() -> Self {
        let z = Vec3::zero();
        CellLoads {
            fluid_force: z,
            fluid_couple: z,
            body_force: z,
            body_couple: z,
            spin_momentum: z,
        }
    }
}

/// A segment's constants in the balance (docs/model.md §3-D 2, 6), gathered once
/// from [`Geometry`] so that the loops over the cells read one record per cell.
#[derive(Clone, Copy, Debug)]
struct Section {
    /// mu, kg/m.
    mu: f64,
    /// m_a2, m_a3, kg/m, and I_a, kg m.
    ma2: f64,
    ma3: f64,
    ia: f64,
    /// J, kg m.
    j: [f64; 3],
    /// rho pi a b, kg/m.
    displaced: f64,
}

impl Section {
    fn all(g: &Geometry) -> Vec<Section> {
        (0..g.cells)
            .map(|i| Section {
                mu: g.mu[i],
                ma2: g.ma2[i],
                ma3: g.ma3[i],
                ia: g.ia[i],
                j: g.j[i],
                displaced: g.displaced[i],
            })
            .collect()
    }
}

/// The physical system: body, fluid and gait law, with its scratch space.
#[derive(Clone, Debug)]
pub struct Dynamics<T: Real = f64> {
    pub geom: Geometry,
    pub resistance: Resistance,
    /// The friction law resolved over the cells (fixed parameters only).
    friction: Friction,
    /// The constants of every segment, from `geom`.
    sections: Vec<Section>,
    pub law: GaitLaw,
    pub time_constant: f64,
    /// g, m/s^2.
    pub gravity: f64,
    /// delta: depth of the sections' mass centres below the backbone, m.
    pub ballast_offset: f64,
    /// Every section displaces its own mass (rho pi a b = mu, exactly): the weight
    /// and buoyancy cancel cell by cell.
    neutral: bool,
    /// Whether a body that stays in its plane takes the in-plane forms (always, but
    /// in the test that compares them with the general ones).
    in_plane_forms: bool,
    pub work: Workspace<T>,
}

/// What the water does at the head's instant, in head-frame components.
struct Water<T: Real> {
    /// U_c and dU_c/dt.
    current: Vec3<T>,
    current_rate: Vec3<T>,
    /// dU_c/dt is exactly zero (a steady current or none, the usual case): the
    /// terms it enters are left out rather than computed as zeros in every cell.
    steady: bool,
    /// e3 (up).
    up: Vec3<T>,
}

/// The nose's velocity relative to the water and its q''-independent
/// axial acceleration part (dv1/dt(0) minus R0^T dV0/dt . e1).
struct Nose<T: Real> {
    v: Vec3<T>,
    dv1_free: T,
}

/// The 6x6 system M q'' = b, lower triangle of M.
struct System<T: Real> {
    m: [[T; 6]; 6],
    b: [T; 6],
}

impl<T: Real> System<T> {
    fn zero() -> Self {
        System {
            m: [[T::zero(); 6]; 6],
            b: [T::zero(); 6],
        }
    }
}

/// A symmetric 3x3 matrix by kinds: its in-plane entries (xx, yx, yy), its
/// couplings out of the plane (zx, zy), and zz.
#[derive(Clone, Copy, Debug)]
struct Sym3<T, O, Z> {
    xx: T,
    yx: T,
    yy: T,
    zx: O,
    zy: O,
    zz: Z,
}

impl<T, O, Z, T2, O2, Z2> std::ops::Add<Sym3<T2, O2, Z2>> for Sym3<T, O, Z>
where
    T: std::ops::Add<T2, Output = T>,
    O: std::ops::Add<O2, Output = O>,
    Z: std::ops::Add<Z2>,
{
    type Output = Sym3<T, O, Z::Output>;
    #[inline]
    fn add(self, o: Sym3<T2, O2, Z2>) -> Self::Output {
        Sym3 {
            xx: self.xx + o.xx,
            yx: self.yx + o.yx,
            yy: self.yy + o.yy,
            zx: self.zx + o.zx,
            zy: self.zy + o.zy,
            zz: self.zz + o.zz,
        }
    }
}

/// A tensor's zz kind in plane P: a sum of constants in the plane ([`C`]).
type Tensor<T, P> = Sym3<T, O<T, P>, C<T, P>>;

/// A [`Tensor`]'s products, over plane P.
struct Tensors<P>(std::marker::PhantomData<P>);

impl<P> Tensors<P> {
    /// mu I + m_a2 t2 t2^T + m_a3 t3 t3^T: each product added to the identity's
    /// entry (in either order, the same sums).
    #[inline]
    fn mass<T: Scalar3<O<T, P>, I<T, P>, C<T, P>>>(
        mu: f64,
        t2: Flat<T, P>,
        ma2: f64,
        t3: Axis<T, P>,
        ma3: f64,
    ) -> Tensor<T, P>
    where
        P: Plane<T>,
    {
        let (zero, mu) = (<O<T, P>>::load(T::zero()), P::constant(mu));
        let (x, y, z) = (t2.x * ma2, t2.y * ma2, t2.z * ma2);
        let (x3, y3, z3) = (t3.x * ma3, t3.y * ma3, t3.z * ma3);
        Sym3 {
            xx: x3 * t3.x + (x * t2.x + mu),
            yx: y3 * t3.x + (y * t2.x + zero),
            yy: y3 * t3.y + (y * t2.y + mu),
            zx: z3 * t3.x + (z * t2.x + zero),
            zy: z3 * t3.y + (z * t2.y + zero),
            zz: z3 * t3.z + (z * t2.z + mu),
        }
    }

    /// k1 t1 t1^T + k2 t2 t2^T + k3 t3 t3^T.
    #[inline]
    fn inertia<T: Scalar3<O<T, P>, I<T, P>, C<T, P>>>(
        t1: Flat<T, P>,
        k1: f64,
        t2: Flat<T, P>,
        k2: f64,
        t3: Axis<T, P>,
        k3: f64,
    ) -> Tensor<T, P>
    where
        P: Plane<T>,
    {
        let (x1, y1, z1) = (t1.x * k1, t1.y * k1, t1.z * k1);
        let (x2, y2, z2) = (t2.x * k2, t2.y * k2, t2.z * k2);
        let (x3, y3, z3) = (t3.x * k3, t3.y * k3, t3.z * k3);
        Sym3 {
            xx: x3 * t3.x + (x2 * t2.x + x1 * t1.x),
            yx: y3 * t3.x + (y2 * t2.x + y1 * t1.x),
            yy: y3 * t3.y + (y2 * t2.y + y1 * t1.y),
            zx: z3 * t3.x + (z2 * t2.x + z1 * t1.x),
            zy: z3 * t3.y + (z2 * t2.y + z1 * t1.y),
            zz: z3 * t3.z + (z2 * t2.z + z1 * t1.z),
        }
    }

    /// M v for v in the plane.
    #[inline]
    fn mul_flat<T: Scalar3<O<T, P>, I<T, P>, C<T, P>>>(
        m: &Tensor<T, P>,
        v: Flat<T, P>,
    ) -> Flat<T, P>
    where
        P: Plane<T>,
    {
        let s = m;
        Vector::new(
            s.xx * v.x + s.yx * v.y + s.zx * v.z,
            s.yx * v.x + s.yy * v.y + s.zy * v.z,
            s.zx * v.x + s.zy * v.y + v.z * s.zz,
        )
    }

    /// M v for v normal to the plane.
    #[inline]
    fn mul_normal<T: Scalar3<O<T, P>, I<T, P>, C<T, P>>>(
        m: &Tensor<T, P>,
        v: Normal<T, P>,
    ) -> Normal<T, P>
    where
        P: Plane<T>,
    {
        let s = m;
        Vector::new(
            s.xx * v.x + s.yx * v.y + s.zx * v.z,
            s.yx * v.x + s.yy * v.y + s.zy * v.z,
            s.zx * v.x + s.zy * v.y + v.z * s.zz,
        )
    }

    /// The rows of M hat(d): (m_i x d)^T, m_i the rows of M.
    #[inline]
    #[allow(clippy::type_complexity)]
    fn rows_cross<T: Scalar3<O<T, P>, I<T, P>, C<T, P>>>(
        m: &Tensor<T, P>,
        d: Flat<T, P>,
    ) -> (Normal<T, P>, Normal<T, P>, Flat<T, P>)
    where
        P: Plane<T>,
    {
        let s = m;
        let row0 = Vector::new(s.xx, s.yx, s.zx);
        let row1 = Vector::new(s.yx, s.yy, s.zy);
        let row2 = Vector::new(
            s.zy * d.z - d.y * s.zz,
            d.x * s.zz - s.zx * d.z,
            s.zx * d.y - s.zy * d.x,
        );
        (row0.cross(d), row1.cross(d), row2)
    }
}

/// hat(d)^T Mc hat(d) = -hat(d) P from the rows `p` of P = Mc hat(d): its column j
/// is (P e_j) x d.
#[inline]
fn hat_sandwich<T: Scalar<O<T, P>, I<T, P>>, P: Plane<T>>(
    p: (Normal<T, P>, Normal<T, P>, Flat<T, P>),
    d: Flat<T, P>,
) -> Sym3<T, O<T, P>, T> {
    let (p0, p1, p2) = p;
    let c0 = Vector::new(p0.x, p1.x, p2.x).cross(d);
    let c1 = Vector::new(p0.y, p1.y, p2.y).cross(d);
    let c2 = Vector::new(p0.z, p1.z, p2.z).cross(d);
    Sym3 {
        xx: c0.x,
        yx: c0.y,
        yy: c1.y,
        zx: c0.z,
        zy: c1.z,
        zz: c2.z,
    }
}

/// The section's inertia tensor R diag(j) R^T applied to the spin-like v.
#[inline]
fn inertia_times<T: Scalar<O<T, P>, I<T, P>>, P: Plane<T>>(
    frame: &FrameRef<'_, T, P>,
    j: [f64; 3],
    v: Normal<T, P>,
) -> Normal<T, P> {
    let s = frame.tr_mul_vec(v);
    frame.mul_vec(Vector::new(s.x * j[0], s.y * j[1], s.z * j[2]))
}

impl<T: Real> Dynamics<T> {
    pub fn new(params: &Params) -> Self {
        let geom = Geometry::new(
            &params.body,
            &params.fluid,
            &params.hydro,
            params.solver.cells,
        );
        let resistance = Resistance::new(&params.fluid, &params.hydro);
        let sections = Section::all(&geom);
        Dynamics {
            neutral: sections.iter().all(|c| c.displaced - c.mu == 0.0),
            in_plane_forms: true,
            work: Workspace::with_cells(geom.cells),
            friction: Friction::new(&resistance, &geom),
            sections,
            resistance,
            law: params.gait.law,
            time_constant: params.gait.time_constant,
            gravity: params.fluid.gravity,
            ballast_offset: params.body.ballast_offset,
            geom,
        }
    }

    pub fn head_state(y: &State<T>) -> HeadState<T> {
        let v = |i: usize| Vec3::from_slice(&y[i..i + 3]);
        HeadState::new(
            v(state::POSITION),
            Quat::from_slice(&y[state::ORIENTATION..state::ORIENTATION + 4]),
            v(state::VELOCITY),
            v(state::ANGULAR_VELOCITY),
        )
    }

    /// The gait's jets at state y, over any scalar (the dual dynamics also takes
    /// plain shapes: see [`Self::evaluate_on_shape`]).
    fn gait_jets<S: Real>(&self, y: &State<S>, targets: &[S; N_FILTERS]) -> GaitJets<S> {
        let values: [S; N_FILTERS] = std::array::from_fn(|k| y[state::FILTER + k]);
        let rates: [S; N_FILTERS] = std::array::from_fn(|k| y[state::FILTER_RATE + k]);
        GaitJets::new(
            self.law,
            self.geom.length,
            &values,
            &rates,
            targets,
            self.time_constant,
            y[state::PHASE],
        )
    }

    /// K and the head-frame shape at state y (docs/model.md §3-D 3, 4), into `shape`,
    /// over any scalar. The shape depends on the phase, the filters and the inputs only.
    pub fn integrate_shape<S: Real>(
        &self,
        y: &State<S>,
        targets: &[S; N_FILTERS],
        shape: &mut Shape<S>,
    ) {
        let gait = self.gait_jets(y, targets);
        gait.strain_along(self.geom.x_mid[0], self.geom.h, &mut shape.strain);
        shape.integrate(&self.geom);
    }

    fn water(head: &HeadState<T>, y: &State<T>) -> Water<T> {
        let filter =
            |base: usize| Vec3::from_slice(&y[base + gait::CURRENT..base + gait::CURRENT + 3]);
        let rate = filter(state::FILTER_RATE);
        Water {
            current: head.to_head(filter(state::FILTER)),
            current_rate: head.to_head(rate),
            steady: rate.is_zero(),
            up: head.frame.row(2),
        }
    }

    /// The shape and head-frame kinematics at state y, into the workspace.
    pub fn kinematics(&mut self, y: &State<T>, targets: &[T; N_FILTERS]) -> HeadState<T> {
        let mut shape = std::mem::take(&mut self.work.shape);
        self.integrate_shape(y, targets, &mut shape);
        self.work.shape = shape;
        self.body_kinematics(y)
    }

    /// The head-frame kinematics of every node and segment at state y, on the shape
    /// already in the workspace.
    fn body_kinematics(&mut self, y: &State<T>) -> HeadState<T> {
        let head = Self::head_state(y);
        let water = Self::water(&head, y);
        let forms = self.forms_for(head.v0_head, head.w0_head, &water);
        let w = &mut self.work;
        w.forms = forms;
        body_kinematics(
            forms,
            &head,
            &w.shape,
            water.current,
            &mut w.cells,
            &mut w.nodes,
        );
        head
    }

    /// World position of the tail tip at state y, m: from the strain's values alone,
    /// cell by cell, so that neither the strain's time derivatives nor the workspace
    /// (which keeps the last evaluation) are touched.
    pub fn tail_position(&mut self, y: &State<T>, targets: &[T; N_FILTERS]) -> Vec3<T> {
        let gait = self.gait_jets(y, targets);
        let mut tip = TailTip::new(&self.geom);
        let (x0, h) = (self.geom.x_mid[0], self.geom.h);
        gait.strain_values_along(x0, h, self.geom.cells, |k2, k3| tip.cross_cell(k2, k3));
        let head = Self::head_state(y);
        head.r0 + head.to_world(tip.xi)
    }

    /// State derivative and the evaluation's loads and powers.
    pub fn evaluate(
        &mut self,
        y: &State<T>,
        targets: &[T; N_FILTERS],
        dy: &mut State<T>,
    ) -> Evaluation<T> {
        let head = self.kinematics(y, targets);
        self.evaluate_kinematics(y, targets, &head, dy)
    }

    /// [`Self::evaluate`] on the shape `shape`, which must be the shape at state y
    /// ([`Self::integrate_shape`]), given over f64 and taken as constant: the tangent
    /// of a seed that moves neither the phase, nor a filter, nor an input (the
    /// shape's only arguments) needs no dual arithmetic in the shape, which is about
    /// half the cost of a dual evaluation.
    pub fn evaluate_on_shape(
        &mut self,
        y: &State<T>,
        targets: &[T; N_FILTERS],
        shape: &Shape<f64>,
        dy: &mut State<T>,
    ) -> Evaluation<T> {
        self.work.shape.set_constant(shape);
        let head = self.body_kinematics(y);
        self.evaluate_kinematics(y, targets, &head, dy)
    }

    /// The loads, the balance and the state derivative from the kinematics in the
    /// workspace.
    fn evaluate_kinematics(
        &mut self,
        y: &State<T>,
        targets: &[T; N_FILTERS],
        head: &HeadState<T>,
        dy: &mut State<T>,
    ) -> Evaluation<T> {
        let head = *head;
        let water = Self::water(&head, y);
        // Decided with the kinematics, which this evaluation's loads read.
        let forms = self.work.forms;
        let tail = self.tail_load(&water);
        let nose = self.nose(&head, &water);
        let system = match forms {
            Forms::InPlane => self.assemble_in_plane(&water, &nose, tail),
            Forms::NearPlane => self.assemble::<NearPlane>(&water, &nose, tail),
            Forms::Space => self.assemble::<Space>(&water, &nose, tail),
        };
        let q = solve_spd6(&system.m, &system.b).unwrap_or([T::cst(f64::NAN); 6]);
        let (acc, ang_acc) = (Vec3::new(q[0], q[1], q[2]), Vec3::new(q[3], q[4], q[5]));
        let nose_force = self.nose_force(&nose, acc);
        let [fluid, gravity, kinetic] = match forms {
            Forms::InPlane => self.complete_loads_in_plane(acc, ang_acc, &water),
            Forms::NearPlane => self.complete_loads::<NearPlane>(acc, ang_acc, &water),
            Forms::Space => self.complete_loads::<Space>(acc, ang_acc, &water),
        };
        self.work.tail_force = tail;
        let power_fluid = self.fluid_power(fluid, &water, tail, nose_force);
        let eval = Evaluation {
            head_acceleration: head.to_world(acc),
            head_angular_acceleration: head.to_world(ang_acc),
            power_fluid,
            power_actuation: kinetic + power_fluid - gravity,
            power_gravity: gravity,
            kinetic_energy_rate: kinetic,
            tail_force: head.to_world(tail),
            nose_force: head.to_world(nose_force),
        };
        self.fill_derivative(y, targets, &head, &eval, dy);
        eval
    }

    fn fill_derivative(
        &self,
        y: &State<T>,
        targets: &[T; N_FILTERS],
        head: &HeadState<T>,
        e: &Evaluation<T>,
        dy: &mut State<T>,
    ) {
        let mut put = |at: usize, v: Vec3<T>| dy[at..at + 3].copy_from_slice(&v.to_array());
        put(state::POSITION, head.v0);
        put(state::VELOCITY, e.head_acceleration);
        put(state::ANGULAR_VELOCITY, e.head_angular_acceleration);
        let current = &y[state::FILTER + gait::CURRENT..state::FILTER + gait::CURRENT + 3];
        put(state::WATER_DISPLACEMENT, Vec3::from_slice(current));
        let q = head.orientation.rate(head.w0).to_array();
        dy[state::ORIENTATION..state::ORIENTATION + 4].copy_from_slice(&q);
        dy[state::PHASE] = y[state::FILTER + gait::FREQUENCY] * TAU;
        for k in 0..N_FILTERS {
            let (v, r) = (y[state::FILTER + k], y[state::FILTER_RATE + k]);
            dy[state::FILTER + k] = r;
            dy[state::FILTER_RATE + k] =
                gait::filter_acceleration(targets[k], v, r, self.time_constant);
        }
        dy[state::ENERGY_FLUID] = e.power_fluid;
        dy[state::ENERGY_ACTUATION] = e.power_actuation;
    }

    /// The internal loads N and C of the last evaluation, by the sweep from the tail
    /// (docs/model.md §3-D 7), into the workspace, and the power of the internal
    /// moments P_act: the same power as the evaluation's (its energy balance) to
    /// round-off. Only the outputs and diagnostics need the loads themselves, so the
    /// right-hand side leaves the sweep to them.
    pub fn internal_loads(&mut self) -> T {
        let w = &mut self.work;
        let (sweep, power): (loads::Sweep<T>, loads::Power<T>) = match w.forms {
            Forms::InPlane => (
                loads::sweep_from_tail::<T, InPlane>,
                loads::actuation_power::<T, InPlane>,
            ),
            Forms::NearPlane => (
                loads::sweep_from_tail::<T, NearPlane>,
                loads::actuation_power::<T, NearPlane>,
            ),
            Forms::Space => (
                loads::sweep_from_tail::<T, Space>,
                loads::actuation_power::<T, Space>,
            ),
        };
        sweep(
            &self.geom,
            &w.nodes,
            &w.cells,
            &w.net_load,
            &w.spin_load,
            w.tail_force,
            &mut w.internal_force,
            &mut w.internal_moment,
        );
        power(&w.shape, &w.internal_moment)
    }

    /// F_rT (docs/model.md §3-D 5), head-frame components; zero when switched off.
    fn tail_load(&self, water: &Water<T>) -> Vec3<T> {
        if !self.resistance.tail_force {
            return Vec3::zero();
        }
        let n = self.geom.cells;
        let frame = &self.work.shape.node_frame[n];
        let v = frame.tr_mul_vec(self.work.nodes[n].vel - water.current);
        let g = &self.geom;
        frame.mul_vec(fluid::tail_force(g.ma2_tail, g.ma3_tail, v))
    }

    /// The nose's relative velocity and dv1/dt(0) = (dV0/dt - dU_c/dt).t1 + (v x w)_1
    /// without its dV0/dt part; at X = 0 the section frame is the head frame.
    fn nose(&self, head: &HeadState<T>, water: &Water<T>) -> Nose<T> {
        let v = self.work.nodes[0].vel - water.current;
        Nose {
            v,
            dv1_free: v.cross(head.w0_head).x - water.current_rate.x,
        }
    }

    /// F_rH + F_vH once the head-frame dV0/dt is known, N.
    ///
    /// The load of [`Self::nose_free_load`] with its dV0/dt part, but rounded as
    /// -M_a1 (dV0/dt + dv1_free) rather than that load minus M_a1 dV0/dt: the other
    /// rounding moves every recorded output (this force enters P_f, integrated as a
    /// state whose error control sets the steps). Nor can that load be this one at
    /// dV0/dt = 0: the extra addition costs an instruction and can flip a zero's sign.
    fn nose_force(&self, nose: &Nose<T>, acc: Vec3<T>) -> Vec3<T> {
        let axial = -((acc.x + nose.dv1_free) * self.geom.ma1_head)
            + self.resistance.nose_drag(&self.geom, nose.v.x);
        Vec3::new(axial, T::zero(), T::zero())
    }

    /// M q'' = b of docs/model.md §3-D 6, moments about r0, head-frame components.
    ///
    /// With r'' = dV0/dt + dw0/dt x d + c and each segment's mass tensor
    /// Mc = mu I + m_a2 t2 t2^T + m_a3 t3 t3^T (body and added mass), M is the sum over
    /// segments of [[Mc, -Mc hat(d)], [hat(d) Mc, hat(d)^T Mc hat(d) + R Jeff R^T]],
    /// Jeff = J + I_a e1 e1^T, plus M_a1 t1(0) t1(0)^T at the nose.
    /// In the plane ([`InPlane`]) the same sums over the plane's known zeros; its
    /// out-of-plane rows are decoupled ([`Plane::DECOUPLED`]) and take an identity.
    fn assemble<P: Plane<T>>(
        &mut self,
        water: &Water<T>,
        nose: &Nose<T>,
        tail: Vec3<T>,
    ) -> System<T>
    where
        T: Scalar3<O<T, P>, I<T, P>, C<T, P>>,
    {
        let g = &self.geom;
        let weight = self.gravity;
        let (zero, zero_off) = (T::zero(), <O<T, P>>::load(T::zero()));
        let zero_c = P::constant(0.0);
        let mut lin = Sym3 {
            xx: zero,
            yx: zero,
            yy: zero,
            zx: zero_off,
            zy: zero_off,
            zz: zero_c,
        };
        let mut ang = Sym3 {
            xx: zero,
            yx: zero,
            yy: zero,
            zx: zero_off,
            zy: zero_off,
            zz: zero,
        };
        let (flat_zero, normal_zero) = (
            Flat::<T, P>::load(Vec3::zero()),
            Normal::<T, P>::load(Vec3::zero()),
        );
        let mut cross_block = (normal_zero, normal_zero, flat_zero);
        let (mut b_lin, mut b_ang) = (flat_zero, normal_zero);
        let current_rate = Flat::<T, P>::load(water.current_rate);
        let w = &mut self.work;
        let cells = w.cells.iter().zip(&self.sections).zip(&mut w.loads);
        for (i, ((k, c), out)) in cells.enumerate() {
            let (mu, ma2, ma3, ia, j) = (c.mu, c.ma2, c.ma3, c.ia, c.j);
            let r = FrameRef::<T, P>::new(&k.frame);
            let (v, spin) = (Flat::<T, P>::load(k.v), Normal::<T, P>::load(k.spin));
            let section_current_rate = if water.steady {
                None
            } else {
                Some(r.tr_mul_vec(current_rate))
            };
            let reactive =
                fluid::reactive_loads::<T, P>(ma2, ma3, ia, v, spin, section_current_rate);
            let viscous = self
                .resistance
                .cell_viscous_force(&self.friction, g, i, k.v);
            let local = r.mul_vec(reactive.force + Flat::<T, P>::load(viscous));
            // The Froude-Krylov force of an accelerating current (docs/model.md §3-D 5).
            let fluid_force = if water.steady {
                local
            } else {
                local + current_rate * c.displaced
            };
            let fluid_couple = r.mul_vec(reactive.couple);
            let body_force = P::off(|| water.up * ((c.displaced - mu) * weight));
            let body_couple =
                P::off(|| k.frame.c[2].cross(water.up) * (mu * weight * self.ballast_offset));
            // J w from the section components of w.
            let jw = r.mul_vec(Vector::new(spin.x * j[0], spin.y * j[1], spin.z * j[2]));

            *out = CellLoads {
                fluid_force: fluid_force.store(),
                fluid_couple: fluid_couple.store(),
                body_force: body_force.store(),
                body_couple: body_couple.store(),
                spin_momentum: jw.store(),
            };

            let (t1, t2, t3) = (r.t1(), r.t2(), r.t3());
            let mc = Tensors::<P>::mass(mu, t2, ma2, t3, ma3);
            let jeff = Tensors::<P>::inertia(t1, j[0] + ia, t2, j[1], t3, j[2]);
            let d = Flat::<T, P>::load(k.point.d);
            let load = fluid_force + body_force
                - Tensors::<P>::mul_flat(&mc, Flat::<T, P>::load(k.point.acc_free));
            b_lin = b_lin + load;
            b_ang = b_ang + d.cross(load) + fluid_couple + body_couple
                - Tensors::<P>::mul_normal(&jeff, Normal::<T, P>::load(k.spin_acc_free))
                - Normal::<T, P>::load(k.w).cross(jw);
            let p = Tensors::<P>::rows_cross(&mc, d);
            cross_block = (
                cross_block.0 + p.0,
                cross_block.1 + p.1,
                cross_block.2 + p.2,
            );
            lin = lin + mc;
            ang = ang + jeff + hat_sandwich::<T, P>(p, d);
        }
        self.finish_system::<P>(lin, cross_block, ang, b_lin, b_ang, nose, tail)
    }

    /// [`Self::assemble`] in the plane, out of line: inlined into
    /// `evaluate_kinematics` it cost 1.3 % more instructions per plain right-hand side
    /// of the planar gait (callgrind, `dd_count`), while the general one is cheaper
    /// inlined.
    #[inline(never)]
    fn assemble_in_plane(&mut self, water: &Water<T>, nose: &Nose<T>, tail: Vec3<T>) -> System<T> {
        self.assemble::<InPlane>(water, nose, tail)
    }

    /// The 6x6 system from its blocks (sums over the segments, before the factor h),
    /// with the nose's point mass and loads and the tail force.
    #[allow(clippy::too_many_arguments, clippy::type_complexity)]
    fn finish_system<P: Plane<T>>(
        &self,
        lin: Tensor<T, P>,
        cross_block: (Normal<T, P>, Normal<T, P>, Flat<T, P>),
        ang: Sym3<T, O<T, P>, T>,
        b_lin: Flat<T, P>,
        b_ang: Normal<T, P>,
        nose: &Nose<T>,
        tail: Vec3<T>,
    ) -> System<T>
    where
        T: Scalar3<O<T, P>, I<T, P>, C<T, P>>,
    {
        let h = self.geom.h;
        let mut sys = System::zero();
        let m = &mut sys.m;
        // The out-of-plane block (rows and columns 2 to 4) of a decoupled plane: an
        // identity in place of its entries.
        let block = |x: T, diagonal: bool| {
            if P::DECOUPLED {
                T::cst(if diagonal { 1.0 } else { 0.0 })
            } else {
                x
            }
        };
        m[0][0] = lin.xx * h;
        m[1][0] = lin.yx * h;
        m[1][1] = lin.yy * h;
        m[2][0] = (lin.zx * h).stored();
        m[2][1] = (lin.zy * h).stored();
        m[2][2] = block(P::real(lin.zz * h), true);
        m[3][3] = block(ang.xx * h, true);
        m[4][3] = block(ang.yx * h, false);
        m[4][4] = block(ang.yy * h, true);
        m[5][3] = (ang.zx * h).stored();
        m[5][4] = (ang.zy * h).stored();
        m[5][5] = ang.zz * h;
        // M_{alpha, A} = hat(d) Mc = -(Mc hat(d))^T: row 3 + i is minus component i
        // of the rows.
        let (p0, p1, p2) = cross_block;
        m[3][0] = (-(p0.x * h)).stored();
        m[4][0] = (-(p0.y * h)).stored();
        m[5][0] = -(p0.z * h);
        m[3][1] = (-(p1.x * h)).stored();
        m[4][1] = (-(p1.y * h)).stored();
        m[5][1] = -(p1.z * h);
        m[3][2] = block(-(p2.x * h), false);
        m[4][2] = block(-(p2.y * h), false);
        m[5][2] = (-(p2.z * h)).stored();
        // Head axial added mass M_a1 t1(0) t1(0)^T; t1(0) = e1 in the head frame.
        let ma1 = self.geom.ma1_head;
        m[0][0] = m[0][0] + ma1;
        let zero = <O<T, P>>::load(T::zero());
        let tail = Flat::<T, P>::load(tail);
        let lin = b_lin * h + tail + Vector::new(self.nose_free_load(nose), zero, zero);
        let tail_arm = Flat::<T, P>::load(self.work.nodes[self.geom.cells].d);
        let ang = b_ang * h + tail_arm.cross(tail);
        sys.b = [
            lin.x,
            lin.y,
            lin.z.stored(),
            ang.x.stored(),
            ang.y.stored(),
            ang.z,
        ];
        sys
    }

    /// The nose's axial load without its dV0/dt part: -M_a1 dv1_free + F_vH, N.
    fn nose_free_load(&self, nose: &Nose<T>) -> T {
        -(nose.dv1_free * self.geom.ma1_head) + self.resistance.nose_drag(&self.geom, nose.v.x)
    }

    /// The whole fluid loads and the net loads of every cell from r'' and dw/dt,
    /// and the powers they make (docs/model.md §3-D 8): P_f over the fluid loads
    /// relative to the water (without the point loads, added by the caller), P_g,
    /// and dKE/dt. In the plane ([`InPlane`]) the weight's loads are known zeros
    /// (`in_plane`: no net weight), so P_g is zero.
    fn complete_loads<P: Plane<T>>(
        &mut self,
        acc: Vec3<T>,
        ang_acc: Vec3<T>,
        water: &Water<T>,
    ) -> [T; 3]
    where
        T: Scalar<O<T, P>, I<T, P>>,
    {
        let w = &mut self.work;
        let (acc, ang_acc) = (Flat::<T, P>::load(acc), Normal::<T, P>::load(ang_acc));
        let current = Flat::<T, P>::load(water.current);
        let (mut fluid, mut gravity, mut kinetic) =
            (T::zero(), <O<T, P>>::load(T::zero()), T::zero());
        let cells = w
            .cells
            .iter()
            .zip(&self.sections)
            .zip(&w.loads)
            .zip(w.net_load.iter_mut().zip(&mut w.spin_load));
        for (((k, c), l), (net_load, spin_load)) in cells {
            let r = FrameRef::<T, P>::new(&k.frame);
            let (d, free) = (
                Flat::<T, P>::load(k.point.d),
                Flat::<T, P>::load(k.point.acc_free),
            );
            let (vel, spin) = (Flat::<T, P>::load(k.point.vel), Normal::<T, P>::load(k.w));
            let body_force = Vector::<O<T, P>, O<T, P>, O<T, P>>::load(l.body_force);
            let body_couple = Vector::<O<T, P>, O<T, P>, O<T, P>>::load(l.body_couple);
            let spin_momentum = Normal::<T, P>::load(l.spin_momentum);
            let a = acc + ang_acc.cross(d) + free;
            let dw = ang_acc + Normal::<T, P>::load(k.spin_acc_free);
            let fluid_force = Flat::<T, P>::load(l.fluid_force)
                - r.t2() * (r.t2().dot_with(a) * c.ma2)
                - r.t3() * (r.t3().dot_with(a) * c.ma3);
            let fluid_couple =
                Normal::<T, P>::load(l.fluid_couple) - r.t1() * (r.t1().dot_with(dw) * c.ia);
            let jdw = inertia_times(&r, c.j, dw);
            *net_load = (a * c.mu - fluid_force - body_force).store();
            *spin_load = (jdw + spin.cross(spin_momentum) - fluid_couple - body_couple).store();
            fluid = fluid + fluid_force.dot_with(vel - current) + fluid_couple.dot_with(spin);
            gravity = gravity + body_force.dot_with(vel) + body_couple.dot_with(spin);
            kinetic = kinetic + vel.dot_with(a) * c.mu + spin.dot_with(jdw);
        }
        let h = self.geom.h;
        [fluid * h, (gravity * h).stored(), kinetic * h]
    }

    /// [`Self::complete_loads`] in the plane, out of line (measured).
    #[inline(never)]
    fn complete_loads_in_plane(
        &mut self,
        acc: Vec3<T>,
        ang_acc: Vec3<T>,
        water: &Water<T>,
    ) -> [T; 3] {
        self.complete_loads::<InPlane>(acc, ang_acc, water)
    }

    /// P_f = -[integral (f.(r' - U_c) + c.w) + F_rT.(r'(L) - U_c) + (F_rH + F_vH).(r'(0) - U_c)]
    /// over the fluid loads (docs/model.md §3-D 8), from the distributed part.
    fn fluid_power(
        &self,
        distributed: T,
        water: &Water<T>,
        tail: Vec3<T>,
        nose_force: Vec3<T>,
    ) -> T {
        let w = &self.work;
        let n = self.geom.cells;
        -(distributed
            + tail.dot(w.nodes[n].vel - water.current)
            + nose_force.dot(w.nodes[0].vel - water.current))
    }

    /// KE = (1/2) integral (mu |r'|^2 + w . R J R^T w), J, from the last kinematics.
    pub fn kinetic_energy(&self) -> T {
        match self.work.forms {
            Forms::InPlane => self.kinetic_energy_in::<InPlane>(),
            Forms::NearPlane => self.kinetic_energy_in::<NearPlane>(),
            Forms::Space => self.kinetic_energy_in::<Space>(),
        }
    }

    /// [`Self::kinetic_energy`] with the kinds of plane P.
    fn kinetic_energy_in<P: Plane<T>>(&self) -> T
    where
        T: Scalar<O<T, P>, I<T, P>>,
    {
        let (g, w) = (&self.geom, &self.work);
        let mut e = T::zero();
        for i in 0..g.cells {
            let k = &w.cells[i];
            let spin = Normal::<T, P>::load(k.w);
            let inertia = inertia_times(&FrameRef::<T, P>::new(&k.frame), g.j[i], spin);
            e = e + k.point.vel.norm_squared() * g.mu[i] + spin.dot_with(inertia);
        }
        e * (0.5 * g.h)
    }

    /// The linear impulse integral (mu r' + p) dX and the angular impulse about the
    /// world origin, integral [r x (mu r' + p) + R J R^T w + I_a w1 t1] dX
    /// (docs/model.md §3-D 9.3), world frame, from the last kinematics.
    pub fn impulse(&self, head: &HeadState<T>) -> (Vec3<T>, Vec3<T>) {
        let (g, w) = (&self.geom, &self.work);
        let (mut p, mut l) = (Vec3::zero(), Vec3::zero());
        for i in 0..g.cells {
            let k = &w.cells[i];
            let r = &k.frame;
            let fluid = r.mul_vec(Vec3::new(T::zero(), k.v.y * g.ma2[i], k.v.z * g.ma3[i]));
            let local = k.point.vel * g.mu[i] + fluid;
            p = p + local;
            let spin = inertia_times::<T, Space>(&FrameRef::new(r), g.j[i], Stores::load(k.w));
            let spin = spin.store() + r.c[0].scale(k.spin.x * g.ia[i]);
            l = l + k.point.d.cross(local) + spin;
        }
        let (p, l) = (head.to_world(p * g.h), head.to_world(l * g.h));
        (p, head.r0.cross(p) + l)
    }

    /// Centre of mass relative to r0, world frame, m, from the last kinematics.
    pub fn centre_of_mass_offset(&self, head: &HeadState<T>) -> Vec3<T> {
        let (g, w) = (&self.geom, &self.work);
        let mut s = Vec3::zero();
        for i in 0..g.cells {
            s = s + w.cells[i].point.d * g.mu[i];
        }
        head.to_world(s * (g.h / g.mass))
    }
}
