"""What the three environments share: the FMU, the saved steady swim every episode
starts from, the step (one fmi2DoStep per env step), the checks on actions, and the
episode's frame.

Units throughout: seconds, metres, radians, joules. The episode frame has its origin
at the nose at the start of the episode (the saved state), its axes those of the FMU
(x, y horizontal, z up, heading counter-clockwise from +x seen from above).
"""
from __future__ import annotations

import math
import os
from collections import deque
from typing import Any, Sequence

import gymnasium
import numpy as np
from fmpy.fmi2 import fmi2False, fmi2Real, fmi2ValueReference

from ..fmu import find_fmu
from ..swimmer import Swimmer

#: m/s: `initial.speed`, close to the steady swim of the default gait (about 0.78 m/s),
#: so the start-up dies out within the warm-up (examples/heading_control.py).
START_SPEED = 0.75
#: Gait periods of straight swimming before the saved state (8 beats = 6 s at the
#: default 4/3 Hz).
WARMUP_BEATS = 8
#: 1/m: the bound on `gait.turn_curvature` and `gait.dive_curvature` of the examples'
#: controllers (examples/heading_control.py U_MAX, examples/depth_control.py DIVE_MAX).
CURVATURE_MAX = 1.0
#: Hz: the range of `gait.frequency` when it is an action.
FREQUENCY_RANGE = (0.8, 2.0)
#: Seconds of the nose's path the renderer draws.
PATH_SECONDS = 4.0
#: Tolerance on times (s) when a set-point or an episode's end is due, for sums of
#: control steps that are not exact in binary.
TIME_EPS = 1e-9


def wrap_angle(angle: float) -> float:
    """angle (rad) on (-pi, pi]."""
    wrapped = math.pi - (math.pi - angle) % (2.0 * math.pi)
    # (pi - angle) % 2 pi can round up to 2 pi exactly for a tiny negative argument.
    return wrapped + 2.0 * math.pi if wrapped <= -math.pi else wrapped


def clamp(value: float, bound: float) -> float:
    """value limited to [-bound, bound]."""
    return -bound if value < -bound else bound if value > bound else value


def check_finite_table(name: str, rows: Sequence[Sequence[float]], width: int) -> list[tuple[float, ...]]:
    """`rows` as a list of tuples of `width` finite floats; ValueError naming `name` otherwise."""
    table = []
    for row in rows:
        values = tuple(float(v) for v in row)
        if len(values) != width or not all(math.isfinite(v) for v in values):
            raise ValueError(f"{name}: {row!r} is not {width} finite numbers")
        table.append(values)
    if not table:
        raise ValueError(f"{name}: empty")
    return table


class Schedule:
    """Set-points that change at given times: entries (t, value, ...) with t in seconds
    since the episode's start, ascending. The entry in force at t is the last one whose
    time is not after t; before the first entry's time the first one holds."""

    def __init__(self, entries: Sequence[tuple[float, ...]], name: str = "setpoints"):
        times = [e[0] for e in entries]
        if any(b < a for a, b in zip(times, times[1:])):
            raise ValueError(f"{name}: times {times} are not ascending")
        self.entries = [tuple(e) for e in entries]
        self._index = 0

    def at(self, t: float) -> tuple[float, ...]:
        """The values (without the time) in force at t; t must not decrease between calls
        (one pass along the episode, O(1) a step)."""
        entries, i = self.entries, self._index
        while i + 1 < len(entries) and t >= entries[i + 1][0] - TIME_EPS:
            i += 1
        self._index = i
        return entries[i][1:]


def random_times(rng: np.random.Generator, seconds: float, every: tuple[float, float]) -> list[float]:
    """0 and then times a uniform draw in `every` (s) apart, up to `seconds`."""
    times, t = [0.0], float(rng.uniform(*every))
    while t < seconds:
        times.append(t)
        t += float(rng.uniform(*every))
    return times


