"""Optimal manoeuvres of EelSwimmer by direct multiple shooting with CasADi and IPOPT on
the Model Exchange FMU, one shooting interval per gait period (examples/shooting.py),
the commands piecewise constant per period and bounded as the PI example's
(|gait.turn_curvature| <= 1/m, |gait.dive_curvature| <= 1/m).

From straight steady swimming (eight beats held at heading 0 by the PI controller of
examples/heading_control.py, so every manoeuvre starts from the same plant state):

(a) turn to +90 degrees and hold it in minimum time: the fewest periods K after which
    every period's mean heading stays within the planning tolerance of the target up
    to the end of the horizon (an exact-penalty problem, the summed distance outside
    the band, gives a feasible K; K is then lowered while IPOPT finds the problem
    "within the band from period K on" feasible in 40 iterations);
(b) the same turn in a fixed time, K of (a) plus two periods, with the least actuation
    energy (the state energy.actuation at the horizon's end);
(c) in 3-D, change depth by -0.5 m while the heading stays within the tolerance, in
    minimum time, with gait.dive_curvature and gait.turn_curvature.

Each optimal command is flown on the Co-Simulation FMU (the full 100-cell model, its
own integrator); the PI controller flies the same turn from the same state. Reported
on the plant: time until the heading averaged over the last gait period stays within
5 degrees, the overshoot of that mean, and the actuation energy over the horizon; and
for each solve IPOPT's iterations, the wall time and where it went.

    .venv/bin/python examples/optimal_turn.py [--fmu target/fmu/EelSwimmer.fmu] [--out out] [--quick]

writes out/optimal_turn.png and out/optimal_turn.json. --quick solves a small version
of (a) alone (a 30-degree turn reached in three periods of a four-period horizon) and
the PI's run, for the tests.
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import casadi as ca
import numpy as np
from eelswimmer import casadi as ec

import heading_control as hc
import shooting as sh
from heading_pi import HeadingPI

STRAIGHT_BEATS = 8  # gait periods of PI-held straight swimming before each manoeuvre
TOLERANCE = math.radians(5.0)  # the acceptance: within 5 degrees, as heading_control.py
PLAN_TOLERANCE = math.radians(4.0)  # the planner's: a margin for the model's mismatch
DEPTH_TOLERANCE = 0.05  # m, accepted; the planner's is 0.04 m
PLAN_DEPTH_TOLERANCE = 0.04


def straight_swim(fmu: str, design: hc.Design) -> tuple[sh.Plant, HeadingPI]:
    """The plant after STRAIGHT_BEATS periods with the PI holding heading 0, and the PI."""
    plant = sh.Plant(fmu)
    pi = HeadingPI(design.kp, design.ti, sh.SAMPLE, round(sh.PERIOD / sh.SAMPLE), sh.U_MAX)
    for _ in range(round(STRAIGHT_BEATS * sh.PERIOD / sh.SAMPLE)):
        turn = pi.update(0.0, plant.record["heading"][-1])
        plant.fly(turn, 0.0, sh.SAMPLE)
    return plant, pi


def fly_pi(fmu: str, design: hc.Design, target: float, duration: float) -> dict:
    plant, pi = straight_swim(fmu, design)
    start = plant.swimmer.time
    for _ in range(round(duration / sh.SAMPLE)):
        turn = pi.update(target, plant.record["heading"][-1])
        plant.fly(turn, 0.0, sh.SAMPLE)
    rec = plant.arrays()
    plant.close()
    return {"record": rec, "start": start}


def fly_commands(fmu: str, design: hc.Design, commands: np.ndarray) -> dict:
    plant, _ = straight_swim(fmu, design)
    start = plant.swimmer.time
    for turn, dive in commands:
        plant.fly(float(turn), float(dive), sh.PERIOD)
    rec = plant.arrays()
    plant.close()
    return {"record": rec, "start": start}


def start_state(fmu: str, design: hc.Design) -> np.ndarray:
    plant, _ = straight_swim(fmu, design)
    x = plant.state()
    plant.close()
    return x


def metrics(flight: dict, target: float, z_target: float | None = None) -> dict:
    """What the plant did from the manoeuvre's start: settling of the period-mean heading
    (and depth), its overshoot, and the actuation energy."""
    r, start = flight["record"], flight["start"]
    after = r["time"] >= start - 1e-9
    t, mean = r["time"], r["mean_heading"]
    sign = math.copysign(1.0, target) if target else 1.0
    out = {
        "time_within_5deg": sh.settling(t, mean, target, TOLERANCE, start),
        "overshoot_deg": float(max(0.0, np.max(sign * (mean[after] - target))) * 180 / math.pi),
        "actuation_energy_J": float(r["energy"][-1] - r["energy"][after][0]),
        "final_mean_heading_deg": float(np.degrees(mean[-1])),
    }
    if z_target is not None:
        out["time_within_depth"] = sh.settling(t, r["mean_z"], z_target, DEPTH_TOLERANCE, start)
        out["worst_heading_error_deg"] = float(np.degrees(np.max(np.abs(mean[after] - target))))
        out["final_mean_z"] = float(r["mean_z"][-1])
    return out


def hold_from(problem: sh.Shooting, row: int, target: float, tolerance: float, first: int) -> None:
    for k in range(first, problem.horizon):
        problem.opti.subject_to(problem.opti.bounded(target - tolerance, problem.M[row, k], target + tolerance))


def smoothness(problem: sh.Shooting, weight: float = 1e-3):
    dw = problem.W[:, 1:] - problem.W[:, :-1]
    return weight * ca.sumsqr(dw)


def tracking_problem(model: sh.Model, horizon: int, target: float, reach: int, dive: bool = False,
                     z_target: float | None = None, max_iter: int = 150) -> sh.Shooting:
    """Reach and hold the heading target (and the depth target) from period `reach` on;
    the objective the squared distance of every period's means from the targets."""
    p = sh.Shooting(model, horizon, dive=dive, max_iter=max_iter)
    hold_from(p, 0, target, PLAN_TOLERANCE, 0 if z_target is not None else reach)
    objective = ca.sumsqr(p.M[0, :] - target) + smoothness(p)
    if z_target is not None:
        hold_from(p, 1, z_target, PLAN_DEPTH_TOLERANCE, reach)
        objective += ca.sumsqr(p.M[1, :] - z_target)
    p.opti.minimize(objective)
    return p


