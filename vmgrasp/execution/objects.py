"""Real objects for the physical evaluation: a shape (cylinder, sphere, flat box or mesh)
at a pose, with its mass properties and friction.

A real object is usually the plan's template with its size changed and its pose
perturbed *in the template's frame*: translations in metres along the template's axes,
rotations in degrees about the template's axes, through its centre.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from vmgrasp.errors import TemplateError, UnknownNameError
from vmgrasp.poses import Pose, parse_axis_angle, quat_from_axis_angle, quat_from_fixed_axes
from vmgrasp.templates import Template


@dataclass(frozen=True, kw_only=True)
class MeshShape:
    """A mesh object: one or several collision pieces (any format trimesh reads), each
    colliding through its convex hull in MuJoCo, as a folder of convex pieces does.

    Attributes:
        pieces: the mesh files (a single file, or the pieces of one object).
        scale: uniform scale applied to the vertices.
        pose: pose of the mesh frame in the world.
    """

    kind = "mesh"
    pieces: tuple[str, ...]
    scale: float = 1.0
    pose: Pose = field(default_factory=Pose)

    def __post_init__(self) -> None:
        pieces = (self.pieces,) if isinstance(self.pieces, str | Path) else tuple(self.pieces)
        if not pieces:
            raise TemplateError("a mesh object needs at least one mesh file")
        object.__setattr__(self, "pieces", tuple(str(p) for p in pieces))
        if not (math.isfinite(self.scale) and self.scale > 0):
            raise TemplateError(f"mesh scale must be a positive number, got {self.scale!r}")

    def vertices_faces(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """Per piece: vertices [m] (scaled, in the mesh frame) and triangle indices.

        Raises:
            TemplateError: a missing file or one without triangles or finite vertices.
        """
        return [_piece_arrays(path, self.scale) for path in self.pieces]

    def lowest_z(self) -> float:
        """World z [m] of the mesh's lowest vertex at its pose."""
        vertices = np.vstack([v for v, _ in self.vertices_faces()])
        return float(np.min(self.pose.apply(vertices)[:, 2]))

    def with_pose(self, pose: Pose) -> MeshShape:
        """The same mesh at another pose."""
        return dataclasses.replace(self, pose=pose)


@functools.lru_cache(maxsize=256)
def _piece_arrays(path: str, scale: float) -> tuple[np.ndarray, np.ndarray]:
    import trimesh

    if not Path(path).is_file():
        raise TemplateError(f"mesh file not found: {path}")
    mesh = trimesh.load(path, force="mesh")
    if not isinstance(mesh, trimesh.Trimesh) or mesh.is_empty or len(mesh.faces) == 0:
        raise TemplateError(f"mesh file has no triangles: {path}")
    vertices = np.asarray(mesh.vertices, dtype=float) * scale
    if not np.all(np.isfinite(vertices)):
        raise TemplateError(f"mesh file has non-finite vertices: {path}")
    vertices.setflags(write=False)
    faces = np.asarray(mesh.faces, dtype=np.int32)
    faces.setflags(write=False)
    return vertices, faces


@dataclass(frozen=True)
class TableEdge:
    """A table whose straight edge the object's grasped part overhangs: the table top is
    level with the object's lowest point and covers the half-plane behind the edge.

    Attributes:
        point: (x, y) [m] a point of the edge line in the world.
        outward: (x, y) the horizontal direction from the table out over the edge (normalised).
    """

    point: tuple[float, float]
    outward: tuple[float, float]

    def __post_init__(self) -> None:
        point = tuple(float(v) for v in self.point)
        outward = np.asarray(self.outward, dtype=float)
        norm = float(np.linalg.norm(outward)) if outward.shape == (2,) else 0.0
        if len(point) != 2 or not all(map(math.isfinite, point)) or not (math.isfinite(norm) and norm > 1e-9):
            raise TemplateError(f"a table edge needs a finite (x, y) point and direction: {self.point}, {self.outward}")
        object.__setattr__(self, "point", point)
        object.__setattr__(self, "outward", tuple(float(v) for v in outward / norm))


@dataclass(frozen=True, kw_only=True)
class RealObject:
    """An object in the physical world.

    Attributes:
        shape: a Template (kind, sizes, pose in the world) or a MeshShape.
        density: [kg/m^3]; 400 is a 3D-printed part with sparse infill.
        friction: sliding friction coefficient against the hand's skin.
        support: what holds it before the grasp: None for the support of its shape kind
            (vmgrasp.execution.world.SUPPORTS: beads under a sphere, an overhanging
            platform under a flat box, a table under the rest), or a :class:`TableEdge`.
    """

    shape: Template | MeshShape
    density: float = 400.0
    friction: float = 1.0
    support: TableEdge | None = None

    def __post_init__(self) -> None:
        for name in ("density", "friction"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise TemplateError(f"object {name} must be a positive number, got {value!r}")
        if self.support is not None and not isinstance(self.support, TableEdge):
            raise TemplateError(f"an object's support is None or a TableEdge, got {self.support!r}")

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
    """The template's object with some sizes changed and its pose perturbed. Its sizes need
    not be ones the hand can grasp (the judge says no to those; it does not refuse them).

    Raises:
        UnknownNameError: for a size the template does not have.
        TemplateError: for invalid sizes.
    """
    sizes = dict(sizes or {})
    for name in sizes:
        if name not in template.sizes:
            raise UnknownNameError(f"{template.kind} size", name, template.sizes)
    pose = template.pose.compose(perturbation(offset, rotations))
    shape = type(template)(**{**template.sizes, **sizes}, pose=pose, hand_limits=False)
    return RealObject(shape=shape, density=density, friction=friction)


def jittered(real: RealObject, about: Sequence[float], dx: float, dy: float, yaw: float) -> RealObject:
    """The object shifted by (dx, dy) [m] and turned ``yaw`` [deg] about the vertical
    through ``about`` (a world point). Its table stays where it is: a table and its edge
    are large, easily seen planes, the object's pose is what perception gets wrong."""
    turn = Pose((0.0, 0.0, 0.0), tuple(quat_from_axis_angle((0.0, 0.0, 1.0), np.radians(yaw))))
    c = np.asarray(about, dtype=float)
    move = Pose(tuple(c + [dx, dy, 0.0]), turn.quaternion).compose(Pose(tuple(-c), (1.0, 0.0, 0.0, 0.0)))
    return dataclasses.replace(real, shape=real.shape.with_pose(move.compose(real.pose)))
