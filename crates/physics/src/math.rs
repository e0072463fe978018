//! The small 3-D math the model is written in (docs/model.md §3-D 1 and 4): a
//! scalar trait, vectors, rotation matrices, unit quaternions and the 6x6
//! solve of the Newton-Euler system (section 6).
//!
//! Everything is generic over the scalar [`Real`], so that one source serves
//! plain `f64` and dual numbers (exact directional derivatives by forward-mode
//! automatic differentiation through the right-hand side). Transcendental
//! functions of `f64` come from the pure-Rust `libm` crate, not the platform's
//! maths library, so that results are bit-identical on every platform the FMU
//! is built for; `sqrt` is IEEE-exact everywhere and stays the hardware one.
//!
//! # Why not nalgebra's types
//!
//! num-dual (its `nalgebra` feature) makes `Dual64` a nalgebra `RealField`, so
//! nalgebra's `Vector3`, `Matrix3`, `UnitQuaternion` and `Matrix6` would serve both
//! scalars. `examples/nalgebra_count.rs` measures each piece against ours over 100
//! cells (callgrind, instructions per cell or per solve, f64 / `Dual64`):
//!
//! | piece | bits | ours | nalgebra |
//! |---|---|---|---|
//! | `Vec3` (node kinematics: cross, add, scale) | same | 43.7 / 126.5 | 43.7 / 130.0 (+2.8 % dual) |
//! | `Mat3` (R^T (R v + u)) | same | 40.9 / 121.2 | 41.0 / 142.6 (+17.7 % dual) |
//! | `Quat` (normalised, to a matrix) | differ | 47.2 / 123.2 | 46.2 / 141.2 (+14.6 % dual) |
//! | [`solve_spd6`] (Cholesky, 6x6) | differ | 783 / 1384 | 574 / 2222 (+61 % dual) |
//!
//! Every piece costs over dual numbers, which a directional derivative evaluates
//! everywhere, and the quaternion and the solve would move the bits (nalgebra
//! normalises and factors in another order). So the model keeps its own types.
use num_dual::Dual64;
use std::fmt::Debug;
use std::ops::{Add, Div, Mul, Neg, Sub};

pub mod known;
pub mod lanes;
use known::{Eps, One, Zero};

/// A real scalar: `f64`, or a dual number carrying a directional derivative.
///
/// Comparisons and branches use [`Real::re`], the value; the laws of the model are
/// written so that the derivative is finite wherever the value is.
pub trait Real:
    Copy
    + Debug
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + Add<Zero, Output = Self>
    + Sub<Zero, Output = Self>
    + Mul<Zero, Output = Zero>
    + Mul<One, Output = Self>
    + Mul<Eps, Output = Eps>
    + Add<Eps, Output = Self>
    + Sub<Eps, Output = Self>
    + Mul<<Self as Real>::Coef, Output = Self>
    + Add<<Self as Real>::Coef, Output = Self>
    + Sub<<Self as Real>::Coef, Output = Self>
{
    /// The kind of a cell's constant (a mass per length, an inertia) in a formula
    /// over this scalar: `f64` for a scalar, one constant per lane for
    /// [`lanes::Lanes`], whose lanes are several cells.
    type Coef: Real;
    /// The values of [`lanes::LANES`] cells of a per-cell loop over this scalar,
    /// taken together ([`lanes::Group`]): [`lanes::Lanes`] for `f64`, the scalar
    /// itself (one cell at a time) for a dual number.
    type Lanes: lanes::Group<Self>;
    /// The constant x as a cell constant of this scalar.
    fn coef(x: f64) -> Self::Coef;
    /// A cell constant as a value (zero derivative).
    fn from_coef(c: Self::Coef) -> Self;

    /// Whether the scalar has a first-order part (a dual number), so that a
    /// near-plane evaluation ([`known::NearPlane`]) may be chosen over it.
    const HAS_FIRST_ORDER: bool;
    /// The first-order part (0 for f64).
    fn first_order(self) -> f64;
    /// e·ε: no value, first-order part e (0 for f64, which has none).
    fn infinitesimal(e: f64) -> Self;
    /// A constant (zero derivative).
    fn cst(x: f64) -> Self;
    /// The value, without its derivative.
    fn re(self) -> f64;
    fn sqrt(self) -> Self;
    fn sin_cos(self) -> (Self, Self);
    fn exp(self) -> Self;
    /// self^p for self > 0.
    fn powf(self, p: f64) -> Self;
    /// self^(4/5) for self > 0 ([`four_fifths_and_inverse_fifth_root`]).
    fn four_fifths_power(self) -> Self;
    fn is_finite(self) -> bool;
    /// Exactly zero, derivative included: a term it multiplies may be left out.
    fn is_zero(self) -> bool;
    /// The angle of (x, y) = (`x`, self), rad in (-pi, pi].
    fn atan2(self, x: Self) -> Self;
    /// asin(self) for |self| <= 1, rad (the derivative is infinite at +-1).
    fn asin(self) -> Self;
    /// sqrt(self^2 + o^2) without overflow.
    fn hypot(self, o: Self) -> Self;

    #[inline]
    fn zero() -> Self {
        Self::cst(0.0)
    }

    #[inline]
    fn recip(self) -> Self {
        Self::cst(1.0) / self
    }

    /// |x|, with the derivative sign(x) x' (0 at x = 0, where it is used only
    /// in products that vanish there).
    #[inline]
    fn abs(self) -> Self {
        if self.re() < 0.0 { -self } else { self }
    }
}

