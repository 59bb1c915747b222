"""Pieces shared by the mechanisms: site lists, the stiffness assignment, frames."""

from __future__ import annotations

import numpy as np

from vmgrasp.mechanisms.base import Repulsion, skin_of
from vmgrasp.params import Params, stiffness_ij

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


def stiffness_for(params: Params, finger: str, phalanx: str) -> float:
    """k_ij [N/m] of an attracted point, by finger prefix and phalanx name."""
    return stiffness_ij(params, FINGER_INDEX[finger], PHALANX_INDEX[phalanx])


def repulsions(sites: tuple[str, ...], surface: float, squeeze: float) -> list[Repulsion]:
    """Repelled points whose skin rests ``squeeze`` [m] inside a surface at ``surface`` [m]."""
    out = []
    for site in sites:
        skin = skin_of(site)
        out.append(Repulsion(site=site, rest=surface + skin - squeeze, skin=skin, finger=finger_of(site)))
    return out


def frame_quat(x_axis: np.ndarray, z_axis: np.ndarray) -> np.ndarray:
    """Quaternion (w, x, y, z) of the frame with the given x axis and (orthogonalised) z axis."""
    import mujoco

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
    import mujoco

    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.asarray(mat, dtype=float).reshape(-1))
    return tuple(q)  # type: ignore[return-value]
