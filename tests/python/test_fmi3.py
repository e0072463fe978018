"""The FMI 3.0 archive (target/fmu/fmi3/EelSwimmer.fmu, or $EELSWIMMER_FMU3) through
independent importers: fmpy's FMI 3 support (validation, simulate_fmu, FMU states) and
fmi-sim; and "FMI 2 and FMI 3 give the same numbers": the default experiment through
fmpy on both archives, every common output equal bit for bit."""
import os
import subprocess
import zipfile
from xml.etree import ElementTree
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
ARRAYS = {"torque.bending": 500, "torque.pitch_bending": 501, "torque.torsion": 502}


@pytest.fixture(scope="module")
def md3(fmu3_path):
    from fmpy import read_model_description

    return read_model_description(fmu3_path)


# FMI 2.0 folder -> FMI 3.0 folders of the same library (fmu-build/src/targets.rs).
FMI3_FOLDERS = {"linux64": ["x86_64-linux"], "win64": ["x86_64-windows"],
                "aarch64-linux": ["aarch64-linux"], "darwin64": ["aarch64-darwin", "x86_64-darwin"]}


def test_archive_layout_uses_fmi3_platform_names_and_carries_the_icon(fmu_path, fmu3_path):
    """Every library of the FMI 2 archive is in the FMI 3 archive, byte for byte, under
    its FMI 3 folder(s): one build per platform serves both archives."""
    with zipfile.ZipFile(fmu_path) as z2:
        libraries2 = {n.split("/")[1]: z2.read(n) for n in z2.namelist() if n.startswith("binaries/")}
    expected = []
    for folder2 in libraries2:
        for folder3 in FMI3_FOLDERS[folder2]:
            suffix = {"win64": "dll", "darwin64": "dylib"}.get(folder2, "so")
            expected.append((f"binaries/{folder3}/EelSwimmer.{suffix}", libraries2[folder2]))
    with zipfile.ZipFile(fmu3_path) as z:
        names = z.namelist()
        assert names == (["modelDescription.xml"] + [n for n, _ in expected]
                         + ["documentation/index.html", "terminalsAndIcons/icon.png",
                            "resources/profiles/anguilliform.csv",
                            "resources/profiles/paper_default.csv"])
        for name, library in expected:
            assert z.read(name) == library, name
        assert z.read("terminalsAndIcons/icon.png")[:8] == b"\x89PNG\r\n\x1a\n"


def test_fmpy_validates_the_fmi3_archive(fmu3_path):
    from fmpy.validation import validate_fmu

    assert validate_fmu(fmu3_path) == []


def test_the_description_declares_fmi3_co_simulation_and_the_arrays(md3, fmu_path, fmu3_path):
    from fmpy import read_model_description

    md2 = read_model_description(fmu_path)
    assert md3.fmiVersion == "3.0"
    assert md3.instantiationToken == md2.guid
    with zipfile.ZipFile(fmu3_path) as z:
        cs = ElementTree.fromstring(z.read("modelDescription.xml")).find("CoSimulation").attrib
    for flag in ["canGetAndSetFMUState", "canSerializeFMUState",
                 "canHandleVariableCommunicationStepSize"]:
        assert cs[flag] == "true", flag
    assert cs["hasEventMode"] == "false"
    by_name = {v.name: v for v in md3.modelVariables}
    assert by_name["time"].causality == "independent"
    for name, vr in ARRAYS.items():
        v = by_name[name]
        assert (v.valueReference, v.causality, v.shape) == (vr, "output", (9,))
        assert v.declaredType.unit == "N.m"
    assert not any(n.startswith(f"{a}[") for n in by_name for a in ARRAYS), \
        "element rows stay FMI 2 only"
    outputs = {u.variable.name for u in md3.outputs}
    assert set(ARRAYS) <= outputs


def _run(path, outputs, **kwargs):
    from fmpy import simulate_fmu

    return simulate_fmu(path, output=outputs, output_interval=0.01, **kwargs)


# A gait change at 5 s (a repeated time makes a step): slower beat and a turn.
SCHEDULE = np.array([(0, 4 / 3, 0), (5, 4 / 3, 0), (5, 1.0, 0.5), (10, 1.0, 0.5)],
                    dtype=[("time", float), ("gait.frequency", float),
                           ("gait.turn_curvature", float)])


