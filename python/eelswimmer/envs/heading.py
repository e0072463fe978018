"""EelSwimmer/Heading-v0: the planar swimmer at steady swim follows heading set-points."""
from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium import spaces

from .base import (CURVATURE_MAX, FREQUENCY_RANGE, Schedule, SwimmerEnv, check_finite_table,
                   clamp, random_times, wrap_angle)

#: s: how long a random set-point holds (uniform draw).
SETPOINT_EVERY = (5.0, 8.0)
#: rad: a random set-point is the start heading plus a uniform draw in this range.
SETPOINT_RANGE = (-math.pi / 2, math.pi / 2)
#: Bounds of the observation's rates and speeds (rad/s, m/s): far beyond what a
#: swimmer of this size does, they make the Box finite (observations are clipped to them).
RATE_BOUND = 20.0
SPEED_BOUND = 5.0


def heading_observation_space(extra_low=(), extra_high=()) -> spaces.Box:
    """[heading error, yaw rate, forward speed, sin phase, cos phase, *extra]."""
    low = [-math.pi, -RATE_BOUND, -SPEED_BOUND, -1.0, -1.0, *extra_low]
    high = [math.pi, RATE_BOUND, SPEED_BOUND, 1.0, 1.0, *extra_high]
    return spaces.Box(np.array(low, dtype=np.float32), np.array(high, dtype=np.float32), dtype=np.float32)


def turn_action_space(frequency_action: bool) -> spaces.Box:
    """gait.turn_curvature (1/m) and, with frequency_action, gait.frequency (Hz)."""
    low, high = [-CURVATURE_MAX], [CURVATURE_MAX]
    if frequency_action:
        low.append(FREQUENCY_RANGE[0])
        high.append(FREQUENCY_RANGE[1])
    return spaces.Box(np.array(low, dtype=np.float32), np.array(high, dtype=np.float32), dtype=np.float32)


class HeadingEnv(SwimmerEnv):
    """Hold a heading that changes during the episode.

    Action (float32 Box): [gait.turn_curvature in [-1, 1] 1/m] (positive turns
    clockwise: the heading decreases), and with `frequency_action=True` also
    gait.frequency in [0.8, 2.0] Hz.

    Observation (float32 Box): [heading error (set-point minus head.heading, wrapped to
    (-pi, pi]) rad, head.yaw_rate rad/s, head.forward_speed m/s, sin(phase),
    cos(phase)], phase the wave phase state.phase (rad).

    Reward per step: -(heading error)^2 * control_step - energy_weight * (the step's
    increase of energy.actuation, J).

    Set-points: by default drawn from the env's np_random at reset: the start heading,
    then every 5 to 8 s a new one, the start heading plus a uniform draw in
    [-pi/2, pi/2] rad. `reset(options={"setpoints": [(t, heading), ...]})` gives them
    for that episode (t s since the start, heading rad, the FMU's unwrapped heading).

    The episode is truncated after episode_seconds (default 20 s). info: time (s since
    the start), heading (head.heading, unwrapped), setpoint, x, y, z (nose, m, episode
    frame), actuation_energy (J since the start), turn (the applied, clipped curvature)
    and, with frequency_action, frequency.
    """

    OUTPUTS = ("head.x", "head.y", "head.z", "head.heading", "energy.actuation",
               "head.yaw_rate", "head.forward_speed", "state.phase")
    OPTIONS = ("setpoints",)

    def __init__(self, fmu=None, control_step: float = 0.05, episode_seconds: float = 20.0,
                 energy_weight: float = 0.1, render_mode: str | None = None,
                 frequency_action: bool = False):
        self.frequency_action = bool(frequency_action)
        self.ACTION_INPUTS = ("gait.turn_curvature",) + (("gait.frequency",) if frequency_action else ())
        super().__init__(fmu, control_step, episode_seconds, energy_weight, render_mode)
        self.action_space = turn_action_space(self.frequency_action)
        self.observation_space = heading_observation_space()
        self._set_action_bounds()

    def _begin_episode(self, options: dict[str, Any], out: list[float]) -> None:
        if "setpoints" in options:
            entries = check_finite_table("setpoints", options["setpoints"], 2)
        else:
            start = out[self._out_index["head.heading"]]
            entries = [(t, start + (0.0 if t == 0.0 else float(self.np_random.uniform(*SETPOINT_RANGE))))
                       for t in random_times(self.np_random, self.episode_seconds, SETPOINT_EVERY)]
        self.setpoints = Schedule(entries)
        self._setpoint = self.setpoints.at(0.0)[0]
        if self.frequency_action:
            self._last_action = [0.0, self._swimmer["gait.frequency"]]

    def _heading_error(self, out: list[float]) -> float:
        self._setpoint = self.setpoints.at(self.time)[0]
        return wrap_angle(self._setpoint - out[self._out_index["head.heading"]])

    def _observe(self, out: list[float]) -> list[float]:
        i = self._out_index
        self._error = self._heading_error(out)
        return [self._error, clamp(out[i["head.yaw_rate"]], RATE_BOUND),
                clamp(out[i["head.forward_speed"]], SPEED_BOUND), *self._phase_terms(out)]

    def _reward_terms(self, out: list[float]) -> tuple[float, bool]:
        error = self._error
        return -error * error * self.control_step, False

    def _extra_info(self, out: list[float]) -> dict[str, Any]:
        info = {"setpoint": self._setpoint}
        if self.frequency_action:
            info["frequency"] = self._last_action[1]
        return info

    def _decorate(self, scene) -> None:
        scene.heading_setpoint = self._setpoint
