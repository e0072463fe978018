//! Law 4 (docs/model.md §3): K3 is a cubic spline through eight control-point
//! curvatures plus K_turn, linear in them, so that its jets are exact too; K2 is
//! K_dive alone (no pitch wave).
use super::CurvatureLaw;
use crate::gait::{CONTROL_CURVATURE, DIVE, Filters, Strain, TURN, Wave};
use crate::jet::Jet;
use crate::math::Real;
use crate::params::GaitInputs;

/// Law 4's number of curvature control points, nose and tail tip included.
pub const CONTROL_POINTS: usize = 8;

/// The interpolation, the not-a-knot cubic spline through (X_i, c_i),
/// X_i = (i - 1) H, H = L / 7. Not-a-knot rather than natural: it reproduces every
/// cubic exactly (natural only lines), so a smooth curvature profile is matched to
/// fourth order up to the nose and the tail tip, where natural's end condition
/// d2K/dX2 = 0 would be an artificial constraint exactly where the tail makes thrust.
///
/// With the knot spacing as unit, the second derivatives at the knots times H^2
/// are m = G c, G = [`SPLINE_SECOND_DERIVATIVES`]; on the interval [X_j, X_j+1],
/// t = X / H - j, K = (1 - t) c_j + t c_j+1 + ((1-t)^3 - (1-t)) m_j / 6 + (t^3 - t) m_j+1 / 6.
/// The spline is linear in c, so the jets of K are the same combination of the jets
/// of c: exact value and time derivatives. A cell's weights are four numbers of its X.
#[derive(Clone, Copy, Debug)]
struct Spline<T: Real> {
    /// c_i, 1/m.
    values: [Jet<T>; CONTROL_POINTS],
    /// m_i = H^2 d2K/dX2 at the knots, 1/m.
    second: [Jet<T>; CONTROL_POINTS],
    /// 1 / H, 1/m.
    knots_per_length: f64,
}

/// G of [`Spline`]: m = G c for the not-a-knot spline on unit-spaced knots.
const SPLINE_SECOND_DERIVATIVES: [[f64; CONTROL_POINTS]; CONTROL_POINTS] =
    not_a_knot_second_derivatives();

/// Solves A m = B c for G = A^-1 B by Gauss-Jordan elimination with partial pivoting,
/// once, at compile time. Rows 1..6 are the continuity of dK/dX at the interior knots,
/// m_i-1 + 4 m_i + m_i+1 = 6 (c_i-1 - 2 c_i + c_i+1); rows 0 and 7 are not-a-knot,
/// d3K/dX3 continuous at the second and the second-last knots: m_0 - 2 m_1 + m_2 = 0
/// and m_5 - 2 m_6 + m_7 = 0.
const fn not_a_knot_second_derivatives() -> [[f64; CONTROL_POINTS]; CONTROL_POINTS] {
    const N: usize = CONTROL_POINTS;
    let mut a = [[0.0; N]; N];
    let mut b = [[0.0; N]; N];
    a[0][0] = 1.0;
    a[0][1] = -2.0;
    a[0][2] = 1.0;
    a[N - 1][N - 3] = 1.0;
    a[N - 1][N - 2] = -2.0;
    a[N - 1][N - 1] = 1.0;
    let mut i = 1;
    while i < N - 1 {
        a[i][i - 1] = 1.0;
        a[i][i] = 4.0;
        a[i][i + 1] = 1.0;
        b[i][i - 1] = 6.0;
        b[i][i] = -12.0;
        b[i][i + 1] = 6.0;
        i += 1;
    }
    let mut col = 0;
    while col < N {
        let mut pivot = col;
        let mut r = col + 1;
        while r < N {
            if f64::abs(a[r][col]) > f64::abs(a[pivot][col]) {
                pivot = r;
            }
            r += 1;
        }
        let (row_a, row_b) = (a[pivot], b[pivot]);
        a[pivot] = a[col];
        b[pivot] = b[col];
        a[col] = row_a;
        b[col] = row_b;
        let p = a[col][col];
        let mut j = 0;
        while j < N {
            a[col][j] /= p;
            b[col][j] /= p;
            j += 1;
        }
        let mut r = 0;
        while r < N {
            if r != col {
                let f = a[r][col];
                let mut j = 0;
                while j < N {
                    a[r][j] -= f * a[col][j];
                    b[r][j] -= f * b[col][j];
                    j += 1;
                }
            }
            r += 1;
        }
        col += 1;
    }
    b
}

impl<T: Real> Spline<T> {
    #[inline]
    fn new(values: [Jet<T>; CONTROL_POINTS], length: f64) -> Self {
        let second = std::array::from_fn(|i| {
            let g = &SPLINE_SECOND_DERIVATIVES[i];
            (1..CONTROL_POINTS).fold(values[0] * g[0], |acc, j| acc + values[j] * g[j])
        });
        Spline {
            values,
            second,
            knots_per_length: (CONTROL_POINTS - 1) as f64 / length,
        }
    }

    /// K(X), 1/m; outside [0, L] the end intervals' cubics go on.
    #[inline]
    fn at(&self, x: f64) -> Jet<T> {
        let (j, t) = self.interval(x);
        let r = 1.0 - t;
        self.values[j] * r
            + self.values[j + 1] * t
            + self.second[j] * ((r * r * r - r) / 6.0)
            + self.second[j + 1] * ((t * t * t - t) / 6.0)
    }