def first_settled(means: np.ndarray, row: int, target: float, tolerance: float) -> int:
    """The first period from which every period's mean stays within tolerance."""
    outside = np.nonzero(np.abs(means[:, row] - target) > tolerance + 1e-9)[0]
    return 0 if outside.size == 0 else int(outside[-1]) + 1


def earliest_reach(model: sh.Model, x0: np.ndarray, horizon: int, target: float,
                   z_target: float | None) -> tuple[int, sh.Solution]:
    """An exact-penalty problem whose optimum arrives as early as it can: minimise the
    sum over periods of how far each period's mean lies outside its tolerance band
    (slacks, an L1 penalty), the band held at the horizon's end; its first settled
    period is where the minimum-time search starts."""
    dive = z_target is not None
    p = sh.Shooting(model, horizon, dive=dive, max_iter=300)
    rows = [(0, target, PLAN_TOLERANCE)] + ([(1, z_target, PLAN_DEPTH_TOLERANCE)] if dive else [])
    penalty = 0
    for row, goal, tolerance in rows:
        if dive and row == 0:
            hold_from(p, 0, goal, tolerance, 0)  # the heading is held throughout
            continue
        slack = p.opti.variable(horizon)
        p.opti.subject_to(slack >= 0)
        p.opti.subject_to(p.M[row, :].T - goal <= tolerance + slack)
        p.opti.subject_to(goal - p.M[row, :].T <= tolerance + slack)
        p.opti.subject_to(slack[-1] == 0)
        penalty += ca.sum1(slack) / tolerance
    p.opti.minimize(penalty + smoothness(p))
    p.warm_start(x0)
    sol = p.solve(x0)
    reach = max(first_settled(sol.means, row, goal, tol) for row, goal, tol in rows if not (dive and row == 0))
    print(f"  exact penalty: {sol.status} ({sol.iterations} iterations, {sol.wall:.1f} s), settled from period {reach}")
    return reach, sol