impl Real for f64 {
    type Coef = f64;
    type Lanes = lanes::Lanes;
    const HAS_FIRST_ORDER: bool = false;
    #[inline]
    fn coef(x: f64) -> f64 {
        x
    }
    #[inline]
    fn from_coef(c: f64) -> f64 {
        c
    }
    #[inline]
    fn first_order(self) -> f64 {
        0.0
    }
    #[inline]
    fn infinitesimal(_: f64) -> Self {
        0.0
    }
    #[inline]
    fn cst(x: f64) -> Self {
        x
    }
    #[inline]
    fn re(self) -> f64 {
        self
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        libm::sincos(self)
    }
    #[inline]
    fn exp(self) -> Self {
        libm::exp(self)
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        libm::pow(self, p)
    }
    #[inline]
    fn four_fifths_power(self) -> Self {
        four_fifths_and_inverse_fifth_root(self).0
    }
    #[inline]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline]
    fn is_zero(self) -> bool {
        self == 0.0
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        libm::atan2(self, x)
    }
    #[inline]
    fn asin(self) -> Self {
        libm::asin(self)
    }
    #[inline]
    fn hypot(self, o: Self) -> Self {
        libm::hypot(self, o)
    }
}

/// Dual numbers: the arithmetic is num-dual's; the elementary functions apply
/// the chain rule over the same `libm` values as `f64`, so a dual's value is the
/// plain evaluation's up to the rounding of num-dual's division (a times 1/b).
impl Real for Dual64 {
    type Coef = f64;
    type Lanes = lanes::DualLanes;
    const HAS_FIRST_ORDER: bool = true;
    #[inline]
    fn coef(x: f64) -> f64 {
        x
    }
    #[inline]
    fn from_coef(c: f64) -> Dual64 {
        Dual64::new(c, 0.0)
    }
    #[inline]
    fn first_order(self) -> f64 {
        self.eps
    }
    #[inline]
    fn infinitesimal(e: f64) -> Self {
        Dual64::new(0.0, e)
    }
    #[inline]
    fn cst(x: f64) -> Self {
        Dual64::new(x, 0.0)
    }
    #[inline]
    fn re(self) -> f64 {
        self.re
    }
    #[inline]
    fn sqrt(self) -> Self {
        let r = self.re.sqrt();
        Dual64::new(r, 0.5 * self.eps / r)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = libm::sincos(self.re);
        (Dual64::new(s, c * self.eps), Dual64::new(c, -s * self.eps))
    }
    #[inline]
    fn exp(self) -> Self {
        let e = libm::exp(self.re);
        Dual64::new(e, e * self.eps)
    }
    #[inline]
    fn powf(self, p: f64) -> Self {
        let v = libm::pow(self.re, p);
        Dual64::new(v, p * v / self.re * self.eps)
    }
    #[inline]
    fn four_fifths_power(self) -> Self {
        let (v, inverse_fifth_root) = four_fifths_and_inverse_fifth_root(self.re);
        Dual64::new(v, 0.8 * inverse_fifth_root * self.eps)
    }
    #[inline]
    fn is_finite(self) -> bool {
        self.re.is_finite() && self.eps.is_finite()
    }
    #[inline]
    fn is_zero(self) -> bool {
        self.re == 0.0 && self.eps == 0.0
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        let r2 = x.re * x.re + self.re * self.re;
        Dual64::new(
            libm::atan2(self.re, x.re),
            (x.re * self.eps - self.re * x.eps) / r2,
        )
    }
    #[inline]
    fn asin(self) -> Self {
        Dual64::new(
            libm::asin(self.re),
            self.eps / (1.0 - self.re * self.re).sqrt(),
        )
    }
    #[inline]
    fn hypot(self, o: Self) -> Self {
        let h = libm::hypot(self.re, o.re);
        Dual64::new(h, (self.re * self.eps + o.re * o.eps) / h)
    }
}

