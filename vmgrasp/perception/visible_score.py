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

from vmgrasp.objects.fit import COVERAGE_TOLERANCE, RESIDUAL_SCALE, TemplateCandidate
from vmgrasp.perception.segmentation import Segmentation

AROUND = 48
"""Samples around a cylinder's side wall."""

SPHERE_SAMPLES = 400
"""Samples on a sphere (a Fibonacci lattice)."""

BOX_STEP_COUNT = 800
"""About this many samples on a box's faces."""


def primitive_samples(c: TemplateCandidate) -> tuple[np.ndarray, np.ndarray]:
    """Points [m] on a candidate's surface and their outward unit normals, in its frame's
    parent (the world for a cloud fit): a cylinder's side wall, a sphere, a box's faces."""
    rot = np.asarray(c.pose.rotation, dtype=float)
    centre = np.asarray(c.pose.position, dtype=float)
    if c.kind == "cylinder":
        radius, height = c.sizes["diameter"] / 2, c.sizes["height"]
        nz = int(np.clip(round(height / (2 * math.pi * radius / AROUND)), 4, 48))
        th, zz = np.meshgrid(np.linspace(0, 2 * math.pi, AROUND, endpoint=False), (np.arange(nz) + 0.5) / nz - 0.5)
        normal = np.stack([np.cos(th).ravel(), np.sin(th).ravel(), np.zeros(th.size)], axis=1)
        local = radius * normal + np.outer(zz.ravel() * height, [0.0, 0.0, 1.0])
    elif c.kind == "sphere":
        i = np.arange(SPHERE_SAMPLES) + 0.5
        z = 1 - 2 * i / SPHERE_SAMPLES
        th = math.pi * (1 + math.sqrt(5)) * i
        r = np.sqrt(1 - z * z)
        normal = np.stack([r * np.cos(th), r * np.sin(th), z], axis=1)
        local = c.sizes["diameter"] / 2 * normal
    else:
        size = np.array([c.sizes["width"], c.sizes["length"], c.sizes["thickness"]])
        step = math.sqrt(2 * (size[0] * size[1] + size[1] * size[2] + size[0] * size[2]) / BOX_STEP_COUNT)
        pts, nrm = [], []
        for k in range(3):
            i, j = (k + 1) % 3, (k + 2) % 3
            gi, gj = np.meshgrid(*(((np.arange(n) + 0.5) / n - 0.5) * size[m]
                                   for m, n in ((i, max(2, math.ceil(size[i] / step))),
                                                (j, max(2, math.ceil(size[j] / step))))))  # fmt: skip
            for sign in (-1.0, 1.0):
                p = np.zeros((gi.size, 3))
                p[:, i], p[:, j], p[:, k] = gi.ravel(), gj.ravel(), sign * size[k] / 2
                n = np.zeros((gi.size, 3))
                n[:, k] = sign
                pts.append(p)
                nrm.append(n)
        local, normal = np.vstack(pts), np.vstack(nrm)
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
