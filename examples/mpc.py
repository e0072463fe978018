"""Nonlinear model-predictive control of EelSwimmer along a 3-D survey pattern.

The plant is the Co-Simulation FMU (the full 100-cell model, its own integrator,
driven from fmpy through eelswimmer.Swimmer at 0.05 s steps). The controller is a
CasADi multiple-shooting problem on the Model Exchange FMU (examples/shooting.py):
one shooting interval per gait period, gait.turn_curvature and gait.dive_curvature
piecewise constant per period and bounded to +-1/m, a horizon of a few periods,
solved by IPOPT once per gait period from the plant's measured state (the FMU's
continuous state vector), warm-started from the previous solution shifted by one
period, with a cap on IPOPT's iterations so that a solve fits in the control period.

Guidance: line of sight to the active waypoint, which gives the heading and depth
set-points of the horizon; a waypoint is passed when the nose comes within
ACCEPT_RADIUS of it horizontally (or passes its normal plane). The cost is the
squared error of every period's mean heading and mean depth (the means over a gait
period remove the beat oscillation), with a small weight on command changes.

The survey pattern (relative to where the controller takes over): a 5 m leg along x,
a turn to +90 degrees and a 3 m leg diving to -0.5 m, a turn to 180 degrees and a
4 m leg back, and a climb to -0.2 m on the last 2 m.

    .venv/bin/python examples/mpc.py [--fmu target/fmu/EelSwimmer.fmu] [--out out]
        [--horizon 3] [--cells 16] [--steps 8] [--iterations 3] [--quick]

writes out/mpc.png and out/mpc.json: the path against the waypoints, heading, depth
and commands, and the solve time of every control step against the control period
(one gait period, 0.75 s). Reported: the cross-track error (distance of the nose from
the pattern's polyline) and the solve times. --quick flies the first leg's start
(six control steps) for the tests. The defaults are chosen so that every solve fits in
the control period on one core of the machine the README's figures come from: a
horizon of three periods, a controller model of 16 cells with 8 RK4 steps per period
(the plant has 100 cells), and at most three IPOPT iterations per solve.
"""
from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import casadi as ca
import numpy as np

import shooting as sh

ACCEPT_RADIUS = 0.6  # m: a waypoint is passed within this horizontal distance
STRAIGHT_BEATS = 8  # gait periods of straight swimming before the controller takes over
# The pattern, relative to the nose's position when the controller takes over (m).
PATTERN = [(5.0, 0.0, 0.0), (5.0, 3.0, -0.5), (1.0, 3.0, -0.5), (-1.0, 3.0, -0.2)]
DEPTH_WEIGHT = 10.0  # per m^2, against 1 per rad^2 of heading
PITCH_WEIGHT = 5.0  # on the last period's mean sine of the pitch: level out by the horizon's end
COMMAND_WEIGHT = 1e-2


class Guidance:
    """Line of sight to the active waypoint of a polyline."""

    def __init__(self, waypoints: np.ndarray):
        self.waypoints = waypoints
        self.active = 1

    def setpoints(self, nose: np.ndarray) -> tuple[float, float] | None:
        """Heading (rad) and depth (m) set-points from the nose position; None once the
        last waypoint is passed."""
        while self.active < len(self.waypoints):
            a, b = self.waypoints[self.active - 1], self.waypoints[self.active]
            leg = b[:2] - a[:2]
            to_go = b[:2] - nose[:2]
            if np.hypot(*to_go) < ACCEPT_RADIUS or np.dot(leg, to_go) < 0:
                self.active += 1
                continue
            return math.atan2(to_go[1], to_go[0]), float(b[2])
        return None


def cross_track(points: np.ndarray, waypoints: np.ndarray) -> np.ndarray:
    """Distance (m, in 3-D) of each point from the polyline through the waypoints."""
    best = np.full(len(points), np.inf)
    for a, b in zip(waypoints[:-1], waypoints[1:]):
        d = b - a
        s = np.clip(((points - a) @ d) / (d @ d), 0.0, 1.0)
        best = np.minimum(best, np.linalg.norm(points - (a + s[:, None] * d), axis=1))
    return best


