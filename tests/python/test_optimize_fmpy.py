"""examples/optimize_fmpy.py: the gait optimisation through the FMU with fmpy and scipy.

Uses the `fmu_path` and `eel_binary` fixtures of conftest.py. Coarse settings
(40 cells, rel_tol 1e-5) keep each simulation to milliseconds.
"""
import importlib.util
import json
import math
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("optimize_fmpy", ROOT / "examples" / "optimize_fmpy.py")
optimize_fmpy = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(optimize_fmpy)

COARSE = dict(cells=40, rel_tol=1e-5)


def test_fmu_evaluation_equals_the_rust_evaluation_of_eel_optimize(fmu_path, eel_binary, tmp_path):
    """Same design, settings and stepping (one period per step from the same warm
    start): the FMU and the library must agree to round-off (1e-12 relative)."""
    subprocess.run([eel_binary, "optimize", "--population", "4", "--generations", "1", "--simplex-evals", "5",
                    "--cells", "40", "--rel-tol", "1e-5", "--out", tmp_path],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rust = json.loads((tmp_path / "result.json").read_text())["initial"]
    evaluator = optimize_fmpy.FmuEvaluator(fmu_path, optimize_fmpy.Settings(**COARSE))
    try:
        fmu = evaluator.evaluate(optimize_fmpy.INITIAL)
    finally:
        evaluator.close()
    assert fmu.status == rust["status"] == "converged"
    for key, value in (("efficiency", fmu.efficiency), ("speed_body_lengths", fmu.mean_speed),
                       ("strouhal", fmu.strouhal)):
        assert value == pytest.approx(rust[key], rel=1e-12), key


def test_short_nelder_mead_raises_efficiency_inside_the_bounds(fmu_path):
    initial, best, result, history = optimize_fmpy.optimise(fmu_path, maxfev=30,
                                                            settings=optimize_fmpy.Settings(**COARSE))
    assert initial.status == best.status == "converged"
    assert best.efficiency > initial.efficiency + 0.05
    assert all(lo <= x <= hi for lo, x, hi in zip(optimize_fmpy.LOWER, best.design, optimize_fmpy.UPPER))
    assert 5 <= len(history) <= 31  # the cache: scipy's calls, each distinct design once
    assert len({e.design for e in history}) == len(history)


def test_refused_and_unconverged_designs_are_infeasible(fmu_path):
    refused = optimize_fmpy.FmuEvaluator(fmu_path, optimize_fmpy.Settings(cells=3))
    slow = optimize_fmpy.FmuEvaluator(fmu_path, optimize_fmpy.Settings(warm_start_speed=0.0, max_cycles=4,
                                                                         **COARSE))
    try:
        failed = refused.evaluate(optimize_fmpy.INITIAL)
        unconverged = slow.evaluate(optimize_fmpy.INITIAL)
    finally:
        refused.close()
        slow.close()
    assert failed.status == "failed" and failed.message
    assert unconverged.status == "not_converged" and unconverged.cycles == 4
    assert not math.isnan(unconverged.efficiency)  # kept for the record...
    assert optimize_fmpy.loss(failed) == optimize_fmpy.loss(unconverged) == math.inf  # ...but never scored
