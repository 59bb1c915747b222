"""``NAME=VALUE`` assignments, as given on the command line (``--param``, ``--pregrasp``)."""

from __future__ import annotations

import math
import re

from vmgrasp.errors import ParameterError, UnknownNameError
from vmgrasp.params import parameter_names


def parse_assignments(items: list[str] | tuple[str, ...], option: str) -> dict[str, str]:
    """Split ``NAME=VALUE`` strings into a dict of names to (unparsed) values.

    Raises:
        ParameterError: for an item without ``=`` or without a name.
    """
    out: dict[str, str] = {}
    for item in items:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ParameterError(f"{option} expects NAME=VALUE, got {item!r}")
        out[name] = text.strip()
    return out


def parse_number(text: str, what: str) -> float:
    """One finite number.

    Raises:
        ParameterError: if ``text`` is not a finite number.
    """
    try:
        value = float(text)
    except ValueError:
        raise ParameterError(f"{what}: {text!r} is not a number") from None
    if not math.isfinite(value):
        raise ParameterError(f"{what} must be finite, got {text!r}")
    return value


def parse_numbers(text: str, what: str) -> tuple[float, ...]:
    """Comma- or space-separated finite numbers, e.g. ``"-0.5,0,0.5"``.

    Raises:
        ParameterError: if a value is not a finite number or there is none.
    """
    parts = [p for p in re.split(r"[,\s]+", text.strip()) if p]
    if not parts:
        raise ParameterError(f"{what} needs at least one number")
    return tuple(parse_number(p, what) for p in parts)


def param_overrides(items: list[str] | tuple[str, ...]) -> dict[str, float]:
    """Parse ``--param NAME=VALUE`` items into planner parameter overrides.

    Raises:
        ParameterError: for a malformed item or a value that is not a number.
        UnknownNameError: for a name that is not a parameter.
    """
    names = parameter_names()
    out: dict[str, float] = {}
    for name, text in parse_assignments(items, "--param").items():
        if name not in names:
            raise UnknownNameError("parameter", name, names)
        out[name] = parse_number(text, f"parameter {name}")
    return out
