//! Components known at compile time to be exactly zero or one, so that one source
//! serves the body in space and the body in its plane (`dynamics::in_plane`).
//!
//! A formula is written once over the scalar kinds of a [`Plane`]: `P::O`, the kind
//! of a component out of the plane, and `P::I`, the kind of t3's third component.
//! In [`Space`] both are the scalar itself and the formula is the general one; in
//! [`InPlane`] they are [`Zero`] and [`One`], zero-sized types whose products and
//! sums fold away at compile time (`Zero * x` is `Zero`, `x + Zero` is `x`, `One * x`
//! is `x`), leaving the in-plane arithmetic: the same operations on the in-plane
//! components in the same order, so the same bits, without a product by those
//! zeros and ones.
//!
//! [`Vector`] carries one kind per component: `Vector<T, T, P::O>` lies in the
//! plane (positions, velocities, forces, t1 and t2), `Vector<P::O, P::O, T>` is
//! normal to it (spins, couples, moments), and a component known to be zero in
//! every case (the first of d(e1)/dt in the section frame) is `Zero` in both.
use std::fmt::Debug;
use std::marker::PhantomData;
use std::ops::{Add, Mul, Neg, Sub};

use num_dual::Dual64;

use super::{Mat3, Real, Vec3};

/// Exactly zero, value and derivative, known at compile time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Zero;

/// Exactly one, known at compile time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct One;

impl<R> Mul<R> for Zero {
    type Output = Zero;
    #[inline]
    fn mul(self, _: R) -> Zero {
        Zero
    }
}

impl<R> Add<R> for Zero {
    type Output = R;
    #[inline]
    fn add(self, r: R) -> R {
        r
    }
}

impl<R: Neg<Output = R>> Sub<R> for Zero {
    type Output = R;
    #[inline]
    fn sub(self, r: R) -> R {
        -r
    }
}

impl Neg for Zero {
    type Output = Zero;
    #[inline]
    fn neg(self) -> Zero {
        Zero
    }
}

impl<R> Mul<R> for One {
    type Output = R;
    #[inline]
    fn mul(self, r: R) -> R {
        r
    }
}

impl Sub<Zero> for One {
    type Output = One;
    #[inline]
    fn sub(self, _: Zero) -> One {
        One
    }
}

/// A real scalar's operations with [`Zero`] and [`One`] on the right.
macro_rules! known_on_the_right {
    ($($t:ty),*) => {$(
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
    )*};
}
known_on_the_right!(f64, Dual64);

/// A first-order infinitesimal e·ε alone, with no value: the kind of a component out
/// of the plane in [`NearPlane`], where the body lies in its plane and only the
/// tangent moves it out. A product of two is of second order, exactly zero to first
/// order: it is kept as -0.0, which the sums it enters fold away (x + -0.0 is x).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Eps(pub f64);

/// The second-order product of two [`Eps`].
const SECOND_ORDER: Eps = Eps(-0.0);

impl Add for Eps {
    type Output = Eps;
    #[inline]
    fn add(self, o: Eps) -> Eps {
        Eps(self.0 + o.0)
    }
}

impl Sub for Eps {
    type Output = Eps;
    #[inline]
    fn sub(self, o: Eps) -> Eps {
        Eps(self.0 - o.0)
    }
}

impl Mul for Eps {
    type Output = Eps;
    #[inline]
    fn mul(self, _: Eps) -> Eps {
        SECOND_ORDER
    }
}

impl Neg for Eps {
    type Output = Eps;
    #[inline]
    fn neg(self) -> Eps {
        Eps(-self.0)
    }
}

impl Add<Zero> for Eps {
    type Output = Eps;
    #[inline]
    fn add(self, _: Zero) -> Eps {
        self
    }
}

impl Sub<Zero> for Eps {
    type Output = Eps;
    #[inline]
    fn sub(self, _: Zero) -> Eps {
        self
    }
}

impl Mul<Zero> for Eps {
    type Output = Zero;
    #[inline]
    fn mul(self, _: Zero) -> Zero {
        Zero
    }
}

impl Mul<One> for Eps {
    type Output = Eps;
    #[inline]
    fn mul(self, _: One) -> Eps {
        self
    }
}

/// t3's third component is 1 to first order when t3 leaves the plane by an [`Eps`].
impl Add<One> for Eps {
    type Output = One;
    #[inline]
    fn add(self, _: One) -> One {
        One
    }
}

