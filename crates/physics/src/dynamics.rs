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
use super::math::lanes::Group;
use super::math::{Quat, Real, Vec3, solve_spd6};
use super::params::{GaitLaw, Params};

mod cells;
mod in_plane;

use cells::{Cells, NetLoads, Sums, assemble_cells, complete_cells};

/// Layout of the state vector, declared in [`crate::layout`].
pub use super::layout::state;

pub type State<T = f64> = [T; state::LEN];

/// The cells' values of the loops over the loads, in pairs ([`Real::Lanes`]).
type Lanes<T> = <T as Real>::Lanes;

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
    /// The segments in pairs ([`Real::Lanes`]); [`Self::cell`] reads one segment's.
    paired: Layout<Lanes<T>>,
    /// The same one segment at a time, for the dual numbers' evaluations that do not
    /// keep them in pairs ([`Dynamics::pairs_for`]; empty over f64).
    single: Layout<T>,
    pub nodes: Vec<PointKinematics<T>>,
    /// mu r'' - f and d(R J R^T w)/dt - c per cell, N/m and N m/m, of the evaluation
    /// that [`Dynamics::internal_loads`] last swept.
    net_load: Vec<Vec3<T>>,
    spin_load: Vec<Vec3<T>>,
    /// N and C at the nodes (C about r(X)), N and N m, of the evaluation that
    /// [`Dynamics::internal_loads`] last swept (not refreshed by an evaluation).
    pub internal_force: Vec<Vec3<T>>,
    pub internal_moment: Vec<Vec3<T>>,
    /// F_rT of the last evaluation, head-frame components, N: the sweep's start.
    tail_force: Vec3<T>,
    /// The last evaluation's head-frame dV0/dt and dw0/dt (m/s^2, rad/s^2) and U_c
    /// (m/s), from which the sweep takes the net loads.
    accelerations: (Vec3<T>, Vec3<T>),
    current: Vec3<T>,
    /// Whether this evaluation keeps its segments in pairs (`paired`) or one at a time
    /// (`single`): [`Dynamics::pairs_for`].
    in_pairs: bool,
    /// The kinds of the kinematics above: of a body that stays in its plane
    /// (`in_plane`: every w along e3), of the tangent of such a body out of it
    /// ([`NearPlane`]: every value out of the plane is zero), or general.
    forms: Forms,
}

impl<T: Real> Workspace<T> {
    /// Segment i's kinematics.
    pub fn cell(&self, i: usize) -> CellKinematics<T> {
        let lanes = <Lanes<T>>::LANES;
        if self.in_pairs {
            self.paired.kinematics[i / lanes].lane(i % lanes)
        } else {
            self.single.kinematics[i]
        }
    }

    /// For the segments of constants `sections`.
    fn new(sections: &[Section<f64>]) -> Self {
        let (z, n) = (Vec3::zero(), sections.len());
        let one_at_a_time = if T::HAS_FIRST_ORDER { sections } else { &[] };
        Workspace {
            shape: Shape::with_cells(n),
            paired: Layout::new::<T>(sections),
            single: Layout::new::<T>(one_at_a_time),
            nodes: vec![PointKinematics::default(); n + 1],
            net_load: vec![z; n],
            spin_load: vec![z; n],
            internal_force: vec![z; n + 1],
            internal_moment: vec![z; n + 1],
            tail_force: z,
            accelerations: (z, z),
            current: z,
            in_pairs: true,
            forms: Forms::Space,
        }
    }
}

/// The segments' kinematics, loads and constants in groups of `L::LANES`
/// ([`Group`]): in pairs for [`Real::Lanes`], one at a time for a scalar.
#[derive(Clone, Debug)]
struct Layout<L: Real> {
    kinematics: Vec<CellKinematics<L>>,
    /// From the assembly to the net loads.
    loads: Vec<CellLoads<L>>,
    sections: Vec<Section<L::Coef>>,
}

impl<L: Real> Layout<L> {
    fn new<T: Real>(cells: &[Section<f64>]) -> Self
    where
        L: Group<T>,
    {
        let sections = Section::grouped::<T, L>(cells);
        Layout {
            kinematics: vec![CellKinematics::default(); sections.len()],
            loads: vec![CellLoads::default(); sections.len()],
            sections,
        }
    }

    /// What the loops read.
    fn cells<'a>(&'a self, friction: &'a Friction) -> Cells<'a, L> {
        Cells {
            kinematics: &self.kinematics,
            sections: &self.sections,
            friction,
        }
    }

