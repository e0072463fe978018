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
from pathlib import Path
from typing import Mapping

import casadi as ca
import numpy as np
from fmpy import read_model_description

from .fmu import find_fmu, unzipped
from .swimmer import Swimmer

#: Options that keep CasADi's algorithmic differentiation in forward mode, as the
#: FMU function needs (see the module's docstring).
FORWARD = {"ad_weight": 0, "ad_weight_sp": 0}


def dae_builder(fmu: str | os.PathLike | None = None, name: str = "eel") -> ca.DaeBuilder:
    """CasADi's DaeBuilder on the FMI 2 archive, its outputs the Real ones."""
    path = find_fmu(fmu)
    dae = ca.DaeBuilder(name, unzipped(path))
    md = read_model_description(str(path))
    types = {v.name: v.type for v in md.modelVariables}
    dae.set_y([y for y in dae.y() if types[y] == "Real"])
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


def fmu_path(fmu: str | os.PathLike | None = None) -> Path:
    """The FMI 2 archive these helpers use."""
    return find_fmu(fmu)
