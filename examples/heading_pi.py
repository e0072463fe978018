"""The discrete heading controller, with no dependencies beyond the standard library, so
the pythonfmu controller FMU (examples/heading_controller_fmu.py) can carry it along;
examples/heading_control.py runs the same class in its fmpy loop."""


class HeadingPI:
    """PI on the heading averaged over the last gait period (a moving average over exactly
    `period_samples` samples removes the beat oscillation and its harmonics), output
    saturated at +-u_max with a clamped integrator: it stops integrating while the output
    saturates in the direction the error pushes (anti-windup)."""

    def __init__(self, kp: float, ti: float, h: float, period_samples: int, u_max: float):
        self.kp, self.ti, self.h, self.u_max = kp, ti, h, u_max
        self.window = max(1, int(period_samples))
        self.history: list[float] = []
        self.integral = 0.0

    def filtered(self, heading: float) -> float:
        self.history.append(heading)
        del self.history[:-self.window]
        return sum(self.history) / len(self.history)

    def mean_heading(self) -> float:
        return sum(self.history) / len(self.history)

    def update(self, setpoint: float, heading: float) -> float:
        error = setpoint - self.filtered(heading)
        u = self.kp * (error + self.integral / self.ti)
        saturated = abs(u) > self.u_max
        if not saturated or (u > 0) != (error * self.kp > 0):
            self.integral += error * self.h
        return max(-self.u_max, min(self.u_max, u))