impl Sub<Eps> for One {
    type Output = One;
    #[inline]
    fn sub(self, _: Eps) -> One {
        One
    }
}

/// A real scalar times e·ε: its value times e, and e·ε added to it.
impl<T: Real> Mul<T> for Eps {
    type Output = Eps;
    #[inline]
    fn mul(self, t: T) -> Eps {
        Eps(self.0 * t.re())
    }
}

impl<T: Real> Add<T> for Eps {
    type Output = T;
    #[inline]
    fn add(self, t: T) -> T {
        T::infinitesimal(self.0) + t
    }
}

impl<T: Real> Sub<T> for Eps {
    type Output = T;
    #[inline]
    fn sub(self, t: T) -> T {
        T::infinitesimal(self.0) - t
    }
}

impl Mul<Eps> for Dual64 {
    type Output = Eps;
    #[inline]
    fn mul(self, e: Eps) -> Eps {
        Eps(self.re * e.0)
    }
}

impl Add<Eps> for Dual64 {
    type Output = Dual64;
    #[inline]
    fn add(self, e: Eps) -> Dual64 {
        Dual64::new(self.re, self.eps + e.0)
    }
}

impl Sub<Eps> for Dual64 {
    type Output = Dual64;
    #[inline]
    fn sub(self, e: Eps) -> Dual64 {
        Dual64::new(self.re, self.eps - e.0)
    }
}

/// f64 has no first-order part: a near-plane evaluation is never chosen over it
/// ([`Real::HAS_FIRST_ORDER`]); these make its kinds complete. A constant (the kind
/// C of [`NearPlane`]) plus a product of two [`Eps`], which is of second order, is
/// the constant.
impl Mul<Eps> for f64 {
    type Output = Eps;
    #[inline]
    fn mul(self, e: Eps) -> Eps {
        Eps(self * e.0)
    }
}

impl Add<Eps> for f64 {
    type Output = f64;
    #[inline]
    fn add(self, _: Eps) -> f64 {
        self
    }
}

impl Sub<Eps> for f64 {
    type Output = f64;
    #[inline]
    fn sub(self, _: Eps) -> f64 {
        self
    }
}

/// A component's kind over the scalar T: T itself, [`Zero`], [`One`] or [`Eps`].
pub trait Kind<T>: Copy + Debug {
    /// A stored component known to be of this kind (a known one is dropped).
    fn load(t: T) -> Self;
    /// The component to store: T's zero or one for a known one.
    fn stored(self) -> T;
}

impl<T: Real> Kind<T> for T {
    #[inline]
    fn load(t: T) -> T {
        t
    }
    #[inline]
    fn stored(self) -> T {
        self
    }
}

impl<T: Real> Kind<T> for Zero {
    #[inline]
    fn load(_: T) -> Zero {
        Zero
    }
    #[inline]
    fn stored(self) -> T {
        T::zero()
    }
}

impl<T: Real> Kind<T> for One {
    #[inline]
    fn load(_: T) -> One {
        One
    }
    #[inline]
    fn stored(self) -> T {
        T::cst(1.0)
    }
}

impl<T: Real> Kind<T> for Eps {
    /// The first-order part of a component whose value is zero.
    #[inline]
    fn load(t: T) -> Eps {
        debug_assert!(t.re() == 0.0, "a near-plane component has no value");
        Eps(t.first_order())
    }
    #[inline]
    fn stored(self) -> T {
        T::infinitesimal(self.0)
    }
}

/// The kind of a component out of the plane: the scalar T in space, [`Zero`] in
/// the plane, [`Eps`] near it.
pub trait Off<T: Real>:
    Kind<T>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
    + Mul<T, Output = Self>
    + Mul<T::Coef, Output = Self>
    + Add<T, Output = T>
    + Sub<T, Output = T>
    + Add<Zero, Output = Self>
    + Sub<Zero, Output = Self>
    + Mul<Zero, Output = Zero>
    + Mul<One, Output = Self>
{
}

impl<T: Real> Off<T> for T {}

impl<T: Real> Off<T> for Zero {}

impl<T: Real> Off<T> for Eps {}

/// The kind of t3's third component: the scalar T in space, [`One`] in the plane.
pub trait Unit<T>:
    Kind<T> + Mul<T, Output = T> + Mul<Zero, Output = Zero> + Mul<Self, Output = Self>
{
}

impl<T: Real> Unit<T> for T {}

impl<T: Real> Unit<T> for One {}