def minimum_time(model: sh.Model, x0: np.ndarray, horizon: int, target: float,
                 z_target: float | None = None) -> tuple[int, sh.Solution, list]:
    """The fewest periods K after which the means stay within their bands: the
    exact-penalty problem's solution settles from some K (and is feasible for it);
    K is then lowered while IPOPT finds the problem "within the bands from period K
    on" feasible within 40 iterations. Returns K, the last feasible solution and every
    attempt."""
    reach, best = earliest_reach(model, x0, horizon, target, z_target)
    attempts = [{"reach_periods": reach, "status": f"exact penalty: {best.status}",
                 "iterations": best.iterations, "wall_s": best.wall}]
    dive = z_target is not None
    while reach > 0:
        problem = tracking_problem(model, horizon, target, reach - 1, dive=dive, z_target=z_target,
                                   max_iter=40)
        problem.warm_start(x0, best.commands)
        sol = problem.solve(x0)
        attempts.append({"reach_periods": reach - 1, "status": sol.status, "iterations": sol.iterations,
                         "wall_s": sol.wall})
        print(f"  reach in {reach - 1} periods: {sol.status} ({sol.iterations} iterations, {sol.wall:.1f} s)")
        if not sol.success:
            break
        reach, best = reach - 1, sol
    return reach, best, attempts


def solve_report(sol: sh.Solution) -> dict:
    return {"status": sol.status, "iterations": sol.iterations, "wall_s": sol.wall,
            "time_split_s": sh.timing(sol.stats, sol.wall),
            "commands": sol.commands.tolist(), "model_means": sol.means.tolist()}


def run(fmu: str, quick: bool = False) -> dict:
    model_ident = hc.identify(fmu)
    design = hc.design(model_ident)
    target = math.radians(30.0 if quick else 90.0)
    horizon = 4 if quick else 10
    model = sh.Model(fmu)
    x0 = start_state(fmu, design)
    result: dict = {"target_deg": math.degrees(target), "horizon_periods": horizon,
                    "controller_model": {"cells": model.cells, "rk4_steps_per_period": model.steps},
                    "pi": {"kp": design.kp, "ti": design.ti}}

    print("(a) minimum-time turn")
    if quick:
        reach = horizon - 1
        problem = tracking_problem(model, horizon, target, reach)
        problem.warm_start(x0)
        sol_a = problem.solve(x0)
        attempts = [{"reach_periods": reach, "status": sol_a.status, "iterations": sol_a.iterations}]
    else:
        reach, sol_a, attempts = minimum_time(model, x0, horizon, target)
    flight_a = fly_commands(fmu, design, sol_a.commands)
    result["a_min_time"] = {"reach_periods": reach, "attempts": attempts, **solve_report(sol_a),
                            "plant": metrics(flight_a, target)}

    duration = horizon * sh.PERIOD
    flight_pi = fly_pi(fmu, design, target, duration)
    result["pi"]["plant"] = metrics(flight_pi, target)

    flights = {"(a) minimum time": flight_a, "PI (heading_control.py)": flight_pi}
    if not quick:
        print("(b) fixed-time turn with the least actuation energy")
        fixed = min(reach + 2, horizon - 1)
        p = sh.Shooting(model, horizon, dive=False, max_iter=200)
        hold_from(p, 0, target, PLAN_TOLERANCE, fixed)
        p.opti.minimize(p.X[ec.ENERGY_ACTUATION, horizon] - p.X[ec.ENERGY_ACTUATION, 0] + smoothness(p))
        p.warm_start(x0, sol_a.commands)
        sol_b = p.solve(x0)
        print(f"  {sol_b.status} ({sol_b.iterations} iterations, {sol_b.wall:.1f} s)")
        flight_b = fly_commands(fmu, design, sol_b.commands)
        result["b_least_energy"] = {"reach_periods": fixed, **solve_report(sol_b),
                                    "plant": metrics(flight_b, target)}
        flights[f"(b) least energy, {fixed} periods"] = flight_b

    if quick:
        result["_flights"] = flights
        return result

    print("(c) depth change holding the heading")
    dz = -0.5
    z0 = float(x0[ec.POSITION + 2])
    heading0 = 0.0
    depth_horizon = 12
    reach_c, sol_c, attempts_c = minimum_time(model, x0, depth_horizon, heading0, z0 + dz)
    flight_c = fly_commands(fmu, design, sol_c.commands)
    result["c_depth"] = {"depth_change_m": dz, "reach_periods": reach_c, "attempts": attempts_c,
                         **solve_report(sol_c), "plant": metrics(flight_c, heading0, z0 + dz)}
    result["_flights"] = flights
    result["_depth_flight"] = flight_c
    result["_z_target"] = z0 + dz
    return result