class Controller:
    """The shooting problem built once; each solve sets the measured state and the
    set-points, and warm-starts from the previous solution shifted by one period."""

    def __init__(self, fmu: str, horizon: int, cells: int, steps: int, iterations: int):
        self.model = sh.Model(fmu, cells=cells, steps=steps, means=sh.direction_and_depth)
        self.problem = sh.Shooting(self.model, horizon, dive=True, max_iter=iterations, tol=1e-4)
        p = self.problem
        # The set-point direction as (cos, sin): the heading error is the angle of
        # each period's mean nose direction from it, whatever the heading's branch.
        self.direction = p.opti.parameter(2)
        self.depth_ref = p.opti.parameter()
        c, s = self.direction[0], self.direction[1]
        heading_error = ca.atan2(c * p.M[1, :] - s * p.M[0, :], c * p.M[0, :] + s * p.M[1, :])
        # The ballast makes the pitch a lightly damped pendulum (depth_control.py): a
        # horizon of a few periods sees a dive but not its swing; asking for a level
        # nose at the horizon's end damps it.
        objective = (ca.sumsqr(heading_error) + DEPTH_WEIGHT * ca.sumsqr(p.M[2, :] - self.depth_ref)
                     + PITCH_WEIGHT * p.M[3, -1] ** 2
                     + COMMAND_WEIGHT * ca.sumsqr(p.W[:, 1:] - p.W[:, :-1]))
        p.opti.minimize(objective)
        p.solver_options[1].update({"warm_start_init_point": "yes", "acceptable_iter": 1})
        self.previous: sh.Solution | None = None

    def solve(self, x: np.ndarray, heading_ref: float, depth_ref: float) -> sh.Solution:
        p = self.problem
        p.opti.set_value(self.direction, [math.cos(heading_ref), math.sin(heading_ref)])
        p.opti.set_value(self.depth_ref, depth_ref)
        if self.previous is None:
            p.warm_start(x)
        else:
            shifted = np.vstack([self.previous.commands[1:], self.previous.commands[-1:]])
            p.warm_start(x, shifted)
        self.previous = p.solve(x)
        return self.previous


def run(fmu: str, horizon: int, cells: int, steps: int, iterations: int, quick: bool) -> dict:
    plant = sh.Plant(fmu)
    plant.fly(0.0, 0.0, STRAIGHT_BEATS * sh.PERIOD)
    start = np.array([plant.record[k][-1] for k in ("x", "y", "z")])
    waypoints = np.vstack([start, start + np.array(PATTERN)])
    guidance = Guidance(waypoints)
    controller = Controller(fmu, horizon, cells, steps, iterations)
    solves: list[dict] = []
    max_steps = 6 if quick else 60
    for _ in range(max_steps):
        x = plant.state()
        nose = x[:3]
        refs = guidance.setpoints(nose)
        if refs is None:
            break
        wall = time.perf_counter()
        sol = controller.solve(x, *refs)
        wall = time.perf_counter() - wall
        turn, dive = sol.commands[0]
        solves.append({"time": plant.swimmer.time, "wall_s": wall, "iterations": sol.iterations,
                       "time_split_s": sh.timing(sol.stats, sol.wall),
                       "status": sol.status, "waypoint": guidance.active, "turn": float(turn),
                       "dive": float(dive), "heading_ref": refs[0], "depth_ref": refs[1]})
        plant.fly(float(turn), float(dive), sh.PERIOD)
    rec = plant.arrays()
    plant.close()
    controlled = rec["time"] >= rec["time"][0] + STRAIGHT_BEATS * sh.PERIOD - 1e-9
    points = np.column_stack([rec["x"], rec["y"], rec["z"]])[controlled]
    error = cross_track(points, waypoints)
    walls = np.array([s["wall_s"] for s in solves])
    return {
        "horizon_periods": horizon, "controller_cells": cells, "rk4_steps_per_period": steps,
        "max_ipopt_iterations": iterations, "control_period_s": sh.PERIOD,
        "control_steps": len(solves), "waypoints_passed": guidance.active - 1,
        "completed": guidance.active >= len(waypoints),
        "cross_track_rms_m": float(np.sqrt(np.mean(error ** 2))),
        "cross_track_max_m": float(np.max(error)),
        "solve_s_mean": float(walls.mean()), "solve_s_median": float(np.median(walls)),
        "solve_s_max": float(walls.max()),
        "solves_within_period": int(np.sum(walls <= sh.PERIOD)),
        "solves": solves, "_record": rec, "_waypoints": waypoints, "_error": error,
    }


