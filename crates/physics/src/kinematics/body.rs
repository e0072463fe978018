//! The head-frame kinematics of every node and segment from the head's state and
//! the body's shape (docs/model.md §3-D 4), one formula over the kinds of a [`Plane`].
use super::head::HeadState;
use super::shape::Shape;
use crate::math::known::{
    Cross, Flat, Forms, Frame, I, InPlane, NearPlane, Normal, O, Plane, Scalar, Space, Stores,
};
use crate::math::lanes::Group;
use crate::math::{Mat3, Real, Vec3};

/// Kinematics of one backbone point, head-frame components.
#[derive(Clone, Copy, Debug)]
pub struct PointKinematics<T: Real = f64> {
    /// r - r0, m.
    pub d: Vec3<T>,
    /// r', m/s.
    pub vel: Vec3<T>,
    /// c: the part of r'' that does not depend on q'', m/s^2.
    pub acc_free: Vec3<T>,
}

impl<T: Real> Default for PointKinematics<T> {
    fn default() -> Self {
        let z = Vec3::zero();
        PointKinematics {
            d: z,
            vel: z,
            acc_free: z,
        }
    }
}

/// Kinematics of a segment: its midpoint, frame and spin.
#[derive(Clone, Copy, Debug)]
pub struct CellKinematics<T: Real = f64> {
    pub point: PointKinematics<T>,
    /// R_s = [t1 t2 t3] of the segment in the head frame.
    pub frame: Mat3<T>,
    /// Section components of r' - U_c, m/s: (v1, v2, v3).
    pub v: Vec3<T>,
    /// Section components of the segment's angular velocity w, rad/s.
    pub spin: Vec3<T>,
    /// w, head-frame components, rad/s.
    pub w: Vec3<T>,
    /// The part of dw/dt that does not depend on q'', head-frame components, rad/s^2.
    pub spin_acc_free: Vec3<T>,
}

impl<T: Real> Default for CellKinematics<T> {
    fn default() -> Self {
        let z = Vec3::zero();
        CellKinematics {
            point: PointKinematics::default(),
            frame: Mat3::identity(),
            v: z,
            spin: z,
            w: z,
            spin_acc_free: z,
        }
    }
}

impl<L: Real> CellKinematics<L> {
    /// Lane l of a group of cells ([`Group`]): that cell's kinematics.
    pub fn lane<T: Real>(&self, l: usize) -> CellKinematics<T>
    where
        L: Group<T>,
    {
        let v = |v: Vec3<L>| Vec3::new(v.x.lane(l), v.y.lane(l), v.z.lane(l));
        CellKinematics {
            point: PointKinematics {
                d: v(self.point.d),
                vel: v(self.point.vel),
                acc_free: v(self.point.acc_free),
            },
            frame: Mat3::from_columns(v(self.frame.c[0]), v(self.frame.c[1]), v(self.frame.c[2])),
            v: v(self.v),
            spin: v(self.spin),
            w: v(self.w),
            spin_acc_free: v(self.spin_acc_free),
        }
    }
}

/// The vectors `f(l)` of the lanes of a group.
#[inline(always)]
fn gather_vec<T: Real, L: Group<T>>(f: impl Fn(usize) -> Vec3<T>) -> Vec3<L> {
    Vec3::new(
        L::gather(|l| f(l).x),
        L::gather(|l| f(l).y),
        L::gather(|l| f(l).z),
    )
}

/// r - r0, r' and c of a node (docs/model.md §3-D 4), head-frame components.
#[inline]
fn node_kinematics<T: Scalar<O<T, P>, I<T, P>>, P: Plane<T>>(
    v0: Flat<T, P>,
    w: Normal<T, P>,
    xi: Flat<T, P>,
    xi_rate: Flat<T, P>,
    xi_acc: Flat<T, P>,
) -> [Flat<T, P>; 3] {
    let vel = v0 + w.cross(xi) + xi_rate;
    let acc_free = w.cross(w.cross(xi)) + w.cross(xi_rate) * 2.0 + xi_acc;
    [xi, vel, acc_free]
}

