"""What the model-exchange tests of both archives share (test_model_exchange.py for FMI
2.0, test_fmi3_model_exchange.py for FMI 3.0): the outputs compared, one simulate_fmu
call for either interface, and the comparison of a run against a reference run."""
import numpy as np
from fmpy import simulate_fmu

STOP = 2.0
CONTINUOUS = ["head.x", "head.y", "head.z", "head.heading", "head.pitch", "energy.fluid"]
DISCRETE = ["cycle.count", "cycle.mean_speed", "cycle.efficiency"]


def run(path, fmi_type, start_values, **options):
    """0 to STOP s through `fmi_type` ("CoSimulation" or "ModelExchange"), recording
    CONTINUOUS and DISCRETE."""
    return simulate_fmu(path, fmi_type=fmi_type, stop_time=STOP, start_values=start_values,
                        output=CONTINUOUS + DISCRETE, **options)


def largest_difference(reference, result, name):
    """Largest difference over the reference's output times (ME also records events)."""
    resampled = np.interp(reference["time"], result["time"], result[name])
    return float(np.max(np.abs(reference[name] - resampled)))


def co_simulation_runs(path, cases):
    """The reference: each case (name -> start values) through co-simulation, output every 0.01 s."""
    return {case: run(path, "CoSimulation", sv, output_interval=0.01) for case, sv in cases.items()}
