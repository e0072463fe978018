"""Independent FMI importers run the same experiment on EelSwimmer.fmu and must agree:
10 s at a 0.01 s communication step, the gait changed at t = 5 s (frequency 1.3 -> 1.07 Hz,
turn curvature 0 -> 0.5 1/m), every output compared at every communication point.

- fmpy (`simulate_fmu`, its own master loop; the input table has a step at 5 s),
- libcosim through libcosimpy (FMI Library loads the FMU; an override manipulator
  sets the new inputs before the step that starts at 5 s; a last-value observer reads
  the outputs after each step),
- fmi-sim from crates.io (a Rust FMI simulator with its own co-simulation master loop;
  `scripts/test.sh` installs the pinned version with `cargo install --locked` and passes
  its path in $FMI_SIM), fed the input table as a CSV (see run_fmi_sim for the
  half-step shift its left-limit sampling of a jump needs).

Each master samples the outputs at t = k h and applies the inputs due at t before the
step from t, so all three see the same call sequence on the model side.
"""
import csv
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

STOP = 10.0
STEP = 0.01
CHANGE = 5.0
# Frequencies chosen so that no gait cycle ends on a communication point. With the
# default 4/3 Hz (T = 0.75 s) every cycle end t = 0.75 k is one, and
# whether the FMU reaches t + h a hair before or after it (masters form t + h
# differently: fmpy passes h = t_next - t, fmi-sim the nominal h) decides in which step
# the cycle.* outputs update: measured, fmi-sim reported the 5th cycle one point later
# than fmpy (at t = 3.75 s); 1.3 -> 1 Hz had the same at t = 8.44 s. With 1.3 -> 1.07 Hz
# the cycle ends fall at least 5e-4 s from every point (from the phase: k / 1.3 s before
# 5 s, then 1.07 Hz with the filter's settled phase offset after it).
BEFORE = {"gait.frequency": 1.3, "gait.turn_curvature": 0.0}
AFTER = {"gait.frequency": 1.07, "gait.turn_curvature": 0.5}
RTOL = 1e-9
# Outputs that are exactly zero for a while (head.y before the turn is mirror-symmetric
# round-off, cycle.* before the first cycle) are compared with this absolute floor.
ATOL = 1e-12

N_POINTS = round(STOP / STEP) + 1


@pytest.fixture(scope="module")
def model(fmu_path):
    md = read_model_description(fmu_path)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    types = {v.name: v.type for v in md.modelVariables}
    return md, outputs, vrs, types


def _input_rows(jump=CHANGE):
    names = list(BEFORE)
    return names, [(0.0, *BEFORE.values()), (jump, *BEFORE.values()),
                   (jump, *AFTER.values()), (STOP, *AFTER.values())]


def run_fmpy(fmu_path, outputs):
    names, rows = _input_rows()
    signals = np.array(rows, dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
    r = simulate_fmu(fmu_path, stop_time=STOP, output_interval=STEP, input=signals, output=outputs)
    return r["time"], {n: np.asarray(r[n], dtype=float) for n in outputs}


def run_libcosim(fmu_path, outputs, vrs, types):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.WARNING)
    step_ns = round(STEP * 1e9)  # libcosim's time is integer nanoseconds
    execution = CosimExecution.from_step_size(step_ns)
    slave = CosimLocalSlave(fmu_path=fmu_path, instance_name="eel")
    index = execution.add_local_slave(slave)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    override = CosimManipulator.create_override()
    execution.add_manipulator(override)
    for name, value in BEFORE.items():
        execution.real_initial_value(index, vrs[name], value)

    reals = [n for n in outputs if types[n] == "Real"]
    integers = [n for n in outputs if types[n] == "Integer"]
    samples = {n: [] for n in outputs}
    times = []

    def record(k):
        times.append(k * step_ns * 1e-9)
        for n, v in zip(reals, observer.last_real_values(index, [vrs[n] for n in reals])):
            samples[n].append(v)
        for n, v in zip(integers, observer.last_integer_values(index, [vrs[n] for n in integers])):
            samples[n].append(float(v))

    n_steps = round(STOP / STEP)
    change_step = round(CHANGE / STEP)
    for k in range(n_steps):
        if k == change_step:
            override.slave_real_values(index, [vrs[n] for n in AFTER], list(AFTER.values()))
        assert execution.step(1), f"libcosim step {k} failed: {execution.status()}"
        record(k + 1)
    del slave
    return np.array(times), {n: np.array(v) for n, v in samples.items()}


def fmi_sim_binary() -> Path:
    default = Path.home() / ".cache" / "eelswimmer-tools" / "bin" / "fmi-sim"
    return Path(os.environ.get("FMI_SIM", default))


