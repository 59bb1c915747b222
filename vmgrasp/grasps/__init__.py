"""The grasp registry: one entry per grasp type, with its template, mechanism,
pre-grasp configuration, parameter defaults and sweep configuration.

A new grasp type is one module here (its pre-grasp dataclass and ENTRY), its mechanism
under vmgrasp.planning.mechanisms, and one line below.
"""

from __future__ import annotations

from vmgrasp.grasps import lateral_pinch, medium_wrap, power_sphere
from vmgrasp.grasps.config import PregraspConfig
from vmgrasp.grasps.entry import GraspType, PoseAxis, SweepConfig
from vmgrasp.grasps.registry import entries, for_plan, for_template, get, names, register

for _module in (medium_wrap, power_sphere, lateral_pinch):
    register(_module.ENTRY)

GRASP_TYPES = names()
"""The registered grasp types."""


def default_params(grasp: str):
    """The default parameters of a grasp type (see :meth:`GraspType.default_params`).

    Raises:
        UnknownNameError: for an unknown grasp type.
    """
    return get(grasp).default_params()


__all__ = [
    "GRASP_TYPES",
    "GraspType",
    "PoseAxis",
    "PregraspConfig",
    "SweepConfig",
    "default_params",
    "entries",
    "for_plan",
    "for_template",
    "get",
    "names",
    "register",
]
