"""examples/depth_control.py: identification, design and the two closed loops (depth by
`gait.dive_curvature`, heading by `gait.turn_curvature`) through the FMU stepped from fmpy."""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))
import depth_control as dc  # noqa: E402

# Stated limits. After each set-point change (t = 4 s: z = -0.5 m and +90 degrees;
# t = 22 s: z = -0.2 m) the nose depth is within 5 cm of its set-point and stays there
# within DEPTH_LIMIT, the heading within 5 degrees within HEADING_LIMIT. Measured when
# written: depth 9.9 s and 16.8 s, heading 8.9 s and 0 s (it stays in its band while the
# swimmer climbs).
DEPTH_LIMIT = 20.0  # s
HEADING_LIMIT = 12.0  # s
ROLL_LIMIT = 25.0  # degrees: the cascade must not drive the roll (measured about 16)


@pytest.fixture(scope="module")
def summary(fmu_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("depth")
    result = dc.main(["--fmu", fmu_path, "--out", str(out)])
    result["png"] = out / "depth_control.png"
    return result


def test_identified_signs_follow_the_conventions(summary):
    # K_dive > 0 dives: the pitch (nose up positive) is driven down; a nose-up pitch climbs.
    m = summary["depth_model"]
    assert m["b"] < 0
    assert 0.3 < m["depth_gain"] < 1.0  # close to the swimming speed, about 0.7 m/s
    assert summary["heading_model"]["gain"] < 0


def test_the_loops_barely_couple_in_identification(summary):
    # The dive pulse turns the heading by well under a degree; the level turn stays level.
    assert abs(np.degrees(summary["depth_model"]["heading_change"])) < 1.0
    assert abs(summary["turn_coupling"]["depth_change"]) < 1e-6


def test_depth_and_heading_settle_within_their_bands(summary):
    depth = summary["settling"]["depth"]
    heading = summary["settling"]["heading"]
    assert len(depth) == len(heading) == 3
    for ts in depth:
        assert ts is not None and ts <= DEPTH_LIMIT, depth
    for ts in heading:
        assert ts is not None and ts <= HEADING_LIMIT, heading


def test_commands_respect_their_bounds_and_the_roll_stays_small(summary):
    assert summary["max_abs_dive"] <= dc.DIVE_MAX + 1e-12
    assert summary["max_abs_turn"] <= dc.hc.U_MAX + 1e-12
    assert summary["max_abs_pitch_setpoint"] <= dc.PITCH_MAX + 1e-12
    assert summary["max_abs_roll_deg"] < ROLL_LIMIT


def test_writes_a_png(summary):
    data = summary["png"].read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_settling_times_detect_a_depth_that_never_arrives():
    t = np.arange(0, 10, 0.05)
    z = np.zeros_like(t)
    assert dc.hc.segment_settling(t, z, [0.0, -0.5], [0.0, 5.0], 0.05) == [0.0, None]
    z[t >= 7.0] = -0.48
    assert dc.hc.segment_settling(t, z, [0.0, -0.5], [0.0, 5.0], 0.05) == [0.0, pytest.approx(2.0)]
