"""The Model Exchange FMU as CasADi sees it (docs/importers.md, "CasADi").

CasADi's `DaeBuilder` loads the unzipped FMI 2 archive and evaluates the
model's right-hand side and its exact Jacobians through fmi2SetReal on states
and inputs, fmi2GetReal on derivatives and outputs and
fmi2GetDirectionalDerivative. Two things of CasADi 3.8 are worked around here:

- it reads every output with fmi2GetReal, Integer ones too (`cycle.count`): the
  builder's outputs are the Real outputs alone;
- its reverse mode through an FMU function fails (an out-of-bounds sparsity in
  CasADi's adjoint of the FMU): use forward mode (`FORWARD`) on the functions and
  integrators built on it.

The FMU's states are `initial="calculated"` (they follow from the parameters at
initialisation), so `dae.start(dae.x())` is all zeros: `start_state` and
`steady_state` give the real ones.
"""
from __future__ import annotations

import os
from typing import Mapping

import casadi as ca
import numpy as np
from fmpy import read_model_description

from .fmu import find_fmu, unzipped
from .swimmer import Swimmer

#: Options that keep CasADi's algorithmic differentiation in forward mode, as the
#: FMU function needs (see the module's docstring).
FORWARD = {"ad_weight": 0, "ad_weight_sp": 0}


def dae_builder(fmu: str | os.PathLike | None = None, parameters: Mapping[str, float] | None = None,
                name: str = "eel") -> ca.DaeBuilder:
    """CasADi's DaeBuilder on the FMI 2 archive, its outputs the Real ones, with
    `parameters` as start values (applied when CasADi instantiates the FMU)."""
    path = find_fmu(fmu)
    dae = ca.DaeBuilder(name, unzipped(path))
    md = read_model_description(str(path))
    types = {v.name: v.type for v in md.modelVariables}
    dae.set_y([y for y in dae.y() if types[y] == "Real"])
    for key, value in (parameters or {}).items():
        dae.set(key, value)
    return dae


def input_vector(dae: ca.DaeBuilder, inputs: Mapping[str, float] | None = None) -> ca.DM:
    """The inputs in `dae.u()` order: their start values, with `inputs` by name."""
    u = dae.start(dae.u())
    names = dae.u()
    for name, value in (inputs or {}).items():
        if name not in names:
            raise KeyError(f"{name!r} is not an input (inputs: {', '.join(names)})")
        u[names.index(name)] = value
    return ca.DM(u)


def ode_function(dae: ca.DaeBuilder, name: str = "f") -> ca.Function:
    """dx/dt = f(x, u) as a CasADi function of the 67 states and the 24 inputs
    (every evaluation sets both and reads the derivatives; its Jacobians come
    from fmi2GetDirectionalDerivative)."""
    return dae.create(name, ["x", "u"], ["ode"], FORWARD)


def output_function(names: list[str], fmu: str | os.PathLike | None = None,
                    parameters: Mapping[str, float] | None = None, name: str = "h") -> ca.Function:
    """y = h(x, u) for the Real outputs `names`, in that order (a builder of its own)."""
    outputs = dae_builder(fmu, parameters, name)
    missing = [n for n in names if n not in outputs.y()]
    if missing:
        raise KeyError(f"not Real outputs of the FMU: {missing}")
    outputs.set_y(list(names))
    return outputs.create(name, ["x", "u"], ["y"], FORWARD)


#: Where the state vector holds what (README.md, "Model Exchange and exact
#: directional derivatives"): the nose
#: position r0 (m, world frame, z up), the orientation quaternion (w, x, y, z) of
#: the head frame R0, the nose velocity (m/s) and the angular velocity (rad/s),
#: the wave phase (rad), and the energies (J).
POSITION, ORIENTATION, VELOCITY, ANGULAR_VELOCITY, PHASE = 0, 3, 7, 10, 13
ENERGY_FLUID, ENERGY_ACTUATION = 62, 63