def plot(result: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(12, 8))
    (ax_h, ax_p), (ax_u, ax_z) = axes
    target = result["target_deg"]
    for label, flight in result["_flights"].items():
        r, start = flight["record"], flight["start"]
        t = r["time"] - start
        keep = t >= -1.5
        line, = ax_h.plot(t[keep], np.degrees(r["mean_heading"][keep]), lw=1.6, label=label)
        ax_h.plot(t[keep], np.degrees(r["heading"][keep]), lw=0.5, alpha=0.5, color=line.get_color())
        ax_u.step(t[keep], r["turn"][keep], where="pre", color=line.get_color(), lw=1.2, label=label)
        ax_p.plot(r["x"], r["y"], color=line.get_color(), lw=1.0, label=label)
    ax_h.axhline(target, color="k", lw=0.6)
    ax_h.axhspan(target - 5, target + 5, color="0.9")
    ax_h.set(xlabel="time from the manoeuvre's start (s)", ylabel="heading (deg): thick, mean over the last period",
             title=f"Turn to +{target:.0f} degrees on the plant (co-simulation FMU)")
    ax_h.legend(fontsize=8)
    ax_u.set(xlabel="time from the manoeuvre's start (s)", ylabel="gait.turn_curvature (1/m)",
             title="Commands: optimal (one value per gait period) and PI")
    ax_p.set(xlabel="x (m)", ylabel="y (m)", title="Paths (from the start of the run)")
    ax_p.set_aspect("equal", adjustable="datalim")
    if "_depth_flight" not in result:
        ax_z.set_visible(False)
        fig.tight_layout()
        fig.savefig(path, dpi=100)
        plt.close(fig)
        return
    flight, zt = result["_depth_flight"], result["_z_target"]
    r, start = flight["record"], flight["start"]
    t = r["time"] - start
    keep = t >= -1.5
    ax_z.plot(t[keep], r["mean_z"][keep], lw=1.6, label="depth, period mean")
    ax_z.plot(t[keep], r["z"][keep], lw=0.5, alpha=0.6, label="depth")
    ax_z.axhline(zt, color="k", lw=0.6)
    ax_z.step(t[keep], 0.1 * r["dive"][keep], where="pre", lw=1.0, label="0.1 x gait.dive_curvature (1/m)")
    ax_z.set(xlabel="time from the manoeuvre's start (s)", ylabel="z (m)",
             title=f"(c) depth change of {result['c_depth']['depth_change_m']} m holding the heading")
    ax_z.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", default=str(hc.DEFAULT_FMU))
    parser.add_argument("--out", default="out")
    parser.add_argument("--quick", action="store_true", help="small problems, for the tests")
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    result = run(args.fmu, args.quick)
    plot(result, out / "optimal_turn.png")
    public = {k: v for k, v in result.items() if not k.startswith("_")}
    (out / "optimal_turn.json").write_text(json.dumps(public, indent=2))
    for key in ("a_min_time", "b_least_energy"):
        if key in public:
            print(key, json.dumps(public[key]["plant"]), f"IPOPT {public[key]['iterations']} iterations,",
                  f"{public[key]['wall_s']:.1f} s")
    print("pi", json.dumps(public["pi"]["plant"]))
    if "c_depth" in public:
        print("c_depth", json.dumps(public["c_depth"]["plant"]),
              f"IPOPT {public['c_depth']['iterations']} iterations")
    return result


if __name__ == "__main__":
    main()
