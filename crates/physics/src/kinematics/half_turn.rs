//! The half rotation of each segment, E = exp(hat(theta)) with theta = K h / 2,
//! and the spin J_r(theta) dtheta/dt it adds (docs/model.md §3-D 4), for every cell
//! in one pass over arrays.
use super::rodrigues::{
    SHORT_SERIES_LIMIT, rodrigues_coefficients, rotation_coefficients, series_coefficients_at,
};
use crate::gait::Strain;
use crate::math::Real;
use crate::math::known::{
    Cross, Frame, I, InPlane, Kind, NearPlane, Normal, O, Plane, Scalar, Space, Vector,
};

/// The half rotation E = exp(hat(theta)), theta = K h / 2, of one segment, with
/// the spin J_r(theta) dtheta/dt it adds and that spin's rate. In the plane
/// ([`InPlane`]: K2 = 0) E turns about t3 and both spins lie along it.
pub(super) struct HalfTurn<T: Real, P: Plane<T>> {
    pub(super) rotation: Frame<T, P>,
    pub(super) spin: Normal<T, P>,
    pub(super) spin_rate: Normal<T, P>,
}

impl<T: Scalar<O<T, P>, I<T, P>>, P: Plane<T>> HalfTurn<T, P> {
    /// With theta = (0, b, c) (no torsion), the general forms
    /// E = I + f0 hat(theta) + f1 hat(theta)^2,
    /// spin = theta' - f1 theta x theta' + f2 theta x (theta x theta') and its rate
    /// reduce to a few products: theta x theta' = (b c' - c b', 0, 0).
    #[inline(always)]
    pub(super) fn new(k: Strain<T>, half_length: f64) -> Self {
        Self::with_coefficients(k, half_length, rodrigues_coefficients)
    }

    /// [`Self::new`] with the Rodrigues coefficients of theta^2 from `coefficients`.
    /// In the plane b and its rates are known zeros, and so is theta x theta'.
    #[inline(always)]
    pub(super) fn with_coefficients(
        k: Strain<T>,
        half_length: f64,
        coefficients: impl FnOnce(T) -> [T; 5],
    ) -> Self {
        let off = |t: T| <O<T, P>>::load(t) * half_length;
        let (b, c) = (off(k.k2.v), k.k3.v * half_length);
        let (bd, cd) = (off(k.k2.d), k.k3.d * half_length);
        let (bdd, cdd) = (off(k.k2.dd), k.k3.dd * half_length);
        let s = b * b + c * c;
        let s_rate = (b * bd + c * cd) * 2.0;
        let [f0, f1, f2, f1p, f2p] = coefficients(s);
        let rotation = Self::rotation_from(b, c, s, f0, f1);
        // w = (theta x theta')_1, w2 = (theta x theta'')_1.
        let w = b * cd - c * bd;
        let w2 = b * cdd - c * bdd;
        let spin = Vector::new(-(f1 * w), bd + f2 * c * w, cd - f2 * b * w);
        let (f1r, f2r) = (f1p * s_rate, f2p * s_rate);
        let spin_rate = Vector::new(
            -(f1 * w2) - f1r * w,
            bdd + f2 * c * w2 + f2r * c * w + f2 * cd * w,
            cdd - f2 * b * w2 - f2r * b * w - f2 * bd * w,
        );
        HalfTurn {
            rotation,
            spin,
            spin_rate,
        }
    }

    /// exp(hat(theta)) for theta = (0, b, c).
    #[inline(always)]
    pub(super) fn rotation(b: O<T, P>, c: T) -> Frame<T, P> {
        let s = b * b + c * c;
        let (f0, f1) = rotation_coefficients(s);
        Self::rotation_from(b, c, s, f0, f1)
    }

    /// I + f0 hat(theta) + f1 hat(theta)^2, with hat(theta)^2 = theta theta^T - s I.
    #[inline]
    fn rotation_from(b: O<T, P>, c: T, s: T, f0: T, f1: T) -> Frame<T, P> {
        let (f0b, f0c, f1bc) = (f0 * b, f0 * c, f1 * b * c);
        let one = T::cst(1.0);
        Frame {
            t1: Vector::new(one - f1 * s, f0c, -f0b),
            t2: Vector::new(-f0c, one - f1 * c * c, f1bc),
            t3: Vector::new(f0b, f1bc, <I<T, P>>::load(one) - f1 * b * b),
        }
    }

    /// The spin and spin rate carried through E: Om' = E^T Om + spin, and its rate.
    #[inline(always)]
    pub(super) fn carry(
        &self,
        spin: Normal<T, P>,
        spin_rate: Normal<T, P>,
    ) -> (Normal<T, P>, Normal<T, P>) {
        let e = &self.rotation;
        let carried = e.tr_mul_vec(spin);
        (
            carried + self.spin,
            e.tr_mul_vec(spin_rate) + carried.cross(self.spin) + self.spin_rate,
        )
    }
}

