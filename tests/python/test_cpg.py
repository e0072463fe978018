"""examples/cpg.py: a chain of coupled phase oscillators (a pythonfmu FMU) drives
EelSwimmer's eight control-point curvatures (gait law 4) in libcosim; the chain locks
into a travelling wave and the swimmer swims forward."""
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))
import cpg  # noqa: E402
import pythonfmu_exit  # noqa: E402

STOP = 8.0  # s: the short mode (the README picture is 20 s)


@pytest.fixture(scope="module")
def run(fmu_path, tmp_path_factory):
    # pythonfmu's export library frees its state twice at process exit
    # (tests/python/pythonfmu_exit.py): released at interpreter exit instead.
    pythonfmu_exit.install()
    out = tmp_path_factory.mktemp("cpg")
    return cpg.main(["--fmu", fmu_path, "--out", str(out), "--stop-time", str(STOP)])


def test_the_cpg_fmu_built_by_pythonfmu_has_one_output_per_control_point(run):
    md = read_model_description(str(run["cpg_fmu"]))
    assert md.generationTool.startswith("PythonFMU")
    outputs = {v.name for v in md.modelVariables if v.causality == "output"}
    assert {f"curvature_{i}" for i in range(1, 9)} <= outputs


def test_the_oscillators_lock_into_the_travelling_wave(run):
    error = run["record"]["phase_error"]
    assert error[0] > 0.5  # they start out of step (1 rad instead of -2 pi / 7)
    assert error[-1] < 1e-3


def test_the_swimmer_receives_a_wave_travelling_tail_wards(run):
    rec = run["record"]
    t, k = rec["time"], rec["curvature"]  # the swimmer's gait.curvature[1..8], as set
    last = t > STOP - 1.0  # the last period (1 Hz)
    amplitude = np.abs(k[last]).max(axis=0)
    # The amplitudes grow from 2 to 8 1/m towards the tail (within the period's sampling).
    assert amplitude == pytest.approx(np.linspace(2.0, 8.0, 8), rel=0.02)
    # Each point lags the one ahead by 2 pi / 7: the phase of each column's fundamental.
    phases = np.angle(np.exp(-2j * np.pi * t[last]) @ k[last])
    lags = np.angle(np.exp(1j * (phases[:-1] - phases[1:])))
    assert lags == pytest.approx(np.full(7, 2.0 * np.pi / 7.0), abs=0.02)


def test_the_swimmer_swims_forward_at_a_sensible_speed(run):
    rec = run["record"]
    # Slower than the wave (f lambda = 1 m/s), and well above a drift.
    assert 0.4 < run["mean_speed"] < 1.0
    assert 0.4 < rec["cycle.mean_speed"][-1] < 1.0
    travelled = math.hypot(rec["head.x"][-1], rec["head.y"][-1])
    assert travelled > 3.0


def test_writes_a_png(run):
    assert Path(run["picture"]).read_bytes()[:4] == b"\x89PNG"
