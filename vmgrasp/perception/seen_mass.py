"""Where the mass of an object seen from one side lies: its centre of mass from the cloud.

The placement rule keeps an object's centre of mass on the table when it slides a lying
handle to the table's edge (vmgrasp.sweeps.placement). Of a perceived object it has only
what the camera saw; the convex hull of the points and their shadows fills the gaps
between a knife's handle and its blade tip, so the hull's centroid lies towards the thin
end, and a knife pushed out to it tips off the table. A height field is nearer the
object's own volume: the seen points, projected onto the table plane, binned into square
``cell`` columns, each column filled from the table to its highest seen point; the centre
of mass is the volume-weighted centre of the columns (uniform density, as for the
shipped meshes' hulls). What the camera cannot see under an overhang counts as solid.
"""

from __future__ import annotations

import numpy as np

from vmgrasp.perception.height_field import binned_feet
from vmgrasp.perception.segmentation import Segmentation

CELL = 0.005
"""[m] side of a height field's column (a few pixels at the camera's distance)."""


def seen_centre_of_mass(seg: Segmentation, cell: float = CELL) -> np.ndarray:
    """The centre of mass [m, world] of the segmented object as a height field on the
    table plane (module docstring).

    Args:
        seg: the segmentation (the object's points and the table plane).
        cell: [m] the columns' side.

    Raises:
        ValueError: no points, or a non-positive cell.
    """
    if len(seg.object_points) == 0 or not cell > 0:
        raise ValueError("a centre of mass needs points and a positive cell")
    foot, height, _, _, keys = binned_feet(seg, cell)
    _, column, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    column = column.reshape(-1)
    top = np.zeros(len(counts))
    np.maximum.at(top, column, height)
    centre = np.zeros((len(counts), 3))
    np.add.at(centre, column, foot)
    centre /= counts[:, None]  # each column's footprint: the mean of its points' feet
    if top.sum() <= 0:
        return centre.mean(axis=0)
    mid = centre + 0.5 * top[:, None] * seg.normal[None, :]
    return (top @ mid) / top.sum()
