"""Pre-grasp configuration as data: frozen dataclasses whose fields carry a unit, a range
and a one-line source, validated on construction, overridable by name.

A field is a number (:func:`number`), a pair or list of numbers (:func:`numbers`), a
posture (:func:`posture`: hand joint name -> angle [rad]) or a grid of postures
(:func:`grid`: hand joint name -> the angles [rad] searched). Overrides name a field
(``face_gap=0.009``), one joint of a posture or grid (``index_posture.rh_FFJ3=1.4``,
``thumb_grid.rh_THJ1=0,0.25``) or, for numbers, a list (``pinch_point=-0.045,0.085``).
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Self

from vmgrasp.errors import ParameterError, UnknownNameError
from vmgrasp.hand import JOINT_NAMES
from vmgrasp.overrides import parse_assignments, parse_number, parse_numbers

NUMBER, NUMBERS, POSTURE, GRID = "number", "numbers", "posture", "grid"
JOINT_LIMIT = 2 * math.pi
"""No hand joint turns further than this [rad] either way: a bound on posture values."""


def number(default: float, unit: str, doc: str, *, lo: float = -math.inf, hi: float = math.inf) -> Any:
    """A scalar field [unit] with an accepted range [lo, hi]."""
    return dataclasses.field(default=default, metadata={"kind": NUMBER, "unit": unit, "doc": doc, "range": (lo, hi)})


def numbers(default: tuple[float, ...], unit: str, doc: str, *, lo: float = -math.inf, hi: float = math.inf) -> Any:
    """A fixed-length tuple of numbers [unit], each within [lo, hi]."""
    meta = {"kind": NUMBERS, "unit": unit, "doc": doc, "range": (lo, hi), "length": len(default)}
    return dataclasses.field(default=tuple(default), metadata=meta)


def posture(default: Mapping[str, float], doc: str) -> Any:
    """Joint angles [rad] by hand joint name; joints not named keep their default."""
    meta = {"kind": POSTURE, "unit": "rad", "doc": doc}
    return dataclasses.field(default_factory=lambda: dict(default), metadata=meta)


def grid(default: Mapping[str, tuple[float, ...]], doc: str) -> Any:
    """Per hand joint, the angles [rad] a search goes through (their product is the grid)."""
    frozen = {k: tuple(float(v) for v in vs) for k, vs in default.items()}
    return dataclasses.field(default_factory=lambda: dict(frozen), metadata={"kind": GRID, "unit": "rad", "doc": doc})


def _joint(name: str, field: str) -> str:
    if name not in JOINT_NAMES:
        raise UnknownNameError(f"hand joint in pre-grasp {field}", name, JOINT_NAMES)
    return name


def _checked_number(value: Any, what: str, lo: float, hi: float, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ParameterError(f"pre-grasp {what} must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ParameterError(f"pre-grasp {what} must be finite, got {value}")
    if not lo <= value <= hi:
        raise ParameterError(f"pre-grasp {what}={value} is out of range [{lo}, {hi}] {unit}")
    return value


def _validated(field: dataclasses.Field, value: Any) -> Any:
    """The field's value checked and normalised (floats, tuples, fresh dicts)."""
    meta, name = field.metadata, field.name
    kind = meta["kind"]
    if kind == NUMBER:
        return _checked_number(value, name, *meta["range"], meta["unit"])
    if kind == NUMBERS:
        if not isinstance(value, list | tuple) or len(value) != meta["length"]:
            raise ParameterError(f"pre-grasp {name} must be {meta['length']} numbers, got {value!r}")
        return tuple(_checked_number(v, name, *meta["range"], meta["unit"]) for v in value)
    if not isinstance(value, Mapping):
        raise ParameterError(f"pre-grasp {name} must be a table of joint names, got {value!r}")
    if kind == POSTURE:
        return {
            _joint(str(j), name): _checked_number(v, f"{name}.{j}", -JOINT_LIMIT, JOINT_LIMIT, "rad")
            for j, v in value.items()
        }
    out = {}
    for j, vs in value.items():
        if not isinstance(vs, list | tuple) or not vs:
            raise ParameterError(f"pre-grasp {name}.{j} must be a non-empty list of angles, got {vs!r}")
        out[_joint(str(j), name)] = tuple(
            _checked_number(v, f"{name}.{j}", -JOINT_LIMIT, JOINT_LIMIT, "rad") for v in vs
        )
    return out


