"""Model exchange of the FMI 3.0 archive (target/fmu/fmi3/EelSwimmer.fmu, or
$EELSWIMMER_FMU3) driven by fmpy's own solvers (CVode and forward Euler), against the
FMI 3 archive's co-simulation and the FMI 2 archive's model exchange, on the paper's
gait and a 3-D gait; the FMI 3 ModelExchange part as fmpy reads it."""
import zipfile
from xml.etree import ElementTree

import numpy as np
import pytest
from fmpy import read_model_description

from exchange_helpers import CONTINUOUS, DISCRETE, co_simulation_runs, largest_difference, run

CASES = {
    "paper": {},
    "3d": {"gait.pitch_amplitude": 0.02, "gait.dive_curvature": 0.3},
}


@pytest.fixture(scope="module")
def co_simulation3(fmu3_path):
    return co_simulation_runs(fmu3_path, CASES)


def test_the_fmi3_description_declares_model_exchange_as_fmpy_reads_it(fmu3_path):
    from fmpy.validation import validate_fmu

    assert validate_fmu(fmu3_path) == []
    md = read_model_description(fmu3_path)
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier
    assert md.modelExchange.needsCompletedIntegratorStep
    assert md.numberOfContinuousStates == 67
    assert md.numberOfEventIndicators == 1
    assert md.eventIndicators[0].variable.name == "event.cycle_sample"
    for unknown in md.derivatives:
        state = unknown.variable.derivative
        assert state is not None and unknown.variable.name == f"der({state.name})"
        assert unknown.dependencies, unknown.variable.name
    with zipfile.ZipFile(fmu3_path) as z:
        me = ElementTree.fromstring(z.read("modelDescription.xml")).find("ModelExchange").attrib
    # fmpy 0.3 does not read FMI 3's derivative flags: checked in the XML itself.
    assert (me["providesDirectionalDerivatives"], me["providesAdjointDerivatives"]) == ("true", "false")


def test_the_fmi3_dependencies_are_the_fmi2_ones(fmu_path, fmu3_path):
    md2, md3 = read_model_description(fmu_path), read_model_description(fmu3_path)

    def deps(md):
        # FMI 3 names an array element (FMI 2's gait.curvature[3]) by its array.
        return {u.variable.name: sorted({d.name.split("[")[0] for d in u.dependencies})
                for u in md.derivatives}

    assert deps(md3) == deps(md2)
    assert len(deps(md3)) == md2.numberOfContinuousStates == 67


@pytest.mark.parametrize("case", CASES)
def test_cvode_agrees_with_co_simulation_and_with_fmi2_model_exchange(fmu_path, fmu3_path,
                                                                      co_simulation3, case):
    cs = co_simulation3[case]
    me3 = run(fmu3_path, "ModelExchange", CASES[case], solver="CVode", relative_tolerance=1e-8,
               output_interval=0.01)
    me2 = run(fmu_path, "ModelExchange", CASES[case], solver="CVode", relative_tolerance=1e-8,
               output_interval=0.01)
    # CVode at 1e-8 against the co-simulation's own integrator (about 1e-6 relative):
    # the FMI 2 ME test's bound.
    for name in CONTINUOUS:
        assert largest_difference(cs, me3, name) <= 1e-5, name
    # Same solver, same right-hand side and event indicator through either version.
    assert np.array_equal(me3["time"], me2["time"])
    for name in CONTINUOUS + DISCRETE:
        assert np.array_equal(me3[name], me2[name]), name
    assert me3["cycle.count"][-1] == cs["cycle.count"][-1] == 2
    for name in DISCRETE[1:]:
        assert me3[name][-1] == pytest.approx(cs[name][-1], rel=1e-4), name


@pytest.mark.parametrize("case", CASES)
def test_forward_euler_agrees_with_co_simulation_to_first_order(fmu_path, fmu3_path,
                                                                co_simulation3, case):
    cs = co_simulation3[case]
    me3 = run(fmu3_path, "ModelExchange", CASES[case], solver="Euler", step_size=1e-4,
               output_interval=1e-4)
    # First order, the FMI 2 ME test's bound (10 times its measured worst).
    for name in CONTINUOUS:
        assert largest_difference(cs, me3, name) <= 2.5e-3, name
    assert me3["cycle.count"][-1] == cs["cycle.count"][-1]
    assert me3["cycle.mean_speed"][-1] == pytest.approx(cs["cycle.mean_speed"][-1], rel=1e-2)
