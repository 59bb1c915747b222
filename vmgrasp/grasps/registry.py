"""The grasp registry: one :class:`GraspType` per grasp type, by name."""

from __future__ import annotations

from vmgrasp.errors import PlanFileError, UnknownNameError
from vmgrasp.grasps.entry import GraspType
from vmgrasp.templates import TEMPLATE_KINDS

_REGISTRY: dict[str, GraspType] = {}


def register(entry: GraspType) -> GraspType:
    """Add an entry.

    Raises:
        ValueError: for a name registered twice or a template class that is not a template kind.
    """
    if entry.name in _REGISTRY:
        raise ValueError(f"grasp type {entry.name!r} is registered twice")
    if TEMPLATE_KINDS.get(getattr(entry.template, "kind", None)) is not entry.template:
        raise ValueError(f"grasp type {entry.name!r}: {entry.template.__name__} is not a template kind")
    _REGISTRY[entry.name] = entry
    return entry


def names() -> tuple[str, ...]:
    """Registered grasp types, in registration order."""
    return tuple(_REGISTRY)


def get(name: str) -> GraspType:
    """The entry of a grasp type.

    Raises:
        UnknownNameError: for a name that is not registered (the message lists those that are).
    """
    if name not in _REGISTRY:
        raise UnknownNameError("grasp type", name, _REGISTRY)
    return _REGISTRY[name]


def entries() -> tuple[GraspType, ...]:
    """All entries, in registration order."""
    return tuple(_REGISTRY.values())


def for_template(kind: str) -> GraspType:
    """The default grasp type of a template kind: the first registered for it.

    Raises:
        UnknownNameError: if no grasp type plans for that kind.
    """
    for entry in _REGISTRY.values():
        if entry.template.kind == kind:
            return entry
    raise UnknownNameError("template kind", kind, sorted({e.template.kind for e in _REGISTRY.values()}))


def for_plan(grasp: str, template_kind: str, source: str = "plan") -> GraspType:
    """The entry of a plan's grasp type, checked against the plan's template kind.

    Raises:
        PlanFileError: for an unknown grasp type or one that plans for another template kind.
    """
    if grasp not in _REGISTRY:
        raise PlanFileError(f"{source}: unknown grasp type {grasp!r}; known: {', '.join(_REGISTRY)}")
    entry = _REGISTRY[grasp]
    if entry.template.kind != template_kind:
        raise PlanFileError(
            f"{source}: grasp type {grasp} plans for a {entry.template.kind}, but the template is a {template_kind}"
        )
    return entry
