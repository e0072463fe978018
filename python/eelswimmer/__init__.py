"""Python access to the EelSwimmer FMU (see python/README.md).

`find_fmu` locates the FMU the build made; `Swimmer` drives it as an FMI 2.0
co-simulation slave through fmpy with named variables and FMU-state save and
restore; `eelswimmer.casadi` (which needs the `casadi` package) gives the model
exchange FMU to CasADi.
"""
from .fmu import FmuNotFound, find_fmu, unzipped
from .swimmer import STATE_COUNT, FIRST_STATE_VR, Swimmer

__all__ = ["FmuNotFound", "find_fmu", "unzipped", "Swimmer", "STATE_COUNT", "FIRST_STATE_VR"]
