"""Gymnasium environments of the EelSwimmer FMU (python/README.md, "Environments").

- `EelSwimmer/Heading-v0` (`HeadingEnv`): the planar swimmer holds changing headings.
- `EelSwimmer/Waypoints-v0` (`WaypointsEnv`): it reaches a sequence of points.
- `EelSwimmer/DepthHeading-v0` (`DepthHeadingEnv`): the 3-D swimmer holds changing
  depths and headings.

`import eelswimmer` registers them when gymnasium is installed; this subpackage needs
gymnasium (and Pillow to render).
"""
from __future__ import annotations

import gymnasium

from .base import SwimmerEnv, wrap_angle
from .depth_heading import DepthHeadingEnv
from .heading import HeadingEnv
from .waypoints import WaypointsEnv

#: Gymnasium id -> entry point. The episode's length is the env's own
#: `episode_seconds` (it truncates itself), so no TimeLimit wrapper is registered.
ENTRY_POINTS = {
    "EelSwimmer/Heading-v0": "eelswimmer.envs.heading:HeadingEnv",
    "EelSwimmer/Waypoints-v0": "eelswimmer.envs.waypoints:WaypointsEnv",
    "EelSwimmer/DepthHeading-v0": "eelswimmer.envs.depth_heading:DepthHeadingEnv",
}


def register_envs() -> None:
    """Registers the three ids with gymnasium (once: a second call does nothing)."""
    for env_id, entry_point in ENTRY_POINTS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point=entry_point)


__all__ = ["ENTRY_POINTS", "register_envs", "SwimmerEnv", "HeadingEnv", "WaypointsEnv",
           "DepthHeadingEnv", "wrap_angle"]
