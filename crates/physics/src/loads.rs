//! Internal loads by one backward sweep from the tail, and the actuation power
//! (docs/model.md §3-D 7). Vectors in head-frame components.
use super::geometry::Geometry;
use super::kinematics::{PointKinematics, Shape};
use super::math::known::{Cross, Dot, Flat, FrameRef, I, Normal, O, Plane, Scalar, Stores};
use super::math::{Mat3, Real, Vec3};

/// [`sweep_from_tail`] in space or in the plane (`dynamics::in_plane`).
pub type Sweep<T> = fn(
    &Geometry,
    &[PointKinematics<T>],
    &[Vec3<T>],
    &[Vec3<T>],
    Vec3<T>,
    &mut [Vec3<T>],
    &mut [Vec3<T>],
);

/// [`actuation_power`] in space or in the plane.
pub type Power<T> = fn(&Shape<T>, &[Vec3<T>]) -> T;

/// Internal force N and moment C at every node, N and N m: the wrench exerted
/// by the part [0, X) on the part (X, L], C about r(X).
///
/// `net_load[i]` is the lineic mu r'' - f of segment i (N/m) and `spin_load[i]`
/// its lineic d(R J R^T w)/dt - c (N m/m), applied at its midpoint, the mean of its
/// nodes (as in `kinematics`). In the plane
/// ([`InPlane`](crate::math::known::InPlane)) the forces lie in it and the moments
/// along e3.
#[allow(clippy::too_many_arguments)]
pub fn sweep_from_tail<T: Scalar<O<T, P>, I<T, P>>, P: Plane<T>>(
    geom: &Geometry,
    nodes: &[PointKinematics<T>],
    net_load: &[Vec3<T>],
    spin_load: &[Vec3<T>],
    tail_force: Vec3<T>,
    internal_force: &mut [Vec3<T>],
    internal_moment: &mut [Vec3<T>],
) {
    let n = geom.cells;
    let h = geom.h;
    // The wrench at node i + 1, carried from one segment to the next towards the nose.
    let mut force = -Flat::<T, P>::load(tail_force);
    let mut moment = Normal::<T, P>::load(Vec3::zero());
    internal_force[n] = force.store();
    internal_moment[n] = moment.store();
    let segments = nodes.windows(2).zip(net_load.iter().zip(spin_load)).zip(
        internal_force[..n]
            .iter_mut()
            .zip(&mut internal_moment[..n]),
    );
    for ((ends, (&g, &spin)), (force_out, moment_out)) in segments.rev() {
        let (ra, rb) = (Flat::<T, P>::load(ends[0].d), Flat::<T, P>::load(ends[1].d));
        let (g, spin) = (Flat::<T, P>::load(g), Normal::<T, P>::load(spin));
        let midpoint = (ends[0].d + ends[1].d) * 0.5;
        let lever = Flat::<T, P>::load(midpoint) - ra;
        moment = moment + (rb - ra).cross(force) + (lever.cross(g) + spin) * h;
        force = force + g * h;
        *force_out = force.store();
        *moment_out = moment.store();
    }
}

/// P_act: the power of the internal moments on the relative rotation of the
/// segments at every node, sum over segments of C(X_i) . (R_mid omega_i) +
/// C(X_i+1) . (R(X_i+1) omega_i), omega_i = J_r(theta_i) dtheta_i/dt the spin of each
/// half turn (`kinematics`). This is the discrete form of integral C . (R dK/dt) dX
/// that the discrete dynamics conserves exactly; in the plane it is the 2-D
/// sum of (C_i + C_i+1) / 2 dkappa_i/dt h.
pub fn actuation_power<T: Scalar<O<T, P>, I<T, P>>, P: Plane<T>>(
    shape: &Shape<T>,
    moment: &[Vec3<T>],
) -> T {
    let mut p = T::zero();
    let segments = shape
        .half_turn_rate
        .iter()
        .zip(&shape.mid_frame)
        .zip(&shape.node_frame[1..])
        .zip(moment.windows(2));
    let moment_at = |m: &Vec3<T>| Normal::<T, P>::load(*m);
    for (((&spin, mid), node), ends) in segments {
        let spin = Normal::<T, P>::load(spin);
        let (mid, node) = (FrameRef::<T, P>::new(mid), FrameRef::<T, P>::new(node));
        p = p
            + moment_at(&ends[0]).dot_with(mid.mul_vec(spin))
            + moment_at(&ends[1]).dot_with(node.mul_vec(spin));
    }
    p
}

/// The components (C . t1, C . t2, C . t3) of the internal moment at abscissa x (m) in the
/// section frame: torsion, bending in the vertical plane, bending in the horizontal
/// plane. Each node's components are interpolated linearly between nodes, N m.
pub fn moment_components_at<T: Real>(
    geom: &Geometry,
    frames: &[Mat3<T>],
    moment: &[Vec3<T>],
    x: f64,
) -> Vec3<T> {
    let p = (x / geom.h).clamp(0.0, geom.cells as f64);
    let i = (p.floor() as usize).min(geom.cells - 1);
    let frac = p - i as f64;
    let at = |k: usize| frames[k].tr_mul_vec(moment[k]);
    at(i) * (1.0 - frac) + at(i + 1) * frac
}
