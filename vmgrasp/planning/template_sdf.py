"""The signed distance to a template's surface, and its outward normal.

Exact for each kind, in the template's frame: a sphere ``|p| - r``; a finite cylinder
(axis local z, flat caps) and a box (half extents width/2, length/2, thickness/2 along
local x, y, z) by the usual closed-form SDFs. Negative inside. The normal is the SDF's
gradient, taken by central differences (it is exact away from edges and corners, and a
unit average across them).
"""

from __future__ import annotations

import numpy as np

from vmgrasp.templates import Cylinder, FlatBox, Sphere, Template

NORMAL_STEP = 1e-5
"""[m] central-difference step of the normal."""


def _local_sdf(template: Template, p: np.ndarray) -> np.ndarray:
    """Signed distance [m] of points ``p`` (..., 3) given in the template's own frame."""
    if isinstance(template, Sphere):
        return np.linalg.norm(p, axis=-1) - template.radius
    if isinstance(template, Cylinder):
        d = np.stack([np.linalg.norm(p[..., :2], axis=-1) - template.radius, np.abs(p[..., 2]) - template.height / 2],
                     axis=-1)  # fmt: skip
    elif isinstance(template, FlatBox):
        half = np.array([template.width, template.length, template.thickness]) / 2
        d = np.abs(p) - half
    else:  # pragma: no cover - every template kind is handled above
        raise TypeError(f"no signed distance for {type(template).__name__}")
    outside = np.linalg.norm(np.maximum(d, 0.0), axis=-1)
    inside = np.minimum(np.max(d, axis=-1), 0.0)
    return outside + inside


def to_local(template: Template, points: np.ndarray) -> np.ndarray:
    """World points (..., 3) in the template's frame."""
    pose = template.pose
    return (np.asarray(points, dtype=float) - np.asarray(pose.position)) @ pose.rotation


def signed_distance(template: Template, points: np.ndarray) -> np.ndarray:
    """Signed distance [m] from world points (..., 3) to the template's surface (negative inside)."""
    return _local_sdf(template, to_local(template, points))


def surface_normal(template: Template, points: np.ndarray) -> np.ndarray:
    """Outward unit normals (..., 3), in the world frame, of the surface nearest each point."""
    local = to_local(template, points)
    grad = np.zeros(local.shape)
    for axis in range(3):
        step = np.zeros(3)
        step[axis] = NORMAL_STEP
        grad[..., axis] = (_local_sdf(template, local + step) - _local_sdf(template, local - step)) / (2 * NORMAL_STEP)
    norm = np.linalg.norm(grad, axis=-1, keepdims=True)
    grad = grad / np.where(norm > 0, norm, 1.0)
    return grad @ template.pose.rotation.T


def closest_surface_point(template: Template, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(surface points, outward normals) nearest world points (..., 3): each point moved
    along its normal by minus its signed distance."""
    normals = surface_normal(template, points)
    return np.asarray(points) - signed_distance(template, points)[..., None] * normals, normals
