"""examples/optimal_turn.py and examples/mpc.py in their short versions: multiple
shooting with CasADi and IPOPT on the Model Exchange FMU, the commands flown on the
Co-Simulation FMU."""
import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))
import mpc  # noqa: E402
import optimal_turn  # noqa: E402
import shooting as sh  # noqa: E402


@pytest.fixture(scope="module")
def turn(fmu_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("optimal_turn")
    result = optimal_turn.main(["--fmu", fmu_path, "--out", str(out), "--quick"])
    result["png"] = out / "optimal_turn.png"
    return result


def test_the_optimal_turn_solves_and_its_command_respects_the_bound(turn):
    a = turn["a_min_time"]
    assert a["status"] == "Solve_Succeeded", a["status"]
    commands = np.array(a["commands"])
    assert commands.shape == (turn["horizon_periods"], 2)
    assert np.all(np.abs(commands[:, 0]) <= sh.U_MAX + 1e-6)
    assert np.all(commands[:, 1] == 0.0), "no dive in the planar turn"
    assert commands[0, 0] < -0.5, "a left turn (heading up) takes a negative curvature first"


def test_the_plant_flies_the_planned_turn(turn):
    """The plan's per-period mean headings (40-cell model, RK4) against what the
    100-cell co-simulation FMU does with the same command: the model's mismatch."""
    a = turn["a_min_time"]
    target = turn["target_deg"]
    planned_last = math.degrees(a["model_means"][-1][0])
    assert abs(planned_last - target) <= 4.0 + 1e-6
    flown = a["plant"]["final_mean_heading_deg"]
    assert abs(flown - planned_last) < 2.0, (flown, planned_last)
    assert a["plant"]["time_within_5deg"] is not None


def test_the_pi_controller_flies_the_same_turn_for_comparison(turn):
    pi = turn["pi"]["plant"]
    assert pi["time_within_5deg"] is not None
    assert pi["actuation_energy_J"] > 0
    assert turn["png"].stat().st_size > 10_000


def test_the_mpc_follows_the_first_leg_within_its_cross_track_bound(fmu_path, tmp_path):
    result = mpc.main(["--fmu", fmu_path, "--out", str(tmp_path), "--quick"])
    assert result["control_steps"] == 6
    for s in result["solves"]:
        assert abs(s["turn"]) <= sh.U_MAX + 1e-6 and abs(s["dive"]) <= sh.DIVE_MAX + 1e-6
        assert s["status"] in ("Solve_Succeeded", "Solved_To_Acceptable_Level", "Maximum_Iterations_Exceeded")
    assert result["cross_track_max_m"] < 0.1
    assert (tmp_path / "mpc.png").stat().st_size > 10_000
