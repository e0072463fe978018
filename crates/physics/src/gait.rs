//! The imposed strain (spec section 3, spec-3d section 3): input filters, phase,
//! and the curvature laws in both bending planes plus the uniform turn and dive
//! curvatures, each written once over [`Jet`] so that K, dK/dt and d2K/dt2 are
//! exact.
//!
//! Laws 1 and 2 share an exponential envelope; law 3 (issue 12) replaces it with a
//! normalised quadratic polynomial; law 4 takes K3 from a cubic spline through eight
//! control-point curvatures, linear in them, so that its jets are exact too.
use std::f64::consts::TAU;

use super::jet::Jet;
use super::math::Real;
use super::params::{CONTROL_POINTS, GaitLaw};

// The filtered inputs, in the order of `GaitInputs::to_array`, and the filters
// that start at 0 so that the body starts straight: declared in `crate::layout`.
use super::layout::START_AT_ZERO;
pub use super::layout::{
    ALPHA, AMPLITUDE, CONTROL_CURVATURE, CURRENT, CURVATURE_AMPLITUDE, DIVE, ENVELOPE, FREQUENCY,
    N_FILTERS, PITCH_AMPLITUDE, PITCH_CURVATURE_AMPLITUDE, PITCH_PHASE, TURN, WAVELENGTH,
};

/// The critically damped filter of spec section 3: p'' = w^2 (p_in - p) - 2 w p', w = 1/tau.
#[inline]
pub fn filter_acceleration<T: Real>(target: T, value: T, rate: T, time_constant: f64) -> T {
    let w = 1.0 / time_constant;
    (target - value) * (w * w) - rate * (2.0 * w)
}

/// Starting values of the filters.
pub fn initial_filter_values(inputs: &[f64; N_FILTERS]) -> [f64; N_FILTERS] {
    let mut v = *inputs;
    for i in START_AT_ZERO {
        v[i] = 0.0;
    }
    v
}

/// The strain of one section: K3 (bending in the (t1, t2) plane, the 2-D
/// curvature) and K2 (bending in the (t1, t3) plane); K1, torsion, is 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Strain<T: Real = f64> {
    pub k2: Jet<T>,
    pub k3: Jet<T>,
}

impl<T: Real> Default for Strain<T> {
    fn default() -> Self {
        Strain {
            k2: Jet::zero(),
            k3: Jet::zero(),
        }
    }
}

/// One bending plane's wave under laws 1 and 2: amplitude times the law's shape factor.
#[derive(Clone, Copy, Debug)]
struct PlaneWave<T: Real> {
    /// Coefficients of sin and cos of the wave's angle, amplitude included.
    sin: Jet<T>,
    cos: Jet<T>,
    uniform: Jet<T>,
}

impl<T: Real> PlaneWave<T> {
    #[inline]
    fn at(&self, envelope: Jet<T>, s: Jet<T>, c: Jet<T>) -> Jet<T> {
        envelope * (self.sin * s + self.cos * c) + self.uniform
    }

    /// No wave, only the uniform curvature: [`Self::at`] is `uniform` (the same
    /// values, up to the sign of an exact zero).
    fn is_uniform(&self) -> bool {
        self.sin.is_zero() && self.cos.is_zero()
    }

    /// The value part of [`Self::at`], by the same operations.
    #[inline]
    fn value_at(&self, envelope: T, s: T, c: T) -> T {
        envelope * (self.sin.v * s + self.cos.v * c) + self.uniform.v
    }
}

/// One bending plane's wave under law 3: the coefficients of sin and cos of the
/// wave's angle are quadratics in s = X/L (constant term first), amplitude and
/// normalisation included.
#[derive(Clone, Copy, Debug)]
struct PolynomialWave<T: Real> {
    sin: [Jet<T>; 3],
    cos: [Jet<T>; 3],
    uniform: Jet<T>,
}

/// a0 + a1 s + a2 s^2, by Horner's rule.
#[inline]
fn quadratic<T: Real>(a: &[Jet<T>; 3], s: f64) -> Jet<T> {
    (a[2] * s + a[1]) * s + a[0]
}

impl<T: Real> PolynomialWave<T> {
    #[inline]
    fn at(&self, s_rel: f64, s: Jet<T>, c: Jet<T>) -> Jet<T> {
        quadratic(&self.sin, s_rel) * s + quadratic(&self.cos, s_rel) * c + self.uniform
    }