def nose_direction(x) -> ca.MX:
    """The unit vector the nose points along, world frame: n = -t1(0) (docs/model.md,
    "Frames and conventions"),
    from the quaternion of the state vector `x` (normalised, as the FMU does)."""
    w, a, b, c = (x[ORIENTATION + i] for i in range(4))
    n2 = w * w + a * a + b * b + c * c
    first_column = ca.vertcat(w * w + a * a - b * b - c * c, 2 * (a * b + w * c), 2 * (a * c - w * b))
    return -first_column / n2


def heading_of(x, reference: float = 0.0) -> ca.MX:
    """The heading (rad, from the x axis, counter-clockwise) of the horizontal nose
    direction, on the branch (reference - pi, reference + pi]; the FMU's output
    `head.heading` is this angle, unwrapped along the run."""
    nose = nose_direction(x)
    c, s = np.cos(reference), np.sin(reference)
    return reference + ca.atan2(c * nose[1] - s * nose[0], c * nose[0] + s * nose[1])


def period_map(dae: ca.DaeBuilder, controls: list[str], inputs: Mapping[str, float] | None = None,
               period: float = 0.75, steps: int = 30, means=None, name: str = "period") -> ca.Function:
    """One shooting interval: (x0, w) -> (xf, m), the state after `period` seconds
    from x0 with the inputs `controls` held at w (the other inputs at `inputs`, else
    their start values), by `steps` classical Runge-Kutta steps of the FMU's ODE, and
    m the mean over the interval of `means(x)` (a CasADi expression of the state, a
    quadrature of the same steps; for example the heading, `heading_of`). The
    derivatives come from the FMU's directional derivatives in forward mode. Four
    steps of RK4 per 0.1 s (30 per default gait period) keep the state within about
    1e-5 m of the FMU's own integrator over a period; 15 within about 2e-4 m."""
    names = dae.u()
    u_all = input_vector(dae, inputs)
    x = ca.MX.sym("x", len(dae.x()))
    w = ca.MX.sym("w", len(controls))
    parts = [ca.MX(u_all[i]) for i in range(len(names))]
    for j, control in enumerate(controls):
        if control not in names:
            raise KeyError(f"{control!r} is not an input (inputs: {', '.join(names)})")
        parts[names.index(control)] = w[j]
    u = ca.vertcat(*parts)
    f = ode_function(dae, name + "_f")
    problem = {"x": x, "p": w, "ode": f(x, u)}
    if means is not None:
        problem["quad"] = means(x) / period
    options = {"number_of_finite_elements": steps, **FORWARD}
    integrator = ca.integrator(name + "_rk", "rk", problem, 0.0, period, options)
    x0 = ca.MX.sym("x0", x.shape[0])
    result = integrator(x0=x0, p=w)
    if means is None:
        return ca.Function(name, [x0, w], [result["xf"]], ["x0", "w"], ["xf"], FORWARD)
    return ca.Function(name, [x0, w], [result["xf"], result["qf"]], ["x0", "w"], ["xf", "mean"], FORWARD)


def start_state(parameters: Mapping[str, float] | None = None,
                fmu: str | os.PathLike | None = None) -> ca.DM:
    """The state vector at initialisation for these parameters and input start
    values (the FMU's own initial state, read after fmi2ExitInitializationMode)."""
    with Swimmer(parameters, fmu=fmu) as s:
        return ca.DM(s.continuous_state())


def steady_state(beats: int = 4, parameters: Mapping[str, float] | None = None,
                 fmu: str | os.PathLike | None = None) -> tuple[ca.DM, float]:
    """The state vector after `beats` gait periods of co-simulation from the start
    (straight steady swimming once the start-up has died out, after about four
    beats of the default gait), and that time, s. The gait period is
    1 / gait.frequency of the parameters (the default's 0.75 s)."""
    with Swimmer(parameters, fmu=fmu) as s:
        period = 1.0 / s["gait.frequency"]
        s.advance_to(beats * period)
        return ca.DM(s.continuous_state()), s.time