/// Every cell's [`HalfTurn`], one array per component: the cells do not depend on
/// each other, so one pass over arrays computes them all, two cells at a time
/// where the compiler vectorises. E is kept as its six distinct entries
/// (E = I + f0 hat(theta) + f1 hat(theta)^2 is symmetric but for the f0 part).
#[derive(Clone, Debug)]
pub(super) struct HalfTurns<T: Real> {
    /// 1 - f1 theta^2, 1 - f1 c^2, 1 - f1 b^2 (the diagonal), f0 b, f0 c, f1 b c.
    rotation: [Vec<T>; 6],
    spin: [Vec<T>; 3],
    spin_rate: [Vec<T>; 3],
    /// K2 is exactly zero in every cell, value and rates: every theta is along
    /// t3, so E is a turn about t3, and the spins lie along t3.
    pub(super) planar: bool,
    /// K2's values and rates are zero in every cell but their first-order parts
    /// are not ([`NearPlane`]: the tangent of a planar shape out of its plane).
    pub(super) near_planar: bool,
}

impl<T: Real> Default for HalfTurns<T> {
    fn default() -> Self {
        HalfTurns {
            rotation: Default::default(),
            spin: Default::default(),
            spin_rate: Default::default(),
            planar: false,
            near_planar: false,
        }
    }
}

impl<T: Real> HalfTurns<T> {
    pub(super) fn with_cells(cells: usize) -> Self {
        let column = || vec![T::zero(); cells];
        HalfTurns {
            rotation: std::array::from_fn(|_| column()),
            spin: std::array::from_fn(|_| column()),
            spin_rate: std::array::from_fn(|_| column()),
            planar: false,
            near_planar: false,
        }
    }

    /// The half turns of the cells of strain `strain`, theta = K `half_length`.
    #[inline]
    pub(super) fn compute(&mut self, strain: &[Strain<T>], half_length: f64) {
        self.planar = strain
            .iter()
            .all(|k| k.k2.v.is_zero() && k.k2.d.is_zero() && k.k2.dd.is_zero());
        self.near_planar = !self.planar
            && T::HAS_FIRST_ORDER
            && strain
                .iter()
                .all(|k| k.k2.v.re() == 0.0 && k.k2.d.re() == 0.0 && k.k2.dd.re() == 0.0);
        if self.planar {
            self.compute_in::<InPlane>(strain, half_length);
        } else if self.near_planar {
            self.compute_in::<NearPlane>(strain, half_length);
        } else {
            self.compute_in::<Space>(strain, half_length);
        }
    }

    /// [`Self::compute`] with the kinds of plane P.
    fn compute_in<P: Plane<T>>(&mut self, strain: &[Strain<T>], half_length: f64)
    where
        T: Scalar<O<T, P>, I<T, P>>,
    {
        let n = strain.len();
        let mut out = HalfTurnsMut {
            rotation: self.rotation.each_mut().map(|v| &mut v[..n]),
            spin: self.spin.each_mut().map(|v| &mut v[..n]),
            spin_rate: self.spin_rate.each_mut().map(|v| &mut v[..n]),
        };
        // Every cell by the short series first (one branch-free pass), then the
        // rare cells bent too much for it again with the general coefficients.
        let mut all_short = true;
        for (i, k) in strain.iter().enumerate() {
            let turn = HalfTurn::<T, P>::with_coefficients(*k, half_length, |s| {
                all_short &= s.re() < SHORT_SERIES_LIMIT;
                series_coefficients_at::<T, 5>(s)
            });
            out.set(i, &turn);
        }
        if all_short {
            return;
        }
        for (i, k) in strain.iter().enumerate() {
            let b = <O<T, P>>::load(k.k2.v) * half_length;
            let c = k.k3.v * half_length;
            if (b * b + c * c).re() >= SHORT_SERIES_LIMIT {
                out.set(i, &HalfTurn::<T, P>::new(*k, half_length));
            }
        }
    }

    /// The first `n` cells' columns, for reading them in a loop without bounds checks.
    pub(super) fn cells(&self, n: usize) -> HalfTurnsRef<'_, T> {
        HalfTurnsRef {
            planar: self.planar,
            near_planar: self.near_planar,
            rotation: self.rotation.each_ref().map(|v| &v[..n]),
            spin: self.spin.each_ref().map(|v| &v[..n]),
            spin_rate: self.spin_rate.each_ref().map(|v| &v[..n]),
        }
    }
}