    /// The value part of [`Self::at`], by the same operations.
    #[inline]
    fn value_at(&self, s_rel: f64, s: T, c: T) -> T {
        let quadratic = |a: &[Jet<T>; 3]| (a[2].v * s_rel + a[1].v) * s_rel + a[0].v;
        quadratic(&self.sin) * s + quadratic(&self.cos) * c + self.uniform.v
    }

    /// The wave lagging by phi_p: with sin(a - p) = s cos p - c sin p and
    /// cos(a - p) = c cos p + s sin p, its coefficients on the unlagged (s, c).
    fn lagged(self, sin_lag: Jet<T>, cos_lag: Jet<T>) -> Self {
        let (ps, pc) = (self.sin, self.cos);
        PolynomialWave {
            sin: std::array::from_fn(|k| ps[k] * cos_lag + pc[k] * sin_lag),
            cos: std::array::from_fn(|k| pc[k] * cos_lag - ps[k] * sin_lag),
            uniform: self.uniform,
        }
    }
}

/// Law 3's sin and cos coefficients of K = d2y/dX2 for y = a E(X/L) sin(kX - phi),
/// E(s) = p(s) / p(1), p = e0 + e1 s + e2 s^2, `envelope` = (e0, e1, e2) / p(1):
/// with p' = dp/ds, y'' = (a / p(1)) [(p''/L^2 - k^2 p) sin + 2 k (p'/L) cos].
fn polynomial_law<T: Real>(
    a: Jet<T>,
    envelope: &[Jet<T>; 3],
    wavenumber: Jet<T>,
    per_length: f64,
    uniform: Jet<T>,
) -> PolynomialWave<T> {
    let [e0, e1, e2] = envelope.map(|e| a * e);
    let k2 = wavenumber * wavenumber;
    let two_k_per_length = wavenumber.scale(2.0 * per_length);
    PolynomialWave {
        sin: [
            e2.scale(2.0 * per_length * per_length) - k2 * e0,
            -(k2 * e1),
            -(k2 * e2),
        ],
        cos: [
            two_k_per_length * e1,
            two_k_per_length * e2.scale(2.0),
            Jet::zero(),
        ],
        uniform,
    }
}

/// Law 4's interpolation, the not-a-knot cubic spline through (X_i, c_i),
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

/// How K varies along the body, per law.
#[derive(Clone, Copy, Debug)]
enum Profile<T: Real> {
    /// Laws 1 and 2: the envelope e^{alpha(X/L-1)} times each plane's wave.
    Exponential {
        /// alpha / L, 1/m.
        alpha_per_length: Jet<T>,
        alpha: Jet<T>,
        yaw: PlaneWave<T>,
        /// On the yaw wave's sin and cos: the lag phi_p is folded into its coefficients.
        pitch: PlaneWave<T>,
    },
    /// Law 3: each plane's coefficients are quadratics in s = X/L.
    Polynomial {
        /// 1 / L, 1/m.
        per_length: f64,
        /// (e0, e1, e2) / (e0 + e1 + e2), for the deflection.
        envelope: [Jet<T>; 3],
        yaw: PolynomialWave<T>,
        /// With the lag phi_p folded in, as for laws 1 and 2.
        pitch: PolynomialWave<T>,
    },
    /// Law 4: K3 = the spline + K_turn; K2 = K_dive alone (no pitch wave).
    ControlPoints {
        spline: Spline<T>,
        turn: Jet<T>,
        dive: Jet<T>,
    },
}

/// The gait's time-dependent coefficients, shared by every cell at one instant.
#[derive(Clone, Copy, Debug)]
pub struct GaitJets<T: Real = f64> {
    law: GaitLaw,
    /// k = 2 pi / lambda, 1/m.
    wavenumber: Jet<T>,
    /// phi, rad.
    phase: Jet<T>,
    profile: Profile<T>,
    /// Laws 1 and 3's deflection amplitude A (for comparison with the imposed shape).
    deflection_amplitude: Jet<T>,
}