    /// The value part of [`Self::at`], by the same operations.
    #[inline]
    fn value_at(&self, x: f64) -> T {
        let (j, t) = self.interval(x);
        let r = 1.0 - t;
        self.values[j].v * r
            + self.values[j + 1].v * t
            + self.second[j].v * ((r * r * r - r) / 6.0)
            + self.second[j + 1].v * ((t * t * t - t) / 6.0)
    }

    /// The interval j of abscissa x and its local coordinate t in [0, 1].
    #[inline]
    fn interval(&self, x: f64) -> (usize, f64) {
        let u = x * self.knots_per_length;
        let j = (u.floor().max(0.0) as usize).min(CONTROL_POINTS - 2);
        (j, u - j as f64)
    }
}

/// The spline with the uniform curvatures.
#[derive(Clone, Copy, Debug)]
pub struct ControlPoints<T: Real> {
    spline: Spline<T>,
    turn: Jet<T>,
    dive: Jet<T>,
}

impl<T: Real> CurvatureLaw<T> for ControlPoints<T> {
    #[inline]
    fn new(filters: &Filters<'_, T>, _wave: &Wave<T>, length: f64) -> Self {
        let values = std::array::from_fn(|i| filters.jet(CONTROL_CURVATURE + i));
        ControlPoints {
            spline: Spline::new(values, length),
            turn: filters.jet(TURN),
            dive: filters.jet(DIVE),
        }
    }

    /// Evaluated directly at each abscissa (along the body too): a few jet
    /// multiply-adds, no drift.
    #[inline]
    fn strain(&self, _wave: &Wave<T>, x: f64) -> Strain<T> {
        Strain {
            k3: self.spline.at(x) + self.turn,
            k2: self.dive,
        }
    }

    #[inline]
    fn strain_values_along(
        &self,
        _wave: &Wave<T>,
        x0: f64,
        h: f64,
        cells: usize,
        mut each: impl FnMut(T, T),
    ) {
        for i in 0..cells {
            each(self.dive.v, self.spline.value_at(x0 + i as f64 * h) + self.turn.v);
        }
    }

    #[inline]
    fn yaw_summary(inputs: &GaitInputs) -> String {
        format!("K at the control points {:?} 1/m", inputs.curvature)
    }

    /// The pitch plane has the dive curvature alone.
    #[inline]
    fn pitch_summary(_inputs: &GaitInputs) -> Option<(&'static str, f64, &'static str)> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::*;
    use super::CONTROL_POINTS;
    use crate::gait::*;
    use crate::jet::Jet;

    /// Law 4 with the given control-point values and rates.
    fn control_points(
        values: [f64; CONTROL_POINTS],
        rates: [f64; CONTROL_POINTS],
        length: f64,
    ) -> GaitJets {
        let mut v = [0.0; N_FILTERS];
        let mut r = [0.0; N_FILTERS];
        v[WAVELENGTH] = 1.0;
        v[CONTROL_CURVATURE..].copy_from_slice(&values);
        r[CONTROL_CURVATURE..].copy_from_slice(&rates);
        GaitJets::new(GaitLaw::ControlPoints, length, &v, &r, &v, 0.1, 0.0)
    }

    #[test]
    fn the_not_a_knot_spline_reproduces_cubics_value_and_rate() {
        let length = 0.9;
        let knot = |i: usize| i as f64 * length / 7.0;
        let p = |x: f64| 1.5 - 4.0 * x + 7.0 * x * x - 9.0 * x * x * x;
        let q = |x: f64| -0.5 + 2.0 * x * x * x;
        let g = control_points(
            std::array::from_fn(|i| p(knot(i))),
            std::array::from_fn(|i| q(knot(i))),
            length,
        );
        for i in 0..=90 {
            let x = i as f64 * length / 90.0;
            let k = g.strain(x).k3;
            assert!((k.v - p(x)).abs() < 1e-12, "X = {x}: {} vs {}", k.v, p(x));
            assert!((k.d - q(x)).abs() < 1e-12, "X = {x}: {} vs {}", k.d, q(x));
            // On their targets, the filters decelerate the rates: d2c/dt2 = -2 c' / tau.
            assert!((k.dd + 20.0 * q(x)).abs() < 1e-11, "X = {x}: {}", k.dd);
            assert_eq!(g.strain(x).k2, Jet::zero());
        }
        // It interpolates: at the knots, exactly the given values (to round-off).
        let wiggly: [f64; CONTROL_POINTS] = std::array::from_fn(|i| ((i * i) % 5) as f64 - 2.0);
        let g = control_points(wiggly, [0.0; CONTROL_POINTS], length);
        for (i, &c) in wiggly.iter().enumerate() {
            assert!((g.strain(knot(i)).k3.v - c).abs() < 1e-13);
        }
        // A quartic is not reproduced: the test above could fail.
        let quartic = |x: f64| x.powi(4) * 10.0;
        let g = control_points(
            std::array::from_fn(|i| quartic(knot(i))),
            [0.0; CONTROL_POINTS],
            length,
        );
        assert!((g.strain(0.5 * knot(1)).k3.v - quartic(0.5 * knot(1))).abs() > 1e-6);
    }

    #[test]
    fn equal_control_points_are_a_uniform_curvature() {
        let g = control_points([0.8; CONTROL_POINTS], [-0.3; CONTROL_POINTS], 1.0);
        let mut along = vec![Strain::default(); 100];
        g.strain_along(0.005, 0.01, &mut along);
        for k in along {
            assert!((k.k3.v - 0.8).abs() < 1e-14 && (k.k3.d + 0.3).abs() < 1e-14);
        }
    }

    #[test]
    fn time_derivatives_match_finite_differences() {
        assert_time_derivatives_match_finite_differences(GaitLaw::ControlPoints);
    }
}
