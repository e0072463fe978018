"""EelSwimmer/DepthHeading-v0: the 3-D swimmer holds a depth and a heading."""
from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium import spaces

from .base import CURVATURE_MAX, Schedule, SwimmerEnv, check_finite_table, clamp, random_times, wrap_angle
from .heading import RATE_BOUND, SETPOINT_EVERY, SETPOINT_RANGE, SPEED_BOUND

#: m: a random depth set-point is the start depth plus a uniform draw in this range
#: (z is up: negative is deeper).
DEPTH_RANGE = (-0.75, 0.75)
#: m: bound of the observed depth error (clipped to it), far beyond an episode's reach.
DEPTH_ERROR_BOUND = 100.0


class DepthHeadingEnv(SwimmerEnv):
    """Hold a depth and a heading that change during the episode, with the 3-D model
    (gravity and the ballast that rights the body are the FMU's defaults).

    Action (float32 Box 2): [gait.turn_curvature, gait.dive_curvature], each in [-1, 1]
    1/m (a positive turn curvature turns clockwise, a positive dive curvature dives).

    Observation (float32 Box 9): [heading error (set-point minus head.heading, wrapped
    to (-pi, pi]) rad, depth error (set-point minus head.z, z up) m, head.yaw_rate rad/s,
    head.pitch rad (nose up positive), head.pitch_rate rad/s, head.roll rad (wrapped to
    (-pi, pi]: the FMU's is unwrapped and the body can roll over), head.forward_speed
    m/s, sin(phase), cos(phase)].

    Reward per step: -(heading error^2 + depth_weight * depth error^2) * control_step
    - energy_weight * (increase of energy.actuation, J); depth_weight in rad^2/m^2.

    Set-points: by default drawn from np_random at reset: the start heading and depth,
    then every 5 to 8 s new ones, the start heading plus a uniform draw in
    [-pi/2, pi/2] rad and the start depth plus one in [-0.75, 0.75] m.
    `reset(options={"setpoints": [(t, heading, z), ...]})` gives them (t s since the
    start, heading rad, z m in the episode frame: 0 is the start depth).

    Truncated after episode_seconds (default 20 s). info: as Heading-v0's, and
    depth_setpoint, dive (the applied, clipped dive curvature), pitch, roll.
    """

    OUTPUTS = ("head.x", "head.y", "head.z", "head.heading", "energy.actuation",
               "head.yaw_rate", "head.pitch", "head.pitch_rate", "head.roll",
               "head.forward_speed", "state.phase")
    ACTION_INPUTS = ("gait.turn_curvature", "gait.dive_curvature")
    OPTIONS = ("setpoints",)
    VIEWS = ("top", "side")

    def __init__(self, fmu=None, control_step: float = 0.05, episode_seconds: float = 20.0,
                 energy_weight: float = 0.1, render_mode: str | None = None,
                 depth_weight: float = 1.0):
        super().__init__(fmu, control_step, episode_seconds, energy_weight, render_mode)
        if not math.isfinite(depth_weight):
            raise ValueError(f"depth_weight = {depth_weight!r}: must be finite")
        self.depth_weight = float(depth_weight)
        self.action_space = spaces.Box(-CURVATURE_MAX, CURVATURE_MAX, shape=(2,), dtype=np.float32)
        low = [-math.pi, -DEPTH_ERROR_BOUND, -RATE_BOUND, -math.pi / 2, -RATE_BOUND, -math.pi,
               -SPEED_BOUND, -1.0, -1.0]
        self.observation_space = spaces.Box(np.array(low, dtype=np.float32),
                                            -np.array(low, dtype=np.float32), dtype=np.float32)
        self._set_action_bounds()

    def _begin_episode(self, options: dict[str, Any], out: list[float]) -> None:
        if "setpoints" in options:
            entries = check_finite_table("setpoints", options["setpoints"], 3)
        else:
            start, rng = out[self._out_index["head.heading"]], self.np_random
            entries = [(0.0, start, 0.0)]
            for t in random_times(rng, self.episode_seconds, SETPOINT_EVERY)[1:]:
                entries.append((t, start + float(rng.uniform(*SETPOINT_RANGE)),
                                float(rng.uniform(*DEPTH_RANGE))))
        self.setpoints = Schedule(entries)
        self._setpoint, self._depth_setpoint = self.setpoints.at(0.0)

    def _observe(self, out: list[float]) -> list[float]:
        i = self._out_index
        self._setpoint, self._depth_setpoint = self.setpoints.at(self.time)
        self._error = wrap_angle(self._setpoint - out[i["head.heading"]])
        self._depth_error = clamp(self._depth_setpoint - (out[i["head.z"]] - self._origin[2]),
                                  DEPTH_ERROR_BOUND)
        return [self._error, self._depth_error, clamp(out[i["head.yaw_rate"]], RATE_BOUND),
                clamp(out[i["head.pitch"]], math.pi / 2), clamp(out[i["head.pitch_rate"]], RATE_BOUND),
                wrap_angle(out[i["head.roll"]]), clamp(out[i["head.forward_speed"]], SPEED_BOUND),
                *self._phase_terms(out)]

    def _reward_terms(self, out: list[float]) -> tuple[float, bool]:
        cost = self._error * self._error + self.depth_weight * self._depth_error * self._depth_error
        return -cost * self.control_step, False

    def _extra_info(self, out: list[float]) -> dict[str, Any]:
        i = self._out_index
        return {"setpoint": self._setpoint, "depth_setpoint": self._depth_setpoint,
                "dive": self._last_action[1], "pitch": out[i["head.pitch"]], "roll": out[i["head.roll"]]}

    def _decorate(self, scene) -> None:
        scene.heading_setpoint = self._setpoint
        scene.depth_setpoint = self._depth_setpoint
