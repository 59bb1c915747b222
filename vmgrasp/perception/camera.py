"""A simulated depth camera: a RealSense D435i's geometry, depth by MuJoCo ray casting.

One ray per pixel from the camera's optical centre through the pixel's centre, cast with
``mujoco.mj_multiRay`` over the scene's geoms (pure CPU: no OpenGL context). The image is
z-depth (the distance along the optical axis, as the D435i reports it), in metres, 0 where
there is no return. Frames follow OpenCV's pinhole convention: x right, y down, z forward.

The camera looks at a ``target`` point from ``distance`` metres, ``elevation`` degrees
above the horizontal and ``azimuth`` degrees about the world's z axis (0: the camera on
the target's +x side, looking towards -x), as a tripod or a robot's head camera would.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from vmgrasp.errors import TemplateError
from vmgrasp.perception.noise import DepthNoise
from vmgrasp.poses import Pose


@dataclass(frozen=True)
class DepthCamera:
    """A pinhole depth camera.

    Attributes:
        width: [px] image width (the D435i's depth stream: 848 x 480 or 640 x 480).
        height: [px] image height.
        hfov: [deg] horizontal field of view (D435i depth: 87).
        vfov: [deg] vertical field of view (D435i depth: 58).
        target: [m] the world point on the optical axis.
        distance: [m] from the optical centre to the target.
        elevation: [deg] of the optical centre above the target's horizontal plane (looking down).
        azimuth: [deg] direction from the target to the camera, about world z (0: +x).
        min_depth: [m] nearest valid depth (D435i at 848 x 480: about 0.28).
        max_depth: [m] farthest depth reported.
    """

    width: int = 848
    height: int = 480
    hfov: float = 87.0
    vfov: float = 58.0
    target: tuple[float, float, float] = (0.0, 0.0, 0.0)
    distance: float = 0.65
    elevation: float = 45.0
    azimuth: float = 180.0
    min_depth: float = 0.28
    max_depth: float = 3.0

    def __post_init__(self) -> None:
        if not (isinstance(self.width, int) and isinstance(self.height, int) and self.width > 1 and self.height > 1):
            raise TemplateError(f"camera image size must be whole pixels above 1, got {self.width} x {self.height}")
        for name in ("hfov", "vfov"):
            value = getattr(self, name)
            if not (math.isfinite(value) and 0.0 < value < 170.0):
                raise TemplateError(f"camera {name} must be in (0, 170) degrees, got {value!r}")
        if not (math.isfinite(self.distance) and self.distance > 0):
            raise TemplateError(f"camera distance must be a positive number of metres, got {self.distance!r}")
        if not (math.isfinite(self.elevation) and -90.0 < self.elevation < 90.0):
            raise TemplateError(f"camera elevation must be in (-90, 90) degrees, got {self.elevation!r}")
        if not (0.0 <= self.min_depth < self.max_depth and math.isfinite(self.max_depth)):
            raise TemplateError(f"camera depth range must be 0 <= min < max, got {self.min_depth}, {self.max_depth}")
        if len(self.target) != 3 or not all(math.isfinite(v) for v in self.target):
            raise TemplateError(f"camera target must be three finite numbers, got {self.target!r}")

    @property
    def fx(self) -> float:
        """[px] focal length along x."""
        return self.width / 2 / math.tan(math.radians(self.hfov) / 2)

    @property
    def fy(self) -> float:
        """[px] focal length along y."""
        return self.height / 2 / math.tan(math.radians(self.vfov) / 2)

    @property
    def principal_point(self) -> tuple[float, float]:
        """[px] (cx, cy): the image centre."""
        return (self.width - 1) / 2, (self.height - 1) / 2

    @property
    def position(self) -> np.ndarray:
        """[m] the optical centre in the world."""
        el, az = math.radians(self.elevation), math.radians(self.azimuth)
        offset = self.distance * np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
        return np.asarray(self.target, dtype=float) + offset

    @property
    def rotation(self) -> np.ndarray:
        """3x3: the camera frame's axes (x right, y down, z forward) as world columns."""
        forward = np.asarray(self.target, dtype=float) - self.position
        forward /= np.linalg.norm(forward)
        right = np.cross(forward, np.array([0.0, 0.0, 1.0]))
        right /= np.linalg.norm(right)
        down = np.cross(forward, right)
        return np.column_stack([right, down, forward])

    @property
    def pose(self) -> Pose:
        """The camera frame in the world."""
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, np.ascontiguousarray(self.rotation).reshape(-1))
        return Pose(tuple(float(v) for v in self.position), tuple(float(v) for v in quat))

    def pixel_directions(self) -> np.ndarray:
        """(height, width, 3): per pixel, the ray direction in the camera frame, scaled so
        that its z component is 1 (a point at z-depth ``z`` lies at ``z * direction``)."""
        cx, cy = self.principal_point
        u, v = np.meshgrid(np.arange(self.width, dtype=float), np.arange(self.height, dtype=float))
        return np.stack([(u - cx) / self.fx, (v - cy) / self.fy, np.ones_like(u)], axis=-1)

    def render(self, model: mujoco.MjModel, data: mujoco.MjData | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Cast one ray per pixel over ``model``'s geoms at ``data``'s state.

        Returns:
            (depth, normals): the ideal z-depth image [m] (height, width), 0 where the ray
            hits nothing within the range; and the hit surfaces' unit normals in the world
            (height, width, 3), zero where there is no hit.
        """
        if data is None:
            data = mujoco.MjData(model)
            mujoco.mj_forward(model, data)
        rays_cam = self.pixel_directions().reshape(-1, 3)
        scale = np.linalg.norm(rays_cam, axis=1)
        vec = (rays_cam / scale[:, None]) @ self.rotation.T
        n = len(vec)
        geomid = np.zeros(n, dtype=np.int32)
        dist = np.zeros(n)
        normal = np.zeros((n, 3))
        cutoff = self.max_depth * float(scale.max())
        mujoco.mj_multiRay(model, data, self.position, np.ascontiguousarray(vec).reshape(-1), None, True, -1,
                           geomid, dist, normal.reshape(-1), n, cutoff)  # fmt: skip
        depth = np.where(dist >= 0, dist / scale, 0.0)
        depth[(depth < self.min_depth) | (depth > self.max_depth)] = 0.0
        normal[depth == 0] = 0.0
        return depth.reshape(self.height, self.width), normal.reshape(self.height, self.width, 3)

    def points(self, depth: np.ndarray) -> np.ndarray:
        """The valid pixels of a z-depth image [m] as world points (N, 3) [m], row by row."""
        if depth.shape != (self.height, self.width):
            raise TemplateError(f"depth image is {depth.shape}, the camera's is {(self.height, self.width)}")
        valid = depth > 0
        cam = self.pixel_directions()[valid] * depth[valid][:, None]
        return cam @ self.rotation.T + self.position

    def capture(
        self, model: mujoco.MjModel, noise: DepthNoise | None = None, seed: int = 0, data: mujoco.MjData | None = None
    ) -> np.ndarray:
        """A depth image [m] (height, width) of ``model`` with ``noise``'s faults (None: ideal), seeded."""
        depth, normals = self.render(model, data)
        if noise is None:
            return depth
        directions = self.pixel_directions() @ self.rotation.T
        return noise.apply(depth, normals, directions, self.fx, seed)
