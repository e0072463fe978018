//! The body's shape (docs/model.md §3-D 4): frames, spins and positions along the
//! body from the strain, chained from the nose through each cell's half turns.
//! Each chain is one formula over the kinds of a [`Plane`]: a planar shape
//! (K2 = 0) takes it with the out-of-plane components known to be zero.
use super::half_turn::{HalfTurns, HalfTurnsRef};
use crate::gait::Strain;
use crate::geometry::Geometry;
use crate::jet::Jet;
use crate::math::known::{
    Flat, Frame, I, InPlane, NearPlane, Normal, O, Plane, Scalar, Space, Stores, Vector, Zero,
};
use crate::math::{Mat3, Real, Vec3};

/// The body's shape in the head frame, from the strain at the cell midpoints.
#[derive(Clone, Debug)]
pub struct Shape<T: Real = f64> {
    /// K at the cell midpoints, 1/m.
    pub strain: Vec<Strain<T>>,
    /// R_s at the N + 1 nodes.
    pub node_frame: Vec<Mat3<T>>,
    /// xi = R0^T (r - r0) at the nodes and its first two time derivatives, m, m/s, m/s^2.
    pub xi: Vec<Vec3<T>>,
    pub xi_rate: Vec<Vec3<T>>,
    pub xi_acc: Vec<Vec3<T>>,
    /// R_s of each segment (at its midpoint).
    pub mid_frame: Vec<Mat3<T>>,
    /// Om and dOm/dt of each segment, section components, rad/s and rad/s^2.
    pub mid_spin: Vec<Vec3<T>>,
    pub mid_spin_rate: Vec<Vec3<T>>,
    /// J_r(theta) dtheta/dt of each half rotation, theta = K h / 2: the spin of
    /// the segment's second half relative to its first half, in the half
    /// rotation's own frame, rad/s (for the actuation power).
    pub half_turn_rate: Vec<Vec3<T>>,
    /// Every cell's half rotation, computed before the frames are chained.
    pub(super) turns: HalfTurns<T>,
}

/// No cells at all, not even the nose's node: a placeholder that allocates nothing,
/// for a shape taken out of its buffer while it is recomputed.
impl<T: Real> Default for Shape<T> {
    fn default() -> Self {
        Shape {
            strain: Vec::new(),
            node_frame: Vec::new(),
            xi: Vec::new(),
            xi_rate: Vec::new(),
            xi_acc: Vec::new(),
            mid_frame: Vec::new(),
            mid_spin: Vec::new(),
            mid_spin_rate: Vec::new(),
            half_turn_rate: Vec::new(),
            turns: HalfTurns::default(),
        }
    }
}

impl<T: Real> Shape<T> {
    pub fn with_cells(cells: usize) -> Self {
        let zero = Vec3::zero();
        Shape {
            strain: vec![Strain::default(); cells],
            node_frame: vec![Mat3::identity(); cells + 1],
            xi: vec![zero; cells + 1],
            xi_rate: vec![zero; cells + 1],
            xi_acc: vec![zero; cells + 1],
            mid_frame: vec![Mat3::identity(); cells],
            mid_spin: vec![zero; cells],
            mid_spin_rate: vec![zero; cells],
            half_turn_rate: vec![zero; cells],
            turns: HalfTurns::with_cells(cells),
        }
    }

    /// The plain shape `plain` as constants of this scalar (zero derivative part).
    pub fn set_constant(&mut self, plain: &Shape<f64>) {
        fn lift<A, B: Copy>(to: &mut [A], from: &[B], f: impl Fn(B) -> A) {
            for (a, &b) in to.iter_mut().zip(from) {
                *a = f(b);
            }
        }
        let jet = |j: Jet<f64>| Jet::new(T::cst(j.v), T::cst(j.d), T::cst(j.dd));
        let vec = |v: Vec3<f64>| Vec3::cst(v.x, v.y, v.z);
        let mat = |m: Mat3<f64>| Mat3::from_columns(vec(m.c[0]), vec(m.c[1]), vec(m.c[2]));
        lift(&mut self.strain, &plain.strain, |k| Strain {
            k2: jet(k.k2),
            k3: jet(k.k3),
        });
        lift(&mut self.node_frame, &plain.node_frame, mat);
        lift(&mut self.xi, &plain.xi, vec);
        lift(&mut self.xi_rate, &plain.xi_rate, vec);
        lift(&mut self.xi_acc, &plain.xi_acc, vec);
        lift(&mut self.mid_frame, &plain.mid_frame, mat);
        lift(&mut self.mid_spin, &plain.mid_spin, vec);
        lift(&mut self.mid_spin_rate, &plain.mid_spin_rate, vec);
        lift(&mut self.half_turn_rate, &plain.half_turn_rate, vec);
        self.turns.planar = plain.turns.planar;
        self.turns.near_planar = false;
    }

