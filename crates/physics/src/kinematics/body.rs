//! The head-frame kinematics of every node and segment from the head's state and
//! the body's shape (docs/model.md §3-D 4), one formula over the kinds of a [`Plane`].
use super::head::HeadState;
use super::shape::Shape;
use crate::math::known::{
    Cross, Flat, Forms, Frame, I, InPlane, NearPlane, Normal, O, Plane, Scalar, Space, Stores,
};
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
/// components. [`Forms::InPlane`]: the shape is planar ([`Shape::is_planar`]) and
/// the head moves in that plane (v0 and the current with no third head-frame
/// component, w0 along e3), so that every node and segment stays in the plane and
/// every spin lies along e3: the same formulas with those components known to be
/// zero; [`Forms::NearPlane`]: so are their values, their first-order parts are not.
pub fn body_kinematics<T: Real>(
    forms: Forms,
    head: &HeadState<T>,
    shape: &Shape<T>,
    current: Vec3<T>,
    cells: &mut [CellKinematics<T>],
    nodes: &mut [PointKinematics<T>],
) {
    match forms {
        Forms::InPlane => body_kinematics_in::<T, InPlane>(head, shape, current, cells, nodes),
        Forms::NearPlane => body_kinematics_in::<T, NearPlane>(head, shape, current, cells, nodes),
        Forms::Space => body_kinematics_in::<T, Space>(head, shape, current, cells, nodes),
    }
}

/// [`body_kinematics`] with the kinds of plane P (its own function for each plane,
/// so that neither is compiled into the other's loop).
#[inline(never)]
fn body_kinematics_in<T: Scalar<O<T, P>, I<T, P>>, P: Plane<T>>(
    head: &HeadState<T>,
    shape: &Shape<T>,
    current: Vec3<T>,
    cells: &mut [CellKinematics<T>],
    nodes: &mut [PointKinematics<T>],
) {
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
    let current = Flat::<T, P>::load(current);
    let segments = shape
        .mid_frame
        .iter()
        .zip(&shape.mid_spin)
        .zip(&shape.mid_spin_rate)
        .zip(nodes.windows(2));
    for (cell, (((&stored_frame, &spin), &spin_rate), ends)) in cells.iter_mut().zip(segments) {
        let (a, b) = (&ends[0], &ends[1]);
        let point = PointKinematics {
            d: (a.d + b.d) * 0.5,
            vel: (a.vel + b.vel) * 0.5,
            acc_free: (a.acc_free + b.acc_free) * 0.5,
        };
        let frame = Frame::<T, P>::read(&stored_frame);
        let relative_spin = frame.mul_vec(Normal::<T, P>::load(spin));
        let w = w0 + relative_spin;
        let spin_rate = frame.mul_vec(Normal::<T, P>::load(spin_rate));
        let vel = Flat::<T, P>::load(point.vel);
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
