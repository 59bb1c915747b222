"""Choose how a lying cylinder is grasped: synthetic lying cylinders, never a reported object.

A lying cylinder is grasped from above (vmgrasp.sweeps.placement), first at a table's edge
with one end overhanging it (the fingers curl under a handle where the table is not).
Three rules decide it:

* ``PlacementRules.lying_thumb_inward``: at the edge, the thumb towards the table first.
  The medium wrap's thumb closes about 7 cm along the axis from the middle finger; towards
  the overhanging end it closes past it, and the fingers curling under the end push the
  cylinder unopposed: a round one rolls off the edge.
* ``PlacementRules.lying_shift``: on the table (a cylinder too short to overhang), the
  grasp is first moved this far along the axis away from the thumb (at most half the held
  part's height), so that the thumb closes on the object, not past its end.
* ``PlacementRules.lying_edge_diameter``: only a cylinder thinner than this is tried at the
  edge.

The cylinders are meshes generated here (DIAMETERS by LENGTHS), lying on the
table with their axis along y, loaded as a user's mesh (default density 700 kg/m^3,
friction 1.0). Each is grasped as in ``vmgrasp objects run``: placed and planned once,
then executed at the nominal placement and at 4 jittered ones (seed 0). A candidate's
score is its successful trials.

    python benchmarks/tune_lying_cylinder.py [--workers 2]

writes benchmarks/results/tuning/lying_cylinder/scores.md (about 8 minutes on two cores).
The thresholds lie between the grid's diameters, whose fitted diameters come out a
fraction of a millimetre under the nominal.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np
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

DIAMETERS = (0.02, 0.025, 0.03, 0.035, 0.04, 0.045, 0.05, 0.06, 0.07)
"""[m] the synthetic cylinders' diameters."""
LENGTHS = (0.08, 0.12, 0.16, 0.20)
"""[m] their lengths."""
_BEFORE = {"lying_shift": 0.0, "lying_edge_diameter": math.inf, "lying_thumb_inward": False}
CANDIDATES = {
    "before: no shift, the edge at every diameter, the thumb outwards first": _BEFORE,
    "the thumb inwards first, no shift": {**_BEFORE, "lying_thumb_inward": True},
    "shift 5 cm": {**_BEFORE, "lying_shift": 0.05},
    "shift 5 cm, the edge below 3.25 cm": {**_BEFORE, "lying_shift": 0.05, "lying_edge_diameter": 0.0325},
    "the thumb inwards first, shift 3 cm": {"lying_shift": 0.03, "lying_edge_diameter": math.inf},
    "the thumb inwards first, shift 4 cm": {"lying_shift": 0.04, "lying_edge_diameter": math.inf},
    "the thumb inwards first, shift 5 cm": {"lying_shift": 0.05, "lying_edge_diameter": math.inf},
    "the thumb inwards first, shift 6 cm": {"lying_shift": 0.06, "lying_edge_diameter": math.inf},
    "the thumb inwards first, shift 5 cm, the edge below 3.25 cm": {"lying_shift": 0.05, "lying_edge_diameter": 0.0325},
    "the thumb inwards first, shift 5 cm, the edge below 4.25 cm": {"lying_shift": 0.05, "lying_edge_diameter": 0.0425},
    "the thumb inwards first, shift 5 cm, the edge below 5.5 cm (chosen)": {
        "lying_shift": 0.05,
        "lying_edge_diameter": 0.055,
    },
    "the thumb inwards first, shift 5 cm, never the edge": {"lying_shift": 0.05, "lying_edge_diameter": 0.0},
}
"""Candidate ``PlacementRules`` changes."""
OUT = Path(__file__).parent / "results" / "tuning" / "lying_cylinder" / "scores.md"


def lying_cylinder(folder: Path, diameter: float, length: float) -> Path:
    """A cylinder of ``diameter`` and ``length`` [m] lying on the table, its axis along y,
    as an STL in ``folder``."""
    mesh = trimesh.creation.cylinder(radius=diameter / 2, height=length, sections=48)
    mesh.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [1.0, 0.0, 0.0]))
    mesh.apply_translation((0.0, 0.0, diameter / 2))
    path = folder / f"cylinder_{diameter * 100:g}x{length * 100:g}cm.stl"
    mesh.export(path)
    return path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    start = time.perf_counter()
    shapes = [(d, n) for d in DIAMETERS for n in LENGTHS]
    with tempfile.TemporaryDirectory(prefix="vmgrasp-cylinders-") as tmp:
        objects = [load(lying_cylinder(Path(tmp), d, n)) for d, n in shapes]
        rules = {name: dataclasses.replace(PlacementRules(**STOP40_PINNED, **STOP43_PINNED, **STOP45_PINNED), **change)
                 for name, change in CANDIDATES.items()}  # fmt: skip
        table = score(objects, rules, args.workers)
    wall = time.perf_counter() - start
    by_d = [[k for k, (d, _) in enumerate(shapes) if d == dd] for dd in DIAMETERS]
    head = " | ".join(f"{d * 100:g} cm" for d in DIAMETERS)
    lines = [
        "# How a lying cylinder is grasped: synthetic lying cylinders",
        "",
        f"vmgrasp {vmgrasp.__version__}, MuJoCo {mujoco.__version__}; `python benchmarks/tune_lying_cylinder.py "
        f"--workers {args.workers}`, {wall:.0f} s. Cylinders generated by the script (lying on the table, a user's "
        "mesh: density 700 kg/m^3, friction 1.0), diameters "
        + ", ".join(f"{d * 100:g}" for d in DIAMETERS)
        + " cm by lengths "
        + ", ".join(f"{n * 100:g}" for n in LENGTHS)
        + " cm, each placed and planned once and executed at its nominal placement and 4 jittered ones (seed 0). "
        f"Successful trials per diameter (of {5 * len(LENGTHS)}, over the lengths) and in all.",
        "",
        f"| candidate | {head} | all |",
        "|---|" + "---:|" * (len(DIAMETERS) + 1),
    ]
    for name, row in table.items():
        cells = " | ".join(str(sum(row[k] for k in ks)) for ks in by_d)
        lines.append(f"| {name} | {cells} | {sum(row)} of {5 * len(shapes)} |")
    lines += ["", "Per cylinder (diameter x length, cm):", "", "| candidate | "
              + " | ".join(f"{d * 100:g}x{n * 100:g}" for d, n in shapes) + " |",
              "|---|" + "---:|" * len(shapes)]  # fmt: skip
    for name, row in table.items():
        lines.append(f"| {name} | " + " | ".join(map(str, row)) + " |")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(OUT, "\n".join(lines) + "\n")
    print(f"wrote {OUT}", file=sys.stderr)


if __name__ == "__main__":
    main()