/// Where a body lies: [`Space`] or [`InPlane`], the kinds of its components.
pub trait Plane<T: Real>: Copy + 'static {
    /// A component out of the plane.
    type O: Off<T>
        + Mul<Self::I, Output = Self::O>
        + Add<Self::I, Output = Self::I>
        + Add<Self::C, Output = Self::C>
        + Mul<Self::C, Output = Self::O>;
    /// t3's third component.
    type I: Unit<T>
        + Mul<Self::O, Output = Self::O>
        + Sub<Self::O, Output = Self::I>
        + Mul<T::Coef, Output = Self::C>;
    /// A sum of constants and of t3's third component: a scalar in space, a cell
    /// constant in the plane (the mass tensor's mu + m_a3 and the inertia's j3 along
    /// e3).
    type C: Copy
        + Debug
        + Mul<f64, Output = Self::C>
        + Add<Output = Self::C>
        + Add<Self::O, Output = Self::C>
        + Mul<Self::I, Output = Self::C>
        + Mul<Self::O, Output = Self::O>;
    /// The out-of-plane rows of the Newton-Euler system are decoupled from the
    /// in-plane ones (their couplings are known zeros) and have a zero right-hand
    /// side: their accelerations are zero whatever that block is.
    const DECOUPLED: bool;

    /// The cell constant x of kind C.
    fn constant(x: T::Coef) -> Self::C;
    /// A value of kind C as a scalar.
    fn real(c: Self::C) -> T;
    /// A vector out of the plane and zero for a body that stays in it (the net
    /// weight's loads): computed in space only.
    fn off(f: impl FnOnce() -> Vec3<T>) -> Vector<Self::O, Self::O, Self::O>;
}

/// Which kinds a body's kinematics and loads take, as decided at run time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Forms {
    /// [`InPlane`].
    InPlane,
    /// [`NearPlane`].
    NearPlane,
    /// [`Space`].
    Space,
}

/// The general forms: every component is a scalar.
#[derive(Clone, Copy, Debug)]
pub struct Space;

/// A body in its (e1, e2) plane: the components out of it are [`Zero`], t3 = e3.
#[derive(Clone, Copy, Debug)]
pub struct InPlane;

impl<T: Real> Plane<T> for Space {
    type O = T;
    type I = T;
    type C = T;
    const DECOUPLED: bool = false;

    #[inline]
    fn constant(x: T::Coef) -> T {
        T::from_coef(x)
    }
    #[inline]
    fn real(c: T) -> T {
        c
    }
    #[inline]
    fn off(f: impl FnOnce() -> Vec3<T>) -> Vector<T, T, T> {
        let v = f();
        Vector::new(v.x, v.y, v.z)
    }
}

/// A body in its (e1, e2) plane whose tangent leaves it: the value of every
/// component out of the plane is zero, its first-order part is not ([`Eps`]); t3's
/// third component is 1 to first order. The tangent of a seed that moves the body
/// out of its plane at a state in it (a dense seed on a planar gait) takes the
/// in-plane arithmetic for the values and one product per first-order term out of
/// the plane, instead of dual numbers everywhere. Its out-of-plane rows of the
/// Newton-Euler system are not decoupled: their first-order accelerations are the
/// tangent out of the plane.
#[derive(Clone, Copy, Debug)]
pub struct NearPlane;

impl<T: Real> Plane<T> for NearPlane {
    type O = Eps;
    type I = One;
    type C = T::Coef;
    const DECOUPLED: bool = false;

    #[inline]
    fn constant(x: T::Coef) -> T::Coef {
        x
    }
    #[inline]
    fn real(c: T::Coef) -> T {
        T::from_coef(c)
    }
    #[inline]
    fn off(f: impl FnOnce() -> Vec3<T>) -> Vector<Eps, Eps, Eps> {
        let v = f();
        Vector::new(Eps::load(v.x), Eps::load(v.y), Eps::load(v.z))
    }
}

impl<T: Real> Plane<T> for InPlane {
    type O = Zero;
    type I = One;
    type C = T::Coef;
    const DECOUPLED: bool = true;

    #[inline]
    fn constant(x: T::Coef) -> T::Coef {
        x
    }
    #[inline]
    fn real(c: T::Coef) -> T {
        T::from_coef(c)
    }
    #[inline]
    fn off(_: impl FnOnce() -> Vec3<T>) -> Vector<Zero, Zero, Zero> {
        Vector::new(Zero, Zero, Zero)
    }
}

