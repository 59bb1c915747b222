"""Score a partial cloud's template candidate by what the camera could have seen of it.

The mesh fit (:func:`vmgrasp.objects.fit_template`) scores a candidate by how much of the
primitive's surface lies near the object's surface (``coverage``) and how near the surface
lies to the primitive (``residual``). Fitted to one view's completed cloud, both count what
no camera sees: the back and the underside of the primitive, and the walls the shadows and
the columns put under a seen surface. A lying handle's cylinder then covers little (its
lower half is in the air beside the shadows' vertical walls) and lies far from those walls,
and the flat box around the whole tool, handle and head, outscores it.

Here the candidate's fit is measured only where a camera at ``view`` could see it:

* coverage: the fraction of the primitive's surface samples that face the camera (their
  outward normal within ``grazing`` of the line of sight: steeper ones are lost to the noise
  model's grazing rule) and stand above the table by more than ``floor``, within
  ``max(COVERAGE_TOLERANCE * scale, tolerance)`` of a visible point. A cylinder counts its
  side wall, a sphere its surface, a box its faces (as the mesh fit does).
* residual: the mean distance of the visible points to the refitted primitive (a cylinder's
  over the points within its height: a hammer's head does not count against its handle).

The candidate's score becomes its shape term (the rule, from the mesh fit) times
``coverage * exp(-residual / (RESIDUAL_SCALE * scale))``, the mesh fit's own fit factor,
with ``scale`` the geometric mean of the completed cloud's extents. Other parts of the
object may hide some of a primitive's camera-facing surface (a hammer's head in front of
its handle); that lowers the coverage, as a real occlusion does.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

from vmgrasp.objects.fit import (
    COVERAGE_TOLERANCE,
    RESIDUAL_SCALE,
    TemplateCandidate,
    box_surface,
    cylinder_wall,
    fibonacci_directions,
)
from vmgrasp.perception.segmentation import Segmentation

ROWS = 48
"""Most rows of samples along a cylinder's side wall (the mesh fit's coverage takes 24)."""

SPHERE_SAMPLES = 400
"""Samples on a sphere (a Fibonacci lattice)."""


def primitive_samples(c: TemplateCandidate) -> tuple[np.ndarray, np.ndarray]:
    """Points [m] on a candidate's surface and their outward unit normals, in its frame's
    parent (the world for a cloud fit): a cylinder's side wall, a sphere, a box's faces, on
    the mesh fit's own grids (:func:`vmgrasp.objects.fit.cylinder_wall`, ``fibonacci_directions``,
    ``box_surface``)."""
    rot = np.asarray(c.pose.rotation, dtype=float)
    centre = np.asarray(c.pose.position, dtype=float)
    if c.kind == "cylinder":
        radius = c.sizes["diameter"] / 2
        points = cylinder_wall(centre, rot, radius, c.sizes["height"], max_rows=ROWS)
        rel = points - centre
        axis = rot[:, 2]
        return points, (rel - np.outer(rel @ axis, axis)) / radius
    if c.kind == "sphere":
        normal = fibonacci_directions(SPHERE_SAMPLES) @ rot.T
        return centre + c.sizes["diameter"] / 2 * normal, normal
    half = np.array([c.sizes["width"], c.sizes["length"], c.sizes["thickness"]]) / 2
    local = box_surface(half)
    normal = np.where(np.isclose(np.abs(local), half), np.sign(local), 0.0)  # each sample's own face
    return centre + local @ rot.T, normal @ rot.T


def visible_coverage(
    c: TemplateCandidate,
    points: np.ndarray,
    seg: Segmentation,
    view: np.ndarray,
    tolerance: float,
    grazing: float,
    floor: float,
) -> float:
    """[0, 1] the fraction of the candidate's camera-facing surface above the table that lies
    within ``tolerance`` [m] of a visible point (module docstring); 0 when none faces it.

    Args:
        c: the candidate (world frame).
        points: [m] the visible points (N, 3).
        seg: the segmentation (the table plane).
        view: [m] the camera's position.
        tolerance: [m] how near a visible point must be.
        grazing: [deg] the largest angle between a sample's normal and its line of sight.
        floor: [m] samples this near the table or lower are not counted.
    """
    surf, normal = primitive_samples(c)
    sight = view - surf
    sight /= np.linalg.norm(sight, axis=1, keepdims=True)
    facing = (np.einsum("ij,ij->i", normal, sight) >= math.cos(math.radians(grazing))) & (seg.height(surf) > floor)
    if not np.any(facing) or len(points) == 0:
        return 0.0
    dist = cKDTree(points).query(surf[facing], distance_upper_bound=tolerance * (1 + 1e-9))[0]
    return float(np.count_nonzero(dist <= tolerance)) / int(np.count_nonzero(facing))


def visible_score(c: TemplateCandidate, coverage: float, residual: float, scale: float) -> float:
    """The candidate's shape term times the mesh fit's fit factor on what the camera saw:
    ``coverage`` [0, 1], ``residual`` [m] (mean distance of the visible points), ``scale`` [m]."""
    return c.shape * coverage * math.exp(-residual / (RESIDUAL_SCALE * scale))


def tolerance_for(scale: float, least: float) -> float:
    """[m] the coverage tolerance: the mesh fit's share of the object's ``scale`` [m], at least ``least`` [m]."""
    return max(COVERAGE_TOLERANCE * scale, least)