@pytest.mark.parametrize("experiment", [
    pytest.param({}, id="default experiment, 0 to 20 s"),
    pytest.param({"stop_time": 10.0, "input": SCHEDULE}, id="gait change at 5 s"),
])
def test_fmi2_and_fmi3_give_the_same_numbers_bit_for_bit(fmu_path, fmu3_path, md3, output_names,
                                                         experiment):
    """The same experiment through fmpy on both archives, 10 ms steps."""
    outputs3 = [v.name for v in md3.modelVariables if v.causality == "output"]
    r2 = _run(fmu_path, output_names, **experiment)
    r3 = _run(fmu3_path, outputs3, **experiment)
    assert len(r2) == len(r3) == round(experiment.get("stop_time", 20.0) / 0.01) + 1
    assert np.array_equal(r2["time"], r3["time"])
    compared = 0
    for name in output_names:
        if "[" in name:
            base, index = name[:-1].split("[")
            fmi3 = r3[base][:, int(index) - 1]
        else:
            fmi3 = r3[name]
        a = np.ascontiguousarray(r2[name], dtype=np.float64)
        b = np.ascontiguousarray(fmi3, dtype=np.float64)
        assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), name
        compared += 1
    assert compared == len(output_names) > 50
    if "input" in experiment:
        heading = r3["head.heading"]
        assert abs(heading[-1] - heading[r3["time"] == 5.0][0]) > 0.5, "the inputs reached the model"
    assert np.ptp(r3["torque.bending"]) > 0, "the arrays carry the moments, not zeros"


def test_fmpy_fmu_state_serialised_and_restored_repeats_the_run(fmu3_path, md3, tmp_path):
    from fmpy import extract
    from fmpy.fmi3 import FMU3Slave

    vrs = [v.valueReference for v in md3.modelVariables if v.causality == "output"]
    n_values = sum(int(np.prod(v.shape)) if v.shape else 1
                   for v in md3.modelVariables if v.causality == "output" and v.type == "Float64")
    float_vrs = [v.valueReference for v in md3.modelVariables
                 if v.causality == "output" and v.type == "Float64"]
    assert len(float_vrs) <= len(vrs)
    slave = FMU3Slave(guid=md3.instantiationToken, unzipDirectory=extract(fmu3_path, str(tmp_path)),
                      modelIdentifier=md3.coSimulation.modelIdentifier, instanceName="eel")
    slave.instantiate()
    slave.enterInitializationMode(startTime=0.0)
    slave.exitInitializationMode()
    h, t = 0.01, 0.0
    for _ in range(30):
        slave.doStep(t, h)
        t += h
    blob = slave.serializeFMUState(slave.getFMUState())
    t_saved = t
    for _ in range(30):
        slave.doStep(t, h)
        t += h
    first = slave.getFloat64(float_vrs, n_values)
    slave.setFMUState(slave.deserializeFMUState(blob))
    t = t_saved
    for _ in range(30):
        slave.doStep(t, h)
        t += h
    again = slave.getFloat64(float_vrs, n_values)
    slave.terminate()
    slave.freeInstance()
    assert len(first) == n_values
    assert np.array_equal(np.array(first).view(np.uint64), np.array(again).view(np.uint64))


def fmi_sim_binary() -> Path:
    default = Path.home() / ".cache" / "eelswimmer-tools" / "bin" / "fmi-sim"
    return Path(os.environ.get("FMI_SIM", default))


def test_fmi_sim_reads_arrays_as_scalars_and_is_refused_by_name(fmu3_path, tmp_path):
    """fmi-sim 0.7.0 (the latest release) loads the FMI 3 archive, instantiates and
    initialises it, then records every output with fmi3GetFloat64(vr, nValues = 1),
    arrays included; the FMU refuses that call as the standard requires (nValues counts
    the elements) with a message naming both counts. When fmi-sim learns arrays this
    test fails, and should become a comparison with fmpy."""
    binary = fmi_sim_binary()
    if not binary.is_file():
        pytest.fail(f"{binary} not found: scripts/test.sh installs fmi-sim (set $FMI_SIM)")
    result = tmp_path / "fmi_sim.csv"
    run = subprocess.run([str(binary), "-vvvv", "--model", fmu3_path, "-o", str(result),
                          "co-simulation", "-s", "0", "-f", "0.1", "--output-interval", "0.01"],
                         capture_output=True, text=True, env={**os.environ, "RUST_BACKTRACE": "0", "RUST_LOG": "info"})
    log = run.stdout + run.stderr
    assert run.returncode != 0
    assert "fmi3ExitInitializationMode" in log, log[:2000]
    assert "fmi3GetFloat64: nValues = 1, but the value references name 9 values" in log, log[:2000]