/// The operations of a scalar T with the kinds of a plane, as one bound.
pub trait Scalar<O, I>:
    Real + Mul<O, Output = O> + Add<O, Output = Self> + Sub<O, Output = Self> + Mul<I, Output = Self>
{
}

impl<T, O, I> Scalar<O, I> for T where
    T: Real + Mul<O, Output = O> + Add<O, Output = T> + Sub<O, Output = T> + Mul<I, Output = T>
{
}

/// [`Scalar`] with the plane's constants.
pub trait Scalar3<O, I, C>: Scalar<O, I> + Add<C, Output = Self> + Mul<C, Output = Self> {}

impl<T, O, I, C> Scalar3<O, I, C> for T where
    T: Scalar<O, I> + Add<C, Output = T> + Mul<C, Output = T>
{
}

/// The constant kind of plane P over T.
pub type C<T, P> = <P as Plane<T>>::C;
/// The out-of-plane kind of plane P over T.
pub type O<T, P> = <P as Plane<T>>::O;
/// The kind of t3's third component in plane P over T.
pub type I<T, P> = <P as Plane<T>>::I;
/// A vector in the plane: (x, y) and an out-of-plane z.
pub type Flat<T, P> = Vector<T, T, O<T, P>>;
/// A vector normal to the plane: an out-of-plane (x, y) and z.
pub type Normal<T, P> = Vector<O<T, P>, O<T, P>, T>;

/// A 3-vector with a kind per component.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vector<X, Y, Z> {
    pub x: X,
    pub y: Y,
    pub z: Z,
}

impl<X, Y, Z> Vector<X, Y, Z> {
    #[inline]
    pub fn new(x: X, y: Y, z: Z) -> Self {
        Vector { x, y, z }
    }
}

/// Between a stored [`Vec3`] and a [`Vector`] of known kinds.
pub trait Stores<T> {
    /// The vector stored as `v`, its known components dropped.
    fn load(v: Vec3<T>) -> Self;
    /// The vector to store, its known components as T's zeros and ones.
    fn store(self) -> Vec3<T>;
}

impl<T: Real, X: Kind<T>, Y: Kind<T>, Z: Kind<T>> Stores<T> for Vector<X, Y, Z> {
    #[inline]
    fn load(v: Vec3<T>) -> Self {
        Vector::new(X::load(v.x), Y::load(v.y), Z::load(v.z))
    }
    #[inline]
    fn store(self) -> Vec3<T> {
        Vec3::new(self.x.stored(), self.y.stored(), self.z.stored())
    }
}

