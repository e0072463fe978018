"""Where CasADi spends the FMU's time: one evaluation of the ODE and one
Jacobian-vector product through CasADi's FMU import, against the same through the
FMU's C API called directly (fmpy's ctypes bindings of fmi2SetContinuousStates +
fmi2GetDerivatives, and fmi2GetDirectionalDerivative). A benchmark, not a test:

    .venv/bin/python examples/casadi_speed.py [--fmu target/fmu/EelSwimmer.fmu] [--repeat 2000]

Every call is at a new state (a state component nudged each time), so that the FMU
evaluates its right-hand side on every call, as inside an integrator. Prints
microseconds per call, best of five rounds, on the default planar gait and on the
helix (gait.pitch_amplitude 0.08, gait.pitch_phase pi/2), N = 100 cells, both from
Python (which adds its own call overhead on both sides) and, for the ODE, inside a
CVODES integrator over one gait period (CasADi's own counters, no Python).
"""
from __future__ import annotations

import argparse
import math
import time

import casadi as ca
import numpy as np
from fmpy.fmi2 import fmi2Real, fmi2ValueReference

from eelswimmer import STATE_COUNT, FIRST_STATE_VR, find_fmu, model_exchange
from eelswimmer import casadi as ec

HELIX = {"gait.pitch_amplitude": 0.08, "gait.pitch_phase": math.pi / 2}
FIRST_DERIVATIVE_VR = 400


def best_of(rounds: int, repeat: int, call) -> float:
    """Microseconds per call, the best round's mean."""
    best = math.inf
    for _ in range(rounds):
        started = time.perf_counter()
        for i in range(repeat):
            call(i)
        best = min(best, (time.perf_counter() - started) / repeat)
    return best * 1e6


def direct(fmu: str, x0: np.ndarray, inputs: dict, repeat: int) -> dict:
    m = model_exchange(fmu, inputs, instance_name="bare")
    n = STATE_COUNT
    x = (fmi2Real * n)(*x0)
    dx = (fmi2Real * n)()
    unknowns = (fmi2ValueReference * n)(*range(FIRST_DERIVATIVE_VR, FIRST_DERIVATIVE_VR + n))
    knowns = (fmi2ValueReference * n)(*range(FIRST_STATE_VR, FIRST_STATE_VR + n))
    seed = (fmi2Real * n)(*np.linspace(0.1, 1.0, n) * 1e-3)
    sensitivity = (fmi2Real * n)()

    def rhs(i):
        x[0] = x0[0] + 1e-9 * (i % 7)
        m.fmi2SetContinuousStates(m.component, x, n)
        m.fmi2GetDerivatives(m.component, dx, n)

    def jvp(i):
        rhs(i)
        m.fmi2GetDirectionalDerivative(m.component, unknowns, n, knowns, n, seed, sensitivity)

    out = {"rhs_us": best_of(5, repeat, rhs), "rhs_and_jvp_us": best_of(5, repeat, jvp)}
    m.terminate()
    m.freeInstance()
    return out


def through_casadi(fmu: str, x0: np.ndarray, inputs: dict, repeat: int) -> dict:
    dae = ec.dae_builder(fmu)
    f = ec.ode_function(dae)
    u = np.array(ec.input_vector(dae, inputs)).ravel()
    fwd = f.forward(1)
    seed = np.linspace(0.1, 1.0, STATE_COUNT) * 1e-3
    zero_u = np.zeros_like(u)
    x = x0.copy()
    buffers = {}

    def ode(i):
        x[0] = x0[0] + 1e-9 * (i % 7)
        buffers["dx"] = f(x, u)

    def jvp(i):
        x[0] = x0[0] + 1e-9 * (i % 7)
        buffers["jv"] = fwd(x, u, 0, seed, zero_u)

    # Inside an integrator, without Python's call overhead: CVODES's own counters of
    # its ODE evaluations over one gait period.
    xs = ca.MX.sym("x", STATE_COUNT)
    cvodes = ca.integrator("F", "cvodes", {"x": xs, "ode": f(xs, u)}, 0.0, 0.75,
                           {"reltol": 1e-8, "abstol": 1e-10, **ec.FORWARD})
    cvodes(x0=x0)
    stats = cvodes.stats()
    in_integrator = {"ode_in_cvodes_us": stats["t_wall_daeF"] / stats["n_call_daeF"] * 1e6}
    # A full Jacobian with respect to x and u (CasADi colours the declared sparsity).
    jac = f.jacobian()
    full = {"jacobian_ms": best_of(3, max(1, repeat // 100), lambda i: jac(x, u, 0)) / 1e3}
    return {"ode_us": best_of(5, repeat, ode), "jvp_us": best_of(5, repeat, jvp), **full, **in_integrator}


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", default=None)
    parser.add_argument("--repeat", type=int, default=2000)
    args = parser.parse_args(argv)
    fmu = str(find_fmu(args.fmu))
    results = {}
    for gait, inputs in (("planar", {}), ("helix", HELIX)):
        x0, _ = ec.steady_state(8, {"initial.speed": 0.75, **inputs}, fmu)
        x0 = np.array(x0).ravel()
        bare = direct(fmu, x0, inputs, args.repeat)
        cas = through_casadi(fmu, x0, inputs, args.repeat)
        results[gait] = {**bare, **cas}
        print(f"{gait}: right-hand side {bare['rhs_us']:.1f} us bare, {cas['ode_us']:.1f} us through CasADi "
              f"(x {cas['ode_us'] / bare['rhs_us']:.2f}; {cas['ode_in_cvodes_us']:.1f} us inside a CVODES "
              "integrator, without Python); right-hand side + Jacobian-vector product "
              f"{bare['rhs_and_jvp_us']:.1f} us bare, {cas['jvp_us']:.1f} us through CasADi "
              f"(x {cas['jvp_us'] / bare['rhs_and_jvp_us']:.2f}); full 67 x 91 Jacobian through CasADi "
              f"{cas['jacobian_ms']:.2f} ms")
    return results


if __name__ == "__main__":
    main()
