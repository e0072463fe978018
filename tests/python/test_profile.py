"""body.profile (docs/model.md §2.4) through fmpy: a shipped profile selected by
name swims, a table from a file gives the paper's default body back, and a bad
file fails initialisation with fmi2Error and a message naming the file, the
line and the problem."""
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException


def test_body_profile_is_a_fixed_string_parameter_with_an_empty_start(fmu_path):
    md = read_model_description(fmu_path)
    v = next(v for v in md.modelVariables if v.name == "body.profile")
    assert (v.type, v.causality, v.variability, v.valueReference) == ("String", "parameter", "fixed", 41)
    assert v.start == ""


def test_the_shipped_anguilliform_profile_swims(fmu_path):
    plain = simulate_fmu(fmu_path, stop_time=4.0, output_interval=0.05)
    eel = simulate_fmu(fmu_path, stop_time=4.0, output_interval=0.05,
                       start_values={"body.profile": "anguilliform"})
    assert eel["head.x"][-1] > 0.5
    assert eel["cycle.count"][-1] >= 3
    assert abs(eel["head.x"][-1] - plain["head.x"][-1]) > 1e-3, "another body, another swim"


def test_the_default_body_as_a_file_swims_like_the_parametric_one(fmu_path, tmp_path):
    import zipfile

    with zipfile.ZipFile(fmu_path) as z:
        text = z.read("resources/profiles/paper_default.csv")
    table = tmp_path / "paper_default.csv"
    table.write_bytes(text)
    plain = simulate_fmu(fmu_path, stop_time=3.0, output_interval=0.05)
    tabulated = simulate_fmu(fmu_path, stop_time=3.0, output_interval=0.05,
                             start_values={"body.profile": str(table)})
    # crates/physics/tests/profile.rs measures about 1e-4 relative.
    assert tabulated["head.x"][-1] == pytest.approx(plain["head.x"][-1], rel=1e-3)


def test_a_bad_table_gives_fmi2error_with_the_file_the_line_and_the_problem(fmu_path, tmp_path):
    bad = tmp_path / "negative.csv"
    bad.write_text("s,half_width,half_height\n0,0,0\n0.5,-0.02,0.05\n1,0.01,0.04\n")
    messages = []

    def logger(component_environment, instance_name, status, category, message):
        messages.append(message.decode())

    with pytest.raises(FMICallException) as failure:
        simulate_fmu(fmu_path, stop_time=1.0, start_values={"body.profile": str(bad)},
                     logger=logger, debug_logging=False)
    assert "fmi2ExitInitializationMode failed with status 3 (error)" in str(failure.value)
    assert any(f"{bad}, line 3: half_width = -0.02 is negative" in m for m in messages), messages
