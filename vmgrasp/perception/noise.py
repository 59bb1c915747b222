"""The depth camera's faults, as a stereo camera such as the D435i shows them, seeded.

Applied to an ideal z-depth image (vmgrasp.perception.camera), in this order:

1. **Grazing surfaces**: a pixel whose ray meets the surface at more than
   ``grazing_angle`` from its normal gets no depth (stereo matching fails on surfaces
   seen edge-on).
2. **Depth edges**: a pixel next to a jump in depth of more than ``edge_jump`` (among its
   four neighbours) is dropped with probability ``edge_dropout`` (the invalid band and
   flying pixels at object silhouettes).
3. **Random dropout**: any other pixel is dropped with probability ``dropout``.
4. **Depth noise**: Gaussian, with the stereo RMS error ``sigma(z) = z^2 * subpixel /
   (fx * baseline)`` (Intel's depth-RMS formula: ``subpixel`` the disparity error in
   pixels, ``baseline`` the stereo baseline, ``fx`` the focal length in pixels; 0.08 px,
   50 mm and 447 px give 1.5 mm at 0.65 m).
5. **Quantisation** to ``depth_unit`` (the D435i's z16 stream: 1 mm).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vmgrasp.errors import TemplateError


@dataclass(frozen=True)
class DepthNoise:
    """The noise model's numbers (module docstring).

    Attributes:
        subpixel: [px] RMS disparity error (D435i: 0.08 typical, up to 0.1-0.2 indoors).
        baseline: [m] stereo baseline (D435i: 0.050).
        depth_unit: [m] quantisation step; 0 turns it off.
        edge_jump: [m] a depth difference to a neighbour above this makes a depth edge.
        edge_dropout: probability that a pixel at a depth edge is dropped.
        grazing_angle: [deg] incidence angles above this give no depth.
        dropout: probability that any other pixel is dropped.
    """

    subpixel: float = 0.08
    baseline: float = 0.050
    depth_unit: float = 0.001
    edge_jump: float = 0.01
    edge_dropout: float = 0.5
    grazing_angle: float = 80.0
    dropout: float = 0.01

    def __post_init__(self) -> None:
        for name in ("subpixel", "depth_unit", "edge_jump"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise TemplateError(f"depth noise {name} must be a non-negative number, got {value!r}")
        if not (math.isfinite(self.baseline) and self.baseline > 0):
            raise TemplateError(f"depth noise baseline must be a positive number, got {self.baseline!r}")
        for name in ("edge_dropout", "dropout"):
            value = getattr(self, name)
            if not (0.0 <= value <= 1.0):
                raise TemplateError(f"depth noise {name} must be a probability in [0, 1], got {value!r}")
        if not (0.0 < self.grazing_angle <= 90.0):
            raise TemplateError(f"depth noise grazing_angle must be in (0, 90] degrees, got {self.grazing_angle!r}")

    def sigma(self, depth: np.ndarray | float, fx: float) -> np.ndarray:
        """[m] the RMS depth error at z-depth ``depth`` [m] for a focal length ``fx`` [px]."""
        return np.asarray(depth, dtype=float) ** 2 * self.subpixel / (fx * self.baseline)

    def apply(
        self, depth: np.ndarray, normals: np.ndarray, directions: np.ndarray, fx: float, seed: int
    ) -> np.ndarray:
        """The noisy image of an ideal one.

        Args:
            depth: (H, W) ideal z-depth [m], 0 for no return.
            normals: (H, W, 3) the hit surfaces' unit normals, in the frame of ``directions``.
            directions: (H, W, 3) the pixels' ray directions (any length), same frame.
            fx: [px] focal length.
            seed: the noise's seed.

        Returns:
            (H, W) noisy z-depth [m], 0 where no depth is reported.
        """
        rng = np.random.default_rng(seed)
        out = np.array(depth, dtype=float)
        valid = out > 0
        rays = directions / np.linalg.norm(directions, axis=-1, keepdims=True)
        cos_inc = np.abs(np.sum(rays * normals, axis=-1))
        valid &= cos_inc >= math.cos(math.radians(self.grazing_angle))
        padded = np.pad(np.where(depth > 0, depth, np.inf), 1, mode="edge")
        centre = padded[1:-1, 1:-1]
        jump = np.zeros(depth.shape, dtype=bool)
        for dy, dx in ((0, 1), (2, 1), (1, 0), (1, 2)):
            neighbour = padded[dy : dy + depth.shape[0], dx : dx + depth.shape[1]]
            with np.errstate(invalid="ignore"):
                jump |= ~(np.abs(neighbour - centre) <= self.edge_jump)
        draws = rng.random(depth.shape)
        valid &= ~(jump & (draws < self.edge_dropout))
        valid &= ~(~jump & (draws < self.dropout))
        out += rng.standard_normal(depth.shape) * self.sigma(out, fx)
        if self.depth_unit > 0:
            out = np.round(out / self.depth_unit) * self.depth_unit
        out[~valid | (out <= 0)] = 0.0
        return out