/// A 3-vector: components in some frame named where it is used.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vec3<T> {
    pub x: T,
    pub y: T,
    pub z: T,
}

impl<T: Real> Vec3<T> {
    #[inline]
    pub fn new(x: T, y: T, z: T) -> Self {
        Vec3 { x, y, z }
    }

    #[inline]
    pub fn zero() -> Self {
        Self::splat(T::zero())
    }

    #[inline]
    pub fn splat(v: T) -> Self {
        Vec3 { x: v, y: v, z: v }
    }

    /// The constant vector (x, y, z).
    #[inline]
    pub fn cst(x: f64, y: f64, z: f64) -> Self {
        Vec3::new(T::cst(x), T::cst(y), T::cst(z))
    }

    #[inline]
    pub fn e1() -> Self {
        Self::cst(1.0, 0.0, 0.0)
    }

    #[inline]
    pub fn e3() -> Self {
        Self::cst(0.0, 0.0, 1.0)
    }

    #[inline]
    pub fn dot(self, o: Self) -> T {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    #[inline]
    pub fn cross(self, o: Self) -> Self {
        Vec3::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }

    /// The vector times a cell constant ([`Real::Coef`]).
    #[inline]
    pub fn scale_coef(self, k: T::Coef) -> Self {
        Vec3::new(self.x * k, self.y * k, self.z * k)
    }

    #[inline]
    pub fn scale(self, k: T) -> Self {
        Vec3::new(self.x * k, self.y * k, self.z * k)
    }

    #[inline]
    pub fn norm_squared(self) -> T {
        self.dot(self)
    }

    #[inline]
    pub fn norm(self) -> T {
        self.norm_squared().sqrt()
    }

    #[inline]
    pub fn to_array(self) -> [T; 3] {
        [self.x, self.y, self.z]
    }

    #[inline]
    pub fn from_slice(s: &[T]) -> Self {
        Vec3::new(s[0], s[1], s[2])
    }

    /// The values of the components.
    #[inline]
    pub fn re(self) -> Vec3<f64> {
        Vec3::new(self.x.re(), self.y.re(), self.z.re())
    }

    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }

    /// Exactly zero, derivatives included.
    pub fn is_zero(self) -> bool {
        self.x.is_zero() && self.y.is_zero() && self.z.is_zero()
    }
}

impl<T: Real> Add for Vec3<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Vec3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl<T: Real> Sub for Vec3<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Vec3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl<T: Real> Neg for Vec3<T> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Vec3::new(-self.x, -self.y, -self.z)
    }
}

impl<T: Real> Mul<f64> for Vec3<T> {
    type Output = Self;
    #[inline]
    fn mul(self, k: f64) -> Self {
        Vec3::new(self.x * k, self.y * k, self.z * k)
    }
}

/// A 3x3 matrix stored by columns: for a rotation [t1 t2 t3], the columns are
/// the rotated frame's axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mat3<T> {
    pub c: [Vec3<T>; 3],
}

impl<T: Real> Mat3<T> {
    #[inline]
    pub fn from_columns(c0: Vec3<T>, c1: Vec3<T>, c2: Vec3<T>) -> Self {
        Mat3 { c: [c0, c1, c2] }
    }

    #[inline]
    pub fn identity() -> Self {
        Mat3::from_columns(
            Vec3::cst(1.0, 0.0, 0.0),
            Vec3::cst(0.0, 1.0, 0.0),
            Vec3::cst(0.0, 0.0, 1.0),
        )
    }

    /// M v.
    #[inline]
    pub fn mul_vec(&self, v: Vec3<T>) -> Vec3<T> {
        self.c[0].scale(v.x) + self.c[1].scale(v.y) + self.c[2].scale(v.z)
    }

    /// M^T v: the components of v on the columns.
    #[inline]
    pub fn tr_mul_vec(&self, v: Vec3<T>) -> Vec3<T> {
        Vec3::new(self.c[0].dot(v), self.c[1].dot(v), self.c[2].dot(v))
    }