    /// K2 is exactly zero in every cell, value and rates: the body lies in its head
    /// frame's (t1, t2) plane, its frames are turns about e3 and its spins lie along e3.
    pub fn is_planar(&self) -> bool {
        self.turns.planar
    }

    /// K2 is zero in value and rates but not in its first-order part: the tangent of
    /// a planar shape out of its plane ([`NearPlane`]).
    pub fn is_near_planar(&self) -> bool {
        self.turns.near_planar
    }

    /// Frames, spins and xi along the body (docs/model.md §3-D 4), from the strain
    /// already stored at the midpoints.
    ///
    /// Every cell's half rotation first (the cells are independent: the compiler
    /// vectorises that pass across them), then three chains from the nose, each
    /// short enough to keep its state in registers: the frames, the spins, and xi
    /// with its rates from both.
    pub fn integrate(&mut self, geom: &Geometry) {
        let (h, n) = (geom.h, geom.cells);
        self.turns.compute(&self.strain[..n], 0.5 * h);
        let turns = self.turns.cells(n);
        chain_frames(&turns, &mut self.mid_frame, &mut self.node_frame);
        chain_spins(
            &turns,
            &mut self.mid_spin,
            &mut self.mid_spin_rate,
            &mut self.half_turn_rate,
        );
        self.chain_positions(h);
    }

    /// xi and its rates at the nodes: each segment adds h t1 and its rates at its
    /// midpoint.
    pub(super) fn chain_positions(&mut self, h: f64) {
        if self.turns.planar {
            self.chain_positions_in::<InPlane>(h);
        } else if self.turns.near_planar {
            self.chain_positions_in::<NearPlane>(h);
        } else {
            self.chain_positions_in::<Space>(h);
        }
    }

    /// [`Self::chain_positions`] with the kinds of plane P.
    fn chain_positions_in<P: Plane<T>>(&mut self, h: f64)
    where
        T: Scalar<O<T, P>, I<T, P>>,
    {
        let n = self.mid_frame.len().min(self.xi.len() - 1);
        let zero = Flat::<T, P>::load(Vec3::zero());
        let (mut xi, mut xi_rate, mut xi_acc) = (zero, zero, zero);
        self.xi[0] = xi.store();
        self.xi_rate[0] = xi_rate.store();
        self.xi_acc[0] = xi_acc.store();
        let cells = self.mid_frame[..n]
            .iter()
            .zip(&self.mid_spin[..n])
            .zip(&self.mid_spin_rate[..n]);
        let nodes = self.xi[1..=n]
            .iter_mut()
            .zip(&mut self.xi_rate[1..=n])
            .zip(&mut self.xi_acc[1..=n]);
        for (((mid, &spin), &spin_rate), ((x, xr), xa)) in cells.zip(nodes) {
            let mid = Frame::<T, P>::read(mid);
            let (rate, acc) = tangent_rates::<T, P>(Stores::load(spin), Stores::load(spin_rate));
            xi = xi + mid.t1 * h;
            xi_rate = xi_rate + mid.mul_vec(rate) * h;
            xi_acc = xi_acc + mid.mul_vec(acc) * h;
            *x = xi.store();
            *xr = xi_rate.store();
            *xa = xi_acc.store();
        }
    }
}

/// R_s at the midpoints and the nodes: R_mid = R_i E, R_i+1 = R_mid E.
pub(super) fn chain_frames<T: Real>(
    turns: &HalfTurnsRef<'_, T>,
    mid_frame: &mut [Mat3<T>],
    node_frame: &mut [Mat3<T>],
) {
    if turns.planar {
        chain_frames_in::<T, InPlane>(turns, mid_frame, node_frame);
    } else if turns.near_planar {
        chain_frames_in::<T, NearPlane>(turns, mid_frame, node_frame);
    } else {
        chain_frames_in::<T, Space>(turns, mid_frame, node_frame);
    }
}

