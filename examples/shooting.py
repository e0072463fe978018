"""Direct multiple shooting on the EelSwimmer FMU with CasADi, one shooting interval
per gait period: the pieces that examples/optimal_turn.py and examples/mpc.py share.

The controller's model is the Model Exchange FMU through CasADi (eelswimmer.casadi):
each interval is `period_map`, RK4 steps of the FMU's ODE with the commanded inputs
held, its Jacobians from the FMU's exact directional derivatives. Along with the
state it returns the interval's mean heading and mean depth (the heading averaged
over a gait period is the signal the PI controller of examples/heading_control.py
uses: it removes the beat oscillation).

The plant is the Co-Simulation FMU (eelswimmer.Swimmer) with the full model
(100 cells, the FMU's own integrator): a command planned on the controller's model
is always flown on the plant, and every figure reported is the plant's.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import casadi as ca
import numpy as np

from eelswimmer import Swimmer
from eelswimmer import casadi as ec

FREQUENCY = 4.0 / 3.0  # Hz: the default gait (T = 0.75 s), as in heading_control.py
PERIOD = 1.0 / FREQUENCY
U_MAX = 1.0  # 1/m: bound on gait.turn_curvature (heading_control.py's U_MAX)
DIVE_MAX = 1.0  # 1/m: bound on gait.dive_curvature (depth_control.py's DIVE_MAX)
WARM = {"initial.speed": 0.75, "gait.frequency": FREQUENCY}
SAMPLE = 0.05  # s: the plant's communication step when a command is flown
CONTROLS = ["gait.turn_curvature", "gait.dive_curvature"]


DEFAULT_FMU = Path(__file__).resolve().parents[1] / "target" / "fmu" / "EelSwimmer.fmu"


def heading_and_depth(x):
    """What an interval averages for a turn: the heading (rad, on the branch
    (-pi, pi]) and the nose height z (m)."""
    return ca.vertcat(ec.heading_of(x), x[ec.POSITION + 2])


def direction_and_depth(x):
    """What an interval averages for guidance in any direction: the horizontal nose
    direction (x and y components of the unit nose vector; their mean's angle is the
    period's circular mean heading, free of any branch of the angle), z (m), and the
    nose vector's vertical component (the sine of the pitch)."""
    nose = ec.nose_direction(x)
    return ca.vertcat(nose[0], nose[1], x[ec.POSITION + 2], nose[2])


@dataclass
class Model:
    """The controller's model: the ODE of the ME FMU, cells and RK4 steps per period
    chosen for speed (fewer cells than the plant's 100: a model mismatch the plant
    runs reveal)."""

    fmu: str
    cells: int = 40
    steps: int = 15
    means: Callable = heading_and_depth
    dae: ca.DaeBuilder = field(init=False)
    F: ca.Function = field(init=False)

    def __post_init__(self):
        self.parameters = {**WARM, "solver.cells": self.cells}
        self.dae = ec.dae_builder(self.fmu, self.parameters)
        self.F = ec.period_map(self.dae, CONTROLS, period=PERIOD, steps=self.steps, means=self.means)


@dataclass
class Solution:
    commands: np.ndarray  # (horizon, 2): turn and dive curvature per period, 1/m
    states: np.ndarray  # (horizon + 1, 67): the model's states at the period boundaries
    means: np.ndarray  # (horizon, n): the model's per-period means (Model.means)
    success: bool
    status: str
    iterations: int
    wall: float  # s
    stats: dict


class Shooting:
    """min J(X, W, M) over the states X at the period boundaries, the commands W and the
    per-period means M, subject to X[k+1], M[k] = F(X[k], W[k]), X[0] = the start state
    and the commands' bounds; the problem's own terms are added by the caller through
    `opti`, `X`, `W`, `M`."""

    def __init__(self, model: Model, horizon: int, dive: bool = True, max_iter: int = 100,
                 tol: float = 1e-6, print_level: int = 0):
        self.model, self.horizon = model, horizon
        opti = ca.Opti()
        nx = len(model.dae.x())
        self.X = opti.variable(nx, horizon + 1)
        self.W = opti.variable(2, horizon)
        self.M = opti.variable(model.F.size1_out(1), horizon)
        self.x0 = opti.parameter(nx)
        opti.subject_to(self.X[:, 0] == self.x0)
        for k in range(horizon):
            xf, m = model.F(self.X[:, k], self.W[:, k])
            opti.subject_to(self.X[:, k + 1] == xf)
            opti.subject_to(self.M[:, k] == m)
        opti.subject_to(opti.bounded(-U_MAX, self.W[0, :], U_MAX))
        if dive:
            opti.subject_to(opti.bounded(-DIVE_MAX, self.W[1, :], DIVE_MAX))
        else:
            opti.subject_to(self.W[1, :] == 0)
        self.opti = opti
        # No second derivatives from the FMU: IPOPT's limited-memory Hessian. CasADi's
        # derivatives of the FMU function in forward mode (eelswimmer.casadi.FORWARD).
        self.solver_options = (
            {**ec.FORWARD, "print_time": False},
            {"hessian_approximation": "limited-memory", "max_iter": max_iter, "tol": tol,
             "acceptable_tol": 1e-4, "print_level": print_level, "sb": "yes",
             "mu_strategy": "adaptive"},
        )

    def warm_start(self, x_start: np.ndarray, commands: np.ndarray | None = None) -> None:
        """Initial guess: the model's own run of `commands` (zeros if None) from x_start."""
        commands = np.zeros((self.horizon, 2)) if commands is None else commands
        xs, ms = rollout(self.model.F, x_start, commands)
        self.opti.set_initial(self.X, xs.T)
        self.opti.set_initial(self.W, commands.T)
        self.opti.set_initial(self.M, ms.T)

    def solve(self, x_start: np.ndarray) -> Solution:
        self.opti.set_value(self.x0, x_start)
        self.opti.solver("ipopt", *self.solver_options)
        started = time.perf_counter()
        try:
            sol = self.opti.solve()
            values, success = sol.value, True
        except RuntimeError:
            values, success = self.opti.debug.value, False
        wall = time.perf_counter() - started
        stats = self.opti.stats()
        return Solution(commands=np.atleast_2d(values(self.W)).T.reshape(self.horizon, 2),
                        states=np.array(values(self.X)).T, means=np.atleast_2d(values(self.M)).T.reshape(self.horizon, -1),
                        success=success and stats.get("success", False),
                        status=stats.get("return_status", "?"), iterations=int(stats.get("iter_count", 0)),
                        wall=wall, stats=stats)


def rollout(F: ca.Function, x_start: np.ndarray, commands: np.ndarray):
    """The model's states at the period boundaries and its per-period means under
    `commands` (one row per period)."""
    xs, ms = [np.asarray(x_start, float)], []
    for w in commands:
        xf, m = F(xs[-1], w)
        xs.append(np.array(xf).ravel())
        ms.append(np.array(m).ravel())
    return np.array(xs), np.array(ms)


def timing(stats: dict, wall: float) -> dict:
    """Where a solve's wall time went, s: CasADi's counters of the NLP's functions,
    each with its number of calls (nlp_g evaluates the shooting intervals, i.e. the
    FMU's right-hand sides; nlp_jac_g their Jacobians, i.e. the FMU's directional
    derivatives), and the rest: IPOPT's own work and CasADi's overhead."""
    parts = {k[len("t_wall_"):]: v for k, v in stats.items() if k.startswith("t_wall_nlp_")}
    out = {f"{k} ({stats.get('n_call_' + k, 0)} calls)": v for k, v in parts.items() if v > 0}
    return {"total": wall, **out, "ipopt and overhead": wall - sum(parts.values())}


class Plant:
    """The Co-Simulation FMU flown at SAMPLE steps, recording the heading's moving
    average over the last gait period (as the PI controller sees it), the depth,
    the commands and the actuation energy."""

    def __init__(self, fmu: str, parameters: dict | None = None):
        self.swimmer = Swimmer({**WARM, **(parameters or {})}, fmu=fmu)
        self.window = round(PERIOD / SAMPLE)
        self.record: dict[str, list[float]] = {k: [] for k in (
            "time", "heading", "mean_heading", "z", "mean_z", "x", "y", "turn", "dive", "energy")}
        self._history: list[tuple[float, float]] = []
        self._log(0.0, 0.0)

    OUTPUTS = ("head.heading", "head.z", "head.x", "head.y", "energy.actuation")

    def _log(self, turn: float, dive: float) -> None:
        psi, z, x, y, energy = self.swimmer.get(self.OUTPUTS)
        self._history.append((psi, z))
        del self._history[:-self.window]
        r = self.record
        for key, value in (("time", self.swimmer.time), ("heading", psi), ("z", z), ("x", x), ("y", y),
                           ("turn", turn), ("dive", dive), ("energy", energy),
                           ("mean_heading", float(np.mean([h[0] for h in self._history]))),
                           ("mean_z", float(np.mean([h[1] for h in self._history])))):
            r[key].append(value)

    def fly(self, turn: float, dive: float, duration: float) -> None:
        """Holds the commands for `duration` seconds (a whole number of samples)."""
        self.swimmer.set({"gait.turn_curvature": turn, "gait.dive_curvature": dive})
        for _ in range(round(duration / SAMPLE)):
            self.swimmer.step(SAMPLE)
            self._log(turn, dive)

    def state(self) -> np.ndarray:
        return self.swimmer.continuous_state()

    def arrays(self) -> dict[str, np.ndarray]:
        return {k: np.array(v) for k, v in self.record.items()}

    def close(self) -> None:
        self.swimmer.close()


def settling(t: np.ndarray, signal: np.ndarray, target: float, tolerance: float, start: float) -> float | None:
    """Time after `start` from which `signal` stays within `tolerance` of `target` to
    the end of the record (None if it is outside at the end)."""
    seg = t >= start - 1e-9
    inside = np.abs(signal[seg] - target) <= tolerance
    if not inside[-1]:
        return None
    outside = np.nonzero(~inside)[0]
    first = 0 if outside.size == 0 else outside[-1] + 1
    return float(t[seg][first] - start)