    /// M N.
    #[inline]
    pub fn mul_mat(&self, n: &Mat3<T>) -> Mat3<T> {
        Mat3::from_columns(
            self.mul_vec(n.c[0]),
            self.mul_vec(n.c[1]),
            self.mul_vec(n.c[2]),
        )
    }

    /// Row i as a vector.
    #[inline]
    pub fn row(&self, i: usize) -> Vec3<T> {
        let pick = |v: &Vec3<T>| v.to_array()[i];
        Vec3::new(pick(&self.c[0]), pick(&self.c[1]), pick(&self.c[2]))
    }

    pub fn re(&self) -> Mat3<f64> {
        Mat3::from_columns(self.c[0].re(), self.c[1].re(), self.c[2].re())
    }
}

/// A quaternion w + x i + y j + z k; a unit one is a rotation (the head's
/// orientation state, docs/model.md §3-D 1: no singularity).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quat<T> {
    pub w: T,
    pub x: T,
    pub y: T,
    pub z: T,
}

impl<T: Real> Quat<T> {
    #[inline]
    pub fn new(w: T, x: T, y: T, z: T) -> Self {
        Quat { w, x, y, z }
    }

    #[inline]
    pub fn from_slice(s: &[T]) -> Self {
        Quat::new(s[0], s[1], s[2], s[3])
    }

    #[inline]
    pub fn to_array(self) -> [T; 4] {
        [self.w, self.x, self.y, self.z]
    }

    /// The unit quaternion of the same rotation. The state's quaternion drifts
    /// from unit norm only by the integrator's error; every use normalises it,
    /// so the dynamics never depends on that drift.
    #[inline]
    pub fn normalised(self) -> Self {
        let n = (self.w * self.w + self.x * self.x + self.y * self.y + self.z * self.z)
            .sqrt()
            .recip();
        Quat::new(self.w * n, self.x * n, self.y * n, self.z * n)
    }

    /// Hamilton product self * o: the rotation o, then self.
    #[inline]
    pub fn compose(self, o: Self) -> Self {
        Quat::new(
            self.w * o.w - self.x * o.x - self.y * o.y - self.z * o.z,
            self.w * o.x + self.x * o.w + self.y * o.z - self.z * o.y,
            self.w * o.y - self.x * o.z + self.y * o.w + self.z * o.x,
            self.w * o.z + self.x * o.y - self.y * o.x + self.z * o.w,
        )
    }

    /// The rotation matrix of a unit quaternion.
    #[inline]
    pub fn to_matrix(self) -> Mat3<T> {
        let (w, x, y, z) = (self.w, self.x, self.y, self.z);
        let one = T::cst(1.0);
        let two = |a: T| a * 2.0;
        Mat3::from_columns(
            Vec3::new(
                one - two(y * y + z * z),
                two(x * y + w * z),
                two(x * z - w * y),
            ),
            Vec3::new(
                two(x * y - w * z),
                one - two(x * x + z * z),
                two(y * z + w * x),
            ),
            Vec3::new(
                two(x * z + w * y),
                two(y * z - w * x),
                one - two(x * x + y * y),
            ),
        )
    }

    /// dq/dt = (1/2) (0, w) * q for the world-frame angular velocity w.
    #[inline]
    pub fn rate(self, w: Vec3<T>) -> Self {
        let p = Quat::new(T::zero(), w.x, w.y, w.z).compose(self);
        Quat::new(p.w * 0.5, p.x * 0.5, p.y * 0.5, p.z * 0.5)
    }
}

impl Quat<f64> {
    /// Rotation by `angle` rad about the unit `axis`.
    pub fn from_axis_angle(axis: [f64; 3], angle: f64) -> Self {
        let (s, c) = libm::sincos(0.5 * angle);
        Quat::new(c, axis[0] * s, axis[1] * s, axis[2] * s)
    }
}

