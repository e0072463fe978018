//! The tail tip alone: the shape's position chain without its rates, cell by cell.
use super::half_turn::HalfTurn;
use crate::geometry::Geometry;
use crate::math::known::{Flat, Frame, I, InPlane, O, Plane, Scalar, Space, Stores};
use crate::math::{Mat3, Real, Vec3};

/// xi(L) alone, the tail tip in the head frame, m: the same discrete shape as
/// [`Shape::integrate`](super::Shape::integrate) without its rates or any stored
/// cell, fed the strain's values cell by cell from the nose (the cycle tracker's
/// tail samples).
pub struct TailTip<T: Real> {
    /// The cell h and its half, m.
    h: f64,
    half_h: f64,
    /// Every cell so far had K2 = 0: the frame turns about e3 alone.
    in_plane: bool,
    /// R_s at the node reached so far.
    frame: Mat3<T>,
    /// xi at that node, m.
    pub xi: Vec3<T>,
}

impl<T: Real> TailTip<T> {
    /// At the nose, before the first cell.
    pub fn new(geom: &Geometry) -> Self {
        TailTip {
            h: geom.h,
            half_h: 0.5 * geom.h,
            in_plane: true,
            frame: Mat3::identity(),
            xi: Vec3::zero(),
        }
    }

    /// Across the next cell, of strain (K2, K3), 1/m.
    #[inline]
    pub fn cross_cell(&mut self, k2: T, k3: T) {
        self.in_plane &= k2.is_zero();
        if self.in_plane {
            self.cross_cell_in::<InPlane>(k2, k3);
        } else {
            self.cross_cell_in::<Space>(k2, k3);
        }
    }

    /// [`Self::cross_cell`] with the kinds of plane P (in the plane, K2 = 0 and
    /// the frame turns about e3).
    #[inline(always)]
    fn cross_cell_in<P: Plane<T>>(&mut self, k2: T, k3: T)
    where
        T: Scalar<O<T, P>, I<T, P>>,
    {
        let b = <O<T, P> as crate::math::known::Kind<T>>::load(k2) * self.half_h;
        let e = HalfTurn::<T, P>::rotation(b, k3 * self.half_h);
        let mid = Frame::<T, P>::read(&self.frame).mul_frame(&e);
        let xi = Flat::<T, P>::load(self.xi) + mid.t1 * self.h;
        self.xi = xi.store();
        self.frame = mid.mul_frame(&e).store();
    }
}