class SwimmerEnv(gymnasium.Env):
    """Base of the EelSwimmer environments (not registered itself).

    Subclasses set OUTPUTS (the Real outputs read after every step, in one fmi2GetReal),
    ACTION_INPUTS (the inputs an action sets), the spaces, and implement
    `_begin_episode`, `_observe` and `_reward_terms`.

    fmu: path of the FMI 2 archive (else `eelswimmer.find_fmu()`); control_step: s of
    simulated time per env step (one fmi2DoStep); episode_seconds: s, the episode is
    truncated after that; energy_weight: reward per joule of actuation energy spent;
    render_mode: None or "rgb_array".
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    #: Real outputs read after every step; every subclass reads at least these.
    OUTPUTS: tuple[str, ...] = ("head.x", "head.y", "head.z", "head.heading", "energy.actuation")
    #: Inputs the action sets, in the action's order.
    ACTION_INPUTS: tuple[str, ...] = ("gait.turn_curvature",)
    #: Views the renderer draws: "top" (from above) and "side" (x against z).
    VIEWS: tuple[str, ...] = ("top",)

    def __init__(self, fmu: str | os.PathLike | None = None, control_step: float = 0.05,
                 episode_seconds: float = 20.0, energy_weight: float = 0.1,
                 render_mode: str | None = None):
        super().__init__()
        for name, value in (("control_step", control_step), ("episode_seconds", episode_seconds)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} = {value!r}: must be a positive number of seconds")
        if not math.isfinite(energy_weight):
            raise ValueError(f"energy_weight = {energy_weight!r}: must be finite")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode = {render_mode!r}: None or one of {self.metadata['render_modes']}")
        self.render_mode = render_mode
        self.control_step = float(control_step)
        self.episode_seconds = float(episode_seconds)
        self.energy_weight = float(energy_weight)
        self.episode_steps = max(1, round(self.episode_seconds / self.control_step))
        # An instance attribute: the frame rate of a rendered episode is that of its steps.
        self.metadata = {**self.metadata, "render_fps": max(1, round(1.0 / self.control_step))}
        self.fmu_path = str(find_fmu(fmu))
        self._swimmer = Swimmer({"initial.speed": START_SPEED}, fmu=self.fmu_path,
                                instance_name=type(self).__name__)
        self._bind_fast_calls()
        self._steady = self._warm_up()
        self._start = self._read_outputs()
        self._episode_open = False
        self._path: deque = deque(maxlen=max(2, round(PATH_SECONDS / self.control_step) + 1))

    # ---------------------------------------------------------------- FMU access

    def _bind_fast_calls(self) -> None:
        """Value references and ctypes buffers built once: a step is then one
        fmi2SetReal, one fmi2DoStep and one fmi2GetReal with no allocation in fmpy
        (fmpy's getReal/setReal build both arrays on every call)."""
        s = self._swimmer
        self._slave, self._component = s.slave, s.slave.component
        out_vrs = [s.variable(n).valueReference for n in self.OUTPUTS]
        in_vrs = [s.variable(n).valueReference for n in self.ACTION_INPUTS]
        self._out_vrs = (fmi2ValueReference * len(out_vrs))(*out_vrs)
        self._out_values = (fmi2Real * len(out_vrs))()
        self._in_vrs = (fmi2ValueReference * len(in_vrs))(*in_vrs)
        self._in_values = (fmi2Real * len(in_vrs))()
        self._out_index = {n: i for i, n in enumerate(self.OUTPUTS)}

    def _warm_up(self):
        """Straight swimming for WARMUP_BEATS gait periods, saved (fmi2GetFMUstate) for
        every reset to restore."""
        s = self._swimmer
        s.advance_to(s.time + WARMUP_BEATS / s["gait.frequency"])
        return s.save()

    def _read_outputs(self) -> list[float]:
        self._slave.fmi2GetReal(self._component, self._out_vrs, len(self._out_vrs), self._out_values)
        return self._out_values[:]

    def _advance(self, inputs: list[float]) -> list[float]:
        """Sets the action's inputs, one fmi2DoStep of control_step, the outputs."""
        slave, c = self._slave, self._component
        self._in_values[:] = inputs
        slave.fmi2SetReal(c, self._in_vrs, len(self._in_vrs), self._in_values)
        # fmi2False: the FMU must keep what setFMUstate needs, as every reset rewinds it.
        slave.fmi2DoStep(c, self._swimmer.time, self.control_step, fmi2False)
        self._swimmer.time += self.control_step
        return self._read_outputs()

    # ---------------------------------------------------------------- actions

    def _checked_action(self, action) -> list[float]:
        """The action as floats clipped to the Box (Gymnasium's convention for
        out-of-bounds actions); a NaN or infinite component raises ValueError naming
        the action, before anything reaches the FMU."""
        values = np.asarray(action, dtype=np.float64)
        if values.shape != self.action_space.shape:
            raise ValueError(f"action {action!r}: shape {values.shape}, expected {self.action_space.shape}")
        values = values.tolist()
        for v in values:
            if not math.isfinite(v):
                raise ValueError(f"action {action!r} is not finite (NaN or infinity): refused, "
                                 "the FMU was not stepped")
        return [lo if v < lo else hi if v > hi else v
                for v, lo, hi in zip(values, self._action_low, self._action_high)]

    def _set_action_bounds(self) -> None:
        self._action_low = self.action_space.low.astype(np.float64).tolist()
        self._action_high = self.action_space.high.astype(np.float64).tolist()

    # ---------------------------------------------------------------- the episode

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Back to the saved steady swim (fmi2SetFMUstate, bit for bit: no re-simulation).
        options: see the subclass; an unknown key raises ValueError."""
        super().reset(seed=seed)
        options = dict(options or {})
        unknown = set(options) - set(self.OPTIONS)
        if unknown:
            raise ValueError(f"unknown reset options {sorted(unknown)}; known: {list(self.OPTIONS)}")
        self._swimmer.restore(self._steady)
        self._steps = 0
        out = self._read_outputs()
        i = self._out_index
        self._origin = (out[i["head.x"]], out[i["head.y"]], out[i["head.z"]])
        self._energy = out[i["energy.actuation"]]
        self._last_action = [0.0] * len(self.ACTION_INPUTS)
        self._begin_episode(options, out)
        self._episode_open = True
        self._path.clear()
        self._remember_path(out)
        return self._observation(out), self._info(out)

    def step(self, action):
        if not self._episode_open:
            raise RuntimeError("the episode has ended (or never began): call reset() first")
        inputs = self._checked_action(action)
        out = self._advance(inputs)
        self._steps += 1
        self._last_action = inputs
        energy = out[self._out_index["energy.actuation"]]
        spent, self._energy = energy - self._energy, energy
        # The observation first: it computes the errors the reward reuses.
        observation = self._observation(out)
        reward, terminated = self._reward_terms(out)
        reward -= self.energy_weight * spent
        truncated = self._steps >= self.episode_steps and not terminated
        self._episode_open = not (terminated or truncated)
        if self.render_mode is not None:
            self._remember_path(out)
        return observation, float(reward), terminated, truncated, self._info(out)

    def _observation(self, out: list[float]) -> np.ndarray:
        return np.array(self._observe(out), dtype=np.float32)

    @property
    def time(self) -> float:
        """s since the episode's start."""
        return self._steps * self.control_step

    def _info(self, out: list[float]) -> dict[str, Any]:
        i, (x0, y0, z0) = self._out_index, self._origin
        info = {"time": self.time, "heading": out[i["head.heading"]],
                "x": out[i["head.x"]] - x0, "y": out[i["head.y"]] - y0,
                "z": out[i["head.z"]] - z0,
                "actuation_energy": out[i["energy.actuation"]] - self._steady_energy,
                "turn": self._last_action[0]}
        info.update(self._extra_info(out))
        return info

    @property
    def _steady_energy(self) -> float:
        return self._start[self._out_index["energy.actuation"]]

    def _remember_path(self, out: list[float]) -> None:
        i = self._out_index
        self._path.append((out[i["head.x"]], out[i["head.y"]], out[i["head.z"]]))

    # ---------------------------------------------------------------- rendering

    def render(self):
        """An HxWx3 uint8 image (render_mode "rgb_array"), see `eelswimmer.envs.render`."""
        if self.render_mode is None:
            gymnasium.logger.warn("render() without a render_mode: pass render_mode='rgb_array'")
            return None
        from .render import Scene, draw

        s = self._swimmer
        names = ("head.x", "head.y", "head.z", "com.x", "com.y", "com.z", "tail.x", "tail.y", "tail.z")
        v = s.get(names)
        x0, y0, z0 = self._origin
        body = [(v[3 * k] - x0, v[3 * k + 1] - y0, v[3 * k + 2] - z0) for k in range(3)]
        path = [(x - x0, y - y0, z - z0) for x, y, z in self._path]
        scene = Scene(body=body, path=path, time=self.time, views=self.VIEWS)
        self._decorate(scene)
        return draw(scene)

    def close(self) -> None:
        if getattr(self, "_swimmer", None) is not None:
            self._swimmer.free(self._steady)
            self._swimmer.close()
            self._swimmer = None

    # ---------------------------------------------------------------- for subclasses

    #: Keys `reset(options=...)` accepts.
    OPTIONS: tuple[str, ...] = ()

    def _begin_episode(self, options: dict[str, Any], out: list[float]) -> None:
        raise NotImplementedError

    def _observe(self, out: list[float]) -> list[float]:
        raise NotImplementedError

    def _reward_terms(self, out: list[float]) -> tuple[float, bool]:
        """(reward before the energy term, terminated) after a step; called after
        `_observe` on the same outputs."""
        raise NotImplementedError

    def _extra_info(self, out: list[float]) -> dict[str, Any]:
        return {}

    def _decorate(self, scene) -> None:
        """Adds the task's marks (set-points, waypoints) to the rendered scene."""

    def _phase_terms(self, out: list[float]) -> tuple[float, float]:
        phase = out[self._out_index["state.phase"]]
        return math.sin(phase), math.cos(phase)
