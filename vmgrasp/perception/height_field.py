"""A segmented object seen from one side as a height field on the table: square columns,
each filled from the table to its highest seen point.

A single view sees an object's top and its near side; what lies under the seen surface
is taken as solid down to the table. Unlike the convex hull of the points and their
shadows, a height field keeps the object's concavities as seen from above: a lying
spoon's handle stays a thin ridge beside its bowl, a hammer's handle beside its head,
where the hull fills the wedge between them. The pipeline's cloud fit takes a lying
cylinder fitted to this surface beside the hull's candidates and keeps the better seen
(``CloudFitSettings.fit_surface = "both"``, vmgrasp.perception.cloud_fit); the templates can
also be fitted to it alone (``"height_field"``; both compared on the pipeline's tuning
objects in benchmarks/tune_pipeline.py). The perceived
centre of mass (vmgrasp.perception.seen_mass) bins the same columns but places each at the
mean of its points' feet (:func:`binned_feet`), as it was chosen.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh
from scipy import ndimage

from vmgrasp.perception.segmentation import Segmentation


@dataclass(frozen=True, eq=False)
class HeightField:
    """Columns on the table plane.

    Attributes:
        origin: [m] a point of the table plane, the grid's corner (world frame).
        u: unit vector of the grid's first axis, in the table plane.
        v: unit vector of its second axis (``normal`` x ``u``).
        normal: the table's unit normal, pointing up.
        cell: [m] the columns' side.
        top: (nu, nv) [m] each column's height above the table (0: no column).
    """

    origin: np.ndarray
    u: np.ndarray
    v: np.ndarray
    normal: np.ndarray
    cell: float
    top: np.ndarray

    def mesh(self) -> trimesh.Trimesh:
        """The columns' outer surface as one closed triangle mesh [m, world frame]: each
        column's top and bottom, and a wall wherever a neighbour is lower (or absent)."""
        top = np.pad(self.top, 1)  # an empty ring: outer walls where the field ends
        quads = []  # each (n, 4, 3) in grid units (cells, cells, m), counter-clockwise seen from outside
        filled = np.argwhere(top > 0)
        i, j = filled[:, 0], filled[:, 1]
        for z, outward in ((top[i, j], True), (np.zeros(len(filled)), False)):  # tops (facing up), bottoms
            quad = np.stack([_corner(i, j, z), _corner(i + 1, j, z), _corner(i + 1, j + 1, z), _corner(i, j + 1, z)], 1)
            quads.append(quad if outward else quad[:, ::-1])
        for axis in (0, 1):  # walls between neighbours along each grid axis, facing the lower one
            a = top[:-1, :] if axis == 0 else top[:, :-1]
            b = top[1:, :] if axis == 0 else top[:, 1:]
            i, j = np.nonzero(a != b)
            lo, hi = np.minimum(a[i, j], b[i, j]), np.maximum(a[i, j], b[i, j])
            if axis == 0:  # between columns (i, j) and (i + 1, j), at grid line i + 1; as listed it faces +u
                (i0, j0), (i1, j1) = (i + 1, j), (i + 1, j + 1)
                flip = a[i, j] < b[i, j]
            else:  # between (i, j) and (i, j + 1), at grid line j + 1; as listed it faces -v
                (i0, j0), (i1, j1) = (i, j + 1), (i + 1, j + 1)
                flip = a[i, j] > b[i, j]
            quad = np.stack([_corner(i0, j0, lo), _corner(i1, j1, lo), _corner(i1, j1, hi), _corner(i0, j0, hi)], 1)
            quads.append(np.where(flip[:, None, None], quad[:, ::-1], quad))
        local = np.concatenate(quads)
        world = (
            self.origin
            + ((local[..., 0:1] - 1) * self.cell) * self.u
            + ((local[..., 1:2] - 1) * self.cell) * self.v
            + local[..., 2:3] * self.normal
        )
        vertices = world.reshape(-1, 3)
        k = 4 * np.arange(len(local))[:, None]
        faces = np.vstack([k + [0, 1, 2], k + [0, 2, 3]])
        return trimesh.Trimesh(vertices, faces, process=True)

    def centre_of_mass(self) -> np.ndarray:
        """[m, world] the volume-weighted centre of the columns (uniform density)."""
        i, j = np.nonzero(self.top > 0)
        h = self.top[i, j]
        mid = self.origin + ((i + 0.5) * self.cell)[:, None] * self.u + ((j + 0.5) * self.cell)[:, None] * self.v
        mid = mid + 0.5 * h[:, None] * self.normal
        return (h @ mid) / h.sum()


def _corner(i: np.ndarray, j: np.ndarray, z: np.ndarray) -> np.ndarray:
    return np.column_stack([np.asarray(i, float), np.asarray(j, float), np.asarray(z, float)])


def binned_feet(seg: Segmentation, cell: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The object's points dropped onto the table plane and binned into square columns.

    Returns:
        feet (N, 3) [m, world] on the table plane, heights (N,) [m] above it (at least 0),
        the plane's grid axes u and v (unit, ``v = normal x u``), and each point's column
        (N, 2), integer cell indices along u and v from the plane's origin.
    """
    pts = np.asarray(seg.object_points, dtype=float)
    normal = np.asarray(seg.normal, dtype=float)
    height = np.maximum(seg.height(pts), 0.0)
    foot = pts - height[:, None] * normal[None, :]
    u, v = seg.plane_axes()
    keys = np.floor(np.column_stack([foot @ u, foot @ v]) / cell).astype(np.int64)
    return foot, height, u, v, keys


def height_field(seg: Segmentation, cell: float, *, close: bool = True) -> HeightField:
    """The segmented object's height field (module docstring).

    Args:
        seg: the segmentation (the object's points and the table plane).
        cell: [m] the columns' side.
        close: fill an empty column whose neighbours on both sides along a grid axis are
            filled (a gap between a few pixels' rays), at its neighbours' mean height.

    Raises:
        ValueError: no points above the table, or a non-positive cell.
    """
    if len(seg.object_points) == 0 or not cell > 0:
        raise ValueError("a height field needs points and a positive cell")
    foot, height, u, v, keys = binned_feet(seg, cell)
    first = keys.min(axis=0)
    keys = keys - first
    top = np.zeros(tuple(int(n) for n in keys.max(axis=0) + 1))
    np.maximum.at(top, (keys[:, 0], keys[:, 1]), height)
    if not (top > 0).any():
        raise ValueError("a height field needs points above the table")
    if close:
        top = _closed(top)
    lo = first * cell  # the grid's corner, in (u, v) on the plane
    origin = foot[0] - (foot[0] @ u - lo[0]) * u - (foot[0] @ v - lo[1]) * v
    return HeightField(origin, u, v, np.asarray(seg.normal, dtype=float), float(cell), top)


def _closed(top: np.ndarray) -> np.ndarray:
    """``top`` with each empty column between two filled ones along a grid axis filled at
    the mean height of its filled neighbours (one pass)."""
    filled = top > 0
    padded = np.pad(filled, 1)
    between = (padded[:-2, 1:-1] & padded[2:, 1:-1]) | (padded[1:-1, :-2] & padded[1:-1, 2:])
    gaps = between & ~filled
    if not gaps.any():
        return top
    kernel = np.array([[0, 1, 0], [1, 0, 1], [0, 1, 0]], dtype=float)
    total = ndimage.convolve(top, kernel, mode="constant")
    count = ndimage.convolve(filled.astype(float), kernel, mode="constant")
    out = top.copy()
    out[gaps] = total[gaps] / count[gaps]
    return out
