"""The eelswimmer package (python/): finding the FMU, the named co-simulation wrapper,
FMU-state save and restore, and the state-vector helpers that CasADi users need."""
import math

import casadi as ca
import numpy as np
import pytest

from eelswimmer import FmuNotFound, Swimmer, find_fmu
from eelswimmer import casadi as ec


def test_find_fmu_takes_a_path_the_environment_or_the_build_and_says_where_it_looked(fmu_path, tmp_path,
                                                                                       monkeypatch):
    assert find_fmu(fmu_path).samefile(fmu_path)
    monkeypatch.setenv("EELSWIMMER_FMU", fmu_path)
    assert find_fmu().samefile(fmu_path)
    monkeypatch.delenv("EELSWIMMER_FMU")
    monkeypatch.chdir(tmp_path)
    with pytest.raises(FmuNotFound, match="cargo run --release -p fmu-build"):
        find_fmu()
    with pytest.raises(FmuNotFound, match="no such FMU"):
        find_fmu(tmp_path / "missing.fmu")
    with pytest.raises(ValueError, match="FMI 2 or FMI 3"):
        find_fmu(version=1)


def test_named_values_steps_and_refusals(fmu_path):
    with Swimmer({"initial.speed": 0.75, "gait.frequency": 1.2}, fmu=fmu_path) as s:
        assert s["gait.frequency"] == 1.2
        s.step(0.5)
        s.set({"gait.turn_curvature": 0.4})
        s.advance_to(2.0)
        assert s.time == pytest.approx(2.0)
        heading, x = s.get(["head.heading", "head.x"])
        assert x > 1.0
        assert isinstance(s["cycle.count"], int) and s["cycle.count"] >= 1
        with pytest.raises(KeyError, match="not.a.variable"):
            s["not.a.variable"]
        with pytest.raises(ValueError, match="gait.amplitude"):
            s.set({"gait.amplitude": -5.0})
        assert s.get(["head.heading"])[0] == heading, "a refused set changed nothing"


def test_saved_states_restore_bit_for_bit_in_the_same_and_another_instance(fmu_path):
    with Swimmer(fmu=fmu_path) as a, Swimmer(fmu=fmu_path) as b:
        a.advance_to(1.5)
        saved = a.save()
        blob = a.serialize(saved)
        a.set({"gait.turn_curvature": -0.5})
        a.advance_to(3.0)
        first = a.continuous_state()
        a.restore(saved)
        assert a.time == 1.5
        a.set({"gait.turn_curvature": -0.5})
        a.advance_to(3.0)
        assert a.continuous_state().tobytes() == first.tobytes()
        b.restore(b.deserialize(blob))
        b.set({"gait.turn_curvature": -0.5})
        b.advance_to(3.0)
        assert b.continuous_state().tobytes() == first.tobytes()
        a.free(saved)


def test_the_heading_from_the_state_vector_is_the_fmus_output(fmu_path):
    with Swimmer({"initial.heading": 2.8, "initial.speed": 0.6}, fmu=fmu_path) as s:
        s.set({"gait.turn_curvature": -0.8})
        for _ in range(20):
            s.step(0.2)
            x = ca.DM(s.continuous_state())
            reference = s["head.heading"]
            assert float(ec.heading_of(x, reference)) == pytest.approx(reference, abs=1e-12)
            nose = np.array(ec.nose_direction(x)).ravel()
            assert np.linalg.norm(nose) == pytest.approx(1.0)
            assert math.asin(nose[2]) == pytest.approx(s["head.pitch"], abs=1e-12)
        assert s["head.heading"] > math.pi, "the run passed the branch cut of atan2"


def test_the_steady_state_is_the_co_simulation_state_after_that_many_beats(fmu_path):
    x, t = ec.steady_state(4, {"initial.speed": 0.75}, fmu_path)
    assert t == pytest.approx(3.0)
    with Swimmer({"initial.speed": 0.75}, fmu=fmu_path) as s:
        s.advance_to(3.0)
        assert np.array(x).ravel().tobytes() == s.continuous_state().tobytes()


def test_the_unzipped_fmu_is_one_folder_per_content_shared_by_processes(fmu_path, tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    from eelswimmer import unzipped, unzipped_bytes

    folder = unzipped(fmu_path)
    assert Path(folder, "modelDescription.xml").is_file()
    assert unzipped_bytes(Path(fmu_path).read_bytes()) == folder
    copy = tmp_path / "copy.fmu"
    copy.write_bytes(Path(fmu_path).read_bytes())
    child = subprocess.run([sys.executable, "-c", "import sys, eelswimmer; print(eelswimmer.unzipped(sys.argv[1]))",
                            str(copy)], capture_output=True, text=True, check=True)
    assert child.stdout.strip() == folder, "another process, another path, the same content: the same folder"
