"""examples/heading_control.py: identification, PI design and closed-loop tracking of
the heading through the FMU stepped from fmpy."""
import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))
import heading_control as hc  # noqa: E402

# Stated settling limits: after each set-point change the heading (raw, with its
# beat oscillation of about +-2 degrees) is within 5 degrees of the set-point and
# stays there within RAW_LIMIT; the period-mean heading the controller sees within MEAN_LIMIT.
RAW_LIMIT = 10.0  # s
MEAN_LIMIT = 6.0  # s


@pytest.fixture(scope="module")
def summary(fmu_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("heading")
    result = hc.main(["--fmu", fmu_path, "--out", str(out)])
    result["png"] = out / "heading_control.png"
    return result


def test_identified_gain_turns_clockwise_for_positive_curvature(summary):
    # docs/model.md: K_turn = 0.5 1/m turns the heading by -0.30 rad per 0.75 s cycle,
    # i.e. about -0.8 rad/s per 1/m.
    gain = summary["model"]["gain"]
    assert -1.2 < gain < -0.5


def test_design_meets_its_phase_margin_with_a_stable_loop(summary):
    d = summary["design"]
    assert d["phase_margin"] == pytest.approx(hc.PHASE_MARGIN, abs=0.5)
    assert d["gain_margin_db"] > 6.0
    assert d["kp"] < 0  # negative plant gain, negative controller gain


def test_heading_settles_within_5_degrees_of_each_setpoint(summary):
    raw = summary["settling_time_heading"]
    mean = summary["settling_time_mean_heading"]
    assert len(raw) == 3
    for ts in raw:
        assert ts is not None and ts <= RAW_LIMIT
    for ts in mean:
        assert ts is not None and ts <= MEAN_LIMIT


def test_turn_command_respects_its_bound(summary):
    assert summary["max_abs_turn"] <= hc.U_MAX + 1e-12


def test_writes_a_png(summary):
    data = summary["png"].read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_settling_time_detects_a_heading_that_never_arrives():
    t = np.arange(0, 10, 0.05)
    rec = {"time": t, "heading": np.zeros_like(t)}
    assert hc.settling_times(rec, [(0.0, 0.0), (5.0, 90.0)]) == [0.0, None]
    rec["heading"][t >= 7.0] = math.radians(88.0)
    assert hc.settling_times(rec, [(0.0, 0.0), (5.0, 90.0)]) == [0.0, pytest.approx(2.0)]