/// [`HalfTurns`]' columns cut to the cells, to write.
struct HalfTurnsMut<'a, T> {
    rotation: [&'a mut [T]; 6],
    spin: [&'a mut [T]; 3],
    spin_rate: [&'a mut [T]; 3],
}

impl<T: Real> HalfTurnsMut<'_, T> {
    #[inline(always)]
    fn set<P: Plane<T>>(&mut self, i: usize, turn: &HalfTurn<T, P>) {
        let e = &turn.rotation;
        let entries = [
            e.t1.x,
            e.t2.y,
            e.t3.z.stored(),
            e.t3.x.stored(),
            e.t1.y,
            e.t2.z.stored(),
        ];
        for (column, entry) in self.rotation.iter_mut().zip(entries) {
            column[i] = entry;
        }
        let spins = [turn.spin, turn.spin_rate].map(|v| [v.x.stored(), v.y.stored(), v.z]);
        for (column, v) in self.spin.iter_mut().zip(spins[0]) {
            column[i] = v;
        }
        for (column, v) in self.spin_rate.iter_mut().zip(spins[1]) {
            column[i] = v;
        }
    }
}

/// [`HalfTurns`]' columns cut to the cells, to read.
pub(super) struct HalfTurnsRef<'a, T> {
    pub(super) planar: bool,
    pub(super) near_planar: bool,
    rotation: [&'a [T]; 6],
    spin: [&'a [T]; 3],
    spin_rate: [&'a [T]; 3],
}

impl<T: Real> HalfTurnsRef<'_, T> {
    pub(super) fn len(&self) -> usize {
        self.rotation[0].len()
    }

    /// E of cell i; in the plane, only its in-plane entries are read.
    #[inline(always)]
    pub(super) fn rotation<P: Plane<T>>(&self, i: usize) -> Frame<T, P> {
        let r = &self.rotation;
        let off = |column: &[T]| <O<T, P>>::load(column[i]);
        let (d0, d1, d2) = (r[0][i], r[1][i], <I<T, P>>::load(r[2][i]));
        let (f0b, f0c, f1bc) = (off(r[3]), r[4][i], off(r[5]));
        Frame {
            t1: Vector::new(d0, f0c, -f0b),
            t2: Vector::new(-f0c, d1, f1bc),
            t3: Vector::new(f0b, f1bc, d2),
        }
    }

    /// The same columns, each cut to `n` cells where the caller's loop sees it, so
    /// that reading cells below `n` needs no bounds check.
    #[inline(always)]
    pub(super) fn cut(&self, n: usize) -> Self {
        let r = &self.rotation;
        let (s, sr) = (&self.spin, &self.spin_rate);
        HalfTurnsRef {
            planar: self.planar,
            near_planar: self.near_planar,
            rotation: [
                &r[0][..n],
                &r[1][..n],
                &r[2][..n],
                &r[3][..n],
                &r[4][..n],
                &r[5][..n],
            ],
            spin: [&s[0][..n], &s[1][..n], &s[2][..n]],
            spin_rate: [&sr[0][..n], &sr[1][..n], &sr[2][..n]],
        }
    }

    #[inline(always)]
    pub(super) fn get<P: Plane<T>>(&self, i: usize) -> HalfTurn<T, P> {
        let normal = |v: &[&[T]; 3]| {
            let off = |column: &[T]| <O<T, P>>::load(column[i]);
            Vector::new(off(v[0]), off(v[1]), v[2][i])
        };
        HalfTurn {
            rotation: self.rotation(i),
            spin: normal(&self.spin),
            spin_rate: normal(&self.spin_rate),
        }
    }
}

/// The stored components of a spin.
#[cfg(test)]
pub(super) fn stored<T: Real, P: Plane<T>>(v: Normal<T, P>) -> crate::math::Vec3<T> {
    crate::math::Vec3::new(v.x.stored(), v.y.stored(), v.z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::jet::Jet;
    use crate::kinematics::rodrigues::SERIES_LIMIT;

    #[test]
    fn the_half_turns_pass_gives_each_cells_half_turn_to_the_bit() {
        // |theta|^2 from 0 to about 1: the short series, the long one and the closed
        // forms, in one body.
        let strain: Vec<Strain<f64>> = (0..60)
            .map(|i| {
                let x = i as f64 * 0.05;
                Strain {
                    k2: Jet::new(20.0 * x * x.sin(), 3.0 * x.cos(), -7.0 * x),
                    k3: Jet::new(25.0 * x * x.cos() - 4.0, -2.0 * x, 5.0 * x.sin()),
                }
            })
            .collect();
        let half_length = 0.02;
        let mut turns = HalfTurns::with_cells(strain.len());
        turns.compute(&strain, half_length);
        let cells = turns.cells(strain.len());
        let mut regimes = [0; 3];
        for (i, k) in strain.iter().enumerate() {
            let (b, c) = (k.k2.v * half_length, k.k3.v * half_length);
            let s = b * b + c * c;
            regimes[(s >= SHORT_SERIES_LIMIT) as usize + (s >= SERIES_LIMIT) as usize] += 1;
            let got = cells.get::<Space>(i);
            let expected = HalfTurn::<f64, Space>::new(*k, half_length);
            assert_eq!(got.rotation.store(), expected.rotation.store(), "cell {i}");
            assert_eq!(got.spin, expected.spin, "cell {i}");
            assert_eq!(got.spin_rate, expected.spin_rate, "cell {i}");
        }
        assert!(regimes.iter().all(|&n| n > 0), "every regime: {regimes:?}");
    }
}
