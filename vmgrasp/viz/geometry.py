"""Shared pieces of the Rerun recordings: MuJoCo geoms as Rerun shapes, quaternion order,
and writing a recording atomically."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import mujoco
import numpy as np
import rerun as rr

from vmgrasp.atomic import atomic_path

HAND_COLOR = (200, 200, 205)


def write_recording(path: str | Path, recording_id: str, write: Callable[[rr.RecordingStream], None]) -> Path:
    """Write a recording to ``path`` through a temporary file in its folder, renamed into
    place; ``write(rec)`` logs everything to the stream."""
    with atomic_path(path) as tmp:
        rec = rr.RecordingStream("vmgrasp", recording_id=recording_id)
        rec.save(str(tmp))
        rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        write(rec)
        rec.flush()
    return Path(path)


def xyzw(wxyz: np.ndarray) -> np.ndarray:
    """MuJoCo quaternions (w, x, y, z) to Rerun's (x, y, z, w), row-wise."""
    q = np.atleast_2d(wxyz)
    return np.column_stack([q[:, 1:], q[:, :1]])


def shape_of(model: mujoco.MjModel, g: int, color) -> rr.AsComponents | None:
    kind = model.geom_type[g]
    size = model.geom_size[g]
    if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
        return rr.Capsules3D(lengths=[2 * size[1]], radii=[size[0]], translations=[[0, 0, -size[1]]], colors=[color])
    if kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
        return rr.Cylinders3D(lengths=[2 * size[1]], radii=[size[0]], colors=[color])
    if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
        return rr.Ellipsoids3D(half_sizes=[[size[0]] * 3], colors=[color], fill_mode="solid")
    if kind == mujoco.mjtGeom.mjGEOM_BOX:
        return rr.Boxes3D(half_sizes=[size], colors=[color], fill_mode="solid")
    return None


def log_geom(rec: rr.RecordingStream, path: str, model: mujoco.MjModel, g: int, color) -> None:
    shape = shape_of(model, g, color)
    if shape is None:
        return
    rec.log(path, rr.Transform3D(translation=model.geom_pos[g], quaternion=xyzw(model.geom_quat[g])[0]), static=True)
    rec.log(path, shape, static=True)