@dataclasses.dataclass(frozen=True)
class PregraspConfig:
    """Base of the per-grasp pre-grasp configurations.

    Subclasses declare their fields with :func:`number`, :func:`numbers`, :func:`posture`
    and :func:`grid`; construction validates every field (one-line ParameterError).
    """

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            object.__setattr__(self, f.name, _validated(f, getattr(self, f.name)))

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        """The fields, in declaration order."""
        return tuple(f.name for f in dataclasses.fields(cls))

    @classmethod
    def describe(cls) -> list[dict[str, Any]]:
        """Name, kind, unit, range, default and documentation of every field."""
        defaults = cls()
        return [
            {
                "name": f.name,
                "kind": f.metadata["kind"],
                "unit": f.metadata["unit"],
                "range": f.metadata.get("range"),
                "default": getattr(defaults, f.name),
                "doc": f.metadata["doc"],
            }
            for f in dataclasses.fields(cls)
        ]

    def replace(self, **changes: Any) -> Self:
        """A validated copy with some fields changed. A posture or grid given as a mapping
        changes only the joints it names.

        Raises:
            UnknownNameError: for a name that is not a field.
            ParameterError: for an invalid value.
        """
        kinds = {f.name: f.metadata["kind"] for f in dataclasses.fields(self)}
        merged: dict[str, Any] = {}
        for name, value in changes.items():
            if name not in kinds:
                raise UnknownNameError(f"{type(self).__name__} field", name, kinds)
            if kinds[name] in (POSTURE, GRID) and isinstance(value, Mapping):
                value = {**getattr(self, name), **value}
            merged[name] = value
        return dataclasses.replace(self, **merged)

    def with_assignments(self, assignments: Mapping[str, str]) -> Self:
        """A copy with textual overrides applied: ``{"face_gap": "0.009",
        "index_posture.rh_FFJ3": "1.4", "thumb_grid.rh_THJ1": "0,0.25", "pinch_point": "-0.04,0.08"}``.

        Raises:
            UnknownNameError, ParameterError: for unknown names or invalid values.
        """
        fields = {f.name: f for f in dataclasses.fields(self)}
        changes: dict[str, Any] = {}
        for key, text in assignments.items():
            name, _, joint = key.partition(".")
            if name not in fields:
                raise UnknownNameError(f"{type(self).__name__} field", name, fields)
            kind = fields[name].metadata["kind"]
            what = f"pre-grasp {key}"
            if kind in (NUMBER, NUMBERS) and joint:
                raise ParameterError(f"pre-grasp {name} is a {kind}, not a table: use {name}=VALUE")
            if kind in (POSTURE, GRID) and not joint:
                raise ParameterError(f"pre-grasp {name} is a table of joints: use {name}.JOINT=VALUE")
            if kind == NUMBER:
                changes[name] = parse_number(text, what)
            elif kind == NUMBERS:
                changes[name] = parse_numbers(text, what)
            elif kind == POSTURE:
                changes.setdefault(name, {})[joint] = parse_number(text, what)
            else:
                changes.setdefault(name, {})[joint] = parse_numbers(text, what)
        return self.replace(**changes)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: numbers, lists and tables of joints."""
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.metadata["kind"] == NUMBERS:
                value = list(value)
            elif f.metadata["kind"] == POSTURE:
                value = dict(value)
            elif f.metadata["kind"] == GRID:
                value = {k: list(v) for k, v in value.items()}
            out[f.name] = value
        return out

    @classmethod
    def from_dict(cls, data: Any) -> Self:
        """Inverse of :meth:`to_dict`: every field must be given (a plan file's record).

        Raises:
            ParameterError: for a missing, unknown or invalid field.
        """
        if not isinstance(data, Mapping):
            raise ParameterError(f"pre-grasp must be an object, got {type(data).__name__}")
        names = cls.field_names()
        unknown = sorted(set(data) - set(names))
        missing = [n for n in names if n not in data]
        if unknown or missing:
            raise ParameterError(
                f"{cls.__name__}: " + "; ".join(
                    ([f"unknown fields {', '.join(unknown)}"] if unknown else [])
                    + ([f"missing fields {', '.join(missing)}"] if missing else [])
                )
            )
        return cls(**dict(data))

    def with_toml(self, path: str | Path) -> Self:
        """A copy with the fields given in a TOML file changed (tables for postures and
        grids, e.g. ``face_gap = 0.009`` and ``[index_posture] rh_FFJ3 = 1.4``).

        Raises:
            ParameterError: if the file cannot be read or parsed, or holds invalid values.
        """
        path = Path(path)
        try:
            data = tomllib.loads(path.read_text())
        except OSError as exc:
            raise ParameterError(f"cannot read pre-grasp file {path}: {exc.strerror}") from None
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
            raise ParameterError(f"{path} is not a TOML file: {exc}") from None
        return self.replace(**data)


def assignments_from_items(items: list[str] | tuple[str, ...]) -> dict[str, str]:
    """``--pregrasp NAME=VALUE`` items as a dict (values still text)."""
    return parse_assignments(items, "--pregrasp")
