//! The head's pose and rates, the base of the body's kinematics.
use crate::math::{Mat3, Quat, Real, Vec3};

/// The head's pose and rates (docs/model.md §3-D 1), in the world frame, with the
/// head-frame components that the loads use.
#[derive(Clone, Copy, Debug)]
pub struct HeadState<T: Real = f64> {
    /// r0, m.
    pub r0: Vec3<T>,
    /// The unit quaternion of R0.
    pub orientation: Quat<T>,
    /// R0 = [t1 t2 t3](0).
    pub frame: Mat3<T>,
    /// V0 = dr0/dt and w0, world frame, m/s and rad/s.
    pub v0: Vec3<T>,
    pub w0: Vec3<T>,
    /// R0^T V0 and R0^T w0.
    pub v0_head: Vec3<T>,
    pub w0_head: Vec3<T>,
}

impl<T: Real> HeadState<T> {
    pub fn new(r0: Vec3<T>, orientation: Quat<T>, v0: Vec3<T>, w0: Vec3<T>) -> Self {
        let orientation = orientation.normalised();
        let frame = orientation.to_matrix();
        HeadState {
            r0,
            orientation,
            frame,
            v0,
            w0,
            v0_head: frame.tr_mul_vec(v0),
            w0_head: frame.tr_mul_vec(w0),
        }
    }

    /// Head-frame components of a world vector.
    #[inline]
    pub fn to_head(&self, v: Vec3<T>) -> Vec3<T> {
        self.frame.tr_mul_vec(v)
    }

    /// World components of a head-frame vector.
    #[inline]
    pub fn to_world(&self, v: Vec3<T>) -> Vec3<T> {
        self.frame.mul_vec(v)
    }
}