/// Head-frame kinematics of every node and segment; `current` is U_c in head
/// components. With `paired`, the segments' go into `cells.0` in pairs
/// ([`Real::Lanes`]), the last pair padded with the last segment again; otherwise into
/// `cells.1` one at a time (the near-plane forms always, whose out-of-plane kind holds
/// one cell's first-order part). [`Forms::InPlane`]: the shape is planar
/// ([`Shape::is_planar`]) and the head moves in that plane (v0 and the current with no
/// third head-frame component, w0 along e3), so that every node and segment stays in
/// the plane and every spin lies along e3: the same formulas with those components
/// known to be zero; [`Forms::NearPlane`]: so are their values, their first-order
/// parts are not.
pub fn body_kinematics<T: Real>(
    (forms, paired): (Forms, bool),
    head: &HeadState<T>,
    shape: &Shape<T>,
    current: Vec3<T>,
    (cells, near_cells): (&mut [CellKinematics<T::Lanes>], &mut [CellKinematics<T>]),
    nodes: &mut [PointKinematics<T>],
) {
    type L<T> = <T as Real>::Lanes;
    match (forms, paired) {
        (Forms::InPlane, true) => {
            body_kinematics_in::<T, L<T>, InPlane>(head, shape, current, cells, nodes)
        }
        (Forms::InPlane, false) => {
            body_kinematics_in::<T, T, InPlane>(head, shape, current, near_cells, nodes)
        }
        (Forms::NearPlane, _) => {
            body_kinematics_in::<T, T, NearPlane>(head, shape, current, near_cells, nodes)
        }
        (Forms::Space, _) => {
            body_kinematics_in::<T, L<T>, Space>(head, shape, current, cells, nodes)
        }
    }
}

/// [`body_kinematics`] with the kinds of plane P (its own function for each plane,
/// so that neither is compiled into the other's loop).
#[inline(never)]
fn body_kinematics_in<T, L, P: Plane<T> + Plane<L>>(
    head: &HeadState<T>,
    shape: &Shape<T>,
    current: Vec3<T>,
    cells: &mut [CellKinematics<L>],
    nodes: &mut [PointKinematics<T>],
) where
    T: Scalar<O<T, P>, I<T, P>>,
    L: Group<T> + Scalar<O<L, P>, I<L, P>>,
{
    let v0 = Flat::<T, P>::load(head.v0_head);
    let w0 = Normal::<T, P>::load(head.w0_head);
    let xi = shape.xi.iter().zip(&shape.xi_rate).zip(&shape.xi_acc);
    for (node, ((&x, &rate), &acc)) in nodes.iter_mut().zip(xi) {
        let [d, vel, acc_free] = node_kinematics::<T, P>(
            v0,
            w0,
            Stores::load(x),
            Stores::load(rate),
            Stores::load(acc),
        );
        *node = PointKinematics {
            d: d.store(),
            vel: vel.store(),
            acc_free: acc_free.store(),
        };
    }
    let splat = |v: Vec3<T>| gather_vec::<T, L>(|_| v);
    let current = Flat::<L, P>::load(splat(current));
    let w0 = Normal::<L, P>::load(splat(head.w0_head));
    let n = shape.mid_frame.len().min(nodes.len() - 1);
    let (frames, spins, spin_rates) = (
        &shape.mid_frame[..n],
        &shape.mid_spin[..n],
        &shape.mid_spin_rate[..n],
    );
    let nodes = &nodes[..=n];
    for (group, cell) in cells.iter_mut().enumerate() {
        // The last group's padding repeats the last segment, whose loads its
        // sections (all zero) cancel.
        let index = |l: usize| {
            let i = group * L::LANES + l;
            if L::LANES == 1 { i } else { i.min(n - 1) }
        };
        let column = |c: usize| gather_vec::<T, L>(|l| frames[index(l)].c[c]);
        let ends = |f: fn(&PointKinematics<T>) -> Vec3<T>| {
            let a = gather_vec::<T, L>(|l| f(&nodes[index(l)]));
            let b = gather_vec::<T, L>(|l| f(&nodes[index(l) + 1]));
            (a + b) * 0.5
        };
        let point = PointKinematics {
            d: ends(|p| p.d),
            vel: ends(|p| p.vel),
            acc_free: ends(|p| p.acc_free),
        };
        let stored_frame = Mat3::from_columns(column(0), column(1), column(2));
        let spin = gather_vec::<T, L>(|l| spins[index(l)]);
        let spin_rate = gather_vec::<T, L>(|l| spin_rates[index(l)]);
        let frame = Frame::<L, P>::read(&stored_frame);
        let relative_spin = frame.mul_vec(Normal::<L, P>::load(spin));
        let w = w0 + relative_spin;
        let spin_rate = frame.mul_vec(Normal::<L, P>::load(spin_rate));
        let vel = Flat::<L, P>::load(point.vel);
        *cell = CellKinematics {
            point,
            frame: stored_frame,
            v: frame.tr_mul_vec(vel - current).store(),
            spin: frame.tr_mul_vec(w).store(),
            w: w.store(),
            spin_acc_free: (w0.cross(relative_spin) + spin_rate).store(),
        };
    }
}
