"""Model exchange of EelSwimmer.fmu driven by fmpy's own solvers (CVode and
forward Euler) against the co-simulation FMU, on the paper's gait, a turn and
a 3-D gait; the modelDescription's ModelExchange part as fmpy reads it."""
import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from exchange_helpers import CONTINUOUS, DISCRETE, co_simulation_runs, largest_difference, run

CASES = {
    "paper": {},
    "turn": {"gait.turn_curvature": 0.5},
    "3d": {"gait.pitch_amplitude": 0.02, "gait.dive_curvature": 0.3},
}


@pytest.fixture(scope="module")
def co_simulation(fmu_path):
    return co_simulation_runs(fmu_path, CASES)


def test_the_model_description_declares_model_exchange_as_fmpy_reads_it(fmu_path):
    assert validate_fmu(fmu_path) == []
    md = read_model_description(fmu_path)
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier
    assert md.modelExchange.providesDirectionalDerivative
    assert md.numberOfContinuousStates == 67
    assert md.numberOfEventIndicators == 1
    for unknown in md.derivatives:
        assert unknown.variable.derivative is not None
        assert unknown.variable.name == f"der({unknown.variable.derivative.name})"
        assert unknown.dependencies, unknown.variable.name


@pytest.mark.parametrize("case", CASES)
def test_cvode_agrees_with_co_simulation(fmu_path, co_simulation, case):
    cs = co_simulation[case]
    me = run(fmu_path, "ModelExchange", CASES[case], solver="CVode", relative_tolerance=1e-8,
              output_interval=0.01)
    # Both integrate to about 1e-6 relative (the co-simulation's own tolerance); measured
    # differences are below 1.3e-6 over 2 s.
    for name in CONTINUOUS:
        assert largest_difference(cs, me, name) <= 1e-5, name
    # The cycle samples are events located by CVode: the same cycles, the same metrics.
    assert me["cycle.count"][-1] == cs["cycle.count"][-1] == 2
    for name in DISCRETE[1:]:
        assert me[name][-1] == pytest.approx(cs[name][-1], rel=1e-4), name


@pytest.mark.parametrize("case", CASES)
def test_forward_euler_agrees_with_co_simulation_to_first_order(fmu_path, co_simulation, case):
    cs = co_simulation[case]
    # fmpy's Euler takes one step per output interval: 1e-4 s, 20000 steps.
    me = run(fmu_path, "ModelExchange", CASES[case], solver="Euler", step_size=1e-4,
              output_interval=1e-4)
    # First order: measured differences up to 2.5e-4 (energy), 10 times that is the bound.
    for name in CONTINUOUS:
        assert largest_difference(cs, me, name) <= 2.5e-3, name
    assert me["cycle.count"][-1] == cs["cycle.count"][-1]
    assert me["cycle.mean_speed"][-1] == pytest.approx(cs["cycle.mean_speed"][-1], rel=1e-2)


def test_outputs_declare_their_dependencies_as_fmpy_reads_them(fmu_path):
    """Every output of <ModelStructure><Outputs> lists its dependencies: the cycle
    metrics (discrete, changing only at events) none, every other output some
    states or inputs."""
    md = read_model_description(fmu_path)
    assert md.coSimulation.providesDirectionalDerivative
    states = {d.variable.derivative for d in md.derivatives}
    assert len(md.outputs) == sum(v.causality == "output" for v in md.modelVariables)
    for unknown in md.outputs:
        v = unknown.variable
        if v.variability == "discrete":
            assert unknown.dependencies == [], v.name
        else:
            assert unknown.dependencies, v.name
        for known in unknown.dependencies:
            assert known in states or known.causality == "input", (v.name, known.name)


def test_co_simulation_directional_derivatives_through_fmpy_match_central_differences(fmu_path):
    """fmi2GetDirectionalDerivative on the Co-Simulation interface (fmpy's FMU2Slave)
    after 0.5 s: d(outputs)/d(gait inputs) against central differences through
    fmi2SetReal at the same communication point."""
    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(fmu_path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu_path),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="cs_dd")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    t = 0.0
    for _ in range(50):
        fmu.doStep(t, 0.01)
        t += 0.01
    outputs = [u.variable.valueReference for u in md.outputs if u.variable.type == "Real"]
    inputs = {v.name: v.valueReference for v in md.modelVariables if v.causality == "input"}
    worst = 0.0
    for name in ["gait.amplitude", "gait.turn_curvature", "gait.pitch_amplitude"]:
        vr = inputs[name]
        u0 = fmu.getReal([vr])[0]
        exact = np.array(fmu.getDirectionalDerivative(outputs, [vr], [1.0]))
        h = 1e-6
        fmu.setReal([vr], [u0 + h])
        plus = np.array(fmu.getReal(outputs))
        fmu.setReal([vr], [u0 - h])
        minus = np.array(fmu.getReal(outputs))
        fmu.setReal([vr], [u0])
        fd = (plus - minus) / (2 * h)
        floor = 1e-6 * max(np.max(np.abs(exact)), 1e-300)
        relative = np.abs(exact - fd) / np.maximum(np.maximum(np.abs(fd), np.abs(exact)), floor)
        assert np.max(relative) < 1e-6, (name, np.argmax(relative))
        assert np.any(exact != 0.0), name
        worst = max(worst, float(np.max(relative)))
    print(f"co-simulation directional derivatives vs central differences: worst {worst:.1e}")
    fmu.terminate()
    fmu.freeInstance()
