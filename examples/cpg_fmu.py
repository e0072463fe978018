"""A central pattern generator for EelSwimmer's gait law 4, as an FMI 2.0 co-simulation
FMU written with pythonfmu: a chain of eight coupled phase oscillators, one per
curvature control point, after Ijspeert et al. (2007)'s salamander CPG. Build it with

    .venv/bin/pythonfmu build -f examples/cpg_fmu.py -d out

Oscillator i (i = 1 nose ... 8 tail tip) has a phase theta_i and an amplitude r_i:

    dtheta_i/dt = 2 pi f + w sum_{j = i - 1, i + 1} sin(theta_j - theta_i - phi_ij),
                  phi_ij = (j - i) * (-dphi)   (each oscillator lags the one ahead by dphi)
    d2r_i/dt2   = a (a / 4 (R_i - r_i) - dr_i/dt)   (critically damped: r_i -> R_i)
    curvature_i = r_i sin(theta_i),   1/m

so that once locked theta_i - theta_{i+1} = dphi and the curvatures form a wave
travelling tail-wards, K(X_i, t) = r_i sin(2 pi f t - (i - 1) dphi + theta_0): dphi =
2 pi (L / 7) / lambda gives the wavelength lambda. The target amplitudes R_i grow
linearly from `amplitude_head` to `amplitude_tail`. The oscillators start at the
phases `initial_spread` * (0, 1, 2, ...) rad and at zero amplitude (the body straight),
and the chain pulls them into the travelling wave.

Outputs: `curvature_1` .. `curvature_8` (connect to EelSwimmer's gait.curvature[1..8]
with gait.law = 4) and `phase_error`, the largest |theta_i - theta_{i+1} - dphi| (wrapped
to (-pi, pi]), rad, which falls to 0 as the chain locks.
"""
import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

SEGMENTS = 8
# Integration of the oscillators within one communication step, RK4 sub-steps of at
# most this length, s.
MAX_SUBSTEP = 0.002


def wrap(angle: float) -> float:
    """angle in (-pi, pi]."""
    return math.pi - (math.pi - angle) % (2.0 * math.pi)


class Chain:
    """The oscillators' state and right-hand side (pure Python: the FMU carries no numpy)."""

    def __init__(self, frequency, phase_lag, coupling, gain, targets, spread):
        self.frequency = frequency
        self.phase_lag = phase_lag
        self.coupling = coupling
        self.gain = gain
        self.targets = list(targets)
        n = len(self.targets)
        # State: theta (n), r (n), dr/dt (n).
        self.y = [spread * i for i in range(n)] + [0.0] * (2 * n)

    def rates(self, y):
        n = len(self.targets)
        theta, r, dr = y[:n], y[n:2 * n], y[2 * n:]
        omega = 2.0 * math.pi * self.frequency
        dtheta = []
        for i in range(n):
            pull = 0.0
            if i > 0:  # the oscillator ahead: lead it by -dphi, i.e. lag it by dphi
                pull += math.sin(theta[i - 1] - theta[i] - self.phase_lag)
            if i < n - 1:  # the one behind lags by dphi
                pull += math.sin(theta[i + 1] - theta[i] + self.phase_lag)
            dtheta.append(omega + self.coupling * pull)
        a = self.gain
        ddr = [a * (a / 4.0 * (self.targets[i] - r[i]) - dr[i]) for i in range(n)]
        return dtheta + list(dr) + ddr

    def advance(self, h):
        steps = max(1, math.ceil(h / MAX_SUBSTEP - 1e-9))
        dt = h / steps
        for _ in range(steps):
            y = self.y
            k1 = self.rates(y)
            k2 = self.rates([a + 0.5 * dt * b for a, b in zip(y, k1)])
            k3 = self.rates([a + 0.5 * dt * b for a, b in zip(y, k2)])
            k4 = self.rates([a + dt * b for a, b in zip(y, k3)])
            self.y = [a + dt / 6.0 * (b + 2.0 * c + 2.0 * d + e)
                      for a, b, c, d, e in zip(y, k1, k2, k3, k4)]

    def curvatures(self):
        n = len(self.targets)
        return [self.y[n + i] * math.sin(self.y[i]) for i in range(n)]

    def phase_error(self):
        n = len(self.targets)
        return max(abs(wrap(self.y[i] - self.y[i + 1] - self.phase_lag)) for i in range(n - 1))


class CentralPatternGenerator(Fmi2Slave):
    author = "EelSwimmer project"
    description = ("Chain of eight coupled phase oscillators driving EelSwimmer's "
                   "gait.curvature[1..8] (gait law 4)")

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.frequency = 1.0
        self.phase_lag = 2.0 * math.pi / 7.0
        self.coupling = 10.0
        self.gain = 20.0
        self.amplitude_head = 2.0
        self.amplitude_tail = 8.0
        self.initial_spread = 0.0
        self.phase_error = 0.0
        self._chain = None
        for name, description in (
            ("frequency", "f: intrinsic frequency of every oscillator, Hz"),
            ("phase_lag", "dphi: phase lag between neighbours, rad (2 pi (L/7) / lambda)"),
            ("coupling", "w: coupling strength between neighbours, 1/s"),
            ("gain", "a: amplitude convergence rate, 1/s"),
            ("amplitude_head", "R_1: curvature amplitude at the nose, 1/m"),
            ("amplitude_tail", "R_8: curvature amplitude at the tail tip, 1/m"),
            ("initial_spread", "initial phase step from one oscillator to the next, rad"),
        ):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.fixed,
                                        description=description))
        for i in range(1, SEGMENTS + 1):
            setattr(self, f"curvature_{i}", 0.0)
            self.register_variable(Real(
                f"curvature_{i}", causality=Fmi2Causality.output,
                variability=Fmi2Variability.continuous,
                description=f"r_{i} sin(theta_{i}): curvature at control point {i}, 1/m"))
        self.register_variable(Real(
            "phase_error", causality=Fmi2Causality.output,
            variability=Fmi2Variability.continuous,
            description="largest |theta_i - theta_i+1 - dphi| (wrapped), rad"))

    def _targets(self):
        n = SEGMENTS - 1
        return [self.amplitude_head + (self.amplitude_tail - self.amplitude_head) * i / n
                for i in range(SEGMENTS)]

    def do_step(self, current_time: float, step_size: float) -> bool:
        if self._chain is None:  # parameters are final once stepping starts
            self._chain = Chain(self.frequency, self.phase_lag, self.coupling, self.gain,
                                self._targets(), self.initial_spread)
        self._chain.advance(step_size)
        for i, c in enumerate(self._chain.curvatures(), start=1):
            setattr(self, f"curvature_{i}", c)
        self.phase_error = self._chain.phase_error()
        return True
