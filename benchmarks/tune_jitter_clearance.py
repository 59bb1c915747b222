"""Compare an approach chosen to clear the perception error, not the nominal pose alone:
synthetic shapes, never a reported object.

The placement rule (vmgrasp.sweeps.placement) takes the first approach whose open hand
clears the table and the object at the pose the plan is made for. In ``vmgrasp objects
run`` (and on a real robot) the object then lies up to 1 cm and 15 deg away from it, and 23
of the shipped objects' 385 trials at stop 36 started with the open hand inside the
object. ``PlacementRules.jitter_shift`` and ``jitter_yaw`` keep searching past an approach
that clears at the nominal pose but not with the object moved to a corner of that error
(shifted +-shift along each horizontal axis, turned +-yaw about the vertical through the
template's centre); when no approach clears every corner, the first that clears at the
nominal pose is taken, as today. Stop 34's ``preferred_clearance`` (a margin at the
nominal pose, benchmarks/tune_clearance.py) was not adopted; this asks the corners instead.
Each candidate is a (shift, yaw) pair ((0, 0): off, today's rule).

The shapes are benchmarks/tune_clearance.py's (the pipeline search's SHAPES, the ball
pre-grasp search's round shapes, mugs with handles and upright boxes; none a reported
object), each grasped as in ``vmgrasp objects run``: placed and planned once, then executed
at the nominal placement and at 4 jittered ones (seed 0); a candidate's score is its
successful trials, and a shape is held when 3 or more of its 5 succeed.

    python benchmarks/tune_jitter_clearance.py [--workers 2]

writes benchmarks/results/tuning/jitter_clearance/scores.md (about 6 minutes on two cores).
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

# benchmarks/ is on the path when this file is run as a script; clearance_shapes: this search's shapes, for its test
from pinned import STOP38_PINNED, STOP40_PINNED, STOP43_PINNED, STOP45_PINNED
from tune_clearance import clearance_shapes, run_shape_search  # noqa: F401

from vmgrasp.sweeps.placement import PlacementRules

CANDIDATES = {
    "off: the nominal pose alone (stop 36)": (0.0, 0.0),
    "0.5 cm, 7.5 deg": (0.005, 7.5),
    "1 cm, 15 deg (the trials' jitter)": (0.01, 15.0),
}
"""Candidate (``jitter_shift`` [m], ``jitter_yaw`` [deg])."""
PINNED = {"jitter_search": True, "jitter_thumb": 0.0, **STOP38_PINNED, **STOP40_PINNED, **STOP43_PINNED,
          **STOP45_PINNED}
"""The rule as this search compared it (stop 36): searching past an approach whose open hand
does not clear every corner, the open thumb as the registry's (stop 37 chose the other way:
the approach kept and its thumb turned out, benchmarks/tune_thumb_open.py), no thick flat
box taken from above (stop 38) and no wrap moved for a flattened section (stop 40)."""
OUT = Path(__file__).parent / "results" / "tuning" / "jitter_clearance" / "scores.md"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    rules = {name: dataclasses.replace(PlacementRules(), jitter_shift=s, jitter_yaw=y, **PINNED)
             for name, (s, y) in CANDIDATES.items()}  # fmt: skip
    run_shape_search(rules, args.workers, script="tune_jitter_clearance.py",
                     title="An approach chosen to clear the perception error: synthetic shapes",
                     candidate="A candidate is `PlacementRules.jitter_shift` and `jitter_yaw`: the first approach "
                     "whose open hand clears the object at every corner of that error.",
                     first="(`jitter_shift`, `jitter_yaw`)", out=OUT)

if __name__ == "__main__":
    main()