impl<T: Real> GaitJets<T> {
    /// The jets of the filtered inputs and of phi, with dphi/dt = 2 pi f (spec section 3).
    pub fn new(
        law: GaitLaw,
        length: f64,
        values: &[T; N_FILTERS],
        rates: &[T; N_FILTERS],
        targets: &[T; N_FILTERS],
        time_constant: f64,
        phase: T,
    ) -> Self {
        let jet = |i: usize| {
            Jet::new(
                values[i],
                rates[i],
                filter_acceleration(targets[i], values[i], rates[i], time_constant),
            )
        };
        let wavenumber = jet(WAVELENGTH).recip().scale(TAU);
        let f = jet(FREQUENCY);
        let phase = Jet::new(phase, f.v * TAU, f.d * TAU);
        let profile = match law {
            GaitLaw::LateralDeflection | GaitLaw::CurvatureWave => {
                exponential_profile(law, length, wavenumber, &jet)
            }
            GaitLaw::PolynomialEnvelope => polynomial_profile(length, wavenumber, &jet),
            GaitLaw::ControlPoints => Profile::ControlPoints {
                spline: Spline::new(std::array::from_fn(|i| jet(CONTROL_CURVATURE + i)), length),
                turn: jet(TURN),
                dive: jet(DIVE),
            },
        };
        GaitJets {
            law,
            wavenumber,
            phase,
            profile,
            deflection_amplitude: jet(AMPLITUDE),
        }
    }

    /// K(X, t) and its two time derivatives, 1/m.
    #[inline]
    pub fn strain(&self, x: f64) -> Strain<T> {
        match &self.profile {
            Profile::Exponential {
                alpha_per_length,
                alpha,
                yaw,
                pitch,
            } => {
                let envelope = (*alpha_per_length * x - *alpha).exp();
                let (s, c) = self.angle(x).sin_cos();
                Strain {
                    k3: yaw.at(envelope, s, c),
                    k2: pitch.at(envelope, s, c),
                }
            }
            Profile::Polynomial {
                per_length,
                yaw,
                pitch,
                ..
            } => {
                let (s, c) = self.angle(x).sin_cos();
                Strain {
                    k3: yaw.at(x * per_length, s, c),
                    k2: pitch.at(x * per_length, s, c),
                }
            }
            Profile::ControlPoints { spline, turn, dive } => Strain {
                k3: spline.at(x) + *turn,
                k2: *dive,
            },
        }
    }

    /// kX - phi, rad.
    #[inline]
    fn angle(&self, x: f64) -> Jet<T> {
        self.wavenumber * x - self.phase
    }

    /// K at the evenly spaced abscissae x0, x0 + h, ... (one per element of `out`).
    ///
    /// Same law as [`Self::strain`], but the exponential envelope and the wave advance
    /// from one abscissa to the next by exact multiplicative recurrences
    /// (exp(a(x+h)) = exp(ax) exp(ah), and the angle-addition formulas), so the whole
    /// body costs a few transcendental jets instead of a few per cell; the recurrences
    /// drift by about one ulp per cell. Law 3's quadratics and law 4's spline are
    /// evaluated directly at each cell: a few jet multiply-adds, no drift.
    pub fn strain_along(&self, x0: f64, h: f64, out: &mut [Strain<T>]) {
        match &self.profile {
            Profile::Exponential {
                alpha_per_length,
                alpha,
                yaw,
                pitch,
            } => {
                let envelope = (*alpha_per_length * x0 - *alpha).exp();
                let envelope_step = (*alpha_per_length * h).exp();
                let wave = self.angle(x0).sin_cos();
                let wave_step = (self.wavenumber * h).sin_cos();
                let start = (envelope, wave);
                let steps = (envelope_step, wave_step);
                let yaw = |e, s, c| yaw.at(e, s, c);
                if pitch.is_uniform() {
                    // No pitch wave (a planar gait): K2 is the dive curvature alone.
                    exponential_along(out, start, steps, yaw, |_, _, _| pitch.uniform);
                } else {
                    exponential_along(out, start, steps, yaw, |e, s, c| pitch.at(e, s, c));
                }
            }
            Profile::Polynomial {
                per_length,
                yaw,
                pitch,
                ..
            } => {
                let (mut s, mut c) = self.angle(x0).sin_cos();
                let (sh, ch) = (self.wavenumber * h).sin_cos();
                for (i, k) in out.iter_mut().enumerate() {
                    let s_rel = (x0 + i as f64 * h) * per_length;
                    *k = Strain {
                        k3: yaw.at(s_rel, s, c),
                        k2: pitch.at(s_rel, s, c),
                    };
                    (s, c) = (s * ch + c * sh, c * ch - s * sh);
                }
            }
            Profile::ControlPoints { spline, turn, dive } => {
                for (i, k) in out.iter_mut().enumerate() {
                    *k = Strain {
                        k3: spline.at(x0 + i as f64 * h) + *turn,
                        k2: *dive,
                    };
                }
            }
        }
    }

