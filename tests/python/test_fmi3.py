"""The FMI 3.0 archive (target/fmu/fmi3/EelSwimmer.fmu, or $EELSWIMMER_FMU3) through
independent importers: fmpy's FMI 3 support (validation, simulate_fmu, FMU states) and
fmi-sim; and "FMI 2 and FMI 3 give the same numbers": the default experiment through
fmpy on both archives, every common output equal bit for bit."""
import csv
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
                            "resources/profiles/paper_default.csv",
                            "documentation/fmi-ls-ref.txt",
                            "extra/org.fmi-standard.fmi-ls-ref/default.exp",
                            "extra/org.fmi-standard.fmi-ls-ref/default_in.csv",
                            "extra/org.fmi-standard.fmi-ls-ref/default_ref.csv",
                            "extra/org.fmi-standard.fmi-ls-ref/fmi-ls-manifest.xml"])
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


# A few seconds of the default experiment (two and a half gait cycles), 10 ms steps.
FMI_SIM_STOP, FMI_SIM_STEP = 2.0, 0.01


def run_fmi_sim(fmu3_path, tmp_path, interface, step=FMI_SIM_STEP, extra=()):
    """fmi-sim (patched: scripts/install-fmi-sim.sh) on the FMI 3 archive, 0 to
    FMI_SIM_STOP, output (and, in model exchange, forward Euler) every `step`; its CSV as
    name -> column (arrays as name[i]). `extra`: more options (an input file, start values)."""
    binary = fmi_sim_binary()
    if not binary.is_file():
        pytest.fail(f"{binary} not found: scripts/install-fmi-sim.sh installs it (set $FMI_SIM)")
    result = tmp_path / f"fmi_sim_{interface}.csv"
    run = subprocess.run([str(binary), "--model", fmu3_path, "-o", str(result), *extra[:2],
                          interface, *extra[2:], "-s", "0", "-f", repr(FMI_SIM_STOP), "--output-interval", repr(step)],
                         capture_output=True, text=True, env={**os.environ, "RUST_BACKTRACE": "0"})
    assert run.returncode == 0, (run.stdout + run.stderr)[-3000:]
    with result.open(newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], rows[1:]
    return {name: np.array([float(r[j]) for r in data]) for j, name in enumerate(header)}


def fmi_sim_columns(md3):
    """What the patched fmi-sim writes for each output of the description: scalars under
    their names, an array's elements as name[1], name[2], ... (1-based, the names of
    the FMI 2 archive's element rows)."""
    columns = {}
    for v in md3.modelVariables:
        if v.causality != "output":
            continue
        if v.shape:
            for i in range(int(np.prod(v.shape))):
                columns[f"{v.name}[{i + 1}]"] = (v.name, i)
        else:
            columns[v.name] = (v.name, None)
    return columns


def _as_float64_bits(values):
    return np.ascontiguousarray(values, dtype=np.float64).view(np.uint64)


def _assert_same_doubles(sim, ref, columns):
    for column, (name, index) in columns.items():
        expected = ref[name] if index is None else ref[name][:, index]
        assert np.array_equal(_as_float64_bits(sim[column]), _as_float64_bits(expected)), column


def test_fmi_sim_co_simulation_gives_fmpys_numbers_bit_for_bit_arrays_included(fmu3_path, md3,
                                                                               tmp_path):
    """fmi-sim and fmpy step the FMI 3 archive with the same call sequence (the same
    communication grid, start + n h, and no inputs set): every output, each element of
    the torque arrays included, is the same double. fmi-sim's CSV prints the shortest
    representation that reads back as the same double, so the comparison is exact.
    Without the patch, fmi-sim reads the arrays with nValues = 1, the FMU refuses, and
    the run fails."""
    columns = fmi_sim_columns(md3)
    sim = run_fmi_sim(fmu3_path, tmp_path, "co-simulation")
    missing = [c for c in columns if c not in sim]
    assert not missing, f"fmi-sim did not write {missing}"
    ref = _run(fmu3_path, sorted({name for name, _ in columns.values()}),
               stop_time=FMI_SIM_STOP)
    assert len(sim["time"]) == len(ref) == round(FMI_SIM_STOP / FMI_SIM_STEP) + 1
    assert np.array_equal(_as_float64_bits(sim["time"]), _as_float64_bits(ref["time"]))
    _assert_same_doubles(sim, ref, columns)
    assert sum(index is not None for _, index in columns.values()) == 3 * 9
    assert np.ptp(sim["torque.bending[5]"]) > 0, "the elements carry the moments, not zeros"
    assert not np.array_equal(sim["torque.bending[1]"], sim["torque.bending[9]"]), \
        "one column per element, not the first element repeated"


# fmi-sim's model exchange integrates with forward Euler at its output interval.
FMI_SIM_EULER_STEP = 1e-3


