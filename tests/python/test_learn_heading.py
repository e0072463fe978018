"""examples/learn_heading.py: CMA-ES training of a small policy on EelSwimmer/Heading-v0
with its rollouts on a Dask LocalCluster (a short run), and the committed policy
(examples/policy_heading.npz, trained by the full run) against the PI controller of
heading_control.py on the comparison episode, with the same reward."""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))
import heading_control as hc  # noqa: E402
import learn_heading as lh  # noqa: E402

POLICY = Path(__file__).resolve().parents[2] / "examples" / "policy_heading.npz"


def test_a_short_training_run_on_dask_learns_and_is_deterministic(fmu_path, tmp_path):
    runs = [lh.main(["--fmu", fmu_path, "--out", str(tmp_path / f"run{k}"), "--quick", "--workers", str(w)])
            for k, w in enumerate((1, 2))]
    for r in runs:
        assert r["generations"] == 2 and r["evaluations"] == 12
        assert (tmp_path / "run0" / "learn_heading.png").stat().st_size > 10_000
    assert runs[0]["curve"][-1]["best_return"] == runs[1]["curve"][-1]["best_return"], \
        "the same seed gives the same training, whatever the number of workers"
    first = np.load(tmp_path / "run0" / "policy.npz")["parameters"]
    second = np.load(tmp_path / "run1" / "policy.npz")["parameters"]
    assert first.tobytes() == second.tobytes()


@pytest.fixture(scope="module")
def comparison(fmu_path):
    fmu_bytes = Path(fmu_path).read_bytes()
    env = lh.environment(fmu_bytes, lh.EVALUATION_SECONDS)
    policy = lh.Policy(np.load(POLICY)["parameters"])
    learned = lh.rollout(env, lambda o, _i: policy(o), setpoints=lh.EVALUATION)
    design = hc.design(hc.identify(fmu_path))
    pi = lh.rollout(env, lh.pi_controller(design, env.unwrapped.control_step), setpoints=lh.EVALUATION)
    return lh.metrics(learned), lh.metrics(pi)


def test_the_committed_policy_beats_the_pi_controller_on_the_same_reward(comparison):
    learned, pi = comparison
    assert learned["return"] > pi["return"], (learned, pi)
    assert learned["actuation_energy_J"] < pi["actuation_energy_J"]


def test_the_committed_policy_settles_sooner_after_each_turn(comparison):
    """Settled: the heading averaged over the last gait period within 5 degrees of the
    set-point from then on (heading_control.py's measure)."""
    learned, pi = comparison
    for ours, theirs in zip(learned["time_within_5deg_s"], pi["time_within_5deg_s"]):
        assert ours is not None and theirs is not None and ours < theirs, (learned, pi)