    /// The values of K2 and K3 alone (1/m) at the abscissae x0, x0 + h, ..., `cells` of
    /// them, handed to `each` in order: [`Self::strain_along`] without the time
    /// derivatives, for the shape alone (the cycle tracker's tail samples). Each value
    /// takes exactly the operations of the jet's value part, so both give the same
    /// numbers to the last bit.
    pub fn strain_values_along(&self, x0: f64, h: f64, cells: usize, mut each: impl FnMut(T, T)) {
        match &self.profile {
            Profile::Exponential {
                alpha_per_length,
                alpha,
                yaw,
                pitch,
            } => {
                let mut envelope = (alpha_per_length.v * x0 - alpha.v).exp();
                let envelope_step = (alpha_per_length.v * h).exp();
                let (mut s, mut c) = self.angle_value(x0).sin_cos();
                let (sh, ch) = (self.wavenumber.v * h).sin_cos();
                for _ in 0..cells {
                    each(pitch.value_at(envelope, s, c), yaw.value_at(envelope, s, c));
                    envelope = envelope * envelope_step;
                    (s, c) = (s * ch + c * sh, c * ch - s * sh);
                }
            }
            Profile::Polynomial {
                per_length,
                yaw,
                pitch,
                ..
            } => {
                let (mut s, mut c) = self.angle_value(x0).sin_cos();
                let (sh, ch) = (self.wavenumber.v * h).sin_cos();
                for i in 0..cells {
                    let s_rel = (x0 + i as f64 * h) * per_length;
                    each(pitch.value_at(s_rel, s, c), yaw.value_at(s_rel, s, c));
                    (s, c) = (s * ch + c * sh, c * ch - s * sh);
                }
            }
            Profile::ControlPoints { spline, turn, dive } => {
                for i in 0..cells {
                    each(dive.v, spline.value_at(x0 + i as f64 * h) + turn.v);
                }
            }
        }
    }

    /// The value of [`Self::angle`], rad.
    #[inline]
    fn angle_value(&self, x: f64) -> T {
        self.wavenumber.v * x - self.phase.v
    }

    /// Lateral deflection y(X, t) of laws 1 and 3 (m), for comparison with the imposed
    /// shape; None under laws 2 and 4, which impose the curvature itself.
    pub fn deflection(&self, x: f64) -> Option<f64> {
        let envelope = match (&self.profile, self.law) {
            (
                Profile::Exponential {
                    alpha_per_length,
                    alpha,
                    ..
                },
                GaitLaw::LateralDeflection,
            ) => (alpha_per_length.v.re() * x - alpha.v.re()).exp(),
            (
                Profile::Polynomial {
                    per_length,
                    envelope,
                    ..
                },
                _,
            ) => {
                let e = envelope.map(|e| e.v.re());
                let s = x * per_length;
                (e[2] * s + e[1]) * s + e[0]
            }
            _ => return None,
        };
        let sin = (self.wavenumber.v.re() * x - self.phase.v.re()).sin();
        Some(self.deflection_amplitude.v.re() * envelope * sin)
    }
}

/// Laws 1 and 2 along the body (see [`GaitJets::strain_along`]): K3 and K2 of each
/// cell from the envelope and the wave (sin, cos) there, both advanced by their
/// steps from `start`, `steps` = (envelope step, wave step).
///
/// Steps that do not change in time (the wavelength's and alpha's filters at rest,
/// the usual case) are constant jets: multiplying by them is a scaling, which gives
/// the jet product's values (up to the sign of an exact zero) in a third of its
/// operations.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn exponential_along<T: Real>(
    out: &mut [Strain<T>],
    (mut envelope, (mut s, mut c)): (Jet<T>, (Jet<T>, Jet<T>)),
    (step, (sh, ch)): (Jet<T>, (Jet<T>, Jet<T>)),
    k3: impl Fn(Jet<T>, Jet<T>, Jet<T>) -> Jet<T>,
    k2: impl Fn(Jet<T>, Jet<T>, Jet<T>) -> Jet<T>,
) {
    if [step, sh, ch].iter().all(|j| j.is_constant()) {
        let (step, sh, ch) = (step.v, sh.v, ch.v);
        for k in out.iter_mut() {
            *k = Strain {
                k3: k3(envelope, s, c),
                k2: k2(envelope, s, c),
            };
            envelope = envelope.times(step);
            (s, c) = (s.times(ch) + c.times(sh), c.times(ch) - s.times(sh));
        }
    } else {
        for k in out.iter_mut() {
            *k = Strain {
                k3: k3(envelope, s, c),
                k2: k2(envelope, s, c),
            };
            envelope = envelope * step;
            (s, c) = (s * ch + c * sh, c * ch - s * sh);
        }
    }
}

