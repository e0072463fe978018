"""Python access to the EelSwimmer FMU (see python/README.md).

`find_fmu` locates the FMU the build made; `Swimmer` drives it as an FMI 2.0
co-simulation slave through fmpy with named variables and FMU-state save and
restore; `eelswimmer.casadi` (which needs the `casadi` package) gives the model
exchange FMU to CasADi; `eelswimmer.envs` (which needs `gymnasium`) has Gymnasium
environments, registered here as `EelSwimmer/Heading-v0`, `EelSwimmer/Waypoints-v0`
and `EelSwimmer/DepthHeading-v0` when gymnasium is installed.
"""
from .fmu import FmuNotFound, find_fmu, unzipped, unzipped_bytes
from .swimmer import STATE_COUNT, FIRST_STATE_VR, Swimmer, model_exchange

__all__ = ["FmuNotFound", "find_fmu", "unzipped", "unzipped_bytes", "Swimmer", "model_exchange", "STATE_COUNT", "FIRST_STATE_VR"]

try:
    import gymnasium as _gymnasium  # noqa: F401
except ImportError:  # the environments need gymnasium; the rest of the package does not
    pass
else:
    from .envs import register_envs as _register_envs

    _register_envs()
