"""Coarse object templates: cylinder, sphere and flat box, with their size and pose.

The template frame follows MuJoCo's geom conventions: a cylinder's axis is its local z;
a flat box's thickness is along its local z, its width along x and its length along y.
``position`` is the template's centre in the world, ``quaternion`` (w, x, y, z) its
orientation. Only the sizes that shape the closing motion (the diameter; the thickness
and width) change the virtual mechanism; the pose only places the hand.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any, ClassVar

import numpy as np

from vmgrasp.errors import TemplateError, UnknownNameError
from vmgrasp.poses import Pose

WORKSPACE = 10.0
"""[m] a template's centre must lie within this distance of the world origin on each axis,
a generous robot workspace (far positions such as 1e300 m overflow MuJoCo's arithmetic)."""


def _check_size(kind: str, name: str, value: float, lo: float, hi: float, what: str = "") -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise TemplateError(f"{kind} {name} must be a number, got {value!r}") from None
    if not math.isfinite(value):
        raise TemplateError(f"{kind} {name} must be finite, got {value}")
    if value <= 0:
        raise TemplateError(f"{kind} {name} must be positive, got {value} m")
    if what and value > hi:
        raise TemplateError(f"{kind} {name} {value} m is larger than {what} limit of {hi:g} m (are the units metres?)")
    if not lo <= value <= hi:
        raise TemplateError(
            f"{kind} {name} {value} m is outside what the hand can grasp with this template ({lo} to {hi} m)"
        )
    return value


OBJECT_SIZE_LIMIT = 1.0
"""[m] the largest size of a primitive object for the judge (no hand-held object is larger)."""


@dataclass(frozen=True, kw_only=True)
class Template:
    """Base of the three templates: a pose and a kind name.

    Attributes:
        pose: the pose in the world.
        hand_limits: check the sizes against ``limits`` (what the hand can grasp: a
            template). False for a primitive *object* given to the judge, which must be
            able to say no to any size: then a size need only be positive and at most
            OBJECT_SIZE_LIMIT.
    """

    kind: ClassVar[str] = ""
    limits: ClassVar[dict[str, tuple[float, float]]] = {}
    """Accepted range [m] of each size, set by what the hand can grasp."""

    pose: Pose = field(default_factory=Pose)
    hand_limits: bool = field(default=True, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.pose, Pose):
            raise TemplateError(f"pose must be a Pose, got {type(self.pose).__name__}")
        far = max(abs(v) for v in self.pose.position)
        if far > WORKSPACE:
            raise TemplateError(
                f"{self.kind} position {self.pose.position} m is more than {WORKSPACE:g} m from the origin on an axis"
            )
        for name, (lo, hi) in self.limits.items():
            if self.hand_limits:
                value = _check_size(self.kind, name, getattr(self, name), lo, hi)
            else:
                value = _check_size(self.kind, name, getattr(self, name), 0.0, OBJECT_SIZE_LIMIT, "an object's")
            object.__setattr__(self, name, value)

    @property
    def sizes(self) -> dict[str, float]:
        """The template's sizes [m] by name."""
        return {name: getattr(self, name) for name in self.limits}

    def geom(self) -> tuple[str, list[float]]:
        """The MuJoCo geom of this shape: type name ("cylinder", "sphere", "box") and size
        (MuJoCo's convention: radii and half lengths [m])."""
        raise NotImplementedError

    def lowest_z(self) -> float:
        """World z [m] of the shape's lowest point at its pose."""
        raise NotImplementedError

    def with_pose(self, pose: Pose) -> Template:
        """The same template at another pose."""
        return type(self)(**self.sizes, pose=pose)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready description: kind, sizes, position and quaternion (w, x, y, z)."""
        return {
            "kind": self.kind,
            **self.sizes,
            "position": list(self.pose.position),
            "quaternion": list(self.pose.quaternion),
        }

    @staticmethod
    def from_dict(data: dict[str, Any]) -> Template:
        """Inverse of :meth:`to_dict`.

        Raises:
            UnknownNameError: for an unknown kind.
            TemplateError: for missing or invalid fields.
        """
        if not isinstance(data, dict):
            raise TemplateError("template must be an object")
        kind = data.get("kind")
        cls = TEMPLATE_KINDS.get(str(kind))
        if cls is None:
            raise UnknownNameError("template kind", str(kind), TEMPLATE_KINDS)
        try:
            sizes = {name: data[name] for name in cls.limits}
            pose = Pose(tuple(data["position"]), tuple(data["quaternion"]))
        except (KeyError, TypeError) as exc:
            raise TemplateError(f"template is missing or has a malformed field: {exc}") from None
        return cls(**sizes, pose=pose)


@dataclass(frozen=True, kw_only=True)
class Cylinder(Template):
    """A cylinder: axis along its local z.

    Attributes:
        diameter: [m]; shapes the closing motion.
        height: [m]; only bounds where terminals may slide.
    """

    kind: ClassVar[str] = "cylinder"
    limits: ClassVar[dict[str, tuple[float, float]]] = {
        "diameter": (0.015, 0.085),
        "height": (0.04, 0.60),
    }

    diameter: float = 0.05
    height: float = 0.15

    @property
    def radius(self) -> float:
        """Half the diameter [m]."""
        return self.diameter / 2

    def geom(self) -> tuple[str, list[float]]:
        return "cylinder", [self.radius, self.height / 2, 0.0]

    def lowest_z(self) -> float:
        axis = self.pose.rotation[:, 2]
        ends = [self.pose.position[2] + s * axis[2] * self.height / 2 for s in (-1, 1)]
        return float(min(ends) - self.radius * math.sqrt(max(0.0, 1 - axis[2] ** 2)))


@dataclass(frozen=True, kw_only=True)
class Sphere(Template):
    """A sphere.

    Attributes:
        diameter: [m]; shapes the closing motion.
    """

    kind: ClassVar[str] = "sphere"
    limits: ClassVar[dict[str, tuple[float, float]]] = {"diameter": (0.03, 0.12)}

    diameter: float = 0.07

    @property
    def radius(self) -> float:
        """Half the diameter [m]."""
        return self.diameter / 2

    def geom(self) -> tuple[str, list[float]]:
        return "sphere", [self.radius, 0.0, 0.0]

    def lowest_z(self) -> float:
        return float(self.pose.position[2] - self.radius)


@dataclass(frozen=True, kw_only=True)
class FlatBox(Template):
    """A flat box: thickness along its local z, width along x, length along y.

    Attributes:
        thickness: [m]; shapes the closing motion.
        width: [m]; shapes the closing motion (the index finger spans it).
        length: [m]; only bounds where terminals may slide.
    """

    kind: ClassVar[str] = "box"
    limits: ClassVar[dict[str, tuple[float, float]]] = {
        "thickness": (0.003, 0.04),
        "width": (0.02, 0.20),
        "length": (0.03, 0.40),
    }

    thickness: float = 0.02
    width: float = 0.06
    length: float = 0.10

    def geom(self) -> tuple[str, list[float]]:
        return "box", [self.width / 2, self.length / 2, self.thickness / 2]

    def lowest_z(self) -> float:
        half = np.array([self.width, self.length, self.thickness]) / 2
        return float(self.pose.position[2] - np.abs(self.pose.rotation[2]) @ half)


TEMPLATE_KINDS: dict[str, type[Template]] = {c.kind: c for c in (Cylinder, Sphere, FlatBox)}
"""Template classes by kind name."""


def make_template(kind: str, pose: Pose | None = None, **sizes: float) -> Template:
    """Build a template by kind name, e.g. ``make_template("cylinder", diameter=0.05)``.

    Raises:
        UnknownNameError: for an unknown kind or size name.
        TemplateError: for invalid sizes.
    """
    cls = TEMPLATE_KINDS.get(kind)
    if cls is None:
        raise UnknownNameError("template kind", kind, TEMPLATE_KINDS)
    known = [f.name for f in fields(cls) if f.name != "pose"]
    for name in sizes:
        if name not in known:
            raise UnknownNameError(f"{kind} size", name, known)
    return cls(**sizes, pose=pose or Pose())
