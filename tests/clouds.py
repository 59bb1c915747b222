"""Helpers shared by the perception tests: synthetic segmentations and one-sided views."""

import numpy as np

from vmgrasp.perception.cloud_fit import CloudFitSettings
from vmgrasp.perception.segmentation import Segmentation

UP = np.array([0.0, 0.0, 1.0])

STOP29_FIT = CloudFitSettings(fit_surface="hull", visible_score=False, lying_axis_refits=0)
"""The cloud fit of stop 29: the hull only, ranked by the mesh fit's scores."""


def segmentation_of(points: np.ndarray) -> Segmentation:
    """A segmentation of ``points`` [m] on the table z = 0."""
    return Segmentation(object_points=points, normal=UP, offset=0.0, table_points=1000, clusters=(len(points),))


def seen_from(points: np.ndarray, normals: np.ndarray, camera) -> np.ndarray:
    """The points whose surface faces the camera (the back is never seen), above 6 mm."""
    facing = np.sum((np.asarray(camera) - points) * normals, axis=1) > 0
    return points[facing & (points[:, 2] > 0.006)]
