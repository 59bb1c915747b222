"""Rigid poses: a position and a unit quaternion (w, x, y, z), MuJoCo's convention.

The arithmetic is MuJoCo's own (``mju_mulQuat``, ``mju_rotVecQuat`` ...).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import mujoco
import numpy as np

from vmgrasp.errors import TemplateError, UnknownNameError

_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


def normalized_quaternion(quat: tuple[float, ...] | np.ndarray, what: str = "quaternion") -> tuple[float, ...]:
    """Return ``quat`` (w, x, y, z) scaled to unit norm.

    Raises:
        TemplateError: if it does not have four finite components or is zero.
    """
    q = np.asarray(quat, dtype=float).reshape(-1)
    if q.shape != (4,) or not np.all(np.isfinite(q)):
        raise TemplateError(f"{what} must be four finite numbers (w, x, y, z), got {tuple(q)}")
    n = float(np.linalg.norm(q))
    if n < 1e-9:
        raise TemplateError(f"{what} must not be zero")
    q = q / n
    if q[0] < 0:  # one canonical sign, so equal rotations compare equal
        q = -q
    return tuple(float(v) + 0.0 for v in q)


def quat_from_axis_angle(axis: tuple[float, float, float], angle: float) -> np.ndarray:
    """Quaternion of a rotation by ``angle`` [rad] about ``axis`` (any length)."""
    q = np.zeros(4)
    mujoco.mju_axisAngle2Quat(q, np.asarray(axis, dtype=float), float(angle))
    return q


def parse_orientation(text: str) -> tuple[float, float, float, float]:
    """Parse an orientation given on the command line.

    Accepted forms: ``"w,x,y,z"`` (a quaternion, normalised), or a sequence of rotations
    about the fixed axes applied left to right, ``"x:90"``, ``"z:30,x:-10"`` (degrees).

    Raises:
        TemplateError: if the text is neither form.
    """
    text = text.strip()
    parts = [p.strip() for p in text.split(",") if p.strip()]
    if parts and all(":" in p for p in parts):
        q = quat_from_fixed_axes([parse_axis_angle(part, "orientation") for part in parts])
        return normalized_quaternion(q, "orientation")  # type: ignore[return-value]
    values = parse_vector(text, 4, "orientation")
    return normalized_quaternion(values, "orientation")  # type: ignore[return-value]


def parse_axis_angle(item: str, what: str) -> tuple[str, float]:
    """Parse one ``AXIS:DEG`` rotation (``"z:30"``) into (axis, degrees).

    Raises:
        TemplateError: for a malformed item; UnknownNameError: for an unknown axis.
    """
    axis, sep, deg = item.partition(":")
    axis = axis.strip().lower()
    if not sep:
        raise TemplateError(f"{what} expects AXIS:DEG, got {item!r}")
    if axis not in _AXES:
        raise UnknownNameError("rotation axis", axis, _AXES)
    return axis, _parse_float(deg, f"angle in {item!r}")


def quat_from_fixed_axes(rotations: list[tuple[str, float]] | tuple[tuple[str, float], ...]) -> np.ndarray:
    """Quaternion of rotations (axis name, degrees) about fixed axes, applied in order.

    Raises:
        UnknownNameError: for an unknown axis.
    """
    q = np.array([1.0, 0.0, 0.0, 0.0])
    for axis, deg in rotations:
        if axis not in _AXES:
            raise UnknownNameError("rotation axis", axis, _AXES)
        r = quat_from_axis_angle(_AXES[axis], math.radians(deg))
        out = np.zeros(4)
        mujoco.mju_mulQuat(out, r, q)  # fixed axes: later rotations act on the left
        q = out
    return q


def _parse_float(text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise TemplateError(f"cannot parse {what}: {text!r} is not a number") from None
    if not math.isfinite(value):
        raise TemplateError(f"{what} must be finite, got {text!r}")
    return value


def parse_vector(text: str, n: int, what: str) -> tuple[float, ...]:
    """Parse ``n`` comma- or space-separated finite numbers, e.g. ``"0.1,0,0.05"``.

    Raises:
        TemplateError: if the count is wrong or a value is not a finite number.
    """
    parts = [p for p in re.split(r"[,\s]+", text.strip()) if p]
    if len(parts) != n:
        raise TemplateError(f"{what} needs {n} comma-separated numbers, got {text!r}")
    return tuple(_parse_float(p, what) for p in parts)


@dataclass(frozen=True)
class Pose:
    """A rigid transform.

    Attributes:
        position: translation in [m].
        quaternion: rotation as a unit quaternion (w, x, y, z).
    """

    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    quaternion: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        p = np.asarray(self.position, dtype=float).reshape(-1)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise TemplateError(f"position must be three finite numbers, got {tuple(p)}")
        object.__setattr__(self, "position", tuple(float(v) + 0.0 for v in p))
        object.__setattr__(self, "quaternion", normalized_quaternion(self.quaternion))

    @property
    def rotation(self) -> np.ndarray:
        """The 3x3 rotation matrix."""
        mat = np.zeros(9)
        mujoco.mju_quat2Mat(mat, np.asarray(self.quaternion))
        return mat.reshape(3, 3)

    def apply(self, point: np.ndarray) -> np.ndarray:
        """Map points (..., 3) from this pose's local frame to its parent frame."""
        return np.asarray(point) @ self.rotation.T + np.asarray(self.position)

    def compose(self, child: Pose) -> Pose:
        """The pose of ``child`` (given in this pose's frame) in this pose's parent frame."""
        q = np.zeros(4)
        mujoco.mju_mulQuat(q, np.asarray(self.quaternion), np.asarray(child.quaternion))
        return Pose(tuple(self.apply(np.asarray(child.position))), tuple(q))

    def inverse(self) -> Pose:
        """The inverse transform."""
        q = np.zeros(4)
        mujoco.mju_negQuat(q, np.asarray(self.quaternion))
        r = self.rotation
        return Pose(tuple(-r.T @ np.asarray(self.position)), tuple(q))