/// Laws 1 and 2.
fn exponential_profile<T: Real>(
    law: GaitLaw,
    length: f64,
    wavenumber: Jet<T>,
    jet: &impl Fn(usize) -> Jet<T>,
) -> Profile<T> {
    let alpha = jet(ALPHA);
    let alpha_per_length = alpha.scale(1.0 / length);
    // Law 1: K = d2y/dX2 of y = A e^{alpha(X/L-1)} sin(kX - phi):
    // A e^{..} [((alpha/L)^2 - k^2) sin + 2 (alpha/L) k cos].
    let law_one = |a: Jet<T>| {
        let c_sin = alpha_per_length * alpha_per_length - wavenumber * wavenumber;
        let c_cos = (alpha_per_length * wavenumber).scale(2.0);
        (a * c_sin, a * c_cos)
    };
    let ((ys, yc), (ps, pc)) = if law == GaitLaw::LateralDeflection {
        // K2 = -d2z/dX2 (spec-3d section 3).
        let (ps, pc) = law_one(jet(PITCH_AMPLITUDE));
        (law_one(jet(AMPLITUDE)), (-ps, -pc))
    } else {
        (
            (jet(CURVATURE_AMPLITUDE), Jet::zero()),
            (jet(PITCH_CURVATURE_AMPLITUDE), Jet::zero()),
        )
    };
    // The pitch wave's angle is the yaw wave's minus phi_p: with
    // sin(a - p) = s cos p - c sin p and cos(a - p) = c cos p + s sin p, its
    // coefficients on the yaw wave's (s, c) are combined once here.
    let (sl, cl) = jet(PITCH_PHASE).sin_cos();
    Profile::Exponential {
        alpha_per_length,
        alpha,
        yaw: PlaneWave {
            sin: ys,
            cos: yc,
            uniform: jet(TURN),
        },
        pitch: PlaneWave {
            sin: ps * cl + pc * sl,
            cos: pc * cl - ps * sl,
            uniform: jet(DIVE),
        },
    }
}

