"""The FMI 2.0 co-simulation FMU through fmpy, with named variables.

One instance is one swimmer. Names are those of the modelDescription
(`gait.turn_curvature`, `head.heading`, ...); value references are looked up once.
"""
from __future__ import annotations

import os
from typing import Iterable, Mapping

import numpy as np
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave

from .fmu import find_fmu, unzipped

#: The continuous states (the model-exchange state vector), value references
#: FIRST_STATE_VR .. FIRST_STATE_VR + STATE_COUNT - 1 (README.md, "Model Exchange and
#: exact directional derivatives").
FIRST_STATE_VR = 300
STATE_COUNT = 67

_SETTERS = {"Real": "setReal", "Integer": "setInteger", "Boolean": "setBoolean", "String": "setString"}


def set_by_type(instance, variables: Mapping, values: Mapping[str, float | int | bool | str]) -> None:
    """Sets `values` (by name; `variables` maps names to fmpy ScalarVariables) on an
    fmpy FMU instance, each type with its own setter; a refusal raises ValueError
    naming the values of that type."""
    by_type: dict[str, tuple[list[int], list]] = {}
    for name, value in values.items():
        v = variables[name]
        vrs, vals = by_type.setdefault(v.type, ([], []))
        vrs.append(v.valueReference)
        vals.append(int(value) if v.type == "Integer" else value)
    for type_name, (vrs, vals) in by_type.items():
        try:
            getattr(instance, _SETTERS[type_name])(vrs, vals)
        except Exception as e:  # fmpy raises a bare Exception with the status
            names = [n for n in values if variables[n].type == type_name]
            raise ValueError(f"the FMU refused {dict((n, values[n]) for n in names)}: {e}") from e


class Swimmer:
    """An initialised swimmer, stepped with `step(h)`.

    parameters: start values set before initialisation (fixed and tunable
    parameters, and inputs), by name. A bad name or value raises `ValueError`
    naming it (the FMU's own message is in the log that fmpy prints)."""

    def __init__(self, parameters: Mapping[str, float | int | bool | str] | None = None,
                 fmu: str | os.PathLike | None = None, start_time: float = 0.0,
                 instance_name: str = "eelswimmer"):
        self.fmu = find_fmu(fmu)
        md = read_model_description(str(self.fmu))
        self._variables = {v.name: v for v in md.modelVariables}
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped(self.fmu),
                               modelIdentifier=md.coSimulation.modelIdentifier,
                               instanceName=instance_name)
        self.slave.instantiate()
        self._open = True
        self.slave.setupExperiment(startTime=start_time)
        self.set(parameters or {})
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()
        self.time = float(start_time)
        self._state_vrs = list(range(FIRST_STATE_VR, FIRST_STATE_VR + STATE_COUNT))
        self._real_vrs: dict[tuple[str, ...], list[int]] = {}

    def variable(self, name: str):
        """The fmpy ScalarVariable of `name`; KeyError names an unknown one."""
        try:
            return self._variables[name]
        except KeyError:
            raise KeyError(f"{name!r} is not a variable of {self.fmu.name}") from None

    def set(self, values: Mapping[str, float | int | bool | str]) -> None:
        """Sets variables by name, each with its type's setter."""
        for name in values:
            self.variable(name)
        set_by_type(self.slave, self._variables, values)

    def get(self, names: Iterable[str]) -> np.ndarray:
        """The Real (or Integer, as float) values of `names`, in order."""
        names = tuple(names)
        vrs = self._real_vrs.get(names)
        if vrs is None:
            if all(self.variable(n).type == "Real" for n in names):
                vrs = self._real_vrs[names] = [self._variables[n].valueReference for n in names]
            else:
                return np.array([self[n] for n in names], dtype=float)
        return np.array(self.slave.getReal(vrs))

    def __getitem__(self, name: str) -> float:
        v = self.variable(name)
        if v.type == "Real":
            return self.slave.getReal([v.valueReference])[0]
        if v.type == "Integer":
            return self.slave.getInteger([v.valueReference])[0]
        if v.type == "Boolean":
            return self.slave.getBoolean([v.valueReference])[0]
        return self.slave.getString([v.valueReference])[0].decode()

    def step(self, h: float) -> None:
        """Advances by h seconds (one fmi2DoStep); a step the FMU cannot complete
        raises with its message."""
        self.slave.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def advance_to(self, t: float) -> None:
        """One step from the current time to t."""
        self.step(t - self.time)

    def continuous_state(self) -> np.ndarray:
        """The 67 continuous states (the model-exchange state vector) at the current time."""
        return np.array(self.slave.getReal(self._state_vrs))

    def save(self):
        """A handle to the FMU's complete state (fmi2GetFMUstate), for `restore`.
        Free it with `free` when no longer needed."""
        return self.slave.getFMUState(), self.time

    def restore(self, saved) -> None:
        """Back to a state `save` took, bit for bit."""
        state, self.time = saved
        self.slave.setFMUState(state)

    def free(self, saved) -> None:
        self.slave.freeFMUState(saved[0])

    def serialize(self, saved) -> bytes:
        """A saved state as bytes (fmi2SerializeFMUstate), for another instance or process."""
        return bytes(self.slave.serializeFMUState(saved[0])) + np.float64(saved[1]).tobytes()

    def deserialize(self, data: bytes):
        """A handle to the state `serialize` wrote, for `restore`."""
        blob, time = data[:-8], float(np.frombuffer(data[-8:], dtype=np.float64)[0])
        return self.slave.deserializeFMUState(bytes(blob)), time

    def close(self) -> None:
        if self._open:
            self._open = False
            self.slave.terminate()
            self.slave.freeInstance()

    def __enter__(self) -> "Swimmer":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def model_exchange(fmu: str | os.PathLike | None = None, inputs: Mapping[str, float] | None = None,
                   parameters: Mapping[str, float] | None = None, instance_name: str = "exchange"):
    """The FMU as a model-exchange instance (fmpy's FMU2Model) in continuous-time mode
    at t = 0, with `parameters` set before initialisation and `inputs` after: for
    calling fmi2SetContinuousStates, fmi2GetDerivatives and
    fmi2GetDirectionalDerivative directly. The caller terminates and frees it."""
    from fmpy.fmi2 import FMU2Model

    path = find_fmu(fmu)
    md = read_model_description(str(path))
    variables = {v.name: v for v in md.modelVariables}
    m = FMU2Model(guid=md.guid, unzipDirectory=unzipped(path),
                  modelIdentifier=md.modelExchange.modelIdentifier, instanceName=instance_name)
    m.instantiate()
    m.setupExperiment(startTime=0.0)
    set_by_type(m, variables, parameters or {})
    m.enterInitializationMode()
    m.exitInitializationMode()
    m.newDiscreteStates()
    m.enterContinuousTimeMode()
    set_by_type(m, variables, inputs or {})
    return m