/// x^(4/5) and x^(-1/5) for x > 0, the powers of |v1| in the turbulent friction law
/// (docs/model.md §5), within 2 ulps of the exact x^(4/5) and within a few of
/// `libm::pow(x, 0.8)` at swimming speeds (far from 1, pow's 0.8, which is not quite
/// 4/5, shows). The inverse fifth
/// root by division-free Newton steps r <- r + r (1 - x r^5) / 5 from an estimate read
/// off x's bits (the exponent divided by -5, as cbrt's classic estimate divides it by
/// 3), then x^(4/5) = x r. Each step leaves about 3 times the square of the relative
/// error, so five take the estimate's (under 10 %) below 1e-16. Pure IEEE arithmetic
/// (the same bits on every platform) in about 45 operations and no division, against
/// pow's general algorithm; subnormal, infinite or NaN x go to `libm::pow`.
#[inline]
pub fn four_fifths_and_inverse_fifth_root(x: f64) -> (f64, f64) {
    if !(f64::MIN_POSITIVE..f64::INFINITY).contains(&x) {
        return (libm::pow(x, 0.8), libm::pow(x, -0.2));
    }
    /// The bits of 1.0 times 6/5: bits(r) = 6/5 bits(1) - bits(x)/5 maps 1 to 1.
    const ESTIMATE: u64 = (1023u64 << 52) / 5 * 6;
    let mut r = f64::from_bits(ESTIMATE - x.to_bits() / 5);
    for _ in 0..5 {
        let r2 = r * r;
        let r5 = r2 * r2 * r;
        r = r + r * (1.0 - x * r5) * 0.2;
    }
    (x * r, r)
}

