"""Real objects for the physical evaluation: a shape (cylinder, sphere, flat box or mesh)
at a pose, with its mass properties and friction.

A real object is usually the plan's template with its size changed and its pose
perturbed *in the template's frame*: translations in metres along the template's axes,
rotations in degrees about the template's axes, through its centre.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from vmgrasp.errors import TemplateError, UnknownNameError
from vmgrasp.poses import Pose, parse_axis_angle, quat_from_fixed_axes
from vmgrasp.templates import Template


@dataclass(frozen=True, kw_only=True)
class MeshShape:
    """A mesh object loaded with trimesh (its convex hull collides in MuJoCo).

    Attributes:
        path: mesh file (any format trimesh reads).
        scale: uniform scale applied to the vertices.
        pose: pose of the mesh frame in the world.
    """

    kind = "mesh"
    path: str
    scale: float = 1.0
    pose: Pose = field(default_factory=Pose)

    def vertices_faces(self) -> tuple[np.ndarray, np.ndarray]:
        """Vertices [m] (scaled, in the mesh frame) and triangle indices of the mesh."""
        import trimesh

        if not Path(self.path).is_file():
            raise TemplateError(f"mesh file not found: {self.path}")
        mesh = trimesh.load(self.path, force="mesh")
        if mesh.is_empty:
            raise TemplateError(f"mesh file has no triangles: {self.path}")
        return np.asarray(mesh.vertices, dtype=float) * self.scale, np.asarray(mesh.faces, dtype=np.int32)

    def lowest_z(self) -> float:
        """World z [m] of the mesh's lowest vertex at its pose."""
        vertices, _ = self.vertices_faces()
        return float(np.min(self.pose.apply(vertices)[:, 2]))

    def with_pose(self, pose: Pose) -> MeshShape:
        """The same mesh at another pose."""
        return dataclasses.replace(self, pose=pose)


@dataclass(frozen=True, kw_only=True)
class RealObject:
    """An object in the physical world.

    Attributes:
        shape: a Template (kind, sizes, pose in the world) or a MeshShape.
        density: [kg/m^3]; 400 is a 3D-printed part with sparse infill.
        friction: sliding friction coefficient against the hand's skin.
    """

    shape: Template | MeshShape
    density: float = 400.0
    friction: float = 1.0

    def __post_init__(self) -> None:
        for name in ("density", "friction"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise TemplateError(f"object {name} must be a positive number, got {value!r}")

    @property
    def kind(self) -> str:
        """Shape kind: cylinder, sphere, box or mesh."""
        return self.shape.kind

    @property
    def pose(self) -> Pose:
        """The object's pose in the world."""
        return self.shape.pose


def parse_rotations(items: Sequence[str]) -> tuple[tuple[str, float], ...]:
    """Parse ``AXIS:DEG`` strings (``"z:30"``) into (axis, degrees) pairs.

    Raises:
        TemplateError, UnknownNameError: for malformed items.
    """
    return tuple(parse_axis_angle(item, "--rotate") for item in items)


def perturbation(offset: Sequence[float] = (0.0, 0.0, 0.0), rotations: Sequence[tuple[str, float]] = ()) -> Pose:
    """The object's pose relative to the template: a translation [m] along the template's
    axes and rotations [deg] about the template's axes through its centre, applied in order."""
    return Pose(tuple(float(v) for v in offset), tuple(quat_from_fixed_axes(tuple(rotations))))


def object_from_template(
    template: Template,
    *,
    sizes: dict[str, float] | None = None,
    offset: Sequence[float] = (0.0, 0.0, 0.0),
    rotations: Sequence[tuple[str, float]] = (),
    density: float = 400.0,
    friction: float = 1.0,
) -> RealObject:
    """The template's object with some sizes changed and its pose perturbed.

    Raises:
        UnknownNameError: for a size the template does not have.
        TemplateError: for invalid sizes.
    """
    sizes = dict(sizes or {})
    for name in sizes:
        if name not in template.sizes:
            raise UnknownNameError(f"{template.kind} size", name, template.sizes)
    pose = template.pose.compose(perturbation(offset, rotations))
    shape = type(template)(**{**template.sizes, **sizes}, pose=pose)
    return RealObject(shape=shape, density=density, friction=friction)
