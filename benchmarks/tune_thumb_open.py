"""Compare an open thumb swung further out at the start: synthetic shapes, never a reported object.

In ``vmgrasp objects run`` the object lies up to 1 cm and 15 deg away from the pose the plan
is made for, and 23 of the shipped objects' 385 trials at stop 36 started with the open hand
inside the object, most often the thumb (its hub, middle or distal link) of the medium wrap
and the power sphere. The thumb's base rotation at the start (``PregraspConfig.open_posture``'s
``rh_THJ5``: -0.7 rad in the wrap since stop 5, -0.4 in the sphere) swings it away from the
object; since stops 28 and 36 both grasp types retime the thumb's commands so that it
reaches the template with the first of the other fingers (``Params.thumb_sync``), so a
thumb that starts further out does not lead them by more. A candidate turns the thumb out
always (a PlanSettings pre-grasp change; the other fields of ``open_posture`` as in the
registry) or only where the open hand does not clear the object moved to every corner of
the error (``PlacementRules.jitter_thumb``).

The shapes are benchmarks/tune_clearance.py's (the pipeline search's SHAPES, the ball
pre-grasp search's round shapes, mugs with handles and upright boxes; none a reported
object), each grasped as in ``vmgrasp objects run``: placed and planned once, then executed
at the nominal placement and at 4 jittered ones (seed 0); a candidate's score is its
successful trials, and a shape is held when 3 or more of its 5 succeed.

    python benchmarks/tune_thumb_open.py [--workers 2] [--only NAME ...]

writes benchmarks/results/tuning/thumb_open/scores.md (about 10 minutes on two cores).
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

from pinned import (  # benchmarks/ is on the path
    STOP38_PINNED,
    STOP40_PINNED,
    STOP43_PINNED,
    STOP45_PINNED,
)
from tune_clearance import run_shape_search

from vmgrasp.sweeps.placement import PlacementRules, PlanSettings

WRAP = {"rh_THJ4": 1.15, "rh_THJ2": -0.5, "rh_THJ1": -0.26}
"""The medium wrap's registry open thumb but its THJ5 [rad]."""
BEFORE = {"jitter_shift": 0.0, "jitter_yaw": 0.0, "jitter_search": True, "jitter_thumb": 0.0}
"""The placement rule before stop 37 (the open hand checked at the nominal pose alone)."""
RULES = dataclasses.replace(PlacementRules(), **STOP38_PINNED, **STOP40_PINNED, **STOP43_PINNED, **STOP45_PINNED)
"""Today's placement rule as this search ran (stop 37: before stop 38's thick flat box rule,
stop 40's wrap moved for a flattened section and stop 43's oversize sphere)."""
CANDIDATES: dict[str, PlacementRules | tuple[PlacementRules, PlanSettings]] = {
    "the registry's (wrap THJ5 -0.7, sphere -0.4; before stop 37)": dataclasses.replace(RULES, **BEFORE),
    "wrap -1.0 always": (dataclasses.replace(RULES, **BEFORE),
                         PlanSettings(pregrasp={"medium_wrap": {"open_posture": {**WRAP, "rh_THJ5": -1.0}}})),
    "0.3 rad further out where the corners need it (adopted)": RULES,
    "0.2 rad where they need it": dataclasses.replace(RULES, jitter_thumb=0.2),
    "0.4 rad where they need it": dataclasses.replace(RULES, jitter_thumb=0.4),
    "0.3 rad where half the error's corners need it": dataclasses.replace(RULES, jitter_shift=0.005,
                                                                           jitter_yaw=7.5),
    "0.3 rad, then a search past what still does not clear": dataclasses.replace(RULES, jitter_search=True),
}
"""Candidates: placement rules (``PlacementRules.jitter_thumb``: the thumb turned out only at
an approach whose open hand does not clear the object moved to every corner of the error,
1 cm and 15 deg, the approach chosen as before; today's default is 0.3 rad), or with a
pre-grasp change (PlanSettings.pregrasp: the thumb turned out always)."""
OUT = Path(__file__).parent / "results" / "tuning" / "thumb_open" / "scores.md"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--only", nargs="+", metavar="NAME", help="run only these candidates (the table holds only them)")
    args = ap.parse_args()
    names = args.only or list(CANDIDATES)
    unknown = sorted(set(names) - set(CANDIDATES))
    if unknown:
        raise SystemExit(f"error: unknown candidate(s) {unknown}; known: {list(CANDIDATES)}")
    chosen = {name: CANDIDATES[name] for name in names}
    run_shape_search(chosen, args.workers, script="tune_thumb_open.py",
                     title="The open thumb swung further out: synthetic shapes",
                     candidate="A candidate is the open thumb's base rotation `rh_THJ5` [rad] in a grasp type's "
                     "pre-grasp, always, or by `PlacementRules.jitter_thumb`, only at an approach whose open hand does "
                     "not clear the object moved to every corner of the error (`jitter_shift`, `jitter_yaw`; the "
                     "approach chosen as today).",
                     first="open thumb", out=OUT)

if __name__ == "__main__":
    main()
