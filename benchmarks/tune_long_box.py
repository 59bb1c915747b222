"""Choose when a long flat object is wrapped as a handle instead of pinched at its end:
synthetic flat bars, never a reported object.

The fit calls an object with two dominant dimensions a flat box (a toothbrush, a wrench, a
ruler lying flat). The placement rule puts a flat box at a table's edge, one end
overhanging, and pinches that end: a long bar, its centre of mass a lever's length from
the pinch, rises 5-8 cm of the 10 cm lift and slips out. The fit's
second candidate for such a bar is a cylinder along its length, which the rule for lying
cylinders takes at a table's edge too, wrapped from above with the free end overhanging
(as it takes a knife's or a fork's handle). ``PlacementRules.long_box_ratio`` moves that
cylinder ahead of a lying flat box whose length is at least that many times its width,
when the cylinder is graspable; each candidate is a ratio (0: off, the pinch first).

The bars are generated here (BARS: length x width x thickness, lying flat on the table,
8-22 cm long, 2-9 cm wide, 0.8-2 cm thick: ratios of length to width from 1 to 8; none
the size of a shipped object's fit), loaded as a user's mesh (each twice: a tool's
density and a packaged box's, CATEGORIES; friction 1.0), each grasped as in ``vmgrasp
objects run``: placed and planned once, then executed at the nominal placement and at 4
jittered ones (seed 0); a candidate's score is
its successful trials, and a bar is held when 3 or more of its 5 succeed. Beside the bars,
GUARDS: the pipeline search's flat shapes, added after that search showed the rule at 1.5
losing the plate with a block on it (5 -> 1 of 5).

    python benchmarks/tune_long_box.py [--workers 2]

writes benchmarks/results/tuning/long_box/scores.md (about 9 minutes on two cores).
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
import time
from pathlib import Path

import mujoco
import trimesh
from pinned import (  # benchmarks/ is on the path
    STOP40_PINNED,
    STOP43_PINNED,
    STOP45_PINNED,
)
from tune_large_sphere import score, write_held_table
from tune_pipeline import export_pieces, shape_objects, slug

import vmgrasp
from vmgrasp.objects import EverydayObject
from vmgrasp.sweeps.placement import PlacementRules

BARS = (
    # (length, width, thickness) [m], lying flat
    (0.12, 0.03, 0.015),
    (0.14, 0.035, 0.02),
    (0.15, 0.025, 0.012),
    (0.16, 0.02, 0.015),
    (0.17, 0.045, 0.018),
    (0.18, 0.03, 0.01),
    (0.19, 0.06, 0.009),
    (0.20, 0.04, 0.01),
    (0.22, 0.05, 0.012),
    (0.08, 0.025, 0.015),
    (0.10, 0.04, 0.02),
    (0.12, 0.05, 0.015),
    (0.14, 0.06, 0.01),
    (0.15, 0.055, 0.012),
    (0.14, 0.07, 0.008),
    (0.12, 0.07, 0.02),
    (0.09, 0.035, 0.015),
    (0.18, 0.07, 0.015),
    (0.10, 0.08, 0.02),
    (0.09, 0.09, 0.015),
    (0.12, 0.09, 0.02),
    (0.11, 0.075, 0.012),
)
"""The generated flat bars."""
GUARDS = ("box_2x7x12cm_flat", "paddle_1.5x7x15cm_flat", "plate_with_block_12x7cm_flat")
"""The pipeline search's flat shapes (benchmarks/tune_pipeline.py SHAPES, at their own
categories): a plain box, a paddle (a thick handle and a thin blade) and a plate with a
block on it, whose fitted cylinders are the whole box, the handle and the block."""
CANDIDATES = {
    "off: the end pinched first (before)": 0.0,
    "1.5": 1.5,
    "2 (chosen)": 2.0,
    "2.5": 2.5,
    "3": 3.0,
}
"""Candidate ``PlacementRules.long_box_ratio`` (0: off)."""
OUT = Path(__file__).parent / "results" / "tuning" / "long_box" / "scores.md"


CATEGORIES = ("tool", "box")
"""Each bar twice: as a tool (1200 kg/m^3: a wrench, a ruler) and as a packaged box (400 kg/m^3: a
phone, a sponge, a chocolate bar), vmgrasp.objects.catalog.DENSITY."""


def flat_bar(folder: Path, name: str, length: float, width: float, thickness: float,
             category: str = "tool") -> EverydayObject:  # fmt: skip
    """A bar ``length`` x ``width`` x ``thickness`` [m] lying flat on the table (its length
    along x), as an OBJ in ``folder``, of ``category`` (its density)."""
    mesh = trimesh.creation.box((length, width, thickness))
    mesh.apply_translation((0.0, 0.0, thickness / 2))
    return export_pieces(folder, slug(name), [mesh], category)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    pins = {**STOP40_PINNED, **STOP43_PINNED, **STOP45_PINNED}
    rules = {name: dataclasses.replace(PlacementRules(**pins), long_box_ratio=r)
             for name, r in CANDIDATES.items()}  # fmt: skip
    start = time.perf_counter()
    cases = [(f"{cat} {a * 100:g} x {b * 100:g} x {c * 100:g} cm", (a, b, c), cat) for cat in CATEGORIES
             for a, b, c in BARS]  # fmt: skip
    names = [name for name, _, _ in cases]
    with tempfile.TemporaryDirectory(prefix="vmgrasp-bars-") as tmp:
        objects = [flat_bar(Path(tmp), f"bar {name}", *sizes, category=cat) for name, sizes, cat in cases]
        objects += [o for o in shape_objects(Path(tmp)) if o.name in GUARDS]
        names += [o.name for o in objects[len(cases) :]]
        table = score(objects, rules, args.workers)
    wall = time.perf_counter() - start
    lines = [
        "# When a long flat object is wrapped as a handle: synthetic flat bars",
        "",
        f"vmgrasp {vmgrasp.__version__}, MuJoCo {mujoco.__version__}; `python benchmarks/tune_long_box.py "
        f"--workers {args.workers}`, {wall:.0f} s. Bars (length x width x thickness) generated by the script, "
        "lying flat on the table (a user's mesh, as a tool and as a box: 1200 and 400 kg/m^3; friction 1.0), "
        "each placed and planned once and "
        "executed at its nominal placement and 4 jittered ones (seed 0); successful trials of 5 per bar, and "
        "shapes held (3 or more of 5); the last three are the pipeline search's flat shapes. "
        "A candidate is `PlacementRules.long_box_ratio`: the fit's cylinder first "
        "for a lying flat box at least that many times as long as it is wide.",
        "",
    ]
    write_held_table(OUT, lines, "candidate", names, table, "shapes")


if __name__ == "__main__":
    main()