    /// What the loops read and write, with the net loads `net`.
    fn storage<'a, T: Real>(
        &'a mut self,
        friction: &'a Friction,
        net: NetLoads<'a, T>,
    ) -> Storage<'a, T, L> {
        Storage {
            cells: Cells {
                kinematics: &self.kinematics,
                sections: &self.sections,
                friction,
            },
            loads: &mut self.loads,
            net,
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

/// A segment's constants in the balance (docs/model.md §3-D 2, 5, 6), gathered once
/// from [`Geometry`] so that the loops over the cells read one record per cell, or
/// per group of cells ([`Group`]): `K` is the kind of a cell constant of the loop's
/// scalar ([`Real::Coef`]).
#[derive(Clone, Copy, Debug)]
struct Section<K> {
    /// mu, kg/m.
    mu: K,
    /// m_a2, m_a3, kg/m, and I_a, kg m.
    ma2: K,
    ma3: K,
    ia: K,
    /// J, kg m.
    j: [K; 3],
    /// rho pi a b, kg/m.
    displaced: K,
    /// -(1/2) rho C_d2 times the section's height and width (the cross-flow drag of
    /// docs/model.md §3-D 5 along t2 and t3), kg/m^2.
    drag_y: K,
    drag_z: K,
}

impl Section<f64> {
    fn all(g: &Geometry, r: &Resistance) -> Vec<Section<f64>> {
        let drag = -0.5 * r.rho * r.cd2;
        (0..g.cells)
            .map(|i| Section {
                mu: g.mu[i],
                ma2: g.ma2[i],
                ma3: g.ma3[i],
                ia: g.ia[i],
                j: g.j[i],
                displaced: g.displaced[i],
                drag_y: drag * g.height[i],
                drag_z: drag * g.width[i],
            })
            .collect()
    }

    /// The sections in groups of `L::LANES` cells, the last padded with empty
    /// sections (every constant zero: no load, no mass).
    fn grouped<T: Real, L: Group<T>>(cells: &[Section<f64>]) -> Vec<Section<L::Coef>> {
        let empty = Section {
            mu: 0.0,
            ma2: 0.0,
            ma3: 0.0,
            ia: 0.0,
            j: [0.0; 3],
            displaced: 0.0,
            drag_y: 0.0,
            drag_z: 0.0,
        };
        (0..cells.len().div_ceil(L::LANES))
            .map(|g| {
                let at = |l: usize| cells.get(g * L::LANES + l).unwrap_or(&empty);
                let lanes = |f: fn(&Section<f64>) -> f64| L::gather_coef(|l| f(at(l)));
                Section {
                    mu: lanes(|c| c.mu),
                    ma2: lanes(|c| c.ma2),
                    ma3: lanes(|c| c.ma3),
                    ia: lanes(|c| c.ia),
                    j: [lanes(|c| c.j[0]), lanes(|c| c.j[1]), lanes(|c| c.j[2])],
                    displaced: lanes(|c| c.displaced),
                    drag_y: lanes(|c| c.drag_y),
                    drag_z: lanes(|c| c.drag_z),
                }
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

/// What the loops over the loads read and write, for groups of L cells: the cells'
/// kinematics, constants and loads, and the net loads (one per cell).
struct Storage<'a, T: Real, L: Real> {
    cells: Cells<'a, L>,
    loads: &'a mut [CellLoads<L>],
    net: NetLoads<'a, T>,
}

/// Which storage a loop takes ([`Dynamics::grouped`] or [`Dynamics::one_by_one`]).
type Select<T, L> = for<'a> fn(&'a mut Dynamics<T>) -> Storage<'a, T, L>;

/// The weight's constants of the body loads.
struct BodyLoads {
    /// g, m/s^2.
    weight: f64,
    /// delta, m.
    ballast_offset: f64,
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
        mu: T::Coef,
        t2: Flat<T, P>,
        ma2: T::Coef,
        t3: Axis<T, P>,
        ma3: T::Coef,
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
        k1: T::Coef,
        t2: Flat<T, P>,
        k2: T::Coef,
        t3: Axis<T, P>,
        k3: T::Coef,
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
    j: [T::Coef; 3],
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
        let sections = Section::all(&geom, &resistance);
        Dynamics {
            neutral: sections.iter().all(|c| c.displaced - c.mu == 0.0),
            in_plane_forms: true,
            work: Workspace::new(&sections),
            friction: Friction::new(&resistance, &geom),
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
        (w.forms, w.in_pairs) = (forms, Self::pairs_for(forms));
        body_kinematics(
            (forms, w.in_pairs),
            &head,
            &w.shape,
            water.current,
            (&mut w.paired.kinematics, &mut w.single.kinematics),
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
        let system = match (forms, self.work.in_pairs) {
            (Forms::InPlane, true) => self.assemble_in_plane(&water, &nose, tail),
            (Forms::InPlane, false) => {
                self.assemble::<InPlane, T>(Self::one_by_one, &water, &nose, tail)
            }
            (Forms::NearPlane, _) => {
                self.assemble::<NearPlane, T>(Self::one_by_one, &water, &nose, tail)
            }
            (Forms::Space, _) => {
                self.assemble::<Space, Lanes<T>>(Self::grouped, &water, &nose, tail)
            }
        };
        let q = solve_spd6(&system.m, &system.b).unwrap_or([T::cst(f64::NAN); 6]);
        let (acc, ang_acc) = (Vec3::new(q[0], q[1], q[2]), Vec3::new(q[3], q[4], q[5]));
        let nose_force = self.nose_force(&nose, acc);
        let (g, one) = (Self::grouped, Self::one_by_one);
        let [fluid, gravity, kinetic] = match (forms, self.work.in_pairs) {
            (Forms::InPlane, true) => self.complete_loads_in_plane(acc, ang_acc, &water),
            (Forms::InPlane, false) => self.complete_loads::<InPlane, T>(one, acc, ang_acc, &water),
            (Forms::NearPlane, _) => self.complete_loads::<NearPlane, T>(one, acc, ang_acc, &water),
            (Forms::Space, _) => self.complete_loads::<Space, Lanes<T>>(g, acc, ang_acc, &water),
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
        if !Self::NET_LOADS_IN_EVALUATION {
            match (self.work.forms, self.work.in_pairs) {
                (Forms::InPlane, true) => self.net_loads::<InPlane, Lanes<T>>(Self::grouped),
                (Forms::InPlane, false) => self.net_loads::<InPlane, T>(Self::one_by_one),
                (Forms::NearPlane, _) => self.net_loads::<NearPlane, T>(Self::one_by_one),
                (Forms::Space, _) => self.net_loads::<Space, Lanes<T>>(Self::grouped),
            }
        }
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
    fn assemble<P: Plane<T> + Plane<L>, L>(
        &mut self,
        storage: Select<T, L>,
        water: &Water<T>,
        nose: &Nose<T>,
        tail: Vec3<T>,
    ) -> System<T>
    where
        T: Scalar3<O<T, P>, I<T, P>, C<T, P>>,
        L: Group<T> + Scalar3<O<L, P>, I<L, P>, C<L, P>>,
    {
        let body = BodyLoads {
            weight: self.gravity,
            ballast_offset: self.ballast_offset,
        };
        let Storage { cells, loads, .. } = storage(self);
        let sums = assemble_cells::<T, L, P>(&cells, water, &body, loads);
        self.finish_system::<P>(sums, nose, tail)
    }

    /// Whether an evaluation in `forms` keeps its cells in pairs ([`Real::Lanes`]): in
    /// space always; in the plane over f64 but not over dual numbers, whose in-plane
    /// arithmetic is too little to pay for gathering two cells' values and first-order
    /// parts into lanes (measured through the C API: a seed on an input 10.2 us one
    /// cell at a time, 11.3 us in pairs); near the plane never, since its out-of-plane
    /// kind holds one cell's first-order part.
    fn pairs_for(forms: Forms) -> bool {
        match forms {
            Forms::Space => true,
            Forms::InPlane => !T::HAS_FIRST_ORDER,
            Forms::NearPlane => false,
        }
    }

    /// The loops' storage for the cells in pairs ([`Real::Lanes`]).
    fn grouped(&mut self) -> Storage<'_, T, Lanes<T>> {
        let w = &mut self.work;
        w.paired
            .storage(&self.friction, (&mut w.net_load, &mut w.spin_load))
    }

    /// The loops' storage for the cells one at a time.
    fn one_by_one(&mut self) -> Storage<'_, T, T> {
        let w = &mut self.work;
        w.single
            .storage(&self.friction, (&mut w.net_load, &mut w.spin_load))
    }

    /// [`Self::assemble`] in the plane, out of line: inlined into
    /// `evaluate_kinematics` it cost 1.3 % more instructions per plain right-hand side
    /// of the planar gait (callgrind, `dd_count`), while the general one is cheaper
    /// inlined.
    #[inline(never)]
    fn assemble_in_plane(&mut self, water: &Water<T>, nose: &Nose<T>, tail: Vec3<T>) -> System<T> {
        self.assemble::<InPlane, Lanes<T>>(Self::grouped, water, nose, tail)
    }

    /// The 6x6 system from its blocks (sums over the segments, before the factor h),
    /// with the nose's point mass and loads and the tail force.
    fn finish_system<P: Plane<T>>(&self, sums: Sums<T>, nose: &Nose<T>, tail: Vec3<T>) -> System<T>
    where
        T: Scalar3<O<T, P>, I<T, P>, C<T, P>>,
    {
        let off = <O<T, P>>::load;
        let (lin, ang) = (sums.lin, sums.ang);
        let (lin_zx, lin_zy, ang_zx, ang_zy) = (off(lin.zx), off(lin.zy), off(ang.zx), off(ang.zy));
        let [p0, p1, p2] = sums.cross_block;
        let (p0, p1, p2) = (
            Normal::<T, P>::load(p0),
            Normal::<T, P>::load(p1),
            Flat::<T, P>::load(p2),
        );
        let (b_lin, b_ang) = (
            Flat::<T, P>::load(sums.b_lin),
            Normal::<T, P>::load(sums.b_ang),
        );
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
        m[2][0] = (lin_zx * h).stored();
        m[2][1] = (lin_zy * h).stored();
        m[2][2] = block(lin.zz * h, true);
        m[3][3] = block(ang.xx * h, true);
        m[4][3] = block(ang.yx * h, false);
        m[4][4] = block(ang.yy * h, true);
        m[5][3] = (ang_zx * h).stored();
        m[5][4] = (ang_zy * h).stored();
        m[5][5] = ang.zz * h;
        // M_{alpha, A} = hat(d) Mc = -(Mc hat(d))^T: row 3 + i is minus component i
        // of the rows.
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

    /// Whether an evaluation leaves the net loads in the workspace. A dual evaluation
    /// is a directional derivative, whose outputs' tangents sweep the internal loads
    /// after it (so it does); a plain one is mostly a step's stage, whose net loads
    /// only the outputs at a communication point read, so [`Self::internal_loads`]
    /// takes them there (one pass over the cells more per output, one pass's share
    /// less per stage).
    const NET_LOADS_IN_EVALUATION: bool = T::HAS_FIRST_ORDER;

    /// The whole fluid loads of every cell from r'' and dw/dt, and the powers they
    /// make (docs/model.md §3-D 8): P_f over the fluid loads relative to the water
    /// (without the point loads, added by the caller), P_g, and dKE/dt. In the plane
    /// ([`InPlane`]) the weight's loads are known zeros (`in_plane`: no net weight), so
    /// P_g is zero. With them, the net loads ([`Self::NET_LOADS_IN_EVALUATION`]).
    fn complete_loads<P: Plane<T> + Plane<L>, L>(
        &mut self,
        storage: Select<T, L>,
        acc: Vec3<T>,
        ang_acc: Vec3<T>,
        water: &Water<T>,
    ) -> [T; 3]
    where
        L: Group<T> + Scalar<O<L, P>, I<L, P>>,
    {
        let w = &mut self.work;
        (w.accelerations, w.current) = ((acc, ang_acc), water.current);
        let (accelerations, current) = (w.accelerations, w.current);
        let Storage { cells, loads, net } = storage(self);
        let net = Self::NET_LOADS_IN_EVALUATION.then_some(net);
        let [fluid, gravity, kinetic] =
            complete_cells::<T, L, P>(&cells, loads, accelerations, current, net);
        let h = self.geom.h;
        [fluid * h, gravity * h, kinetic * h]
    }

    /// The net loads of every cell of the last evaluation, into the workspace: its
    /// [`Self::complete_loads`] again, with the same inputs.
    fn net_loads<P: Plane<T> + Plane<L>, L>(&mut self, storage: Select<T, L>)
    where
        L: Group<T> + Scalar<O<L, P>, I<L, P>>,
    {
        let (accelerations, current) = (self.work.accelerations, self.work.current);
        let Storage { cells, loads, net } = storage(self);
        complete_cells::<T, L, P>(&cells, loads, accelerations, current, Some(net));
    }

    /// [`Self::complete_loads`] in the plane, out of line (measured).
    #[inline(never)]
    fn complete_loads_in_plane(
        &mut self,
        acc: Vec3<T>,
        ang_acc: Vec3<T>,
        water: &Water<T>,
    ) -> [T; 3] {
        self.complete_loads::<InPlane, Lanes<T>>(Self::grouped, acc, ang_acc, water)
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
        let (g, near) = (self.grouped_cells(), self.cells_one_by_one());
        let e = match (self.work.forms, self.work.in_pairs) {
            (Forms::InPlane, true) => kinetic_energy_of::<T, _, InPlane>(&g),
            (Forms::InPlane, false) => kinetic_energy_of::<T, _, InPlane>(&near),
            (Forms::NearPlane, _) => kinetic_energy_of::<T, _, NearPlane>(&near),
            (Forms::Space, _) => kinetic_energy_of::<T, _, Space>(&g),
        };
        e * (0.5 * self.geom.h)
    }

    /// The linear impulse integral (mu r' + p) dX and the angular impulse about the
    /// world origin, integral [r x (mu r' + p) + R J R^T w + I_a w1 t1] dX
    /// (docs/model.md §3-D 9.3), world frame, from the last kinematics.
    pub fn impulse(&self, head: &HeadState<T>) -> (Vec3<T>, Vec3<T>) {
        let (p, l) = if self.work.in_pairs {
            impulse_of(&self.grouped_cells())
        } else {
            impulse_of(&self.cells_one_by_one())
        };
        let h = self.geom.h;
        let (p, l) = (head.to_world(p * h), head.to_world(l * h));
        (p, head.r0.cross(p) + l)
    }

    /// Centre of mass relative to r0, world frame, m, from the last kinematics.
    pub fn centre_of_mass_offset(&self, head: &HeadState<T>) -> Vec3<T> {
        let s = if self.work.in_pairs {
            mass_moment_of(&self.grouped_cells())
        } else {
            mass_moment_of(&self.cells_one_by_one())
        };
        head.to_world(s * (self.geom.h / self.geom.mass))
    }

    /// The cells in pairs.
    fn grouped_cells(&self) -> Cells<'_, Lanes<T>> {
        self.work.paired.cells(&self.friction)
    }

    /// The cells one at a time.
    fn cells_one_by_one(&self) -> Cells<'_, T> {
        self.work.single.cells(&self.friction)
    }
}

/// The sum over the cells of mu |r'|^2 + w . R J R^T w, with the kinds of plane P,
/// J/m.
fn kinetic_energy_of<T: Real, L, P: Plane<L>>(cells: &Cells<'_, L>) -> T
where
    L: Group<T> + Scalar<O<L, P>, I<L, P>>,
{
    let mut e = L::zero();
    for (k, c) in cells.kinematics.iter().zip(cells.sections) {
        let spin = Normal::<L, P>::load(k.w);
        let inertia = inertia_times(&FrameRef::<L, P>::new(&k.frame), c.j, spin);
        e = e + k.point.vel.norm_squared() * c.mu + spin.dot_with(inertia);
    }
    e.total()
}

/// The sums over the cells of mu r' + p and of r x (mu r' + p) + R J R^T w + I_a w1 t1
/// (head-frame components, about r0), kg m/s/m and kg m^2/s/m.
fn impulse_of<T: Real, L: Group<T>>(cells: &Cells<'_, L>) -> (Vec3<T>, Vec3<T>) {
    let zero = Vec3::<L>::zero();
    let (mut p, mut l) = (zero, zero);
    for (k, c) in cells.kinematics.iter().zip(cells.sections) {
        let r = &k.frame;
        let fluid = r.mul_vec(Vec3::new(L::zero(), k.v.y * c.ma2, k.v.z * c.ma3));
        let local = k.point.vel.scale_coef(c.mu) + fluid;
        p = p + local;
        let frame = FrameRef::<L, Space>::new(r);
        let spin = inertia_times(&frame, c.j, Stores::load(k.w));
        let spin = spin.store() + r.c[0].scale(k.spin.x * c.ia);
        l = l + k.point.d.cross(local) + spin;
    }
    (total(p), total(l))
}

/// The sum over the cells of mu (r - r0), head-frame components, kg m/m.
fn mass_moment_of<T: Real, L: Group<T>>(cells: &Cells<'_, L>) -> Vec3<T> {
    let mut s = Vec3::<L>::zero();
    for (k, c) in cells.kinematics.iter().zip(cells.sections) {
        s = s + k.point.d.scale_coef(c.mu);
    }
    total(s)
}

/// The sum of the lanes of each component.
fn total<T: Real, L: Group<T>>(v: Vec3<L>) -> Vec3<T> {
    Vec3::new(v.x.total(), v.y.total(), v.z.total())
}
