"""Segment the object from a point cloud: the table plane, then clusters above it.

The standard tabletop recipe (as Open3D's ``segment_plane`` and ``cluster_dbscan`` do it),
here with scikit-learn, which is lighter to install (docs/decisions.md):

1. **Table plane**: RANSAC (``sklearn.linear_model.RANSACRegressor``) fits the dominant
   plane ``z = a x + b y + c`` in the world frame (the camera's extrinsics are known, so
   the table is near horizontal there) over the points within ``workspace`` of the
   ``centre``, inliers within ``plane_threshold``.
2. **Above the table**: points more than ``table_margin`` above the plane and less than
   ``max_height`` above it, still within the workspace.
3. **Clusters**: DBSCAN (``sklearn.cluster.DBSCAN``) with ``cluster_eps`` and
   ``min_samples``; clusters of fewer than ``min_points`` points are noise.
4. **The object**: the largest remaining cluster (a real setup points the camera at the
   object it is asked to grasp).

Objects that touch form one cluster: the fit then sees one larger object, and the
pipeline's later stages say what becomes of it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vmgrasp.errors import SegmentationError

__all__ = ["Segmentation", "SegmentationError", "SegmentationSettings", "segment"]


@dataclass(frozen=True)
class SegmentationSettings:
    """The segmentation's numbers (module docstring).

    Attributes:
        centre: [m] (x, y) of the workspace's centre in the world.
        workspace: [m] half side of the square workspace about ``centre``.
        plane_threshold: [m] RANSAC inlier distance to the plane.
        table_margin: [m] points less than this above the plane belong to the table.
        max_height: [m] points higher than this above the plane are ignored.
        cluster_eps: [m] DBSCAN neighbourhood radius.
        min_samples: DBSCAN core-point count.
        min_points: smallest cluster kept as an object.
        plane_samples: points the plane is fitted on (a seeded subsample).
        seed: the RANSAC's and the subsample's seed.
    """

    centre: tuple[float, float] = (0.0, 0.0)
    workspace: float = 0.3
    plane_threshold: float = 0.004
    table_margin: float = 0.006
    max_height: float = 0.4
    cluster_eps: float = 0.012
    min_samples: int = 8
    min_points: int = 100
    plane_samples: int = 20000
    seed: int = 0


@dataclass(frozen=True)
class Segmentation:
    """The result of :func:`segment`.

    Attributes:
        object_points: (N, 3) [m] the object's points in the world.
        normal: the table plane's unit normal (pointing up).
        offset: [m] the plane is ``normal . p = offset``.
        table_points: how many points were table inliers.
        clusters: the sizes of all clusters above the table, largest first.
    """

    object_points: np.ndarray
    normal: np.ndarray
    offset: float
    table_points: int
    clusters: tuple[int, ...]

    def height(self, points: np.ndarray) -> np.ndarray:
        """[m] the points' heights above the table plane."""
        return points @ self.normal - self.offset

    def plane_axes(self) -> tuple[np.ndarray, np.ndarray]:
        """Unit axes u, v of the table plane (``v = normal x u``; u across the world's x
        unless the normal lies near it)."""
        normal = np.asarray(self.normal, dtype=float)
        u = np.cross(normal, [1.0, 0.0, 0.0] if abs(normal[0]) < 0.9 else [0.0, 1.0, 0.0])
        u /= np.linalg.norm(u)
        return u, np.cross(normal, u)

    def to_dict(self) -> dict:
        """JSON-ready summary."""
        return {
            "object_points": len(self.object_points),
            "table_normal": [float(v) for v in self.normal],
            "table_offset": self.offset,
            "table_points": self.table_points,
            "clusters": list(self.clusters),
        }


def segment(points: np.ndarray, settings: SegmentationSettings | None = None) -> Segmentation:
    """Find the table and the object in a world-frame cloud (module docstring).

    Raises:
        SegmentationError: too few points, no table plane, or no cluster above it.
    """
    from sklearn.cluster import DBSCAN
    from sklearn.linear_model import LinearRegression, RANSACRegressor

    s = settings or SegmentationSettings()
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    inside = np.all(np.abs(pts[:, :2] - np.asarray(s.centre)) <= s.workspace, axis=1)
    pts = pts[inside]
    if len(pts) < max(3 * s.min_points, 50):
        raise SegmentationError(f"the cloud has {len(pts)} points in the workspace: no table in view")
    rng = np.random.default_rng(s.seed)
    sample = pts[rng.choice(len(pts), size=min(len(pts), s.plane_samples), replace=False)]
    ransac = RANSACRegressor(LinearRegression(), residual_threshold=s.plane_threshold, max_trials=200,
                             random_state=s.seed)  # fmt: skip
    ransac.fit(sample[:, :2], sample[:, 2])
    a, b = (float(v) for v in ransac.estimator_.coef_)
    c = float(ransac.estimator_.intercept_)
    norm = float(np.sqrt(a * a + b * b + 1.0))
    normal = np.array([-a, -b, 1.0]) / norm
    offset = c / norm
    height = pts @ normal - offset
    table = int(np.count_nonzero(np.abs(height) <= s.plane_threshold))
    if table < s.min_points or np.degrees(np.arccos(normal[2])) > 30.0:
        raise SegmentationError("no table plane in view: the dominant plane is too small or too steep")
    above = pts[(height > s.table_margin) & (height < s.max_height)]
    if len(above) < s.min_points:
        raise SegmentationError(f"no object on the table: {len(above)} points above it")
    labels = DBSCAN(eps=s.cluster_eps, min_samples=s.min_samples).fit_predict(above)
    ids, counts = np.unique(labels[labels >= 0], return_counts=True)
    order = np.argsort(-counts)
    sizes = tuple(int(counts[i]) for i in order if counts[i] >= s.min_points)
    if not sizes:
        raise SegmentationError(f"no object on the table: no cluster of {s.min_points} points or more above it")
    chosen = above[labels == ids[order[0]]]
    return Segmentation(object_points=chosen, normal=normal, offset=offset, table_points=table, clusters=sizes)
