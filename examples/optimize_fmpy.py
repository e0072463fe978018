"""A short scipy Nelder-Mead on the paper's gait-optimisation problem, through the FMU.

The same design cycle as `eel optimize` (paper section 3.1), but with the model
driven as any FMI 2.0 master drives EelSwimmer.fmu: for each design
D = (A, alpha, lambda, T) of gait law 1, a fresh instance starts straight at a
warm-start speed, is stepped half a period at a time until the cycle mean speed
changes by less than 0.1 % between consecutive cycles (docs/model.md §8),
and the last cycle's eta_f is the merit. A failed step or an unconverged gait is
infeasible (+inf to the minimiser), never a normal value.

    python examples/optimize_fmpy.py [--fmu target/fmu/EelSwimmer.fmu] [--maxfev 40]

Needs fmpy and scipy (tests/python/requirements.txt).
"""
import argparse
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from eelswimmer import Swimmer

# Paper table 1: bounds and initial design, in the order A (m), alpha, lambda (m), T (s).
LOWER = (0.05, 2.5, 0.5, 0.5)
UPPER = (0.12, 3.5, 1.5, 1.0)
INITIAL = (0.08, 3.0, 1.0, 0.75)
NAMES = ("A (m)", "alpha", "lambda (m)", "T (s)")


@dataclass
class Settings:
    """The same defaults as the Rust `EvaluationSettings`."""
    cells: int = 100
    rel_tol: float = 1e-6
    warm_start_speed: float = 0.6  # m/s
    tolerance: float = 1e-3  # relative change of the cycle mean speed
    min_cycles: int = 3
    max_cycles: int = 60


@dataclass
class Evaluation:
    design: tuple
    status: str  # "converged", "not_converged" or "failed"
    cycles: int
    mean_speed: float = math.nan  # m/s
    efficiency: float = math.nan
    strouhal: float = math.nan
    message: str = ""


class FmuEvaluator:
    """Simulates designs through the FMU (one eelswimmer.Swimmer each), caching
    identical designs."""

    def __init__(self, fmu_path, settings=None):
        self.settings = settings or Settings()
        self.fmu_path = fmu_path
        self.cache = {}
        self.history = []

    def close(self):
        """Nothing to release: each design's instance is freed after its run (the
        unzipped FMU is the package's one shared folder)."""

    def evaluate(self, design):
        key = tuple(float(x) for x in design)
        if key not in self.cache:
            self.cache[key] = self._simulate(key)
            self.history.append(self.cache[key])
        return self.cache[key]

    def _simulate(self, design):
        amplitude, alpha, wavelength, period = design
        s = self.settings
        start = {"gait.law": 1, "solver.cells": s.cells, "solver.rel_tol": s.rel_tol,
                 "initial.speed": s.warm_start_speed, "gait.amplitude": amplitude, "gait.alpha": alpha,
                 "gait.wavelength": wavelength, "gait.frequency": 1.0 / period}
        try:
            with Swimmer(start, fmu=self.fmu_path, instance_name="optimize") as swimmer:
                return self._swim(swimmer, design)
        except Exception as e:  # fmpy raises on fmi2Error/fmi2Discard: the design failed
            return Evaluation(design, "failed", 0, message=str(e))

    def _swim(self, swimmer, design):
        """Half a period per doStep until a cycle closes, as `Swimmer::swim_until_stable`
        in the Rust evaluation (so no step can close two cycles)."""
        s = self.settings
        half_period = 0.5 * design[3]
        metrics = ("cycle.mean_speed", "cycle.efficiency", "cycle.strouhal")
        seen, previous = 0, None
        while True:
            swimmer.step(half_period)
            cycles = swimmer["cycle.count"]
            if cycles == seen:
                continue
            seen = cycles
            speed, eta, st = swimmer.get(metrics)
            change = math.inf if previous is None else abs((speed - previous) / speed)
            previous = speed
            if change <= s.tolerance and speed > 0.0 and cycles >= s.min_cycles:
                return Evaluation(design, "converged", cycles, speed, eta, st)
            if cycles >= s.max_cycles:
                return Evaluation(design, "not_converged", cycles, speed, eta, st)


def loss(evaluation):
    """Minus eta_f; +inf (explicitly infeasible) unless converged."""
    return -evaluation.efficiency if evaluation.status == "converged" else math.inf


def optimise(fmu_path, maxfev=40, settings=None):
    """scipy's bounded Nelder-Mead from the paper's initial design, in coordinates
    scaled to the unit box so that one tolerance fits every variable."""
    evaluator = FmuEvaluator(fmu_path, settings)
    lo, hi = np.array(LOWER), np.array(UPPER)
    to_design = lambda u: tuple(lo + np.clip(u, 0.0, 1.0) * (hi - lo))
    u0 = (np.array(INITIAL) - lo) / (hi - lo)
    try:
        result = minimize(lambda u: loss(evaluator.evaluate(to_design(u))), u0, method="Nelder-Mead",
                          bounds=[(0.0, 1.0)] * 4,
                          options={"maxfev": maxfev, "xatol": 1e-3, "fatol": 1e-5})
        initial = evaluator.evaluate(INITIAL)
        best = evaluator.evaluate(to_design(result.x))
        return initial, best, result, evaluator.history
    finally:
        evaluator.close()


def print_table(initial, best):
    print(f"{'D':<18}" + "".join(f"{n:>12}" for n in NAMES))
    for name, row in (("lower bounds", LOWER), ("upper bounds", UPPER),
                      ("initial values", initial.design), ("optimised values", best.design)):
        print(f"{name:<18}" + "".join(f"{x:>12.4f}" for x in row))
    print(f"\n{'gait':<18}{'eta_f':>10}{'speed (L/s)':>14}{'St':>10}{'status':>16}")
    for name, e in (("initial", initial), ("optimised", best)):
        # The default body is 1 m long, so m/s = L/s.
        print(f"{name:<18}{e.efficiency:>10.4f}{e.mean_speed:>14.4f}{e.strouhal:>10.4f}{e.status:>16}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", default="target/fmu/EelSwimmer.fmu")
    parser.add_argument("--maxfev", type=int, default=40, help="simulations allowed to Nelder-Mead")
    parser.add_argument("--cells", type=int, default=Settings.cells)
    parser.add_argument("--rel-tol", type=float, default=Settings.rel_tol)
    args = parser.parse_args()
    initial, best, result, history = optimise(args.fmu, args.maxfev, Settings(cells=args.cells, rel_tol=args.rel_tol))
    print_table(initial, best)
    print(f"\n{len(history)} distinct designs simulated; scipy: {result.message}")


if __name__ == "__main__":
    main()
