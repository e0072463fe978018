"""One short simulation of EelSwimmer.fmu through one importer, for tests/valgrind/python.sh
(run under valgrind memcheck with PYTHONMALLOC=malloc) and for tests/python/run_each.sh's
exit-time checks. The process then exits normally, finalising the interpreter and
unloading the native libraries, which is where the abort was once seen.

    python tests/valgrind/importers.py fmpy|libcosim|pythonfmu|casadi FMU [CONTROLLER_FMU]

fmpy: fmpy's own co-simulation loop (simulate_fmu), 0.5 s at 0.05 s.
libcosim: libcosimpy (libcosim + FMI Library) steps the FMU alone, 0.5 s at 0.05 s.
pythonfmu: libcosim runs EelSwimmer with the heading controller FMU built by pythonfmu
(its C++ wrapper runs the controller in this process's interpreter), 0.5 s at 0.05 s;
CONTROLLER_FMU is the controller built beforehand (pythonfmu build, not under valgrind).
casadi: CasADi's DaeBuilder on the unzipped archive (the package eelswimmer.casadi): the
ODE at the start state, its Jacobian (the FMU's directional derivatives) and 0.5 s of RK4
steps of it (ten), with fmi2SetReal on the states as CasADi calls it.
With tests/python/pythonfmu_exit.py's workaround for pythonfmu's use-after-free at exit,
unless EELSWIMMER_PYTHONFMU_EXIT_BUG=1 (to show the bug).
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
# The project's package, from the checkout (the valgrind venv holds the requirements only).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))

STOP = 0.5
STEP = 0.05
# A coarse body keeps the run short under valgrind; 12 cells keep the default gait inside
# the envelope (docs/limits.md) over the run, so nothing is logged (with 10, at 0.45 s the
# backbone turns 0.303 rad within one cell).
START = {"solver.cells": 12}


def run_fmpy(fmu):
    from fmpy import simulate_fmu

    r = simulate_fmu(fmu, stop_time=STOP, output_interval=STEP, start_values=START,
                     output=["head.x", "cycle.count"])
    assert len(r) == round(STOP / STEP) + 1, len(r)
    return float(r["head.x"][-1])


def run_libcosim(fmu):
    from fmpy import read_model_description
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.WARNING)
    vrs = {v.name: v.valueReference for v in read_model_description(fmu).modelVariables}
    execution = CosimExecution.from_step_size(round(STEP * 1e9))
    slave = CosimLocalSlave(fmu_path=fmu, instance_name="eel")
    index = execution.add_local_slave(slave)
    assert execution.integer_initial_value(index, vrs["solver.cells"], START["solver.cells"])
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    for k in range(round(STOP / STEP)):
        assert execution.step(1), f"step {k}: {execution.status()}"
    (x,) = observer.last_real_values(index, [vrs["head.x"]])
    return x


def run_pythonfmu(fmu, controller):
    """examples/cosim.py's connected system, without its imports of scipy and
    python-control (slow under valgrind): heading to the controller, turn curvature back."""
    from fmpy import read_model_description
    from libcosimpy import CosimConstants
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    import pythonfmu_exit

    if os.environ.get("EELSWIMMER_PYTHONFMU_EXIT_BUG") != "1":
        pythonfmu_exit.install()
    log_output_level(CosimLogLevel.WARNING)
    eel_vr = {v.name: v.valueReference for v in read_model_description(fmu).modelVariables}
    ctl_vr = {v.name: v.valueReference
              for v in read_model_description(controller).modelVariables}
    execution = CosimExecution.from_step_size(round(STEP * 1e9))
    eel_slave = CosimLocalSlave(fmu_path=fmu, instance_name="eel")
    ctl_slave = CosimLocalSlave(fmu_path=controller, instance_name="controller")
    eel, ctl = execution.add_local_slave(eel_slave), execution.add_local_slave(ctl_slave)
    assert execution.integer_initial_value(eel, eel_vr["solver.cells"], START["solver.cells"])
    assert execution.real_initial_value(ctl, ctl_vr["setpoint"], 0.2)
    connections = [
        execution.connect_real_variables(eel, eel_vr["head.heading"], ctl, ctl_vr["heading"]),
        execution.connect_real_variables(ctl, ctl_vr["turn_curvature"],
                                         eel, eel_vr["gait.turn_curvature"]),
    ]
    assert connections == [CosimConstants.success] * 2, connections
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    for k in range(round(STOP / STEP)):
        assert execution.step(1), f"step {k}: {execution.status()}"
    (turn,) = observer.last_real_values(ctl, [ctl_vr["turn_curvature"]])
    assert turn != 0.0, "the controller's command did not change"
    assert pythonfmu_exit.loaded_export_libraries(), "no pythonfmu export library loaded"
    (x,) = observer.last_real_values(eel, [eel_vr["head.x"]])
    return x


def run_casadi(fmu):
    import casadi as ca

    from eelswimmer import casadi as ec

    dae = ec.dae_builder(fmu, START)
    f = ec.ode_function(dae)
    x0 = ec.start_state(START, fmu)
    u = ec.input_vector(dae, {"gait.turn_curvature": 0.3})
    dx = f(x0, u)
    jac = f.jacobian()(x0, u, dx)
    assert float(ca.norm_inf(jac[0])) > 0.0, "an empty Jacobian"
    x = ca.MX.sym("x", x0.shape[0])
    step = ca.integrator("F", "rk", {"x": x, "ode": f(x, u)}, 0.0, STOP,
                         {"number_of_finite_elements": 10, **ec.FORWARD})
    xf = step(x0=x0)["xf"]
    return float(xf[0])


def main(argv):
    path, fmu = argv[1], argv[2]
    if path == "fmpy":
        x = run_fmpy(fmu)
    elif path == "libcosim":
        x = run_libcosim(fmu)
    elif path == "pythonfmu":
        x = run_pythonfmu(fmu, argv[3])
    elif path == "casadi":
        x = run_casadi(fmu)
    else:
        raise SystemExit(f"unknown importer path {path!r} (fmpy, libcosim, pythonfmu, casadi)")
    print(f"{path}: head.x = {x:.6f} m at t = {STOP} s")


if __name__ == "__main__":
    main(sys.argv)
