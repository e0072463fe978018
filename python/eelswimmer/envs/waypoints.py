"""EelSwimmer/Waypoints-v0: the planar swimmer reaches a sequence of points."""
from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium import spaces

from .base import SwimmerEnv, check_finite_table, clamp, wrap_angle
from .heading import RATE_BOUND, SPEED_BOUND, heading_observation_space, turn_action_space

#: m: the length of a random leg (uniform draw) between waypoints.
LEG_RANGE = (2.0, 4.0)
#: rad: a random leg's direction turns from the previous one (the first: from the start
#: heading) by a uniform draw in this range.
LEG_TURN = (-math.pi / 2, math.pi / 2)
#: m across the rendered view: wider than the other tasks', so the next waypoint shows.
RENDER_WINDOW = 6.0
#: m: bound of the observed distance (clipped to it).
DISTANCE_BOUND = 1000.0


def random_waypoints(rng: np.random.Generator, count: int, heading: float) -> list[tuple[float, float]]:
    """`count` points (m, episode frame, the start at the origin), each a random leg
    from the previous one."""
    points, x, y, direction = [], 0.0, 0.0, heading
    for _ in range(count):
        direction += float(rng.uniform(*LEG_TURN))
        length = float(rng.uniform(*LEG_RANGE))
        x, y = x + length * math.cos(direction), y + length * math.sin(direction)
        points.append((x, y))
    return points


class WaypointsEnv(SwimmerEnv):
    """Reach waypoints in the plane, one after another.

    Action: as Heading-v0's ([gait.turn_curvature] in [-1, 1] 1/m, and gait.frequency
    in [0.8, 2.0] Hz with `frequency_action=True`).

    Observation (float32 Box 6): [bearing error (bearing of the active waypoint from
    the nose minus head.heading, wrapped to (-pi, pi]) rad, distance from the nose to
    it m, head.yaw_rate rad/s, head.forward_speed m/s, sin(phase), cos(phase)].

    Reward per step: the decrease of the distance to the active waypoint (m), plus
    `reach_bonus` when the nose comes within `reach_radius` (default 0.5 m) of it (the
    next one becomes active), minus energy_weight * (increase of energy.actuation, J).
    Terminated when the last waypoint is reached, truncated after episode_seconds
    (default 40 s).

    Waypoints: by default `n_waypoints` (3) drawn from np_random at reset, legs of 2 to
    4 m each turning by up to 90 degrees from the last; `reset(options={"waypoints":
    [[x, y], ...]})` gives them (m, episode frame: the nose starts at the origin).

    info: as Heading-v0's (setpoint is the bearing of the active waypoint), and
    waypoint (index of the active one), distance, reached (how many so far).
    """

    OUTPUTS = ("head.x", "head.y", "head.z", "head.heading", "energy.actuation",
               "head.yaw_rate", "head.forward_speed", "state.phase")
    OPTIONS = ("waypoints",)

    def __init__(self, fmu=None, control_step: float = 0.05, episode_seconds: float = 40.0,
                 energy_weight: float = 0.1, render_mode: str | None = None,
                 frequency_action: bool = False, n_waypoints: int = 3,
                 reach_radius: float = 0.5, reach_bonus: float = 5.0):
        if int(n_waypoints) < 1:
            raise ValueError(f"n_waypoints = {n_waypoints!r}: at least 1")
        if not (math.isfinite(reach_radius) and reach_radius > 0):
            raise ValueError(f"reach_radius = {reach_radius!r}: a positive distance in m")
        if not math.isfinite(reach_bonus):
            raise ValueError(f"reach_bonus = {reach_bonus!r}: must be finite")
        self.frequency_action = bool(frequency_action)
        self.ACTION_INPUTS = ("gait.turn_curvature",) + (("gait.frequency",) if frequency_action else ())
        self.n_waypoints, self.reach_radius, self.reach_bonus = int(n_waypoints), float(reach_radius), float(reach_bonus)
        super().__init__(fmu, control_step, episode_seconds, energy_weight, render_mode)
        self.action_space = turn_action_space(self.frequency_action)
        box = heading_observation_space(extra_low=(0.0,), extra_high=(DISTANCE_BOUND,))
        # Reordered to [bearing error, distance, yaw rate, speed, sin, cos].
        order = [0, 5, 1, 2, 3, 4]
        self.observation_space = spaces.Box(box.low[order], box.high[order], dtype=np.float32)
        self._set_action_bounds()

    def _begin_episode(self, options: dict[str, Any], out: list[float]) -> None:
        if "waypoints" in options:
            self.waypoints = check_finite_table("waypoints", options["waypoints"], 2)
        else:
            self.waypoints = random_waypoints(self.np_random, self.n_waypoints,
                                              out[self._out_index["head.heading"]])
        self._active = 0
        self._reached_now = False
        self._reached_count = 0
        self._distance = self._geometry(out)[1]
        if self.frequency_action:
            self._last_action = [0.0, self._swimmer["gait.frequency"]]

    def _geometry(self, out: list[float]) -> tuple[float, float]:
        """(bearing rad, distance m) of the active waypoint from the nose."""
        i = self._out_index
        wx, wy = self.waypoints[self._active]
        dx = wx - (out[i["head.x"]] - self._origin[0])
        dy = wy - (out[i["head.y"]] - self._origin[1])
        return math.atan2(dy, dx), math.hypot(dx, dy)

    def _observe(self, out: list[float]) -> list[float]:
        # Progress toward the waypoint that was active during the step, then switch to the
        # next if it was reached (the observation shows the new one).
        bearing, distance = self._geometry(out)
        self._progress = self._distance - distance
        self._reached_now = distance <= self.reach_radius
        if self._reached_now:
            self._reached_count = self._active + 1
            if self._active + 1 < len(self.waypoints):
                self._active += 1
                bearing, distance = self._geometry(out)
        self._distance, self._bearing = distance, bearing
        i = self._out_index
        return [wrap_angle(bearing - out[i["head.heading"]]), min(distance, DISTANCE_BOUND),
                clamp(out[i["head.yaw_rate"]], RATE_BOUND), clamp(out[i["head.forward_speed"]], SPEED_BOUND),
                *self._phase_terms(out)]

    def _reward_terms(self, out: list[float]) -> tuple[float, bool]:
        reward = self._progress + (self.reach_bonus if self._reached_now else 0.0)
        return reward, self._reached_count == len(self.waypoints)

    def _extra_info(self, out: list[float]) -> dict[str, Any]:
        info = {"setpoint": self._bearing, "waypoint": self._active, "distance": self._distance,
                "reached": self._reached_count}
        if self.frequency_action:
            info["frequency"] = self._last_action[1]
        return info

    def _decorate(self, scene) -> None:
        scene.heading_setpoint = self._bearing
        scene.waypoints = list(self.waypoints)
        scene.active_waypoint = self._active
        scene.reach_radius = self.reach_radius
        scene.window = RENDER_WINDOW
