//! Several cells through one loop (docs/model.md, "Cells in lanes"): a value of
//! [`LANES`] cells at once, so that the per-cell loops over the loads take two
//! cells per pass of the same formula.
//!
//! The number of lanes is the code's, not the machine's: two f64 are SSE2's width,
//! which every x86-64 has, and NEON's on aarch64, so one binary loads on any
//! x86-64 and every platform does the same operations. Each lane is rounded as
//! the scalar would round it (IEEE addition, multiplication, division and square
//! root, no fused multiply-add), so a sum over the cells associates the same way
//! everywhere: lane l sums the cells l, l + LANES, l + 2 LANES, ... and the lanes
//! are added in order at the end ([`Group::total`]).
use std::ops::{Add, Div, Mul, Neg, Sub};

use wide::f64x2;

use super::Real;
use super::known::{Eps, One, Zero};

/// Cells per pass of a per-cell loop over f64.
pub const LANES: usize = 2;

/// One quantity of [`LANES`] consecutive cells, lane l the cell l of the group.
#[derive(Clone, Copy, Debug)]
pub struct Lanes(f64x2);

impl Lanes {
    #[inline]
    fn splat(x: f64) -> Self {
        Lanes(f64x2::splat(x))
    }

    #[inline]
    fn to_array(self) -> [f64; LANES] {
        self.0.to_array()
    }

    /// The scalar function f lane by lane.
    #[inline]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let [a, b] = self.to_array();
        Lanes(f64x2::from_array([f(a), f(b)]))
    }

    /// The scalar function f of two arguments lane by lane.
    #[inline]
    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let ([a, b], [c, d]) = (self.to_array(), o.to_array());
        Lanes(f64x2::from_array([f(a, c), f(b, d)]))
    }

    #[inline]
    fn all(self, f: impl Fn(f64) -> bool) -> bool {
        self.to_array().into_iter().all(f)
    }

    /// The first lane, where every lane must hold it: a group of cells has no
    /// single value, and the formulas that branch on one take their lanes one at a
    /// time ([`Group::each`]).
    #[inline]
    fn common(self) -> f64 {
        let [a, b] = self.to_array();
        debug_assert!(
            a == b || (a.is_nan() && b.is_nan()),
            "lanes differ: {a}, {b}"
        );
        a
    }
}

/// The values of a per-cell loop's cells taken together: [`LANES`] cells for
/// [`Lanes`], one for any scalar (a dual number goes cell by cell).
pub trait Group<T: Real>: Real {
    /// Cells per value.
    const LANES: usize;
    /// The value whose lane l is f(l).
    fn gather(f: impl FnMut(usize) -> T) -> Self;
    /// The cell constant whose lane l is f(l).
    fn gather_coef(f: impl FnMut(usize) -> f64) -> Self::Coef;
    /// Lane l.
    fn lane(self, l: usize) -> T;
    /// The sum of the lanes, in lane order: a sum over the cells from its lanes'
    /// partial sums.
    fn total(self) -> T;

    /// f(l, lane l) in every lane: a formula that branches on its argument's value.
    #[inline]
    fn each(self, mut f: impl FnMut(usize, T) -> T) -> Self {
        Self::gather(|l| f(l, self.lane(l)))
    }
}

impl<T: Real> Group<T> for T {
    const LANES: usize = 1;
    #[inline]
    fn gather(mut f: impl FnMut(usize) -> T) -> T {
        f(0)
    }
    #[inline]
    fn gather_coef(mut f: impl FnMut(usize) -> f64) -> T::Coef {
        T::coef(f(0))
    }
    #[inline]
    fn lane(self, _: usize) -> T {
        self
    }
    #[inline]
    fn total(self) -> T {
        self
    }
}

impl Group<f64> for Lanes {
    const LANES: usize = LANES;
    #[inline]
    fn gather(mut f: impl FnMut(usize) -> f64) -> Lanes {
        let a = f(0);
        Lanes(f64x2::from_array([a, f(1)]))
    }
    #[inline]
    fn gather_coef(f: impl FnMut(usize) -> f64) -> Lanes {
        Self::gather(f)
    }
    #[inline]
    fn lane(self, l: usize) -> f64 {
        self.to_array()[l]
    }
    #[inline]
    fn total(self) -> f64 {
        let [a, b] = self.to_array();
        a + b
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for Lanes {
            type Output = Lanes;
            #[inline]
            fn $method(self, o: Lanes) -> Lanes {
                Lanes(self.0 $op o.0)
            }
        }

        impl $trait<f64> for Lanes {
            type Output = Lanes;
            #[inline]
            fn $method(self, o: f64) -> Lanes {
                Lanes(self.0 $op f64x2::splat(o))
            }
        }
    };
}

lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for Lanes {
    type Output = Lanes;
    #[inline]
    fn neg(self) -> Lanes {
        Lanes(-self.0)
    }
}

