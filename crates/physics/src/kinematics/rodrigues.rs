//! The Rodrigues coefficients f0 = sin a / a, f1 = (1 - cos a) / a^2 and
//! f2 = (a - sin a) / a^3 of a rotation by a = |theta| and their slopes in
//! s = a^2: from their series near theta = 0, from the closed forms beyond.
use crate::math::Real;

/// Below this |theta|^2 the Rodrigues coefficients come from their series
/// (no cancellation, no transcendental function, smooth at theta = 0).
pub(super) const SERIES_LIMIT: f64 = 0.25;

/// Series coefficients (-1)^k / (2k + m)!, k = 0..=9, of f0 = sin a / a (m = 1),
/// f1 = (1 - cos a) / a^2 (m = 2) and f2 = (a - sin a) / a^3 (m = 3) in s = a^2;
/// the tenth term is below 1e-19 relative at s = 0.25.
const fn series_coefficients(m: u32) -> [f64; 10] {
    let mut c = [0.0f64; 10];
    let mut fact = 1.0f64;
    let mut n = 1;
    while n <= m {
        fact *= n as f64;
        n += 1;
    }
    let mut k = 0;
    while k < 10 {
        if k > 0 {
            fact *= ((2 * k + m as usize - 1) * (2 * k + m as usize)) as f64;
        }
        c[k] = if k % 2 == 0 { 1.0 / fact } else { -1.0 / fact };
        k += 1;
    }
    c
}

pub(super) const SERIES: [[f64; 10]; 3] = [
    series_coefficients(1),
    series_coefficients(2),
    series_coefficients(3),
];

/// Below this |theta|^2 five terms of each series suffice (the sixth is below
/// 1e-17 relative); the usual case, |K| h / 2 < 0.1.
pub(super) const SHORT_SERIES_LIMIT: f64 = 0.01;

/// The first `TERMS` terms of a series of [`SERIES`] and its derivative in s, by Horner.
#[inline(always)]
pub(super) fn series<T: Real, const TERMS: usize>(s: T, coeff: &[f64; 10]) -> (T, T) {
    let mut value = T::cst(coeff[TERMS - 1]);
    let mut slope = T::zero();
    for k in (0..TERMS - 1).rev() {
        slope = slope * s + value;
        value = value * s + coeff[k];
    }
    (value, slope)
}

/// (f0, f1, f2, f1', f2') from `TERMS` terms of their series.
#[inline(always)]
pub(super) fn series_coefficients_at<T: Real, const TERMS: usize>(s: T) -> [T; 5] {
    let (f0, _) = series::<T, TERMS>(s, &SERIES[0]);
    let (f1, f1p) = series::<T, TERMS>(s, &SERIES[1]);
    let (f2, f2p) = series::<T, TERMS>(s, &SERIES[2]);
    [f0, f1, f2, f1p, f2p]
}

/// (f0, f1) alone, the rotation's coefficients: the same values as
/// [`rodrigues_coefficients`] gives (the same operations), without f2 and the slopes.
#[inline]
pub(super) fn rotation_coefficients<T: Real>(s: T) -> (T, T) {
    if s.re() < SHORT_SERIES_LIMIT {
        return (
            series::<T, 5>(s, &SERIES[0]).0,
            series::<T, 5>(s, &SERIES[1]).0,
        );
    }
    if s.re() < SERIES_LIMIT {
        return (
            series::<T, 10>(s, &SERIES[0]).0,
            series::<T, 10>(s, &SERIES[1]).0,
        );
    }
    let a = s.sqrt();
    let (sin, cos) = a.sin_cos();
    (sin / a, (-cos + 1.0) / s)
}

/// (f0, f1, f2, f1', f2') of [`SERIES`], from the series or the closed forms.
#[inline(always)]
pub(super) fn rodrigues_coefficients<T: Real>(s: T) -> [T; 5] {
    if s.re() < SHORT_SERIES_LIMIT {
        return series_coefficients_at::<T, 5>(s);
    }
    if s.re() < SERIES_LIMIT {
        return series_coefficients_at::<T, 10>(s);
    }
    let a = s.sqrt();
    let (sin, cos) = a.sin_cos();
    let f0 = sin / a;
    let f1 = (-cos + 1.0) / s;
    let f2 = (-f0 + 1.0) / s;
    let f1p = (f0 * 0.5 - f1) / s;
    let f0p = (cos - f0) / (s * 2.0);
    let f2p = (-f0p - f2) / s;
    [f0, f1, f2, f1p, f2p]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rodrigues_series_and_closed_forms_agree_at_the_switch() {
        let below: [f64; 5] = rodrigues_coefficients(SERIES_LIMIT * (1.0 - 1e-12));
        let above: [f64; 5] = rodrigues_coefficients(SERIES_LIMIT);
        for (a, b) in below.iter().zip(&above) {
            assert!((a - b).abs() < 1e-12 * b.abs(), "{below:?} vs {above:?}");
        }
        let [f0, f1, f2, ..] = rodrigues_coefficients(0.0);
        assert_eq!([f0, f1, f2], [1.0, 0.5, 1.0 / 6.0]);
    }
}
