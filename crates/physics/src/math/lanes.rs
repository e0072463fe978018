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

use num_dual::Dual64;
use wide::f64x2;

use super::Real;
use super::known::{Eps, One, Zero};

/// Cells per pass of a per-cell loop over f64.
pub const LANES: usize = 2;

/// One quantity of [`LANES`] consecutive cells, lane l the cell l of the group: f64's
/// lanes.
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

/// The products and sums of a lane type with the known [`Zero`] and [`One`], which fold
/// away as they do for a scalar.
macro_rules! known_kinds {
    ($t:ty) => {
        impl Add<Zero> for $t {
            type Output = $t;
            #[inline]
            fn add(self, _: Zero) -> $t {
                self
            }
        }

        impl Sub<Zero> for $t {
            type Output = $t;
            #[inline]
            fn sub(self, _: Zero) -> $t {
                self
            }
        }

        impl Mul<Zero> for $t {
            type Output = Zero;
            #[inline]
            fn mul(self, _: Zero) -> Zero {
                Zero
            }
        }

        impl Mul<One> for $t {
            type Output = $t;
            #[inline]
            fn mul(self, _: One) -> $t {
                self
            }
        }
    };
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

known_kinds!(Lanes);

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

/// Dual numbers' lanes: [`LANES`] consecutive cells' values and first-order parts,
/// each lane rounded as num-dual rounds a `Dual64` (the same products and sums in the
/// same order), so a lane is the dual number of its cell, bit for bit.
#[derive(Clone, Copy, Debug)]
pub struct DualLanes {
    re: f64x2,
    eps: f64x2,
}

impl DualLanes {
    #[inline]
    fn new(re: f64x2, eps: f64x2) -> Self {
        DualLanes { re, eps }
    }

    /// The dual function f lane by lane.
    #[inline]
    fn map(self, f: impl Fn(Dual64) -> Dual64) -> Self {
        <Self as Group<Dual64>>::gather(|l| f(self.dual(l)))
    }

    /// Lane l as a dual number.
    #[inline]
    fn dual(self, l: usize) -> Dual64 {
        <Self as Group<Dual64>>::lane(self, l)
    }

    /// The dual function f of two arguments lane by lane.
    #[inline]
    fn zip(self, o: Self, f: impl Fn(Dual64, Dual64) -> Dual64) -> Self {
        <Self as Group<Dual64>>::gather(|l| f(self.dual(l), o.dual(l)))
    }

    #[inline]
    fn all(self, f: impl Fn(Dual64) -> bool) -> bool {
        (0..LANES).all(|l| f(self.dual(l)))
    }
}

impl Group<Dual64> for DualLanes {
    const LANES: usize = LANES;
    #[inline]
    fn gather(mut f: impl FnMut(usize) -> Dual64) -> DualLanes {
        let (a, b) = (f(0), f(1));
        DualLanes::new(
            f64x2::from_array([a.re, b.re]),
            f64x2::from_array([a.eps, b.eps]),
        )
    }
    #[inline]
    fn gather_coef(f: impl FnMut(usize) -> f64) -> Lanes {
        <Lanes as Group<f64>>::gather(f)
    }
    #[inline]
    fn lane(self, l: usize) -> Dual64 {
        Dual64::new(self.re.to_array()[l], self.eps.to_array()[l])
    }
    #[inline]
    fn total(self) -> Dual64 {
        let lane = |l| <Self as Group<Dual64>>::lane(self, l);
        lane(0) + lane(1)
    }
}

impl Add for DualLanes {
    type Output = DualLanes;
    #[inline]
    fn add(self, o: DualLanes) -> DualLanes {
        DualLanes::new(self.re + o.re, self.eps + o.eps)
    }
}

impl Sub for DualLanes {
    type Output = DualLanes;
    #[inline]
    fn sub(self, o: DualLanes) -> DualLanes {
        DualLanes::new(self.re - o.re, self.eps - o.eps)
    }
}

/// num-dual's product rule: (a b, a' b + b' a).
impl Mul for DualLanes {
    type Output = DualLanes;
    #[inline]
    fn mul(self, o: DualLanes) -> DualLanes {
        DualLanes::new(self.re * o.re, self.eps * o.re + o.eps * self.re)
    }
}

/// num-dual's quotient rule: with i = 1 / b, (a i, (a' b - b' a) i i).
impl Div for DualLanes {
    type Output = DualLanes;
    #[inline]
    fn div(self, o: DualLanes) -> DualLanes {
        let inv = f64x2::splat(1.0) / o.re;
        DualLanes::new(
            self.re * inv,
            (self.eps * o.re - o.eps * self.re) * inv * inv,
        )
    }
}

impl Neg for DualLanes {
    type Output = DualLanes;
    #[inline]
    fn neg(self) -> DualLanes {
        DualLanes::new(-self.re, -self.eps)
    }
}

/// A cell constant (one per lane): as `Dual64` by an f64.
macro_rules! dual_lanes_by_constant {
    ($k:ty, $lanes:expr) => {
        impl Mul<$k> for DualLanes {
            type Output = DualLanes;
            #[inline]
            fn mul(self, k: $k) -> DualLanes {
                let k = $lanes(k);
                DualLanes::new(self.re * k, self.eps * k)
            }
        }

        impl Div<$k> for DualLanes {
            type Output = DualLanes;
            #[inline]
            fn div(self, k: $k) -> DualLanes {
                let k = $lanes(k);
                DualLanes::new(self.re / k, self.eps / k)
            }
        }

        impl Add<$k> for DualLanes {
            type Output = DualLanes;
            #[inline]
            fn add(self, k: $k) -> DualLanes {
                DualLanes::new(self.re + $lanes(k), self.eps)
            }
        }

        impl Sub<$k> for DualLanes {
            type Output = DualLanes;
            #[inline]
            fn sub(self, k: $k) -> DualLanes {
                DualLanes::new(self.re - $lanes(k), self.eps)
            }
        }
    };
}

dual_lanes_by_constant!(f64, f64x2::splat);
dual_lanes_by_constant!(Lanes, |k: Lanes| k.0);

known_kinds!(DualLanes);

/// The near-plane forms take their cells one at a time (an [`Eps`] holds one cell's
/// first-order part), so dual lanes never meet it; these complete their kinds as
/// `Dual64`'s do, from the first lane where one value is wanted.
impl Mul<Eps> for DualLanes {
    type Output = Eps;
    #[inline]
    fn mul(self, e: Eps) -> Eps {
        Eps(self.re() * e.0)
    }
}

impl Add<Eps> for DualLanes {
    type Output = DualLanes;
    #[inline]
    fn add(self, e: Eps) -> DualLanes {
        DualLanes::new(self.re, self.eps + f64x2::splat(e.0))
    }
}

impl Sub<Eps> for DualLanes {
    type Output = DualLanes;
    #[inline]
    fn sub(self, e: Eps) -> DualLanes {
        DualLanes::new(self.re, self.eps - f64x2::splat(e.0))
    }
}

/// The arithmetic above in both lanes at once; every function through `Dual64`'s own,
/// lane by lane.
impl Real for DualLanes {
    type Coef = Lanes;
    type Lanes = DualLanes;
    const HAS_FIRST_ORDER: bool = true;
    #[inline]
    fn coef(x: f64) -> Lanes {
        Lanes::splat(x)
    }
    #[inline]
    fn from_coef(c: Lanes) -> DualLanes {
        DualLanes::new(c.0, f64x2::ZERO)
    }
    /// The first lane's, where every lane must hold it (see [`Lanes::common`]).
    #[inline]
    fn first_order(self) -> f64 {
        Lanes(self.eps).common()
    }
    #[inline]
    fn infinitesimal(e: f64) -> Self {
        DualLanes::new(f64x2::ZERO, f64x2::splat(e))
    }
    #[inline]
    fn cst(x: f64) -> Self {
        DualLanes::new(f64x2::splat(x), f64x2::ZERO)
    }
    #[inline]
    fn re(self) -> f64 {
        Lanes(self.re).common()
    }
    #[inline]
    fn sqrt(self) -> Self {
        self.map(<Dual64 as Real>::sqrt)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        (
            self.map(|x| Real::sin_cos(x).0),
            self.map(|x| Real::sin_cos(x).1),
        )
    }
    #[inline]
    fn exp(self) -> Self {
        self.map(Real::exp)
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        self.map(|x| Real::powf(x, p))
    }
    #[inline]
    fn four_fifths_power(self) -> Self {
        self.map(<Dual64 as Real>::four_fifths_power)
    }
    #[inline]
    fn is_finite(self) -> bool {
        self.all(Real::is_finite)
    }
    #[inline]
    fn is_zero(self) -> bool {
        self.all(Real::is_zero)
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        self.zip(x, Real::atan2)
    }
    #[inline]
    fn asin(self) -> Self {
        self.map(Real::asin)
    }
    #[inline]
    fn hypot(self, o: Self) -> Self {
        self.zip(o, Real::hypot)
    }
    /// `Dual64`'s |x| lane by lane: -x where the value is below zero.
    #[inline]
    fn abs(self) -> Self {
        let below = self.re.simd_lt(f64x2::ZERO);
        DualLanes::new(
            below.select(-self.re, self.re),
            below.select(-self.eps, self.eps),
        )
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

    #[test]
    fn each_dual_lane_is_rounded_as_num_dual() {
        // Many numbers of every sign and size, so that an operation rounded in
        // another order shows in some lane.
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut number = move || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            let unit = (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            unit * libm::exp(8.0 * unit)
        };
        for _ in 0..2000 {
            let mut dual = || Dual64::new(number(), number());
            let (a, b, c, d) = (dual(), dual(), dual(), dual());
            check_dual_lanes(a, b, c, d);
        }
        let (a, b) = (Dual64::new(0.1, -2.3), Dual64::new(-0.0, 0.7));
        check_dual_lanes(
            a,
            b,
            Dual64::new(7.3, 1.0 / 3.0),
            Dual64::new(1.0 / 3.0, -5.1),
        );
    }

    /// Each operation on the pairs (a, b) and (c, d) against num-dual's on (a, c) and
    /// (b, d), bit for bit.
    fn check_dual_lanes(a: Dual64, b: Dual64, c: Dual64, d: Dual64) {
        let pair = |p: Dual64, q: Dual64| <DualLanes as Group<Dual64>>::gather(|l| [p, q][l]);
        let (x, y) = (pair(a, b), pair(c, d));
        let bits = |v: DualLanes| {
            (0..LANES)
                .map(|l| {
                    let d = v.dual(l);
                    (d.re.to_bits(), d.eps.to_bits())
                })
                .collect::<Vec<_>>()
        };
        let scalar = |f: &dyn Fn(Dual64, Dual64) -> Dual64| {
            [f(a, c), f(b, d)]
                .map(|d| (d.re.to_bits(), d.eps.to_bits()))
                .to_vec()
        };
        assert_eq!(bits(x + y), scalar(&|p, q| p + q));
        assert_eq!(bits(x - y), scalar(&|p, q| p - q));
        assert_eq!(bits(x * y), scalar(&|p, q| p * q));
        assert_eq!(bits(x / y), scalar(&|p, q| p / q));
        assert_eq!(bits(-x * 0.3 + 1.5), scalar(&|p, _| -p * 0.3 + 1.5));
        assert_eq!(bits(x / 0.7 - 2.0), scalar(&|p, _| p / 0.7 - 2.0));
        let (k0, k1) = (c.re, d.re);
        let k = <Lanes as Group<f64>>::gather(|l| [k0, k1][l]);
        let by_cell = [a * k0 - 4.0, b * k1 - 4.0].map(|d| (d.re.to_bits(), d.eps.to_bits()));
        assert_eq!(bits(x * k - 4.0), by_cell.to_vec());
        assert_eq!(bits((x * x).sqrt()), scalar(&|p, _| Real::sqrt(p * p)));
        assert_eq!(bits(x.abs()), scalar(&|p, _| Real::abs(p)));
        assert_eq!(Group::<Dual64>::total(x), a + b);
    }
}
