"""Choose how an upright cylinder too wide for the wrap is taken from above: synthetic
cylinders and square blocks, never a reported object.

The medium wrap closes on cylinders up to 8.5 cm across; a wider can or jar standing on a
table is what a person takes from above, the fingers spread around its rim. The
placement rule (vmgrasp.sweeps.placement, rule 1) plans it as a power sphere of the
cylinder's diameter whose centre lies ``PlacementRules.top_sphere_drop`` of its radius
below the cylinder's top: 1 puts the centre as deep as a ball's, smaller values raise the
hand so that the fingers close nearer the rim. Each candidate is a drop, or the rule off
(the fit's other candidates are then tried: a short wide cylinder's sphere, say).

A second choice is how many headings around that sphere the hand tries
(``top_sphere_headings``): a ball has none to prefer, but the open thumb meets a square
block's corners at some (a block is fitted as a cylinder 8 % wider than its side).

The cylinders and blocks are meshes generated here (DIAMETERS by HEIGHTS, BLOCK_SIDES by
BLOCK_HEIGHTS, none the size of a shipped object's fit), standing on the table, loaded
as a user's mesh (default density 700 kg/m^3, friction 1.0), each grasped as in
``vmgrasp objects run``: placed and planned once, then executed at the nominal placement
and at 4 jittered ones (seed 0); a candidate's score is its successful trials.

    python benchmarks/tune_top_sphere.py [--workers 2]

writes benchmarks/results/tuning/top_sphere/scores.md (about 5 minutes on two cores).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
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
from tune_large_sphere import score

import vmgrasp
from vmgrasp.atomic import write_text_atomic
from vmgrasp.objects import load
from vmgrasp.sweeps.placement import PlacementRules

DIAMETERS = (0.0875, 0.095, 0.105, 0.115)
"""[m] the synthetic cylinders' diameters (wider than the wrap's 8.5 cm, within the sphere's 12)."""
HEIGHTS = (0.07, 0.12)
"""[m] their heights."""
BLOCK_SIDES = (0.085, 0.095, 0.105)
"""[m] the sides of the synthetic square blocks (fitted as cylinders 8 % wider than the side)."""
BLOCK_HEIGHTS = (0.10, 0.15)
"""[m] their heights."""
CANDIDATES = {
    "off (the fit's other candidates only)": {"top_sphere": False},
    "drop 0.4": {"top_sphere_drop": 0.4},
    "drop 0.6": {"top_sphere_drop": 0.6},
    "drop 0.65": {"top_sphere_drop": 0.65},
    "drop 0.7, 8 headings (chosen)": {"top_sphere_drop": 0.7},
    "drop 0.75": {"top_sphere_drop": 0.75},
    "drop 0.8": {"top_sphere_drop": 0.8},
    "drop 0.9": {"top_sphere_drop": 0.9},
    "drop 1.0": {"top_sphere_drop": 1.0},
    "drop 0.7, 4 headings (a sphere's)": {"top_sphere_drop": 0.7, "top_sphere_headings": 4},
    "drop 0.7, 12 headings": {"top_sphere_drop": 0.7, "top_sphere_headings": 12},
}
"""Candidate ``PlacementRules`` changes (8 headings unless named)."""
OUT = Path(__file__).parent / "results" / "tuning" / "top_sphere" / "scores.md"


def upright_cylinder(folder: Path, diameter: float, height: float) -> Path:
    """A cylinder of ``diameter`` and ``height`` [m] standing on the table, as an STL in ``folder``."""
    mesh = trimesh.creation.cylinder(radius=diameter / 2, height=height, sections=48)
    mesh.apply_translation((0.0, 0.0, height / 2))
    path = folder / f"cylinder_{diameter * 100:g}x{height * 100:g}cm.stl"
    mesh.export(path)
    return path


def square_block(folder: Path, side: float, height: float) -> Path:
    """A block ``side`` x ``side`` x ``height`` [m] standing on the table, its faces along x
    and y, as an STL in ``folder``."""
    mesh = trimesh.creation.box((side, side, height))
    mesh.apply_translation((0.0, 0.0, height / 2))
    path = folder / f"block_{side * 100:g}x{height * 100:g}cm.stl"
    mesh.export(path)
    return path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    start = time.perf_counter()
    shapes = [("cylinder", d, h) for d in DIAMETERS for h in HEIGHTS]
    shapes += [("block", a, h) for a in BLOCK_SIDES for h in BLOCK_HEIGHTS]
    make = {"cylinder": upright_cylinder, "block": square_block}
    with tempfile.TemporaryDirectory(prefix="vmgrasp-cylinders-") as tmp:
        objects = [load(make[kind](Path(tmp), a, h)) for kind, a, h in shapes]
        rules = {name: dataclasses.replace(PlacementRules(**STOP40_PINNED, **STOP43_PINNED, **STOP45_PINNED), **change)
                 for name, change in CANDIDATES.items()}  # fmt: skip
        table = score(objects, rules, args.workers)
    wall = time.perf_counter() - start
    n_cyl = sum(kind == "cylinder" for kind, _, _ in shapes)
    lines = [
        "# How an upright cylinder too wide for the wrap is taken: synthetic cylinders and blocks",
        "",
        f"vmgrasp {vmgrasp.__version__}, MuJoCo {mujoco.__version__}; `python benchmarks/tune_top_sphere.py "
        f"--workers {args.workers}`, {wall:.0f} s. Cylinders (diameter x height, cm) and square blocks (side x "
        "height, cm) generated by the script (standing on the table, a user's mesh: density 700 kg/m^3, friction "
        "1.0), each placed and planned once and executed at its nominal placement and 4 jittered ones (seed 0). "
        "Successful trials of 5 per shape, over the cylinders, over the blocks and in all.",
        "",
        "| candidate | " + " | ".join(f"{k} {a * 100:g}x{h * 100:g}" for k, a, h in shapes)
        + " | cylinders | blocks | all |",
        "|---|" + "---:|" * (len(shapes) + 3),
    ]
    for name, row in table.items():
        cyl, blk = sum(row[:n_cyl]), sum(row[n_cyl:])
        sums = f"{cyl} of {5 * n_cyl} | {blk} of {5 * (len(shapes) - n_cyl)} | {sum(row)} of {5 * len(shapes)}"
        lines.append(f"| {name} | " + " | ".join(map(str, row)) + f" | {sums} |")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(OUT, "\n".join(lines) + "\n")
    print(f"wrote {OUT}", file=sys.stderr)


if __name__ == "__main__":
    main()
