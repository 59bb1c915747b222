"""Planner parameters (plain data): the virtual elements' stiffness and damping, the
grasp-specific elements and the simulation settings.

Stiffness and damping do not depend on the template size; the size only sets the
geometry. Units are SI: N/m, N*s/m, m, rad, kg. The defaults of each grasp type (the
paper's table plus the project's choices) are in its registry entry, vmgrasp.grasps.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from vmgrasp.errors import ParameterError, UnknownNameError


def _p(default: float, unit: str, doc: str, *, lo: float = 0.0, hi: float = math.inf) -> Any:
    return field(default=default, metadata={"unit": unit, "doc": doc, "range": (lo, hi)})


@dataclass(frozen=True)
class Params:
    """All tunable numbers of a virtual mechanism.

    The first eight are the paper's table (section 5 of method.md); the rest configure
    the grasp-specific elements and the simulation. Every field can be overridden with
    :meth:`replace` (API) or ``--param NAME=VALUE`` (CLI).
    """

    k_obj: float = _p(5.0, "N/m", "stiffness of the virtual object's ReLU springs")
    c_max: float = _p(5.0, "N*s/m", "peak of the virtual object's ReLU damping")
    k0: float = _p(0.05, "N/m", "base stiffness of the contractive springs")
    alpha: float = _p(1.5, "-", "finger-wise stiffness ratio, thumb over little finger", lo=1e-3)
    beta: float = _p(0.5, "-", "phalanx-wise stiffness ratio, proximal over distal", lo=1e-3)
    c0: float = _p(0.05, "N*s/m", "uniform damping of the contractive springs")
    c1: float = _p(0.1, "N*s/m", "peak of the distance-dependent damping")
    d: float = _p(0.01, "m", "distance where the exponential damping falls to 20 %", lo=1e-5)
    gamma: float = _p(1.05, "-", "inflation of the virtual object where damping starts", lo=1.0, hi=2.0)
    squeeze: float = _p(0.004, "m", "depth of the planned skin inside the template surface (grip force)", hi=0.04)
    rest_floor: float = _p(
        0.5, "-", "a repelled point's rest length is at least this fraction of surface + skin radius "
        "(caps the squeeze on thin templates)", lo=0.05, hi=1.0
    )
    pull_depth: float = _p(
        0.005, "m", "terminals sit this far below the repelled points' rest, so the pull persists", hi=0.03
    )
    palm_gap: float = _p(
        0.015, "m", "wraps: gap between the palm's skin and the template at the start", lo=0.002, hi=0.05
    )
    k_slide: float = _p(0.1, "N/m", "spring pulling cylinder terminals back to their axial start")
    k_spread: float = _p(0.001, "N*m/rad", "power sphere: abduction springs keeping fingers spread")
    spread: float = _p(0.3, "rad", "power sphere: rest spread of the outer fingers' J4")
    thumb_rotation: float = _p(1.2, "rad", "power sphere: rest angle of the thumb rotation THJ5")
    k_corner: float = _p(0.5, "N/m", "lateral pinch: springs driving terminals to corners/centre")
    k_face: float = _p(5.0, "N/m", "lateral pinch: dead-zone springs keeping terminals on the face")
    k_normal_index: float = _p(0.05, "N/m", "lateral pinch: soft normal spring of the index terminals (anisotropy)")
    c_joint: float = _p(1e-4, "N*m*s/rad", "virtual hand: viscous damping of every finger joint")
    c_terminal: float = _p(0.02, "N*s/m", "viscous drag of the terminals sliding on the surface")
    k_coupling: float = _p(
        0.05, "N*m/rad", "virtual hand: spring keeping J1 = J2 as the real hand's coupled tendon does"
    )
    terminal_mass: float = _p(0.01, "kg", "mass of each sliding terminal", lo=1e-5)
    timestep: float = _p(0.002, "s", "integration step of the planning simulation", lo=1e-5, hi=0.01)
    max_time: float = _p(30.0, "s", "simulated time limit of a plan", lo=0.1, hi=120.0)
    settle_speed: float = _p(0.02, "rad/s", "settled when every joint moves slower than this ...")
    settle_window: float = _p(0.3, "s", "... for this long", lo=0.0)
    sample_rate: float = _p(
        100.0, "Hz", "rate of the samples of the planning simulation written to the plan", lo=1.0, hi=1000.0
    )
    pace_floor: float = _p(
        0.0, "rad/s", "the closure's plan (vmc, and interp over its duration) runs every stretch where all "
        "joints move slower than this at this speed (same postures, same final posture; 0: the planning "
        "simulation's own pace; the contact baseline keeps its own timing)", hi=10.0
    )
    final_hold: float = _p(
        0.0, "s", "the closure's plan ends by holding its final posture this long, at sample_rate "
        "(time for the hand's servos to reach it after a paced closure)", hi=10.0
    )
    thumb_sync: float = _p(
        0.0, "-", "share of the lead of the thumb's first arrival over the other fingers' that the "
        "thumb's commands are retimed to take back (0: the planning simulation's timing; 1: the thumb "
        "reaches the template with the first finger; same path, same final posture)", hi=1.0
    )

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            try:
                value = float(value)
            except (TypeError, ValueError):
                raise ParameterError(f"parameter {f.name} must be a number, got {value!r}") from None
            lo, hi = f.metadata["range"]
            if not math.isfinite(value):
                raise ParameterError(f"parameter {f.name} must be finite, got {value}")
            if not lo <= value <= hi:
                raise ParameterError(f"parameter {f.name}={value} is out of range [{lo}, {hi}] {f.metadata['unit']}")
            object.__setattr__(self, f.name, value)

    def replace(self, **overrides: float) -> Params:
        """A copy with some fields changed.

        Raises:
            UnknownNameError: for a name that is not a parameter.
            ParameterError: for an invalid value.
        """
        names = parameter_names()
        for name in overrides:
            if name not in names:
                raise UnknownNameError("parameter", name, names)
        return dataclasses.replace(self, **overrides)

    def to_dict(self) -> dict[str, float]:
        """All fields by name."""
        return dataclasses.asdict(self)


def parameter_names() -> tuple[str, ...]:
    """The names of all parameters, in declaration order."""
    return tuple(f.name for f in dataclasses.fields(Params))
