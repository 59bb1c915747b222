"""Which shipped objects' placement a change of the placement rules changes.

Run: python benchmarks/placement_reach.py FIELD=VALUE [FIELD=VALUE ...] [--subset]

For every shipped object (``--subset``: the tuning subset only), as shipped and at its
nominal pose, it places the fit's grasp (vmgrasp.sweeps.placement.place) under today's
rules and under today's rules with the given ``PlacementRules`` fields set to the given
values (JSON: ``false``, ``0.0``), and prints each object whose placement differs: its
template (kind, sizes and pose), its approach or the placement's own pre-grasp fields (a
ball's centre along the fingers, the open thumb turned out; since stop 44). An object batch (``vmgrasp objects run``,
``vmgrasp compare objects``) places and plans each object once at its nominal pose and
jitters the object after that, so the objects printed are the only ones whose trials the
change can move: their rows removed from a batch's results.csv, the batch resumed, gives
the rerun. Unlike benchmarks/subset_reach.py, which compares the templates' order only,
this covers a change of the approaches too (their headings, their positions).

Stop 40: ``python benchmarks/placement_reach.py section_far_share=0.0`` (77 objects, 80-140 s
on two cores): 12 differ (the ContactDB cup, flashlight, hand, water bottle and wine glass;
the YCB bleach cleanser, chips can, gelatin box, mustard bottle, power drill, sugar box and
tomato soup can).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time

from vmgrasp.objects import fit_template, load
from vmgrasp.objects.catalog import names
from vmgrasp.poses import Pose
from vmgrasp.sweeps.object_run import tuning_subset
from vmgrasp.sweeps.placement import Placement, PlacementRules, place


def _key(p: Placement | None) -> tuple | None:
    """What a batch's trials depend on: the template (kind, sizes, pose), the approach and the
    placement's own pre-grasp fields (a ball's centre along the fingers, the thumb turned out)."""
    return None if p is None else (p.template, p.approach, p.support, tuple(sorted(p.pregrasp.items())))


def reach(objects: list[str], changes: dict) -> list[tuple[str, Placement | None, Placement | None]]:
    """The objects whose placement differs under today's rules and with ``changes`` applied:
    (name, today's placement, the changed one)."""
    today = PlacementRules()
    other = dataclasses.replace(today, **changes)
    out = []
    for name in objects:
        obj = load(name)
        fitted, real = fit_template(obj.mesh()), obj.real_object(Pose())
        a, b = place(fitted, real, rules=today), place(fitted, real, rules=other)
        if _key(a) != _key(b):
            out.append((name, a, b))
    return out


def _line(p: Placement | None) -> str:
    """A placement in one line: its template's kind, sizes and position [cm], its approach and
    its own pre-grasp fields, if any."""
    if p is None:
        return "none"
    t = p.template
    sizes = ", ".join(f"{k} {v * 100:.2f} cm" for k, v in t.sizes.items())
    x, y, z = (100 * c for c in t.pose.position)
    own = f", pre-grasp {dict(p.pregrasp)}" if p.pregrasp else ""
    return f"{t.kind} ({sizes}) at ({x:.2f}, {y:.2f}, {z:.2f}) cm, {p.approach}{own}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("changes", nargs="+", help="FIELD=VALUE (VALUE as JSON)")
    ap.add_argument("--subset", action="store_true", help="the tuning subset only")
    args = ap.parse_args()
    changes = {}
    for item in args.changes:
        field, _, value = item.partition("=")
        if not hasattr(PlacementRules(), field):
            raise SystemExit(f"error: PlacementRules has no field {field!r}")
        parsed = json.loads(value)
        changes[field] = tuple(parsed) if isinstance(parsed, list) else parsed  # a tuple field
    objects = list(tuning_subset()) if args.subset else list(names())
    start = time.perf_counter()
    found = reach(objects, changes)
    for name, a, b in found:
        print(f"differs: {name}\n  today: {_line(a)}\n  with the change: {_line(b)}")
    print(f"{len(objects)} objects compared, {len(found)} differ ({time.perf_counter() - start:.0f} s)")


if __name__ == "__main__":
    main()