impl Add<Zero> for Lanes {
    type Output = Lanes;
    #[inline]
    fn add(self, _: Zero) -> Lanes {
        self
    }
}

impl Sub<Zero> for Lanes {
    type Output = Lanes;
    #[inline]
    fn sub(self, _: Zero) -> Lanes {
        self
    }
}

impl Mul<Zero> for Lanes {
    type Output = Zero;
    #[inline]
    fn mul(self, _: Zero) -> Zero {
        Zero
    }
}

impl Mul<One> for Lanes {
    type Output = Lanes;
    #[inline]
    fn mul(self, _: One) -> Lanes {
        self
    }
}

/// Lanes have no first-order part, as f64 has none: a near-plane evaluation is
/// never chosen over them ([`Real::HAS_FIRST_ORDER`]); these complete their kinds
/// as f64's do.
impl Mul<Eps> for Lanes {
    type Output = Eps;
    #[inline]
    fn mul(self, e: Eps) -> Eps {
        Eps(self.common() * e.0)
    }
}

impl Add<Eps> for Lanes {
    type Output = Lanes;
    #[inline]
    fn add(self, _: Eps) -> Lanes {
        self
    }
}

impl Sub<Eps> for Lanes {
    type Output = Lanes;
    #[inline]
    fn sub(self, _: Eps) -> Lanes {
        self
    }
}

/// Every function lane by lane, through the same `libm` function as f64 (the
/// square root is IEEE-exact in both).
impl Real for Lanes {
    type Coef = Lanes;
    type Lanes = Lanes;
    const HAS_FIRST_ORDER: bool = false;
    #[inline]
    fn coef(x: f64) -> Lanes {
        Lanes::splat(x)
    }
    #[inline]
    fn from_coef(c: Lanes) -> Lanes {
        c
    }
    #[inline]
    fn first_order(self) -> f64 {
        0.0
    }
    #[inline]
    fn infinitesimal(_: f64) -> Self {
        Lanes::splat(0.0)
    }
    #[inline]
    fn cst(x: f64) -> Self {
        Lanes::splat(x)
    }
    #[inline]
    fn re(self) -> f64 {
        self.common()
    }
    #[inline]
    fn sqrt(self) -> Self {
        Lanes(self.0.sqrt())
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        let ([a, b], sc) = (self.to_array(), libm::sincos);
        let ((sa, ca), (sb, cb)) = (sc(a), sc(b));
        (
            Lanes(f64x2::from_array([sa, sb])),
            Lanes(f64x2::from_array([ca, cb])),
        )
    }
    #[inline]
    fn exp(self) -> Self {
        self.map(libm::exp)
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        self.map(|x| libm::pow(x, p))
    }
    #[inline]
    fn four_fifths_power(self) -> Self {
        self.map(|x| x.four_fifths_power())
    }
    #[inline]
    fn is_finite(self) -> bool {
        self.all(f64::is_finite)
    }
    #[inline]
    fn is_zero(self) -> bool {
        self.all(|x| x == 0.0)
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        self.zip(x, libm::atan2)
    }
    #[inline]
    fn asin(self) -> Self {
        self.map(libm::asin)
    }
    #[inline]
    fn hypot(self, o: Self) -> Self {
        self.zip(o, libm::hypot)
    }
    /// f64's |x| lane by lane: -x where x < 0, x itself otherwise (-0 stays -0).
    #[inline]
    fn abs(self) -> Self {
        Lanes(self.0.simd_lt(f64x2::ZERO).select(-self.0, self.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lanes(a: f64, b: f64) -> Lanes {
        <Lanes as Group<f64>>::gather(|l| [a, b][l])
    }

    fn bits(x: Lanes) -> [u64; LANES] {
        x.to_array().map(f64::to_bits)
    }

    #[test]
    fn each_lane_is_rounded_as_the_scalar() {
        let (a, b) = (0.1f64, -3.7e-5f64);
        let (c, d) = (7.3f64, 1.0f64 / 3.0);
        let (x, y) = (lanes(a, b), lanes(c, d));
        let scalar = |f: fn(f64, f64) -> f64| [f(a, c), f(b, d)].map(f64::to_bits);
        assert_eq!(bits(x + y), scalar(|p, q| p + q));
        assert_eq!(bits(x - y), scalar(|p, q| p - q));
        assert_eq!(bits(x * y), scalar(|p, q| p * q));
        assert_eq!(bits(x / y), scalar(|p, q| p / q));
        assert_eq!(bits((x * x).sqrt()), scalar(|p, _| (p * p).sqrt()));
        assert_eq!(
            bits(lanes(-0.0, -2.5).abs()),
            [(-0.0f64).to_bits(), 2.5f64.to_bits()]
        );
        assert_eq!(Group::<f64>::total(x), a + b);
        let scaled = Group::<f64>::each(x, |l, v: f64| v * l as f64);
        assert_eq!(Group::<f64>::lane(scaled, 1), b);
    }
}
