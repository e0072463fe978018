"""examples/sweep.py: grid points run as Dask tasks on a 2-worker LocalCluster give
exactly the values of the same runs made one after another in this process."""
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))
import sweep  # noqa: E402

FREQUENCIES = [1.0, 1.5]
AMPLITUDES = [0.06, 0.10]
DURATION = 3.0  # s: short runs, warm-started
PASSES = 1


@pytest.fixture(scope="module")
def fmu_bytes(fmu_path):
    return Path(fmu_path).read_bytes()


@pytest.fixture(scope="module")
def points():
    return sweep.grid(FREQUENCIES, AMPLITUDES, [1.0])


@pytest.fixture(scope="module")
def sequential(points, fmu_bytes):
    return sweep.run_sequential(points, fmu_bytes, DURATION, passes=PASSES)


@pytest.fixture(scope="module")
def cluster():
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as c:
        yield c


@pytest.fixture(scope="module")
def distributed(points, fmu_bytes, cluster):
    from dask.distributed import Client

    with Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        return sweep.run_dask(points, fmu_bytes, client, DURATION, passes=PASSES)


def test_dask_results_equal_sequential_runs(sequential, distributed):
    assert len(distributed) == len(sequential) == 4
    assert distributed == sequential  # dataclass equality: every float bit for bit


def test_results_come_back_in_grid_order(points, distributed):
    assert [(r.frequency, r.amplitude, r.wavelength) for r in distributed] == \
        [(p.frequency, p.amplitude, p.wavelength) for p in points]


def test_speed_grows_with_frequency_and_amplitude(sequential):
    by = {(r.frequency, r.amplitude): r for r in sequential}
    assert all(r.cycles >= 2 for r in sequential)
    for a in AMPLITUDES:
        assert by[(1.5, a)].mean_speed > by[(1.0, a)].mean_speed
    for f in FREQUENCIES:
        assert by[(f, 0.10)].mean_speed > by[(f, 0.06)].mean_speed
    assert all(0.0 < r.efficiency < 1.0 for r in sequential)


def _grid_args(fmu_path, out):
    return ["--fmu", fmu_path, "--out", str(out),
            "--frequencies", ",".join(map(str, FREQUENCIES)),
            "--amplitudes", ",".join(map(str, AMPLITUDES)),
            "--duration", str(DURATION), "--passes", str(PASSES)]


def test_main_on_an_existing_scheduler_equals_sequential_runs(fmu_path, sequential, cluster,
                                                              tmp_path):
    results = sweep.main(_grid_args(fmu_path, tmp_path) + ["--scheduler", cluster.scheduler_address])
    assert results == sequential


def test_main_writes_a_csv_that_reads_back_and_a_png(fmu_path, sequential, tmp_path):
    results = sweep.main(_grid_args(fmu_path, tmp_path) + ["--sequential"])
    assert results == sequential
    assert sweep.read_csv(tmp_path / "sweep.csv") == sequential
    assert (tmp_path / "sweep.png").read_bytes()[:4] == b"\x89PNG"
