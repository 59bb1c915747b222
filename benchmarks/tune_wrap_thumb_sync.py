"""Compare the medium wrap's thumb timing on free objects on a table: generated shapes,
never a reported object.

``Params.thumb_sync`` retimes the thumb's commands so that it arrives with the first of the
other fingers (vmgrasp.retiming.thumb_synced; 0: the planning simulation's own timing). The
power sphere has used 1 since stop 28 (benchmarks/tune_thumb_sync.py); the medium wrap used
0 until stop 36, which adopted 1 from this search. On a free object an early thumb or early
fingers push it before the other side holds it: rendered at stop 35, the sugar box wrapped
from the side topples out of the closing hand in the pipeline's ground-truth trials from one
of its faces (3 of 3), and a screen over the shipped set with the wrap's thumb synced gained
14 trials. Each candidate here is the wrap's
``thumb_sync`` (a ``PlanSettings`` override; the registry is not changed by this script).

The shapes are generated here (TOOLS: a lying screwdriver, a handle and a long thin shaft,
tune_pipeline.screwdriver;
TALL_BOXES: boxes standing on end at a packaged box's density and at a filled one's, the
sugar box's 660 kg/m^3 among them; both none the size of a shipped object's fit), with the
pipeline search's SHAPES and tune_standing_box.py's STANDING boxes as guards; each loaded as
a user's mesh (friction 1.0) and grasped as in ``vmgrasp objects run``: placed and planned
once, then executed at the nominal placement and at 4 jittered ones (seed 0); a candidate's
score is its successful trials, and a shape is held when 3 or more of its 5 succeed.

    python benchmarks/tune_wrap_thumb_sync.py [--workers 2]

writes benchmarks/results/tuning/wrap_thumb_sync/scores.md (about 6 minutes on two cores).
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
import time
from pathlib import Path

import mujoco
from pinned import (  # benchmarks/ is on the path
    STOP40_PINNED,
    STOP43_PINNED,
    STOP45_PINNED,
)
from tune_clearance import upright_box
from tune_large_sphere import score, write_held_table
from tune_pipeline import screwdriver, shape_objects, slug
from tune_standing_box import STANDING

import vmgrasp
from vmgrasp.objects import EverydayObject
from vmgrasp.sweeps.placement import PlacementRules, PlanSettings

TOOLS = {
    # name: (handle diameter, handle length, shaft diameter, shaft length) [m], lying along x
    "screwdriver 3 x 9 cm, 0.7 x 12 cm shaft": (0.03, 0.09, 0.007, 0.12),
    "screwdriver 3.5 x 8 cm, 0.8 x 13 cm shaft": (0.035, 0.08, 0.008, 0.13),
    "screwdriver 2.8 x 10 cm, 0.6 x 10 cm shaft": (0.028, 0.10, 0.006, 0.10),
    "screwdriver 3.2 x 8.5 cm, 1 x 15 cm shaft": (0.032, 0.085, 0.01, 0.15),
    "screwdriver 4 x 10 cm, 0.8 x 16 cm shaft": (0.04, 0.10, 0.008, 0.16),
    "screwdriver 3 x 7 cm, 0.6 x 8 cm shaft": (0.03, 0.07, 0.006, 0.08),
}
"""The generated lying tools."""
TALL_BOXES = {
    # name: ((width, depth, height) [m], category: its density)
    "tall box 9 x 4.5 x 17 cm, packaged": ((0.09, 0.045, 0.17), "box"),
    "tall box 9 x 4.5 x 17 cm, filled": ((0.09, 0.045, 0.17), "bottle"),
    "tall box 8 x 4 x 16 cm, filled": ((0.08, 0.04, 0.16), "bottle"),
    "tall box 10 x 5 x 19 cm, filled": ((0.10, 0.05, 0.19), "bottle"),
    "tall box 7 x 4 x 15 cm, filled": ((0.07, 0.04, 0.15), "bottle"),
    "tall box 9 x 5 x 20 cm, can": ((0.09, 0.05, 0.20), "can"),
}
"""The generated tall standing boxes (box 400, bottle 700, can 800 kg/m^3)."""
CANDIDATES = {
    "0 (the simulation's timing; the wrap before stop 36)": 0.0,
    "0.5": 0.5,
    "1 (with the first finger, as the power sphere; chosen at stop 36)": 1.0,
}
"""Candidate ``thumb_sync`` shares of the medium wrap."""
OUT = Path(__file__).parent / "results" / "tuning" / "wrap_thumb_sync" / "scores.md"


def tall_box(folder: Path, name: str, sizes: tuple[float, float, float], category: str) -> EverydayObject:
    """tune_clearance.py's upright box, of ``category``."""
    return dataclasses.replace(upright_box(folder, name, *sizes), category=category)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    rules = PlacementRules(**STOP40_PINNED, **STOP43_PINNED, **STOP45_PINNED)  # the rule before stops 40-45
    cands = {name: (rules, PlanSettings(overrides={"medium_wrap": {"thumb_sync": v}}))
             for name, v in CANDIDATES.items()}  # fmt: skip
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="vmgrasp-wrap-sync-") as tmp:
        folder = Path(tmp)
        objects = [screwdriver(folder, slug(name), *spec) for name, spec in TOOLS.items()]
        objects += [tall_box(folder, name, *spec) for name, spec in TALL_BOXES.items()]
        shapes = shape_objects(folder)
        standing = [f"standing box {w * 100:g} x {d * 100:g} x {h * 100:g} cm" for w, d, h in STANDING]
        objects += shapes + [upright_box(folder, name, *s) for name, s in zip(standing, STANDING, strict=True)]
        names = [*TOOLS, *TALL_BOXES, *(o.name for o in shapes), *standing]
        table = score(objects, cands, args.workers)
    wall = time.perf_counter() - start
    lines = [
        "# The medium wrap's thumb timing on free objects: generated shapes",
        "",
        f"vmgrasp {vmgrasp.__version__}, MuJoCo {mujoco.__version__}; `python benchmarks/tune_wrap_thumb_sync.py "
        f"--workers {args.workers}`, {wall:.0f} s. Lying screwdrivers and tall standing boxes generated by the "
        "script, then the pipeline search's SHAPES and tune_standing_box.py's standing boxes as guards; each a "
        "user's mesh (friction 1.0), placed and planned once and executed at its nominal placement and 4 "
        "jittered ones (seed 0); successful trials of 5 per shape, and shapes held (3 or more of 5). A candidate "
        "is the medium wrap's `Params.thumb_sync` (a PlanSettings override).",
        "",
    ]
    write_held_table(OUT, lines, "candidate", names, table, "shapes")


if __name__ == "__main__":
    main()