impl<X, Y, Z, A, B, C> Add<Vector<A, B, C>> for Vector<X, Y, Z>
where
    X: Add<A>,
    Y: Add<B>,
    Z: Add<C>,
{
    type Output = Vector<X::Output, Y::Output, Z::Output>;
    #[inline]
    fn add(self, o: Vector<A, B, C>) -> Self::Output {
        Vector::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl<X, Y, Z, A, B, C> Sub<Vector<A, B, C>> for Vector<X, Y, Z>
where
    X: Sub<A>,
    Y: Sub<B>,
    Z: Sub<C>,
{
    type Output = Vector<X::Output, Y::Output, Z::Output>;
    #[inline]
    fn sub(self, o: Vector<A, B, C>) -> Self::Output {
        Vector::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl<X: Neg, Y: Neg, Z: Neg> Neg for Vector<X, Y, Z> {
    type Output = Vector<X::Output, Y::Output, Z::Output>;
    #[inline]
    fn neg(self) -> Self::Output {
        Vector::new(-self.x, -self.y, -self.z)
    }
}

/// Each component times the scalar k.
impl<X, Y, Z, K: Copy> Mul<K> for Vector<X, Y, Z>
where
    X: Mul<K>,
    Y: Mul<K>,
    Z: Mul<K>,
{
    type Output = Vector<X::Output, Y::Output, Z::Output>;
    #[inline]
    fn mul(self, k: K) -> Self::Output {
        Vector::new(self.x * k, self.y * k, self.z * k)
    }
}

/// A section frame [t1 t2 t3] in the head frame: t1 and t2 in the plane, t3
/// normal to it (e3 in the plane).
#[derive(Clone, Copy, Debug)]
pub struct Frame<T: Real, P: Plane<T>> {
    pub t1: Flat<T, P>,
    pub t2: Flat<T, P>,
    pub t3: Vector<O<T, P>, O<T, P>, I<T, P>>,
}

impl<T: Real, P: Plane<T>> Frame<T, P> {
    /// The frame stored as `m`.
    #[inline]
    pub fn read(m: &Mat3<T>) -> Self {
        let [t1, t2, t3] = m.c;
        Frame {
            t1: Stores::load(t1),
            t2: Stores::load(t2),
            t3: Stores::load(t3),
        }
    }

    #[inline]
    pub fn identity() -> Self {
        Frame::read(&Mat3::identity())
    }

    #[inline]
    pub fn store(self) -> Mat3<T> {
        Mat3::from_columns(self.t1.store(), self.t2.store(), self.t3.store())
    }
}

/// t3's kinds.
pub type Axis<T, P> = Vector<O<T, P>, O<T, P>, I<T, P>>;
type Scaled<V, A> = <V as Mul<A>>::Output;
type Summed<A, B> = <A as Add<B>>::Output;
type Dotted<V, W> = <V as Dot<W>>::Output;

/// The dot product as a trait, to name its kind.
pub trait Dot<W> {
    type Output;
    fn dot_with(self, w: W) -> Self::Output;
}

impl<X, Y, Z, A, B, C> Dot<Vector<A, B, C>> for Vector<X, Y, Z>
where
    X: Mul<A>,
    Y: Mul<B>,
    Z: Mul<C>,
    X::Output: Add<Y::Output>,
    Summed<X::Output, Y::Output>: Add<Z::Output>,
{
    type Output = Summed<Summed<X::Output, Y::Output>, Z::Output>;
    #[inline]
    fn dot_with(self, o: Vector<A, B, C>) -> Self::Output {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
}

impl<T: Scalar<O<T, P>, I<T, P>>, P: Plane<T>> Frame<T, P> {
    /// M v = t1 v_x + t2 v_y + t3 v_z.
    #[inline]
    #[allow(clippy::type_complexity)]
    pub fn mul_vec<A: Copy, B: Copy, C: Copy>(
        &self,
        v: Vector<A, B, C>,
    ) -> Summed<Summed<Scaled<Flat<T, P>, A>, Scaled<Flat<T, P>, B>>, Scaled<Axis<T, P>, C>>
    where
        Flat<T, P>: Mul<A> + Mul<B>,
        Axis<T, P>: Mul<C>,
        Scaled<Flat<T, P>, A>: Add<Scaled<Flat<T, P>, B>>,
        Summed<Scaled<Flat<T, P>, A>, Scaled<Flat<T, P>, B>>: Add<Scaled<Axis<T, P>, C>>,
    {
        self.t1 * v.x + self.t2 * v.y + self.t3 * v.z
    }

    /// M^T v: the components of v on the columns.
    #[inline]
    #[allow(clippy::type_complexity)]
    pub fn tr_mul_vec<V: Copy>(
        &self,
        v: V,
    ) -> Vector<Dotted<Flat<T, P>, V>, Dotted<Flat<T, P>, V>, Dotted<Axis<T, P>, V>>
    where
        Flat<T, P>: Dot<V>,
        Axis<T, P>: Dot<V>,
    {
        Vector::new(
            self.t1.dot_with(v),
            self.t2.dot_with(v),
            self.t3.dot_with(v),
        )
    }

    /// M N, column by column.
    #[inline]
    pub fn mul_frame(&self, n: &Self) -> Self {
        Frame {
            t1: self.mul_vec(n.t1),
            t2: self.mul_vec(n.t2),
            t3: self.mul_vec(n.t3),
        }
    }
}

/// A stored section frame, its columns read where they are used: a frame of dual
/// numbers (18 f64) does not fit in the registers, and reading it whole before the
/// arithmetic that uses it spills it (measured: a few per cent of a dual
/// evaluation in `dynamics::complete_loads`).
#[derive(Clone, Copy)]
pub struct FrameRef<'a, T: Real, P: Plane<T>> {
    m: &'a Mat3<T>,
    plane: PhantomData<P>,
}

impl<'a, T: Real, P: Plane<T>> FrameRef<'a, T, P> {
    #[inline]
    pub fn new(m: &'a Mat3<T>) -> Self {
        FrameRef {
            m,
            plane: PhantomData,
        }
    }

    #[inline]
    pub fn t1(&self) -> Flat<T, P> {
        Stores::load(self.m.c[0])
    }

    #[inline]
    pub fn t2(&self) -> Flat<T, P> {
        Stores::load(self.m.c[1])
    }

    #[inline]
    pub fn t3(&self) -> Axis<T, P> {
        Stores::load(self.m.c[2])
    }
}

impl<T: Scalar<O<T, P>, I<T, P>>, P: Plane<T>> FrameRef<'_, T, P> {
    /// M v = t1 v_x + t2 v_y + t3 v_z.
    #[inline]
    #[allow(clippy::type_complexity)]
    pub fn mul_vec<A: Copy, B: Copy, C: Copy>(
        &self,
        v: Vector<A, B, C>,
    ) -> Summed<Summed<Scaled<Flat<T, P>, A>, Scaled<Flat<T, P>, B>>, Scaled<Axis<T, P>, C>>
    where
        Flat<T, P>: Mul<A> + Mul<B>,
        Axis<T, P>: Mul<C>,
        Scaled<Flat<T, P>, A>: Add<Scaled<Flat<T, P>, B>>,
        Summed<Scaled<Flat<T, P>, A>, Scaled<Flat<T, P>, B>>: Add<Scaled<Axis<T, P>, C>>,
    {
        self.t1() * v.x + self.t2() * v.y + self.t3() * v.z
    }

    /// M^T v: the components of v on the columns.
    #[inline]
    #[allow(clippy::type_complexity)]
    pub fn tr_mul_vec<V: Copy>(
        &self,
        v: V,
    ) -> Vector<Dotted<Flat<T, P>, V>, Dotted<Flat<T, P>, V>, Dotted<Axis<T, P>, V>>
    where
        Flat<T, P>: Dot<V>,
        Axis<T, P>: Dot<V>,
    {
        Vector::new(
            self.t1().dot_with(v),
            self.t2().dot_with(v),
            self.t3().dot_with(v),
        )
    }
}

type Product<A, B> = <A as Mul<B>>::Output;
type Difference<A, B> = <A as Sub<B>>::Output;

/// The cross product as a trait, to name its kinds.
pub trait Cross<W> {
    type Output;
    fn cross(self, w: W) -> Self::Output;
}

impl<X, Y, Z, A, B, C> Cross<Vector<A, B, C>> for Vector<X, Y, Z>
where
    X: Copy + Mul<B> + Mul<C>,
    Y: Copy + Mul<C> + Mul<A>,
    Z: Copy + Mul<A> + Mul<B>,
    A: Copy,
    B: Copy,
    C: Copy,
    Product<Y, C>: Sub<Product<Z, B>>,
    Product<Z, A>: Sub<Product<X, C>>,
    Product<X, B>: Sub<Product<Y, A>>,
{
    type Output = Vector<
        Difference<Product<Y, C>, Product<Z, B>>,
        Difference<Product<Z, A>, Product<X, C>>,
        Difference<Product<X, B>, Product<Y, A>>,
    >;
    #[inline]
    fn cross(self, o: Vector<A, B, C>) -> Self::Output {
        Vector::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rotation by `a` rad about e3.
    fn turn(a: f64) -> Mat3<f64> {
        let (s, c) = libm::sincos(a);
        Mat3::from_columns(Vec3::new(c, s, 0.0), Vec3::new(-s, c, 0.0), Vec3::e3())
    }

    #[test]
    fn the_plane_kinds_give_the_general_products_without_the_zeros() {
        let (a, b) = (turn(0.3), turn(-1.1));
        let product = |m: &Mat3<f64>, n: &Mat3<f64>| {
            (
                Frame::<f64, InPlane>::read(m)
                    .mul_frame(&Frame::read(n))
                    .store(),
                Frame::<f64, Space>::read(m)
                    .mul_frame(&Frame::read(n))
                    .store(),
            )
        };
        let (plane, space) = product(&a, &b);
        // == on f64: equal values, whatever the sign of an exact zero.
        assert_eq!(plane, space);
        assert_eq!(space, a.mul_mat(&b));
        assert!(plane.c[0].y < -0.7, "a turn by -0.8 rad: {plane:?}");
        let (w, u) = (Vec3::new(0.0, 0.0, 0.7), Vec3::new(0.2, -0.5, 0.0));
        let turned = Normal::<f64, InPlane>::load(w).cross(Flat::<f64, InPlane>::load(u));
        assert_eq!(turned.store(), w.cross(u));
        assert_eq!(turned.store(), Vec3::new(0.7 * 0.5, 0.7 * 0.2, 0.0));
        // The known components take no room.
        assert_eq!(std::mem::size_of::<Flat<f64, InPlane>>(), 16);
        assert_eq!(std::mem::size_of::<Normal<f64, InPlane>>(), 8);
    }
}