def run_fmi_sim(fmu_path, outputs, tmp_path):
    binary = fmi_sim_binary()
    if not binary.is_file():
        pytest.fail(f"{binary} not found: scripts/test.sh installs fmi-sim (set $FMI_SIM)")
    # fmi-sim's co-simulation loop samples an input table at a discontinuity by its left
    # limit (apply_input(.., after_event = false)), fmpy by its right limit. To hand the
    # model the same values (the new gait for the step from 5 s on), fmi-sim's table
    # jumps half a step earlier, between two communication points.
    names, rows = _input_rows(jump=CHANGE - STEP / 2)
    inputs = tmp_path / "inputs.csv"
    with inputs.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", *names])
        w.writerows([[repr(x) for x in row] for row in rows])
    result = tmp_path / "fmi_sim.csv"
    subprocess.run([str(binary), "--model", fmu_path, "-i", str(inputs), "-o", str(result),
                    "co-simulation", "-s", "0", "-f", repr(STOP), "--output-interval", repr(STEP)],
                   check=True, capture_output=True, text=True)
    with result.open(newline="") as f:
        table = list(csv.DictReader(f))
    missing = [n for n in outputs if n not in table[0]]
    assert not missing, f"fmi-sim did not write {missing}"
    return (np.array([float(r["time"]) for r in table]),
            {n: np.array([float(r[n]) for r in table]) for n in outputs})


def _worst_relative_difference(a, b):
    """Largest |a - b| / max(|a|, |b|) over every output and point (ATOL floor)."""
    worst = 0.0
    for name in a:
        x, y = a[name], b[name]
        scale = np.maximum(np.maximum(np.abs(x), np.abs(y)), ATOL / RTOL)
        worst = max(worst, float(np.max(np.abs(x - y) / scale)))
    return worst


def _assert_agree(ref, other, label):
    bad = {}
    for name in ref:
        if not np.allclose(other[name], ref[name], rtol=RTOL, atol=ATOL):
            i = int(np.argmax(np.abs(other[name] - ref[name])))
            bad[name] = (i, ref[name][i], other[name][i])
    assert not bad, f"{label} disagrees with fmpy (index, fmpy, {label}): {bad}"


@pytest.fixture(scope="module")
def reference(fmu_path, model):
    _, outputs, _, _ = model
    t, values = run_fmpy(fmu_path, outputs)
    assert len(t) == N_POINTS
    return t, values


def test_fmpy_run_turns_after_the_change_so_the_comparison_sees_it(reference):
    t, v = reference
    before = t <= CHANGE
    assert np.ptp(v["head.heading"][before]) < 0.2
    assert v["head.heading"][-1] - v["head.heading"][t == CHANGE][0] < -0.5  # clockwise


def test_libcosim_agrees_with_fmpy_at_every_communication_point(fmu_path, model, reference):
    _, outputs, vrs, types = model
    t_ref, ref = reference
    t, values = run_libcosim(fmu_path, outputs, vrs, types)
    np.testing.assert_allclose(t, t_ref[1:], rtol=0, atol=1e-12)
    _assert_agree({n: ref[n][1:] for n in outputs}, values, "libcosim")
    print(f"libcosim vs fmpy: worst relative difference "
          f"{_worst_relative_difference({n: ref[n][1:] for n in outputs}, values):.3g}")


def test_fmi_sim_agrees_with_fmpy_at_every_communication_point(fmu_path, model, reference, tmp_path):
    _, outputs, _, _ = model
    t_ref, ref = reference
    t, values = run_fmi_sim(fmu_path, outputs, tmp_path)
    np.testing.assert_allclose(t, t_ref, rtol=0, atol=1e-12)
    _assert_agree(ref, values, "fmi-sim")
    print(f"fmi-sim vs fmpy: worst relative difference {_worst_relative_difference(ref, values):.3g}")


def test_agreement_check_detects_a_one_step_late_input_change(fmu_path, model, reference):
    """The comparison is sharp enough: applying the change one step late is caught."""
    _, outputs, _, _ = model
    names, _ = _input_rows()
    late = CHANGE + STEP
    rows = [(0.0, *BEFORE.values()), (late, *BEFORE.values()), (late, *AFTER.values()),
            (STOP, *AFTER.values())]
    signals = np.array(rows, dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
    r = simulate_fmu(fmu_path, stop_time=STOP, output_interval=STEP, input=signals,
                     output=["head.heading"])
    _, ref = reference
    assert not np.allclose(r["head.heading"], ref["head.heading"], rtol=RTOL, atol=ATOL)
