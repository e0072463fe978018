"""examples/pareto.py: NSGA-II fronts of speed and eta_f through the FMU on Dask.

The efficient end of law 1's front is compared with a live `eel optimize` run (its
defaults) made in this session; the front's shape, the CSVs, the seed and the worker
count are checked on short runs. Uses the `fmu_path` and `eel_binary` fixtures.
"""
import sys
from dataclasses import replace
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))
import pareto  # noqa: E402

# Short runs of both laws for the determinism checks (pareto.QUICK: 16 x 8).
QUICK = pareto.QUICK


@pytest.fixture(scope="module")
def fmu_bytes(fmu_path):
    return Path(fmu_path).read_bytes()


def _cluster(workers):
    from dask.distributed import LocalCluster

    return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                        dashboard_address=None)


@pytest.fixture(scope="module")
def client2():
    from dask.distributed import Client

    with _cluster(2) as cluster, Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        yield client


@pytest.fixture(scope="module")
def eel_optimum(eel_binary, tmp_path_factory):
    return pareto.eel_optimum(eel_binary, tmp_path_factory.mktemp("eel"))


@pytest.fixture(scope="module")
def short_law1(client2, fmu_bytes):
    """pareto.SHORT (40 x 30) on law 1: the cheapest run measured to reach 1 %."""
    return pareto.run(client2, fmu_bytes, pareto.SHORT, laws=(1,))


@pytest.fixture(scope="module")
def quick_2_workers(client2, fmu_bytes):
    return pareto.run(client2, fmu_bytes, QUICK)


def test_efficient_end_reaches_eel_optimize_within_one_percent(short_law1, eel_optimum):
    assert eel_optimum["status"] == "converged"
    best = max(short_law1.fronts[1], key=lambda e: e.efficiency)
    target = eel_optimum["efficiency"]
    assert abs(best.efficiency - target) <= 0.01 * target, (best, target)


def test_paper_initial_gait_swims_as_in_eel_optimize(short_law1, eel_binary, tmp_path):
    """The evaluation mirrors eel optimize's: the paper's initial gait (eel optimize's
    `initial` entry) comes out bit for bit."""
    import json
    import subprocess

    subprocess.run([eel_binary, "optimize", "--population", "4", "--generations", "1",
                    "--simplex-evals", "5", "--out", tmp_path], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rust = json.loads((tmp_path / "result.json").read_text())["initial"]
    ours = short_law1.paper["initial"]
    assert ours.status == rust["status"] == "converged"
    assert ours.efficiency == rust["efficiency"]
    assert ours.speed == rust["speed_body_lengths"]


def _assert_non_dominated(front):
    assert len(front) >= 3
    assert all(e.feasible for e in front)
    for a in front:
        assert not any(pareto.dominates(b, a) for b in front), a
    speeds = [e.speed for e in front]
    etas = [e.efficiency for e in front]
    # Sorted by speed, a non-dominated set trades efficiency for it.
    assert speeds == sorted(speeds)
    assert all(x > y for x, y in zip(etas, etas[1:]))


def test_fronts_are_non_dominated(short_law1, quick_2_workers):
    _assert_non_dominated(short_law1.fronts[1])
    for front in quick_2_workers.fronts.values():
        _assert_non_dominated(front)


def test_fronts_stay_inside_their_bounds(short_law1, quick_2_workers):
    for outcome in (short_law1, quick_2_workers):
        for n, front in outcome.fronts.items():
            law = pareto.LAWS[n]
            for e in front:
                assert all(lo <= x <= hi for lo, x, hi in zip(law.lower, e.design, law.upper))


def test_same_seed_gives_the_same_front(client2, fmu_bytes, quick_2_workers):
    again = pareto.run(client2, fmu_bytes, QUICK)  # a fresh cache: every design rerun
    assert again.fronts == quick_2_workers.fronts  # every float bit for bit
    other = pareto.run(client2, fmu_bytes, replace(QUICK, seed=QUICK.seed + 1), laws=(1,))
    assert other.fronts[1] != quick_2_workers.fronts[1]  # the seed does matter


def test_one_and_two_workers_give_the_same_front(fmu_bytes, quick_2_workers):
    from dask.distributed import Client

    with _cluster(1) as cluster, Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 1
        one = pareto.run(client, fmu_bytes, QUICK)
    assert one.fronts == quick_2_workers.fronts
    assert one.evaluations == quick_2_workers.evaluations


def test_failed_and_unconverged_designs_are_infeasible(client2, fmu_bytes):
    """A design the FMU refuses (3 cells) and one that cannot stabilise in 4 cycles get
    the constraint g = 1, whatever numbers they carry."""
    import numpy as np

    for settings in (pareto.Settings(cells=3), pareto.Settings(max_cycles=4, warm_start_speed=0.0)):
        evaluator = pareto.DaskEvaluator(client2, fmu_bytes, settings)
        problem = pareto._problem(pareto.LAW1, evaluator)
        out = problem.evaluate(np.array([pareto.PAPER_INITIAL]), return_as_dictionary=True)
        (result,) = evaluator.cache.values()
        assert result.status == ("failed" if settings.cells == 3 else "not_converged")
        assert out["G"][0, 0] > 0


def test_a_design_that_leaves_the_envelope_is_infeasible(client2, fmu_bytes):
    """A law-4 gait with large curvatures on the rear half at 2 Hz (the fast end of a
    front run without the envelope constraint) swims faster than 2 L/s, above the
    model's calibration: the FMU warns, and the design gets g = 1; the paper's initial
    gait stays inside."""
    import numpy as np

    evaluator = pareto.DaskEvaluator(client2, fmu_bytes, pareto.Settings())
    problem = pareto._problem(pareto.LAW4, evaluator)
    fast = (0.1, 0.0, 1.2, 4.2, 4.5, 4.2, 0.4, 4.3, 2.0)
    extreme = np.array([fast, pareto.LAW4.initial])
    out = problem.evaluate(extreme, return_as_dictionary=True)
    statuses = [evaluator.cache[k].status for k in evaluator.cache]
    assert sorted(statuses) == ["converged", "outside_envelope"], statuses
    assert out["G"][0, 0] > 0 and out["G"][1, 0] < 0


def test_main_writes_the_csvs_and_the_picture(fmu_path, eel_binary, client2, tmp_path):
    outcome = pareto.main(["--fmu", fmu_path, "--eel", str(eel_binary), "--out", str(tmp_path),
                           "--quick", "--scheduler", client2.scheduler.address])
    for n in (1, 4):
        header, rows = pareto.read_front(tmp_path / f"pareto_law{n}.csv")
        assert header == list(pareto.LAWS[n].names) + ["speed_body_lengths_per_s", "efficiency"]
        front = outcome.fronts[n]
        assert rows.shape == (len(front), len(header))
        assert rows[:, -2].tolist() == [e.speed for e in front]
        assert rows[:, -1].tolist() == [e.efficiency for e in front]
        assert rows[:, :-2].tolist() == [list(e.design) for e in front]
    assert pareto.LAWS[4].names[-1] == "frequency_hz" and len(pareto.LAWS[4].names) == 9
    assert (tmp_path / "pareto.png").stat().st_size > 10_000
    assert outcome.eel["status"] == "converged"
