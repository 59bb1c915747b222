"""Pieces shared by the mechanisms: site lists, the stiffness assignment, frames."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from vmgrasp.errors import ParameterError
from vmgrasp.hand import skin_radius_of
from vmgrasp.params import Params
from vmgrasp.planning.mechanisms.base import Attraction, MechanismParts, Repulsion, add_contractive
from vmgrasp.poses import Pose

FINGER_INDEX = {"lf": 1, "rf": 2, "mf": 3, "ff": 4, "th": 5}
"""i of the scaling law: the little finger is 1, the thumb Nf = 5 (alpha > 1 advances the
thumb and the index)."""

PHALANX_INDEX = {"distal": 1, "middle": 2, "proximal": 3}
"""j of the scaling law: the distal phalanx is 1, the proximal Np = 3."""

WRAP_ATTRACTED = tuple((f, p) for f in ("ff", "mf", "rf", "lf") for p in ("distal", "middle", "proximal")) + (
    ("th", "distal"),
    ("th", "middle"),
)
"""The 14 attracted points of the wraps: every finger phalanx, the thumb's distal and middle."""

HAND_REPELLED = tuple(
    f"rh_rep_{f}{p}" for f in ("ff", "mf", "rf", "lf") for p in ("proximal", "middle", "distal", "tip")
) + (
    "rh_rep_lfmetacarpal",
    "rh_rep_thbase",
    "rh_rep_thproximal",
    "rh_rep_thmiddle",
    "rh_rep_thdistal",
    "rh_rep_thtip",
    "rh_rep_palm_low",
    "rh_rep_palm_mid",
    "rh_rep_palm_high",
    "rh_rep_palm_thenar",
)
"""The repelled points of the wraps (26, of which the four palm points cannot move: the
planner keeps the palm fixed, they only enter the start-clearance check)."""


def finger_of(site: str) -> str:
    """Finger prefix of a hand site name ('ff' ... 'th', or 'palm')."""
    part = site.removeprefix("rh_att_").removeprefix("rh_rep_")
    if part.startswith("palm"):
        return "palm"
    return part[:2]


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


def stiffness_for(params: Params, finger: str, phalanx: str) -> float:
    """k_ij [N/m] of an attracted point, by finger prefix and phalanx name."""
    return stiffness_ij(params, FINGER_INDEX[finger], PHALANX_INDEX[phalanx])


def rest_length(surface: float, skin: float, params: Params) -> float:
    """Rest length [m] of a repelled point: its skin rests ``squeeze`` inside the surface
    (capped at ``params.rest_floor`` of surface + skin: on thin templates no point is asked
    to cross the core)."""
    return max(surface + skin - params.squeeze, params.rest_floor * (surface + skin))


def terminal_distance(surface: float, skin: float, params: Params) -> float:
    """Distance [m] of a terminal from the core: ``pull_depth`` below the rest length
    (at least half the rest length)."""
    rest = rest_length(surface, skin, params)
    return max(rest - params.pull_depth, 0.5 * rest)


def repulsions(sites: tuple[str, ...], surface: float, params: Params) -> list[Repulsion]:
    """The repelled points at ``sites`` for a surface ``surface`` [m] from the core."""
    out = []
    for site in sites:
        skin = skin_radius_of(site)
        out.append(Repulsion(site=site, rest=rest_length(surface, skin, params), skin=skin, finger=finger_of(site)))
    return out


@dataclass(frozen=True)
class TerminalStart:
    """Where one attracted point starts, and how far from the core its terminal sits.

    Attributes:
        finger: finger prefix ('ff' ... 'th').
        phalanx: 'distal', 'middle' or 'proximal'.
        name: element name (``vm_<finger><phalanx>``: the contractive tendon and its actuator).
        local: the attracted site's start [m] in the template frame.
        distance: the terminal's distance [m] from the core (``terminal_distance``).
    """

    finger: str
    phalanx: str
    name: str
    local: np.ndarray
    distance: float

    @property
    def terminal(self) -> str:
        """Name of the terminal's body and site."""
        return f"{self.name}_terminal"