/// [`chain_frames`] with the kinds of plane P: in the plane every E turns about
/// t3, so does every frame, whose third column stays e3.
fn chain_frames_in<T: Scalar<O<T, P>, I<T, P>>, P: Plane<T>>(
    turns: &HalfTurnsRef<'_, T>,
    mid_frame: &mut [Mat3<T>],
    node_frame: &mut [Mat3<T>],
) {
    let n = turns.len();
    let turns = turns.cut(n);
    let mut frame = Frame::<T, P>::identity();
    node_frame[0] = frame.store();
    let (mid_frame, node_frame) = (&mut mid_frame[..n], &mut node_frame[1..=n]);
    for i in 0..n {
        let (mid_out, node_out) = (&mut mid_frame[i], &mut node_frame[i]);
        let e = turns.rotation::<P>(i);
        let mid = frame.mul_frame(&e);
        frame = mid.mul_frame(&e);
        *mid_out = mid.store();
        *node_out = frame.store();
    }
}

/// The midpoints' spins and spin rates, each carried through the half turns
/// ([`HalfTurn::carry`](super::half_turn::HalfTurn::carry)) from the nose, where the section does not turn.
pub(super) fn chain_spins<T: Real>(
    turns: &HalfTurnsRef<'_, T>,
    mid_spin: &mut [Vec3<T>],
    mid_spin_rate: &mut [Vec3<T>],
    half_turn_rate: &mut [Vec3<T>],
) {
    if turns.planar {
        chain_spins_in::<T, InPlane>(turns, mid_spin, mid_spin_rate, half_turn_rate);
    } else if turns.near_planar {
        chain_spins_in::<T, NearPlane>(turns, mid_spin, mid_spin_rate, half_turn_rate);
    } else {
        chain_spins_in::<T, Space>(turns, mid_spin, mid_spin_rate, half_turn_rate);
    }
}

/// [`chain_spins`] with the kinds of plane P: in the plane every spin lies along
/// t3 (= e3 along the whole body) and each half turn adds c' to the spin and c''
/// to its rate.
fn chain_spins_in<T: Scalar<O<T, P>, I<T, P>>, P: Plane<T>>(
    turns: &HalfTurnsRef<'_, T>,
    mid_spin: &mut [Vec3<T>],
    mid_spin_rate: &mut [Vec3<T>],
    half_turn_rate: &mut [Vec3<T>],
) {
    let n = turns.len();
    let turns = turns.cut(n);
    let zero = Normal::<T, P>::load(Vec3::zero());
    let (mut spin, mut spin_rate) = (zero, zero);
    let (mid_spin, mid_spin_rate) = (&mut mid_spin[..n], &mut mid_spin_rate[..n]);
    let half_turn_rate = &mut half_turn_rate[..n];
    for i in 0..n {
        let (spin_out, rate_out) = (&mut mid_spin[i], &mut mid_spin_rate[i]);
        let turn_out = &mut half_turn_rate[i];
        let half = turns.get::<P>(i);
        let (mid_spin, mid_spin_rate) = half.carry(spin, spin_rate);
        (spin, spin_rate) = half.carry(mid_spin, mid_spin_rate);
        *spin_out = mid_spin.store();
        *rate_out = mid_spin_rate.store();
        *turn_out = half.spin.store();
    }
}

/// In the section frame, d(e1)/dt = Om x e1 and d2(e1)/dt2 = Om x (Om x e1) + dOm/dt x e1;
/// the first has no e1 component.
#[inline]
#[allow(clippy::type_complexity)]
fn tangent_rates<T: Scalar<O<T, P>, I<T, P>>, P: Plane<T>>(
    om: Normal<T, P>,
    dom: Normal<T, P>,
) -> (Vector<Zero, T, O<T, P>>, Flat<T, P>) {
    let rate = Vector::new(Zero, om.z, -om.y);
    let acc = Vector::new(
        -(om.y * om.y + om.z * om.z),
        om.x * om.y + dom.z,
        om.x * om.z - dom.y,
    );
    (rate, acc)
}
