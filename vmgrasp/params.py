"""Planner parameters: the paper's table per grasp type, plus the grasp-specific elements.

Stiffness and damping do not depend on the template size; the size only sets the
geometry. Units are SI: N/m, N*s/m, m, rad, kg.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from vmgrasp.errors import ParameterError, UnknownNameError

GRASP_TYPES = ("medium_wrap", "power_sphere", "lateral_pinch")
"""The grasp types, paired with the cylinder, the sphere and the flat box."""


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
    sample_rate: float = _p(100.0, "Hz", "rate of the samples written to the plan", lo=1.0, hi=1000.0)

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


_PAPER_TABLE: dict[str, dict[str, float]] = {
    # The paper's table (method.md, section 5).
    "medium_wrap": dict(k_obj=5.0, c_max=5.0, k0=0.05, alpha=1.5, beta=0.5, c0=0.05, c1=0.1, d=0.01),
    "power_sphere": dict(k_obj=5.0, c_max=5.0, k0=0.05, alpha=1.0, beta=0.1, c0=0.15, c1=0.2, d=0.01),
    "lateral_pinch": dict(k_obj=5.0, c_max=5.0, k0=0.1, alpha=1.0, beta=1.0, c0=0.05, c1=0.1, d=0.005),
}

_CHOSEN_HERE: dict[str, dict[str, float]] = {
    # The squeeze was chosen by lifting the matched objects in the physical world (4, 9,
    # 12, 15 mm tried; see the README). The power sphere starts 12 mm from the palm instead
    # of 15 mm (chosen on held-out 6 and 8 cm templates: 28/28 size and pose cases held
    # against 24/28), with the outer fingers spread 0.35 rad and the thumb's rest rotation
    # 0.9 rad (with the centre 2 cm towards the thumb: held-out 6/6.5/7.5/8 cm templates on
    # 1-1.5 cm smaller spheres and offsets, 27/28 held against 21/28). Everything else is
    # at the field defaults.
    "medium_wrap": dict(squeeze=0.015),
    "power_sphere": dict(squeeze=0.02, palm_gap=0.012, spread=0.35, thumb_rotation=0.9),
    "lateral_pinch": dict(squeeze=0.012),
}

_DEFAULTS: dict[str, dict[str, float]] = {g: {**_PAPER_TABLE[g], **_CHOSEN_HERE[g]} for g in _PAPER_TABLE}


def default_params(grasp: str) -> Params:
    """The default parameters of a grasp type.

    Raises:
        UnknownNameError: for an unknown grasp type.
    """
    if grasp not in _DEFAULTS:
        raise UnknownNameError("grasp type", grasp, GRASP_TYPES)
    return Params(**_DEFAULTS[grasp])


def parse_overrides(items: list[str]) -> dict[str, float]:
    """Parse ``NAME=VALUE`` strings from the command line.

    Raises:
        ParameterError: for a malformed item or a value that is not a number.
        UnknownNameError: for an unknown name.
    """
    names = parameter_names()
    out: dict[str, float] = {}
    for item in items:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ParameterError(f"--param expects NAME=VALUE, got {item!r}")
        if name not in names:
            raise UnknownNameError("parameter", name, names)
        try:
            out[name] = float(text)
        except ValueError:
            raise ParameterError(f"parameter {name}: {text!r} is not a number") from None
    return out


def stiffness_ij(params: Params, finger: int, phalanx: int, n_fingers: int = 5, n_phalanges: int = 3) -> float:
    """The contractive spring stiffness k_ij [N/m] of the geometric scaling law.

    k_ij = k0 * alpha**((i-1)/(Nf-1)) * beta**((j-1)/(Np-1)).

    Args:
        params: supplies k0, alpha and beta.
        finger: i, from 1 (little finger) to Nf (thumb): alpha > 1 advances the thumb
            and the index.
        phalanx: j, from 1 (distal) to Np (proximal): beta < 1 makes the distal
            phalanges the strongest.
        n_fingers: Nf.
        n_phalanges: Np.
    """
    if not (1 <= finger <= n_fingers and 1 <= phalanx <= n_phalanges):
        raise ParameterError(f"finger {finger} / phalanx {phalanx} out of range")
    return (
        params.k0
        * params.alpha ** ((finger - 1) / (n_fingers - 1))
        * params.beta ** ((phalanx - 1) / (n_phalanges - 1))
    )
