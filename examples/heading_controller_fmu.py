"""The heading controller of examples/heading_control.py as an FMI 2.0 co-simulation FMU,
written with pythonfmu. Build it with

    .venv/bin/pythonfmu build -f examples/heading_controller_fmu.py examples/heading_pi.py -d out

Inputs: `heading` (connect EelSwimmer's head.heading) and `setpoint` (rad). Output:
`turn_curvature` (connect to EelSwimmer's gait.turn_curvature). Parameters: the PI gains
`kp` (1/m per rad) and `ti` (s), the moving-average length `window` (samples: one gait
period divided by the communication step) and the bound `u_max` (1/m).

In a co-simulation the output computed in the step from t (from the heading at t) is
handed to the swimmer at t + h, one step later than in the fmpy loop of
heading_control.py, which applies it at once.
"""
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real

from heading_pi import HeadingPI


class HeadingController(Fmi2Slave):
    author = "EelSwimmer project"
    description = "PI heading controller for EelSwimmer (turn curvature from heading error)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.heading = 0.0
        self.setpoint = 0.0
        self.turn_curvature = 0.0
        self.mean_heading = 0.0
        self.kp = -1.0
        self.ti = 10.0
        self.u_max = 1.0
        self.window = 15
        self._pi = None
        for name, causality, variability, description in (
            ("heading", Fmi2Causality.input, Fmi2Variability.continuous, "measured heading, rad"),
            ("setpoint", Fmi2Causality.input, Fmi2Variability.continuous, "heading set-point, rad"),
            ("turn_curvature", Fmi2Causality.output, Fmi2Variability.continuous,
             "commanded gait.turn_curvature, 1/m"),
            ("mean_heading", Fmi2Causality.output, Fmi2Variability.continuous,
             "heading averaged over the last window, rad"),
            ("kp", Fmi2Causality.parameter, Fmi2Variability.fixed, "proportional gain, 1/m per rad"),
            ("ti", Fmi2Causality.parameter, Fmi2Variability.fixed, "integral time, s"),
            ("u_max", Fmi2Causality.parameter, Fmi2Variability.fixed, "output bound, 1/m"),
        ):
            self.register_variable(Real(name, causality=causality, variability=variability,
                                        description=description))
        self.register_variable(Integer("window", causality=Fmi2Causality.parameter,
                                       variability=Fmi2Variability.fixed,
                                       description="moving-average length, samples"))

    def do_step(self, current_time: float, step_size: float) -> bool:
        if self._pi is None:  # parameters are final once stepping starts
            self._pi = HeadingPI(self.kp, self.ti, step_size, self.window, self.u_max)
        self.turn_curvature = self._pi.update(self.setpoint, self.heading)
        self.mean_heading = self._pi.mean_heading()
        return True