def terminal_starts(
    points: tuple[tuple[str, str], ...], frame: Pose, surface: float, sites: dict[str, np.ndarray], params: Params
) -> list[TerminalStart]:
    """One :class:`TerminalStart` per attracted (finger, phalanx), for a template whose
    surface lies ``surface`` [m] from its core; ``sites`` are the open hand's world positions."""
    out = []
    for finger, phalanx in points:
        site = f"rh_att_{finger}{phalanx}"
        distance = terminal_distance(surface, skin_radius_of(site), params)
        local = frame.inverse().apply(sites[site])
        out.append(TerminalStart(finger, phalanx, f"vm_{finger}{phalanx}", local, distance))
    return out


def add_free_hinge(body: mujoco.MjsBody, name: str, axis: list[float], damping: float) -> mujoco.MjsJoint:
    """An unlimited hinge of a terminal, with viscous damping [N*m*s/rad]."""
    hinge = body.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_HINGE, axis=axis)
    hinge.limited = mujoco.mjtLimited.mjLIMITED_FALSE
    hinge.damping[0] = damping
    return hinge


def frame_quat(x_axis: np.ndarray, z_axis: np.ndarray) -> np.ndarray:
    """Quaternion (w, x, y, z) of the frame with the given x axis and (orthogonalised) z axis."""
    x = np.asarray(x_axis, dtype=float)
    x = x / np.linalg.norm(x)
    z = np.asarray(z_axis, dtype=float)
    z = z - (z @ x) * x
    z = z / np.linalg.norm(z)
    y = np.cross(z, x)
    mat = np.column_stack([x, y, z]).reshape(-1)
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, mat)
    return q


def quat_from_matrix(mat: np.ndarray) -> tuple[float, float, float, float]:
    """Quaternion (w, x, y, z) of a 3x3 rotation matrix."""
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.asarray(mat, dtype=float).reshape(-1))
    return tuple(q)  # type: ignore[return-value]


PALM_SKIN_Y = -0.012
"""y [m] of the palm's palmar skin in the palm frame."""

SIDE_APPROACH = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])
"""Palm axes (columns) in the template frame for the wraps: x_palm = z_t (thumb towards
the template's +z), y_palm = -x_t (palm facing +x), z_palm = -y_t (fingers along -y)."""


def side_approach_palm(centre_in_palm: np.ndarray) -> Pose:
    """Palm pose in the template frame that puts the template origin at ``centre_in_palm``
    [m] (a point of the palm frame), with the side-approach orientation."""
    origin = -SIDE_APPROACH @ np.asarray(centre_in_palm, dtype=float)
    return Pose(tuple(origin), quat_from_matrix(SIDE_APPROACH))


def attract(
    spec: mujoco.MjSpec, parts: MechanismParts, params: Params, finger: str, phalanx: str, terminal_site: str
) -> Attraction:
    """Join the attracted point of ``finger``/``phalanx`` to a terminal site by a
    contractive spring of stiffness k_ij, and record it in ``parts``."""
    site = f"rh_att_{finger}{phalanx}"
    k = stiffness_for(params, finger, phalanx)
    name = f"vm_{finger}{phalanx}"
    add_contractive(spec, name, site, terminal_site, k, params.c0)
    attraction = Attraction(name, site, terminal_site, finger, phalanx, k, skin_radius_of(site))
    parts.attractions.append(attraction)
    return attraction


def add_template_geom(spec: mujoco.MjSpec, geom_type: mujoco.mjtGeom, size: list[float]) -> None:
    """The template's (non-colliding) geom, used for display and the start-clearance check."""
    geom = spec.body("template").add_geom(name="template_geom", default=spec.find_default("template"))
    geom.type = geom_type
    geom.size = size