/// Law 3 in both planes: y with A in the yaw plane, z with B in the pitch plane,
/// K2 = -d2z/dX2 (spec-3d section 3), both sharing the normalised envelope.
fn polynomial_profile<T: Real>(
    length: f64,
    wavenumber: Jet<T>,
    jet: &impl Fn(usize) -> Jet<T>,
) -> Profile<T> {
    let per_length = 1.0 / length;
    let coefficients: [Jet<T>; 3] = std::array::from_fn(|i| jet(ENVELOPE + i));
    // 1 / p(1): a jet, since e0, e1, e2 are filtered; > 0 by GaitInputs::validate.
    let normalisation = (coefficients[0] + coefficients[1] + coefficients[2]).recip();
    let envelope = coefficients.map(|e| e * normalisation);
    let yaw = polynomial_law(jet(AMPLITUDE), &envelope, wavenumber, per_length, jet(TURN));
    let pitch = polynomial_law(
        -jet(PITCH_AMPLITUDE),
        &envelope,
        wavenumber,
        per_length,
        jet(DIVE),
    );
    let (sl, cl) = jet(PITCH_PHASE).sin_cos();
    Profile::Polynomial {
        per_length,
        envelope,
        yaw,
        pitch: pitch.lagged(sl, cl),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The filter inputs of a gait with both planes active.
    fn both_planes() -> [f64; N_FILTERS] {
        let mut v = [0.0; N_FILTERS];
        v[AMPLITUDE] = 0.08;
        v[CURVATURE_AMPLITUDE] = 2.0;
        v[ALPHA] = 3.0;
        v[WAVELENGTH] = 0.7;
        v[FREQUENCY] = 1.3;
        v[TURN] = 0.2;
        v[PITCH_AMPLITUDE] = -0.05;
        v[PITCH_CURVATURE_AMPLITUDE] = 1.5;
        v[PITCH_PHASE] = 0.9;
        v[DIVE] = -0.3;
        v[ENVELOPE] = 0.2;
        v[ENVELOPE + 1] = -0.5;
        v[ENVELOPE + 2] = 1.7;
        for i in 0..CONTROL_POINTS {
            v[CONTROL_CURVATURE + i] = 3.0 * (1.3 * i as f64).sin() - 0.4;
        }
        v
    }

    const ALL_LAWS: [GaitLaw; 4] = [
        GaitLaw::LateralDeflection,
        GaitLaw::CurvatureWave,
        GaitLaw::PolynomialEnvelope,
        GaitLaw::ControlPoints,
    ];

    fn jets(law: GaitLaw, values: &[f64; N_FILTERS], rates: &[f64; N_FILTERS]) -> GaitJets {
        GaitJets::new(law, 1.0, values, rates, &[0.0; N_FILTERS], 0.1, 0.7)
    }

    /// z(X) of law 1's pitch plane: B e^{alpha(X/L-1)} sin(kX - phi - phi_p).
    fn vertical_deflection(v: &[f64; N_FILTERS], x: f64) -> f64 {
        let k = TAU / v[WAVELENGTH];
        v[PITCH_AMPLITUDE] * (v[ALPHA] * (x - 1.0)).exp() * (k * x - 0.7 - v[PITCH_PHASE]).sin()
    }

    #[test]
    fn law_one_is_the_second_derivative_of_the_deflection_in_both_planes() {
        let v = both_planes();
        let g = jets(GaitLaw::LateralDeflection, &v, &[0.0; N_FILTERS]);
        let h = 1e-4;
        for &x in &[0.1, 0.5, 0.93] {
            let y = |x| g.deflection(x).unwrap();
            let fd = (y(x + h) - 2.0 * y(x) + y(x - h)) / (h * h);
            let k = g.strain(x).k3.v - v[TURN];
            assert!((k - fd).abs() < 1e-5 * (1.0 + k.abs()), "{k} vs {fd}");
            let z = |x| vertical_deflection(&v, x);
            let fd = -(z(x + h) - 2.0 * z(x) + z(x - h)) / (h * h);
            let k = g.strain(x).k2.v - v[DIVE];
            assert!((k - fd).abs() < 1e-5 * (1.0 + k.abs()), "{k} vs {fd}");
        }
    }

    #[test]
    fn recurrence_along_the_body_matches_direct_evaluation() {
        let moving: [f64; N_FILTERS] = std::array::from_fn(|i| 0.1 * (i as f64) - 0.4);
        // The wavelength's and alpha's filters at rest on their inputs: constant steps.
        let mut settled = moving;
        (settled[WAVELENGTH], settled[ALPHA]) = (0.0, 0.0);
        let mut yaw_only = both_planes();
        (
            yaw_only[PITCH_AMPLITUDE],
            yaw_only[PITCH_CURVATURE_AMPLITUDE],
        ) = (0.0, 0.0);
        let mut yaw_only_rates = settled;
        yaw_only_rates[PITCH_AMPLITUDE..=PITCH_CURVATURE_AMPLITUDE].fill(0.0);
        let cases = [
            (both_planes(), moving),
            (both_planes(), settled),
            (yaw_only, yaw_only_rates),
        ];
        for (law, (values, rates)) in ALL_LAWS
            .into_iter()
            .flat_map(|law| cases.map(|case| (law, case)))
        {
            let g = GaitJets::new(law, 1.0, &values, &rates, &values, 0.1, 0.7);
            let n = 4000;
            let h = 1.0 / n as f64;
            let mut along = vec![Strain::default(); n];
            g.strain_along(0.5 * h, h, &mut along);
            for (i, k) in along.iter().enumerate() {
                let direct = g.strain((i as f64 + 0.5) * h);
                for (a, b) in [(k.k3, direct.k3), (k.k2, direct.k2)] {
                    for (a, b) in [(a.v, b.v), (a.d, b.d), (a.dd, b.dd)] {
                        assert!(
                            (a - b).abs() < 1e-11 * (1.0 + b.abs()),
                            "{law:?} cell {i}: {a} vs {b}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn values_along_the_body_are_the_jets_values_to_the_bit() {
        let values = both_planes();
        let rates: [f64; N_FILTERS] = std::array::from_fn(|i| 0.1 * (i as f64) - 0.4);
        for law in ALL_LAWS {
            let g = jets(law, &values, &rates);
            let (n, h) = (97, 1.0 / 97.0);
            let mut along = vec![Strain::default(); n];
            g.strain_along(0.5 * h, h, &mut along);
            let mut cell = along.iter();
            g.strain_values_along(0.5 * h, h, n, |k2, k3| {
                let jets = cell.next().expect("no more values than cells");
                assert_eq!((k2, k3), (jets.k2.v, jets.k3.v), "{law:?}");
            });
            assert!(cell.next().is_none(), "{law:?}: one value per cell");
        }
    }

    /// E(s) of law 3 written out, independently of the jets.
    fn polynomial_envelope(v: &[f64; N_FILTERS], s: f64) -> f64 {
        let e = &v[ENVELOPE..ENVELOPE + 3];
        (e[0] + e[1] * s + e[2] * s * s) / (e[0] + e[1] + e[2])
    }

    /// Central second differences in X of y(X).
    fn second_difference(y: impl Fn(f64) -> f64, x: f64) -> f64 {
        let h = 1e-4;
        (y(x + h) - 2.0 * y(x) + y(x - h)) / (h * h)
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * (1.0 + b.abs())
    }

    #[test]
    fn law_three_is_the_second_derivative_of_the_deflection_in_both_planes() {
        let v = both_planes();
        let g = jets(GaitLaw::PolynomialEnvelope, &v, &[0.0; N_FILTERS]);
        let k = TAU / v[WAVELENGTH];
        let y = |x: f64| v[AMPLITUDE] * polynomial_envelope(&v, x) * (k * x - 0.7).sin();
        let z = |x: f64| {
            v[PITCH_AMPLITUDE] * polynomial_envelope(&v, x) * (k * x - 0.7 - v[PITCH_PHASE]).sin()
        };
        for &x in &[0.0, 0.1, 0.5, 0.93, 1.0] {
            assert!(close(g.deflection(x).unwrap(), y(x), 1e-14));
            let strain = g.strain(x);
            let (k3, fd) = (strain.k3.v - v[TURN], second_difference(y, x));
            assert!(close(k3, fd, 1e-6), "K3 at {x}: {k3} vs {fd}");
            let (k2, fd) = (strain.k2.v - v[DIVE], -second_difference(z, x));
            assert!(close(k2, fd, 1e-6), "K2 at {x}: {k2} vs {fd}");
        }
    }

    #[test]
    fn law_three_with_carlings_linear_envelope() {
        // Carling et al. 1998: y = 0.125 L (s + 0.03125) / 1.03125 sin(kX - phi), lambda = L.
        let mut v = [0.0; N_FILTERS];
        v[AMPLITUDE] = 0.125;
        v[WAVELENGTH] = 1.0;
        v[FREQUENCY] = 1.0;
        v[ENVELOPE] = 0.03125;
        v[ENVELOPE + 1] = 1.0;
        let g = jets(GaitLaw::PolynomialEnvelope, &v, &[0.0; N_FILTERS]);
        let y = |x: f64| 0.125 * (x + 0.03125) / 1.03125 * (TAU * x - 0.7).sin();
        for i in 0..=20 {
            let x = i as f64 / 20.0;
            assert!(close(g.deflection(x).unwrap(), y(x), 1e-14), "y at {x}");
            let (k, fd) = (g.strain(x).k3.v, second_difference(y, x));
            assert!(close(k, fd, 1e-6), "K3 at {x}: {k} vs {fd}");
            assert_eq!(g.strain(x).k2, Jet::zero());
        }
        // The envelope grows linearly from 0.03125 / 1.03125 at the nose to 1 at the tail.
        let envelope = |x: f64| g.deflection(x).unwrap() / (0.125 * (TAU * x - 0.7).sin());
        assert!(close(envelope(0.0), 0.03125 / 1.03125, 1e-14));
        assert!(close(envelope(1.0), 1.0, 1e-14));
    }

    #[test]
    fn law_three_with_a_constant_envelope_is_law_one_without_growth() {
        let mut v = both_planes();
        v[ALPHA] = 0.0;
        (v[ENVELOPE], v[ENVELOPE + 1], v[ENVELOPE + 2]) = (1.0, 0.0, 0.0);
        // Moving filters, but for the envelope's, which are at rest at (1, 0, 0).
        let mut rates: [f64; N_FILTERS] = std::array::from_fn(|i| 0.1 * (i as f64) - 0.4);
        rates[ENVELOPE..ENVELOPE + 3].fill(0.0);
        rates[ALPHA] = 0.0;
        let targets: [f64; N_FILTERS] = std::array::from_fn(|i| v[i] + 0.05 * i as f64);
        let mut targets = targets;
        targets[ENVELOPE..ENVELOPE + 3].copy_from_slice(&[1.0, 0.0, 0.0]);
        targets[ALPHA] = 0.0;
        let at = |law| GaitJets::new(law, 0.8, &v, &rates, &targets, 0.1, 0.7);
        let (one, three) = (
            at(GaitLaw::LateralDeflection),
            at(GaitLaw::PolynomialEnvelope),
        );
        for i in 0..=16 {
            let x = 0.05 * i as f64;
            let (a, b) = (three.strain(x), one.strain(x));
            for (a, b) in [(a.k3, b.k3), (a.k2, b.k2)] {
                for (a, b) in [(a.v, b.v), (a.d, b.d), (a.dd, b.dd)] {
                    assert!(close(a, b, 1e-13), "X = {x}: {a} vs {b}");
                }
            }
        }
    }

    /// The jets at time t along the filters' quadratic path from (values, rates) with
    /// the accelerations of `targets`, the phase integrating the filtered frequency.
    fn jets_at(law: GaitLaw, v: &[f64; N_FILTERS], r: &[f64; N_FILTERS], t: f64) -> GaitJets {
        let tau = 0.1;
        let targets: [f64; N_FILTERS] = std::array::from_fn(|i| v[i] * 1.01 + 0.005);
        let a: [f64; N_FILTERS] =
            std::array::from_fn(|i| filter_acceleration(targets[i], v[i], r[i], tau));
        let values = std::array::from_fn(|i| v[i] + r[i] * t + 0.5 * a[i] * t * t);
        let rates = std::array::from_fn(|i| r[i] + a[i] * t);
        let f = FREQUENCY;
        let phase = 0.7 + TAU * (v[f] * t + 0.5 * r[f] * t * t + a[f] * t * t * t / 6.0);
        // The accelerations stay those of t = 0: targets moved with the path.
        let targets =
            std::array::from_fn(|i| values[i] + (a[i] + 2.0 * rates[i] / tau) * tau * tau);
        GaitJets::new(law, 1.0, &values, &rates, &targets, tau, phase)
    }

    #[test]
    fn time_derivatives_of_every_law_match_finite_differences() {
        let v = both_planes();
        let r: [f64; N_FILTERS] = std::array::from_fn(|i| 0.3 * ((i as f64) * 0.7).cos());
        for law in ALL_LAWS {
            let g = jets_at(law, &v, &r, 0.0);
            for &x in &[0.0, 0.2, 0.55, 0.97, 1.0] {
                let k =
                    |t: f64, plane: fn(&Strain) -> Jet| plane(&jets_at(law, &v, &r, t).strain(x)).v;
                for plane in [|s: &Strain| s.k3, |s: &Strain| s.k2] {
                    let jet = plane(&g.strain(x));
                    // Central differences err by about h^2 K''' / 6: the filters move fast.
                    let h = 5e-5;
                    let d = (k(h, plane) - k(-h, plane)) / (2.0 * h);
                    assert!(
                        close(jet.d, d, 1e-6),
                        "{law:?} X = {x}: dK/dt {} vs {d}",
                        jet.d
                    );
                    let dd = (k(h, plane) - 2.0 * k(0.0, plane) + k(-h, plane)) / (h * h);
                    assert!(
                        close(jet.dd, dd, 1e-5),
                        "{law:?} X = {x}: d2K/dt2 {} vs {dd}",
                        jet.dd
                    );
                    assert!(jet.is_finite());
                }
            }
        }
    }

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
    fn a_settled_filter_has_the_frequency_as_phase_rate() {
        let mut values = [0.0; N_FILTERS];
        values[CURVATURE_AMPLITUDE] = 1.0;
        values[WAVELENGTH] = 0.5;
        values[FREQUENCY] = 2.0;
        values[TURN] = 0.3;
        let g = GaitJets::new(
            GaitLaw::CurvatureWave,
            1.0,
            &values,
            &[0.0; N_FILTERS],
            &values,
            0.1,
            0.0,
        );
        assert!((g.phase.d - TAU * 2.0).abs() < 1e-12);
        let k = g.strain(0.25).k3;
        // K0 sin(kX - phi) + K_turn with k = 4 pi: sin(pi) = 0.
        assert!((k.v - 0.3).abs() < 1e-12);
        // d/dt of sin(kX - phi) = -cos(kX - phi) * 2 pi f.
        assert!((k.d - (-(std::f64::consts::PI).cos() * TAU * 2.0)).abs() < 1e-9);
        assert_eq!(g.strain(0.25).k2, Jet::zero());
    }

    #[test]
    fn filter_is_critically_damped() {
        // Step response from rest: p(t) = 1 - (1 + t/tau) e^{-t/tau}; integrate by small Euler steps.
        let (mut p, mut dp, dt, tau) = (0.0, 0.0, 1e-5, 0.1);
        for _ in 0..(0.3 / dt) as usize {
            let a = filter_acceleration(1.0, p, dp, tau);
            p += dt * dp;
            dp += dt * a;
        }
        let exact = 1.0 - (1.0 + 3.0) * (-3.0f64).exp();
        assert!((p - exact).abs() < 1e-3, "{p} vs {exact}");
    }
}
