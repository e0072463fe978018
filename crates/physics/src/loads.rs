//! Internal loads by one backward sweep from the tail, and the actuation power
//! (spec-3d section 7). Vectors in head-frame components.
use super::geometry::Geometry;
use super::kinematics::{CellKinematics, PointKinematics, Shape};
use super::math::{Mat3, Real, Vec3};

/// Internal force N and moment C at every node, N and N m: the wrench exerted
/// by the part [0, X) on the part (X, L], C about r(X).
///
/// `net_load[i]` is the lineic mu r'' - f of segment i (N/m) and `spin_load[i]`
/// its lineic d(R J R^T w)/dt - c (N m/m), applied at its midpoint.
#[allow(clippy::too_many_arguments)]
pub fn sweep_from_tail<T: Real>(
    geom: &Geometry,
    nodes: &[PointKinematics<T>],
    cells: &[CellKinematics<T>],
    net_load: &[Vec3<T>],
    spin_load: &[Vec3<T>],
    tail_force: Vec3<T>,
    internal_force: &mut [Vec3<T>],
    internal_moment: &mut [Vec3<T>],
) {
    let n = geom.cells;
    let h = geom.h;
    internal_force[n] = -tail_force;
    internal_moment[n] = Vec3::zero();
    for i in (0..n).rev() {
        let (ra, rb) = (nodes[i].d, nodes[i + 1].d);
        let g = net_load[i];
        internal_force[i] = internal_force[i + 1] + g * h;
        internal_moment[i] = internal_moment[i + 1]
            + (rb - ra).cross(internal_force[i + 1])
            + ((cells[i].point.d - ra).cross(g) + spin_load[i]) * h;
    }
}

/// P_act: the power of the internal moments on the relative rotation of the
/// segments at every node, sum over segments of C(X_i) . (R_mid omega_i) +
/// C(X_i+1) . (R(X_i+1) omega_i), omega_i = J_r(theta_i) dtheta_i/dt the spin of each
/// half turn (`kinematics`). This is the discrete form of integral C . (R dK/dt) dX
/// that the discrete dynamics conserves exactly; in the plane it is the 2-D
/// sum of (C_i + C_i+1) / 2 dkappa_i/dt h.
pub fn actuation_power<T: Real>(shape: &Shape<T>, moment: &[Vec3<T>]) -> T {
    let mut p = T::zero();
    for (i, &spin) in shape.half_turn_rate.iter().enumerate() {
        p = p
            + moment[i].dot(shape.mid_frame[i].mul_vec(spin))
            + moment[i + 1].dot(shape.node_frame[i + 1].mul_vec(spin));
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
