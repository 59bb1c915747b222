"""Tolerance intervals from a sweep's results table (rows as read from results.csv)."""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

SUCCESS_RATE = 0.5
"""A size point of the size sweep succeeds when more than this fraction of its repeats do."""


@dataclass(frozen=True)
class Interval:
    """A closed interval [lo, hi] (object sizes in [m], translations in [m], rotations in [deg])."""

    lo: float
    hi: float
    lo_open: bool = False
    """The grid's lowest value tried still succeeded: the tolerance reaches at least ``lo``."""
    hi_open: bool = False
    """The grid's highest value tried still succeeded: the tolerance reaches at least ``hi``."""

    @property
    def capped(self) -> bool:
        """Whether an end is the grid's edge (the interval is then a lower bound)."""
        return self.lo_open or self.hi_open

    @property
    def width(self) -> float:
        """hi - lo."""
        return self.hi - self.lo


def contiguous_interval(points: Mapping[float, bool], centre: float) -> Interval | None:
    """The largest run of succeeding grid points that contains ``centre`` (None if the
    centre fails or was not tried)."""
    values = sorted(points)
    if centre not in points or not points[centre]:
        return None
    i = values.index(centre)
    lo = hi = i
    while lo > 0 and points[values[lo - 1]]:
        lo -= 1
    while hi < len(values) - 1 and points[values[hi + 1]]:
        hi += 1
    return Interval(values[lo], values[hi], lo_open=lo == 0, hi_open=hi == len(values) - 1)


def _f(row: Mapping[str, object], key: str) -> float:
    return round(float(row[key]), 6)


def size_points(rows: Iterable[Mapping[str, object]]) -> dict[tuple[str, float], dict[float, float]]:
    """Per (grasp, template size): the success rate at each object size."""
    tally: dict[tuple[str, float], dict[float, list[int]]] = defaultdict(lambda: defaultdict(list))
    for row in rows:
        if row["sweep"] == "size":
            tally[(str(row["grasp"]), _f(row, "template_size"))][_f(row, "object_size")].append(int(row["success"]))
    return {k: {size: sum(v) / len(v) for size, v in sorted(pts.items())} for k, pts in sorted(tally.items())}


def size_intervals(rows: Iterable[Mapping[str, object]]) -> dict[tuple[str, float], Interval | None]:
    """Per (grasp, template size): the contiguous interval of object sizes grasped
    (success rate above SUCCESS_RATE) that contains the exact match."""
    out = {}
    for key, rates in size_points(rows).items():
        out[key] = contiguous_interval({s: r > SUCCESS_RATE for s, r in rates.items()}, key[1])
    return out


def pose_intervals(rows: Iterable[Mapping[str, object]]) -> dict[tuple[str, float, str], Interval | None]:
    """Per (grasp, object size, axis): the contiguous interval of perturbations around zero
    that succeed."""
    pts: dict[tuple[str, float, str], dict[float, bool]] = defaultdict(dict)
    for row in rows:
        if row["sweep"] == "pose":
            pts[(str(row["grasp"]), _f(row, "template_size"), str(row["axis"]))][_f(row, "value")] = row["success"] in (
                1,
                "1",
                True,
            )
    return {k: contiguous_interval(v, 0.0) for k, v in sorted(pts.items())}


def shared_ranges(
    intervals: Mapping[tuple[str, float, str], Interval | None],
) -> dict[tuple[str, str], Interval | None]:
    """Per (grasp, axis): the range shared by all objects (None if one has none)."""
    groups: dict[tuple[str, str], list[Interval | None]] = defaultdict(list)
    for (grasp, _size, axis), interval in intervals.items():
        groups[(grasp, axis)].append(interval)
    out: dict[tuple[str, str], Interval | None] = {}
    for key, items in groups.items():
        if any(i is None for i in items):
            out[key] = None
            continue
        lo = max(i.lo for i in items)  # type: ignore[union-attr]
        hi = min(i.hi for i in items)  # type: ignore[union-attr]
        lo_open = all(i.lo_open for i in items if i.lo == lo)  # type: ignore[union-attr]
        hi_open = all(i.hi_open for i in items if i.hi == hi)  # type: ignore[union-attr]
        out[key] = Interval(lo, hi, lo_open, hi_open) if lo <= 0.0 <= hi else None
    return out


def params_failures(rows: Iterable[Mapping[str, object]]) -> list[dict[str, object]]:
    """The params sweep's failed trials: grasp, template size, parameter, factor, reason."""
    return [
        {k: row[k] for k in ("grasp", "template_size", "param", "factor", "status", "reason")}
        for row in rows
        if row["sweep"] == "params" and str(row["success"]) != "1"
    ]
