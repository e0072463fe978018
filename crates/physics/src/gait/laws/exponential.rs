//! What laws 1 and 2 share: the envelope e^{alpha(X/L-1)} times each plane's wave,
//! the pitch wave lagging the yaw wave by phi_p, and their recurrences along the body.
use crate::gait::{ALPHA, DIVE, Filters, PITCH_PHASE, Strain, TURN, Wave};
use crate::jet::Jet;
use crate::math::Real;

/// One bending plane's wave: amplitude times the law's shape factor.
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
    #[inline]
    fn is_uniform(&self) -> bool {
        self.sin.is_zero() && self.cos.is_zero()
    }

    /// The value part of [`Self::at`], by the same operations.
    #[inline]
    fn value_at(&self, envelope: T, s: T, c: T) -> T {
        envelope * (self.sin.v * s + self.cos.v * c) + self.uniform.v
    }
}

/// The exponential envelope and both planes' waves.
#[derive(Clone, Copy, Debug)]
pub struct ExponentialWaves<T: Real> {
    /// alpha / L, 1/m.
    pub alpha_per_length: Jet<T>,
    pub alpha: Jet<T>,
    yaw: PlaneWave<T>,
    /// On the yaw wave's sin and cos: the lag phi_p is folded into its coefficients.
    pitch: PlaneWave<T>,
}

/// alpha and alpha / L.
#[inline]
pub fn growth<T: Real>(filters: &Filters<'_, T>, length: f64) -> (Jet<T>, Jet<T>) {
    let alpha = filters.jet(ALPHA);
    (alpha, alpha.scale(1.0 / length))
}

impl<T: Real> ExponentialWaves<T> {
    /// The waves of sin and cos coefficients `yaw` and `pitch` (amplitudes included,
    /// each on its own plane's angle) plus K_turn and K_dive.
    #[inline]
    pub fn new(
        filters: &Filters<'_, T>,
        (alpha, alpha_per_length): (Jet<T>, Jet<T>),
        (ys, yc): (Jet<T>, Jet<T>),
        (ps, pc): (Jet<T>, Jet<T>),
    ) -> Self {
        // The pitch wave's angle is the yaw wave's minus phi_p: with
        // sin(a - p) = s cos p - c sin p and cos(a - p) = c cos p + s sin p, its
        // coefficients on the yaw wave's (s, c) are combined once here.
        let (sl, cl) = filters.jet(PITCH_PHASE).sin_cos();
        ExponentialWaves {
            alpha_per_length,
            alpha,
            yaw: PlaneWave {
                sin: ys,
                cos: yc,
                uniform: filters.jet(TURN),
            },
            pitch: PlaneWave {
                sin: ps * cl + pc * sl,
                cos: pc * cl - ps * sl,
                uniform: filters.jet(DIVE),
            },
        }
    }

    #[inline]
    pub fn strain(&self, wave: &Wave<T>, x: f64) -> Strain<T> {
        let envelope = (self.alpha_per_length * x - self.alpha).exp();
        let (s, c) = wave.angle(x).sin_cos();
        Strain {
            k3: self.yaw.at(envelope, s, c),
            k2: self.pitch.at(envelope, s, c),
        }
    }

    /// The envelope and the wave advance from one abscissa to the next by exact
    /// multiplicative recurrences: exp(a(x+h)) = exp(ax) exp(ah), and the
    /// angle-addition formulas.
    #[inline]
    pub fn strain_along(&self, wave: &Wave<T>, x0: f64, h: f64, out: &mut [Strain<T>]) {
        let envelope = (self.alpha_per_length * x0 - self.alpha).exp();
        let envelope_step = (self.alpha_per_length * h).exp();
        let angle = wave.angle(x0).sin_cos();
        let angle_step = (wave.wavenumber * h).sin_cos();
        let start = (envelope, angle);
        let steps = (envelope_step, angle_step);
        let (yaw, pitch) = (&self.yaw, &self.pitch);
        let yaw = |e, s, c| yaw.at(e, s, c);
        if pitch.is_uniform() {
            // No pitch wave (a planar gait): K2 is the dive curvature alone.
            exponential_along(out, start, steps, yaw, |_, _, _| pitch.uniform);
        } else {
            exponential_along(out, start, steps, yaw, |e, s, c| pitch.at(e, s, c));
        }
    }

    /// The value parts of [`Self::strain_along`], by the same operations.
    #[inline]
    pub fn strain_values_along(
        &self,
        wave: &Wave<T>,
        x0: f64,
        h: f64,
        cells: usize,
        mut each: impl FnMut(T, T),
    ) {
        let mut envelope = (self.alpha_per_length.v * x0 - self.alpha.v).exp();
        let envelope_step = (self.alpha_per_length.v * h).exp();
        let (mut s, mut c) = wave.angle_value(x0).sin_cos();
        let (sh, ch) = (wave.wavenumber.v * h).sin_cos();
        for _ in 0..cells {
            each(
                self.pitch.value_at(envelope, s, c),
                self.yaw.value_at(envelope, s, c),
            );
            envelope = envelope * envelope_step;
            (s, c) = (s * ch + c * sh, c * ch - s * sh);
        }
    }
}

/// K3 and K2 of each cell from the envelope and the wave (sin, cos) there, both
/// advanced by their steps from `start`, `steps` = (envelope step, wave step).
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
