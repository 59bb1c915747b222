"""Choose where a thick flat object taken from above by its sphere lies along the open
hand's fingers: synthetic thick flat shapes, never a reported object.

The thick-box rule (``PlacementRules.thick_box_sphere``, benchmarks/tune_thick_box.py)
takes a flat object lying flat at least 2.5 cm thick (a computer mouse, a padlock, a clamp)
from above by the fit's sphere, which is under 8 cm and so was planned as a small ball on a
table is: its centre ``ball_centre_height`` (11 cm) along the open fingers, chosen on balls
and round shapes (benchmarks/tune_ball_pregrasp.py), which reach below their equator. A flat
object's sphere reaches far below its 2.5-4.5 cm body, into the table. Each candidate is a
``PlacementRules.thick_box_centre_height`` [m], the centre's place along the fingers for the
sphere that rule moves ahead of a thick flat box (0: the small ball's, as before stop 44).

The shapes are benchmarks/tune_thick_box.py's (SHAPES: boxes, flattened ellipsoids and
pucks 5.5-12 cm long and 2.5-4.5 cm thick, each as a packaged box and as a tool, 400 and
1200 kg/m^3; friction 1.0) and its GUARDS, grasped as in ``vmgrasp objects run``: placed and
planned once, then executed at the nominal placement and at 4 jittered ones (seed 0); a
candidate's score is its successful trials, and a shape is held when 3 or more of its 5
succeed. A shape whose thick-box rule takes no sphere (too thin, its sphere too large, or
ranked first by the fit) is placed alike under every candidate and is run once, under the
first.

    python benchmarks/tune_thick_centre.py [--workers 2]

writes benchmarks/results/tuning/thick_centre/scores.md.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import tempfile
import time
from pathlib import Path

import mujoco
from pinned import (  # benchmarks/ is on the path
    STOP40_PINNED,
    STOP43_PINNED,
    STOP45_PINNED,
)
from tune_large_sphere import score, write_held_table
from tune_thick_box import thick_objects

import vmgrasp
from vmgrasp.poses import Pose
from vmgrasp.sweeps.placement import PlacementRules, thick_box_sphere

CANDIDATES = {
    "as a small ball, 11 cm (before)": 0.0,
    "8 cm": 0.08,
    "9 cm": 0.09,
    "9.5 cm": 0.095,
    "10 cm": 0.10,
    "10.5 cm": 0.105,
    "12 cm": 0.12,
}
"""Candidate ``PlacementRules.thick_box_centre_height`` [m] (0: ``ball_centre_height``)."""
OUT = Path(__file__).parent / "results" / "tuning" / "thick_centre" / "scores.md"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    start = time.perf_counter()
    base = PlacementRules(**STOP40_PINNED, **STOP43_PINNED, **STOP45_PINNED)
    with tempfile.TemporaryDirectory(prefix="vmgrasp-thick-centre-") as tmp:
        names, objects = thick_objects(Path(tmp))
        reached = [thick_box_sphere(vmgrasp.fit_template(o.mesh()), o.real_object(Pose()).pose, base) is not None
                   for o in objects]  # fmt: skip
        table: dict[str, list[int]] = {}
        first: list[int] | None = None
        for name, height in CANDIDATES.items():
            rules = dataclasses.replace(base, thick_box_centre_height=height)
            run = objects if first is None else [o for o, r in zip(objects, reached, strict=True) if r]
            part = iter(score(run, {name: rules}, args.workers)[name])
            row = [next(part) if first is None or r else first[k] for k, r in enumerate(reached)]
            first = first or row
            table[name] = row
            print(f"{name}: {sum(row)} of {5 * len(row)} ({len(run)} shapes run)", file=sys.stderr, flush=True)
    wall = time.perf_counter() - start
    lines = [
        "# Where a thick flat object taken from above by its sphere lies along the fingers: synthetic thick "
        "flat shapes",
        "",
        f"vmgrasp {vmgrasp.__version__}, MuJoCo {mujoco.__version__}; `python benchmarks/tune_thick_centre.py "
        f"--workers {args.workers}`, {wall:.0f} s. The thick flat shapes of benchmarks/tune_thick_box.py "
        "(length x width x thickness, lying flat on the table, a user's mesh as a box and as a tool: 400 and "
        "1200 kg/m^3; friction 1.0) and the pipeline search's flat shapes, each placed and planned once and "
        "executed at its nominal placement and 4 jittered ones (seed 0); successful trials of 5 per shape, and "
        "shapes held (3 or more of 5). A candidate is `PlacementRules.thick_box_centre_height`: the centre's "
        "place along the open fingers for the sphere the thick-box rule takes. The rule takes a sphere for "
        f"{sum(reached)} of the {len(objects)} shapes; the others are placed alike under every candidate and "
        "were run once.",
        "",
    ]
    write_held_table(OUT, lines, "candidate", names, table, "shapes")


if __name__ == "__main__":
    main()
