"""Perception for the autonomous pipeline: a simulated depth camera (ray casting, a
stereo camera's noise), tabletop segmentation and template fitting from a partial cloud.

It sees and fits; it never plans, places or judges (an import contract checks this).
"""

from __future__ import annotations

from vmgrasp.perception.camera import DepthCamera
from vmgrasp.perception.cloud_fit import CloudFit, CloudFitSettings, fit_cloud
from vmgrasp.perception.noise import DepthNoise
from vmgrasp.perception.scene import Table, camera_scene
from vmgrasp.perception.segmentation import Segmentation, SegmentationError, SegmentationSettings, segment

__all__ = [
    "CloudFit",
    "CloudFitSettings",
    "DepthCamera",
    "DepthNoise",
    "Segmentation",
    "SegmentationError",
    "SegmentationSettings",
    "Table",
    "camera_scene",
    "fit_cloud",
    "segment",
]