def test_fmi_sim_model_exchange_is_fmpys_forward_euler_bit_for_bit(fmu3_path, md3, tmp_path):
    """fmi-sim's FMI 3 model exchange (forward Euler, one step per output point, an event
    iteration wherever the event indicator changes sign) against fmpy's FMI 3 model
    exchange with its Euler solver at the same step: the same algorithm and call
    sequence, so the same rows (the event points twice, before and after) and every
    output the same double, arrays included."""
    from fmpy import simulate_fmu

    columns = fmi_sim_columns(md3)
    sim = run_fmi_sim(fmu3_path, tmp_path, "model-exchange", step=FMI_SIM_EULER_STEP)
    ref = simulate_fmu(fmu3_path, fmi_type="ModelExchange", solver="Euler",
                       step_size=FMI_SIM_EULER_STEP, output_interval=FMI_SIM_EULER_STEP,
                       stop_time=FMI_SIM_STOP, output=sorted({n for n, _ in columns.values()}))
    regular = round(FMI_SIM_STOP / FMI_SIM_EULER_STEP) + 1
    assert len(sim["time"]) == len(ref) > regular, "the event points are recorded too"
    assert np.array_equal(_as_float64_bits(sim["time"]), _as_float64_bits(ref["time"]))
    _assert_same_doubles(sim, ref, columns)
    assert sim["cycle.count"][-1] == 2
    assert np.ptp(sim["torque.bending[5]"]) > 0


# Law 4's control-point curvatures (1/m), the FMI 3 array input gait.curvature.
CONTROL_POINT_CURVATURES = [0.0, 1.0, 2.0, 3.0, 2.0, 1.0, 0.0, -1.0]


def test_fmi_sim_sets_the_array_input_from_its_element_columns(fmu3_path, md3, tmp_path):
    """fmi-sim's input table with one column per element, gait.curvature[1] ...
    gait.curvature[8] (held constant), sets the array input whole at every step
    (fmi3SetFloat64 with nValues = 8; release 0.7.0 would call it once per column with
    nValues = 1, which the FMU refuses). The run is fmpy's with the same curvatures as the array's start value, bit
    for bit: the value is set before initialisation in both, and the later sets at each
    step change nothing."""
    from fmpy import simulate_fmu

    inputs = tmp_path / "curvatures.csv"
    with inputs.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time"] + [f"gait.curvature[{i + 1}]" for i in range(8)])
        for t in (0.0, FMI_SIM_STOP):
            w.writerow([t] + CONTROL_POINT_CURVATURES)
    columns = fmi_sim_columns(md3)
    sim = run_fmi_sim(fmu3_path, tmp_path, "co-simulation",
                      extra=("-i", str(inputs), "--init-values", "gait.law=4"))
    ref = simulate_fmu(fmu3_path, stop_time=FMI_SIM_STOP, output_interval=FMI_SIM_STEP,
                       start_values={"gait.law": 4,
                                     "gait.curvature": np.array(CONTROL_POINT_CURVATURES)},
                       output=sorted({n for n, _ in columns.values()}))
    assert np.array_equal(_as_float64_bits(sim["time"]), _as_float64_bits(ref["time"]))
    _assert_same_doubles(sim, ref, columns)
    assert abs(sim["head.heading"][-1]) > 0.5, "the curvatures turned the swimmer"


@pytest.mark.parametrize("archive", ["fmi2", "fmi3"])
def test_stepping_past_the_points_gives_fmpy_the_same_numbers_on_any_output_grid(
        archive, fmu_path, fmu3_path):
    """With solver.step_past_communication_points set through fmpy, the helix's outputs
    at a time do not depend on fmpy's communication step (docs/model.md,
    "Communication points"): 0.01 s and 0.25 s steps agree bit for bit wherever their
    times are the same double; off, they differ (each point ends a step)."""
    from fmpy import simulate_fmu

    path = fmu_path if archive == "fmi2" else fmu3_path
    helix = {"gait.pitch_amplitude": 0.08, "gait.pitch_phase": np.pi / 2}
    outputs = ["head.x", "head.y", "head.z", "head.roll", "head.forward_speed"]

    def run(step, past):
        start = dict(helix, **{"solver.step_past_communication_points": past})
        return simulate_fmu(path, stop_time=2.0, output_interval=step, output=outputs,
                            start_values=start)

    for past in (True, False):
        fine, coarse = run(0.01, past), run(0.25, past)
        common, i_fine, i_coarse = np.intersect1d(
            _as_float64_bits(fine["time"]), _as_float64_bits(coarse["time"]),
            return_indices=True)
        assert len(common) >= 5, "times in common on both grids"
        same = all(np.array_equal(_as_float64_bits(fine[n][i_fine][1:]),
                                  _as_float64_bits(coarse[n][i_coarse][1:]))
                   for n in outputs)
        assert same == past, f"step past the points: {past}"
