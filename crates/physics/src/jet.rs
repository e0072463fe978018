//! Second-order time jets (docs/model.md §3): a value with its exact first and
//! second time derivatives, so that the strain K, dK/dt and d2K/dt2 come from
//! one expression of each law, never from finite differences. Generic over the
//! scalar, so that a jet of dual numbers also carries a directional derivative.
use std::ops::{Add, Div, Mul, Neg, Sub};

use super::math::Real;

/// `v(t)`, `dv/dt`, `d2v/dt2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet<T = f64> {
    pub v: T,
    pub d: T,
    pub dd: T,
}

impl<T: Real> Default for Jet<T> {
    fn default() -> Self {
        Jet::zero()
    }
}

impl<T: Real> Jet<T> {
    #[inline]
    pub fn zero() -> Self {
        Jet::constant(T::zero())
    }

    #[inline]
    pub fn new(v: T, d: T, dd: T) -> Self {
        Jet { v, d, dd }
    }

    /// A quantity that does not change in time.
    #[inline]
    pub fn constant(v: T) -> Self {
        Jet {
            v,
            d: T::zero(),
            dd: T::zero(),
        }
    }

    /// (sin u, cos u) by the chain rule: (sin u)' = cos u u', (sin u)'' = cos u u'' - sin u u'^2.
    #[inline]
    pub fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        let d2 = self.d * self.d;
        let sin = Jet::new(s, c * self.d, c * self.dd - s * d2);
        let cos = Jet::new(c, -(s * self.d), -(s * self.dd) - c * d2);
        (sin, cos)
    }

    #[inline]
    pub fn exp(self) -> Self {
        let e = self.v.exp();
        Jet::new(e, e * self.d, e * (self.dd + self.d * self.d))
    }

    #[inline]
    pub fn recip(self) -> Self {
        let r = self.v.recip();
        let r2 = r * r;
        Jet::new(
            r,
            -(self.d * r2),
            (self.d * self.d * r * 2.0 - self.dd) * r2,
        )
    }

    /// Times a constant k of the scalar type: the product by Jet::constant(k)
    /// without the products by its zero rates.
    #[inline]
    pub fn times(self, k: T) -> Self {
        Jet::new(self.v * k, self.d * k, self.dd * k)
    }

    /// Does not change in time: both rates exactly zero.
    #[inline]
    pub fn is_constant(self) -> bool {
        self.d.is_zero() && self.dd.is_zero()
    }

    /// Exactly zero, rates included.
    #[inline]
    pub fn is_zero(self) -> bool {
        self.v.is_zero() && self.is_constant()
    }

    #[inline]
    pub fn scale(self, k: f64) -> Self {
        Jet::new(self.v * k, self.d * k, self.dd * k)
    }

    pub fn is_finite(self) -> bool {
        self.v.is_finite() && self.d.is_finite() && self.dd.is_finite()
    }
}

impl<T: Real> Add for Jet<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Jet::new(self.v + o.v, self.d + o.d, self.dd + o.dd)
    }
}

impl<T: Real> Sub for Jet<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Jet::new(self.v - o.v, self.d - o.d, self.dd - o.dd)
    }
}

impl<T: Real> Neg for Jet<T> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Jet::new(-self.v, -self.d, -self.dd)
    }
}

impl<T: Real> Mul for Jet<T> {
    type Output = Self;
    /// Leibniz: (uv)'' = u''v + 2u'v' + uv''.
    #[inline]
    fn mul(self, o: Self) -> Self {
        Jet::new(
            self.v * o.v,
            self.d * o.v + self.v * o.d,
            self.dd * o.v + self.d * o.d * 2.0 + self.v * o.dd,
        )
    }
}

impl<T: Real> Mul<f64> for Jet<T> {
    type Output = Self;
    #[inline]
    fn mul(self, k: f64) -> Self {
        self.scale(k)
    }
}

impl<T: Real> Add<f64> for Jet<T> {
    type Output = Self;
    #[inline]
    fn add(self, k: f64) -> Self {
        Jet::new(self.v + k, self.d, self.dd)
    }
}

impl<T: Real> Div for Jet<T> {
    type Output = Self;
    // u / v = u * (1/v): the reciprocal carries the quotient rule.
    #[allow(clippy::suspicious_arithmetic_impl)]
    #[inline]
    fn div(self, o: Self) -> Self {
        self * o.recip()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A jet of u(t) = t^2 + 0.3 t evaluated at t.
    fn poly(t: f64) -> Jet<f64> {
        Jet::new(t * t + 0.3 * t, 2.0 * t + 0.3, 2.0)
    }

    /// Central differences of the jet's value agree with its carried derivatives.
    fn check(f: impl Fn(Jet<f64>) -> Jet<f64>, t: f64) {
        let h = 1e-4;
        let (a, b, c) = (f(poly(t - h)).v, f(poly(t)), f(poly(t + h)).v);
        let d_fd = (c - a) / (2.0 * h);
        let dd_fd = (c - 2.0 * b.v + a) / (h * h);
        assert!(
            (b.d - d_fd).abs() < 1e-6 * (1.0 + d_fd.abs()),
            "d {} vs {}",
            b.d,
            d_fd
        );
        assert!(
            (b.dd - dd_fd).abs() < 1e-3 * (1.0 + dd_fd.abs()),
            "dd {} vs {}",
            b.dd,
            dd_fd
        );
    }

    #[test]
    fn jet_derivatives_match_finite_differences() {
        for &t in &[0.2, 0.7, 1.9] {
            check(|u| u.sin_cos().0, t);
            check(|u| u.sin_cos().1, t);
            check(|u| u.exp(), t);
            check(|u| u.recip(), t);
            check(|u| u * u.sin_cos().0 - u.exp() / (u + 2.0), t);
        }
    }
}