/// Solves M x = b for a symmetric positive definite 6x6 M (only its lower
/// triangle is read) by Cholesky; None when M is not positive definite (a
/// non-finite state).
///
/// Hand-written rather than nalgebra's: nalgebra's decompositions need its
/// `RealField`, whose `f64` functions are the platform's maths library; this
/// needs only `sqrt`, exact everywhere, and works on any [`Real`].
#[allow(clippy::needless_range_loop)] // the index form is the textbook algorithm
#[inline]
pub fn solve_spd6<T: Real>(m: &[[T; 6]; 6], b: &[T; 6]) -> Option<[T; 6]> {
    let mut l = [[T::zero(); 6]; 6];
    for j in 0..6 {
        let mut d = m[j][j];
        for k in 0..j {
            d = d - l[j][k] * l[j][k];
        }
        if d.re().is_nan() || d.re() <= 0.0 {
            return None;
        }
        let djj = d.sqrt();
        l[j][j] = djj;
        for i in j + 1..6 {
            let mut s = m[i][j];
            for k in 0..j {
                s = s - l[i][k] * l[j][k];
            }
            l[i][j] = s / djj;
        }
    }
    let mut y = [T::zero(); 6];
    for i in 0..6 {
        let mut s = b[i];
        for k in 0..i {
            s = s - l[i][k] * y[k];
        }
        y[i] = s / l[i][i];
    }
    let mut x = [T::zero(); 6];
    for i in (0..6).rev() {
        let mut s = y[i];
        for k in i + 1..6 {
            s = s - l[k][i] * x[k];
        }
        x[i] = s / l[i][i];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place.
    fn ulps(a: f64, b: f64) -> u64 {
        a.to_bits().abs_diff(b.to_bits())
    }

    /// Within a few ulps of pow(x, 0.8) at the speeds of swimming, and as close as
    /// 0.8's own rounding (0.8 - 4/5 = 4.4e-17 moves pow(x, 0.8) by 4.4e-17 ln x
    /// relative) anywhere: the root solves r^5 x = 1, pow does not quite.
    #[test]
    fn four_fifths_power_is_pows_to_a_few_ulps() {
        let (mut worst, mut worst_root) = (0, 0);
        let mut x: f64 = 1e-4;
        while x < 1e4 {
            for m in 0..97 {
                let v = x * (1.0 + m as f64 / 97.0);
                let (p, r) = four_fifths_and_inverse_fifth_root(v);
                worst = worst.max(ulps(p, libm::pow(v, 0.8)));
                worst_root = worst_root.max(ulps(r, libm::pow(v, -0.2)));
            }
            x *= 1.37;
        }
        assert!(
            worst <= 6 && worst_root <= 4,
            "{worst} and {worst_root} ulps"
        );
        let mut x: f64 = 1e-300;
        while x < 1e300 {
            let (p, pow) = (four_fifths_and_inverse_fifth_root(x).0, libm::pow(x, 0.8));
            let allowed = 1e-15 + 4.5e-17 * x.ln().abs();
            assert!(
                (p / pow - 1.0).abs() < allowed,
                "{x:e}: {p:e} against {pow:e}"
            );
            x *= 1.37;
        }
        assert_eq!(four_fifths_and_inverse_fifth_root(1.0), (1.0, 1.0));
        assert_eq!(four_fifths_and_inverse_fifth_root(32.0), (16.0, 0.5));
        assert_eq!(
            four_fifths_and_inverse_fifth_root(1.0 / 1024.0),
            (1.0 / 256.0, 4.0)
        );
        let tiny = 1e-310;
        assert_eq!(
            four_fifths_and_inverse_fifth_root(tiny).0,
            libm::pow(tiny, 0.8)
        );
        let d = Dual64::new(0.7, 1.0).four_fifths_power();
        assert!((d.eps - 0.8 * libm::pow(0.7, -0.2)).abs() < 1e-15);
    }

    /// Exact fifth powers, at several scales: (k 2^-e)^5 -> (k 2^-e)^4 to 2 ulps, and
    /// the inverse root 1 / (k 2^-e) to 2 ulps; outside (0, inf), pow's answers.
    #[test]
    fn four_fifths_power_of_an_exact_fifth_power_is_its_fourth_power() {
        for e in [-40, -10, 0, 10, 40] {
            let scale = 2f64.powi(e);
            for k in 1..=1500u64 {
                let root = k as f64 * scale;
                let (p, r) = four_fifths_and_inverse_fifth_root((k.pow(5) as f64) * scale.powi(5));
                assert!(
                    ulps(p, (k.pow(4) as f64) * scale.powi(4)) <= 2,
                    "k = {k}, 2^{e}"
                );
                assert!(ulps(r, 1.0 / root) <= 2, "k = {k}, 2^{e}: {r:e}");
            }
        }
        for x in [0.0, -0.5, f64::INFINITY, f64::NAN] {
            let (p, r) = four_fifths_and_inverse_fifth_root(x);
            let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
            assert!(
                same(p, libm::pow(x, 0.8)) && same(r, libm::pow(x, -0.2)),
                "{x}"
            );
        }
    }

    #[test]
    fn quaternion_matrix_is_a_rotation_and_composes() {
        let a = Quat::from_axis_angle([0.0, 0.0, 1.0], 0.7);
        let b = Quat::from_axis_angle([0.6, 0.0, 0.8], -1.3);
        let (ma, mb, mab) = (a.to_matrix(), b.to_matrix(), a.compose(b).to_matrix());
        let prod = ma.mul_mat(&mb);
        for j in 0..3 {
            let d = prod.c[j] - mab.c[j];
            assert!(d.norm() < 1e-15, "{d:?}");
            for k in 0..3 {
                let expected = if j == k { 1.0 } else { 0.0 };
                assert!((mab.c[j].dot(mab.c[k]) - expected).abs() < 1e-15);
            }
        }
        // A rotation about e3 by 0.7 maps e1 to (cos, sin, 0).
        let c0 = ma.c[0];
        assert!((c0.x - 0.7f64.cos()).abs() < 1e-15 && (c0.y - 0.7f64.sin()).abs() < 1e-15);
    }

    #[test]
    fn spd_solve_recovers_a_known_solution() {
        let mut m = [[0.0; 6]; 6];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = 1.0 / (1.0 + (i as f64 - j as f64).abs()) + if i == j { 2.0 } else { 0.0 };
            }
        }
        let x_true = [1.0, -2.0, 0.5, 3.0, -0.25, 0.125];
        let b: [f64; 6] = std::array::from_fn(|i| (0..6).map(|j| m[i][j] * x_true[j]).sum());
        let x = solve_spd6(&m, &b).unwrap();
        for i in 0..6 {
            assert!((x[i] - x_true[i]).abs() < 1e-14, "{x:?}");
        }
        m[0][0] = -1.0;
        assert!(solve_spd6(&m, &b).is_none());
    }

    #[test]
    fn dual_functions_carry_the_chain_rule() {
        let x = Dual64::new(0.7, 1.0);
        let (s, c) = x.sin_cos();
        assert_eq!(s.re, libm::sin(0.7));
        assert!((s.eps - 0.7f64.cos()).abs() < 1e-15 && (c.eps + 0.7f64.sin()).abs() < 1e-15);
        assert!((Real::exp(x).eps - 0.7f64.exp()).abs() < 1e-15);
        assert!((Real::powf(x, 0.8).eps - 0.8 * 0.7f64.powf(-0.2)).abs() < 1e-15);
        assert!((Real::sqrt(x).eps - 0.5 / 0.7f64.sqrt()).abs() < 1e-15);
    }
}