def plot(result: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rec, wp = result["_record"], result["_waypoints"]
    fig, axes = plt.subplots(2, 2, figsize=(12, 8))
    (ax_xy, ax_z), (ax_u, ax_t) = axes
    ax_xy.plot(rec["x"], rec["y"], lw=1.0, label="nose path (plant)")
    ax_xy.plot(wp[:, 0], wp[:, 1], "k--o", lw=0.8, ms=4, label="waypoints")
    ax_xy.set(xlabel="x (m)", ylabel="y (m)", title="Survey pattern from above")
    ax_xy.set_aspect("equal", adjustable="datalim")
    ax_xy.legend(fontsize=8)
    solves = result["solves"]
    t0 = solves[0]["time"] if solves else 0.0
    t = rec["time"] - t0
    ax_z.plot(t, rec["z"], lw=0.6, alpha=0.6, label="depth")
    ax_z.plot(t, rec["mean_z"], lw=1.4, label="depth, period mean")
    st = np.array([s["time"] for s in solves]) - t0
    ax_z.step(st, [s["depth_ref"] for s in solves], where="post", color="k", lw=0.8, label="depth set-point")
    ax_z.set(xlabel="time (s)", ylabel="z (m)", title="Depth")
    ax_z.legend(fontsize=8)
    ax_u.step(t, rec["turn"], where="pre", lw=1.0, label="gait.turn_curvature")
    ax_u.step(t, rec["dive"], where="pre", lw=1.0, label="gait.dive_curvature")
    ax_u.set(xlabel="time (s)", ylabel="1/m", title="Commands (one per gait period)")
    ax_u.legend(fontsize=8)
    ax_t.bar(st, [s["wall_s"] for s in solves], width=0.5 * sh.PERIOD, label="solve time")
    ax_t.axhline(sh.PERIOD, color="r", lw=1.0, label=f"control period {sh.PERIOD:.2f} s")
    ax_t.set(xlabel="time (s)", ylabel="s", title=f"Solve time per control step (horizon "
             f"{result['horizon_periods']}, <= {result['max_ipopt_iterations']} IPOPT iterations)")
    ax_t.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", default=str(sh.DEFAULT_FMU))
    parser.add_argument("--out", default="out")
    parser.add_argument("--horizon", type=int, default=3)
    parser.add_argument("--cells", type=int, default=16)
    parser.add_argument("--steps", type=int, default=8)
    parser.add_argument("--iterations", type=int, default=3)
    parser.add_argument("--quick", action="store_true", help="six control steps, for the tests")
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    result = run(args.fmu, args.horizon, args.cells, args.steps, args.iterations, args.quick)
    plot(result, out / "mpc.png")
    public = {k: v for k, v in result.items() if not k.startswith("_")}
    (out / "mpc.json").write_text(json.dumps(public, indent=2))
    summary = {k: v for k, v in public.items() if k != "solves"}
    print(json.dumps(summary, indent=1))
    return result


if __name__ == "__main__":
    main()
