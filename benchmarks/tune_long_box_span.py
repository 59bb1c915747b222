"""Choose how much of a long flat box's length its cylinder must span for the long-box rule
to take it: generated flat shapes, never a reported object.

``PlacementRules.long_box_ratio`` takes a flat box lying flat at least that many times as
long as it is wide by the fit's cylinder, wrapped as a handle (benchmarks/tune_long_box.py).
That search chose 2 over 1.5 on one shape: a 12 x 7 cm plate with a 4 cm block on it,
whose fitted cylinder is the block, a feature on the object rather than its length (5 -> 1
of 5 at 1.5). ``PlacementRules.long_box_span`` asks the cylinder to span at least that share
of the box's length, which sets such a feature apart from a handle; each candidate is a pair
(ratio, span; span 0: any cylinder, as before).

The shapes: tune_long_box.py's bars at both densities and its guards (the pipeline search's
flat shapes), and SHAPES here: rounded flat shapes 1.4-1.9 times as long as wide (half
ellipsoids, a computer mouse's or a bar of soap's shape) and plates with a feature on them
(a block, a bar across). Each is loaded as a user's mesh and grasped as in ``vmgrasp objects
run``: placed and planned once, then executed at the nominal placement and at 4 jittered
ones (seed 0); a candidate's score is its successful trials, and a shape is held when 3 or
more of its 5 succeed.

    python benchmarks/tune_long_box_span.py [--workers 2]

writes benchmarks/results/tuning/long_box_span/scores.md (about 7 minutes on two cores).
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np
import trimesh
from pinned import (  # benchmarks/ is on the path
    STOP38_PINNED,
    STOP40_PINNED,
    STOP43_PINNED,
    STOP45_PINNED,
)
from tune_large_sphere import score, write_held_table
from tune_long_box import BARS, CATEGORIES, GUARDS, flat_bar
from tune_pipeline import export_pieces, shape_objects, slug

import vmgrasp
from vmgrasp.objects import EverydayObject
from vmgrasp.sweeps.placement import PlacementRules

SHAPES = {
    # name: (shape, sizes [m], category)
    # the top half of an ellipsoid (length, width, height), resting on its flat face
    "dome 11.5 x 6.5 x 4 cm": ("dome", (0.115, 0.065, 0.04), "toy"),
    "dome 10 x 6 x 3.5 cm": ("dome", (0.10, 0.06, 0.035), "toy"),
    "dome 13 x 7 x 3.5 cm": ("dome", (0.13, 0.07, 0.035), "box"),
    # a whole ellipsoid flattened (a bar of soap, a pebble), resting on the table
    "soap 9 x 6 x 3 cm": ("ellipsoid", (0.09, 0.06, 0.03), "box"),
    "soap 11 x 6.5 x 3.5 cm": ("ellipsoid", (0.11, 0.065, 0.035), "box"),
    # a plate with a feature on it, which the fit's cylinder takes (0.36-0.42 of the length)
    "plate 15 x 9 x 1 cm, 6 x 4.5 x 3 cm block": ("plate", (0.15, 0.09, 0.01, (0.06, 0.045, 0.03)), "box"),
    "plate 16 x 8 x 1 cm, 6 x 3 x 2.5 cm block": ("plate", (0.16, 0.08, 0.01, (0.06, 0.03, 0.025)), "box"),
    "tray 16 x 9 x 0.8 cm, 8 x 2 x 2 cm bar": ("plate", (0.16, 0.09, 0.008, (0.08, 0.02, 0.02)), "kitchen"),
}
"""The generated shapes beside the bars."""
CANDIDATES = {
    "ratio 2, any span (today, kept)": (2.0, 0.0),
    "ratio 1.5, any span": (1.5, 0.0),
    "ratio 1.5, span 0.5": (1.5, 0.5),
    "ratio 1.5, span 0.6": (1.5, 0.6),
    "ratio 1.5, span 0.7": (1.5, 0.7),
    "ratio 2, span 0.6": (2.0, 0.6),
}
"""Candidate (``long_box_ratio``, ``long_box_span``). None was adopted: every span loses the
paddle's handle and the plates' blocks, which are held when wrapped (docs/decisions.md)."""
OUT = Path(__file__).parent / "results" / "tuning" / "long_box_span" / "scores.md"


def flat_shape(folder: Path, name: str, shape: str, sizes: tuple, category: str) -> EverydayObject:
    """One of SHAPES as a mesh in ``folder``: its length along x, resting on z = 0."""
    if shape == "plate":
        length, width, thick, (a, b, c) = sizes
        plate = trimesh.creation.box((length, width, thick))
        plate.apply_translation((0.0, 0.0, thick / 2))
        block = trimesh.creation.box((a, b, c))
        block.apply_translation((0.0, 0.0, thick + c / 2 - 0.001))  # on the plate, overlapping it by 1 mm
        return export_pieces(folder, slug(name), [plate, block], category)
    mesh = trimesh.creation.icosphere(subdivisions=3)
    if shape == "dome":
        length, width, height = sizes
        mesh.apply_scale((length / 2, width / 2, height))
        v = np.array(mesh.vertices)
        v[:, 2] = np.maximum(v[:, 2], 0.0)  # the lower half pressed flat: a dome on its face
        mesh = trimesh.Trimesh(v, mesh.faces)
    else:
        mesh.apply_scale(np.asarray(sizes) / 2)
        mesh.apply_translation((0.0, 0.0, sizes[2] / 2))
    return export_pieces(folder, slug(name), [mesh], category)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    # as this search ran (stop 35), before stop 38's thick flat box rule, stop 40's wrap moved for a
    # flattened section and stop 43's oversize sphere
    pins = {**STOP38_PINNED, **STOP40_PINNED, **STOP43_PINNED, **STOP45_PINNED}
    rules = {name: dataclasses.replace(PlacementRules(**pins),
                                       long_box_ratio=r, long_box_span=f)
             for name, (r, f) in CANDIDATES.items()}  # fmt: skip
    start = time.perf_counter()
    cases = [(f"{cat} {a * 100:g} x {b * 100:g} x {c * 100:g} cm", (a, b, c), cat) for cat in CATEGORIES
             for a, b, c in BARS]  # fmt: skip
    with tempfile.TemporaryDirectory(prefix="vmgrasp-span-") as tmp:
        folder = Path(tmp)
        objects = [flat_bar(folder, f"bar {name}", *sizes, category=cat) for name, sizes, cat in cases]
        objects += [o for o in shape_objects(folder) if o.name in GUARDS]
        objects += [flat_shape(folder, name, *spec) for name, spec in SHAPES.items()]
        names = [name for name, _, _ in cases] + list(GUARDS) + list(SHAPES)
        table = score(objects, rules, args.workers)
    wall = time.perf_counter() - start
    lines = [
        "# How much of a long flat box its cylinder must span: generated flat shapes",
        "",
        f"vmgrasp {vmgrasp.__version__}, MuJoCo {mujoco.__version__}; `python benchmarks/tune_long_box_span.py "
        f"--workers {args.workers}`, {wall:.0f} s. benchmarks/tune_long_box.py's bars (length x width x "
        "thickness, as a tool and as a box: 1200 and 400 kg/m^3) and its three guards, then this script's "
        f"{len(SHAPES)} shapes (rounded flat shapes and plates with a feature); each a user's mesh (friction 1.0), "
        "placed and planned once and executed at its nominal placement and 4 jittered ones (seed 0); "
        "successful trials of 5 per shape, and shapes held (3 or more of 5). A candidate is "
        "`PlacementRules.long_box_ratio` and `long_box_span`: the fit's cylinder first for a lying flat box "
        "at least that many times as long as it is wide, when the cylinder spans at least that share of its "
        "length.",
        "",
    ]
    write_held_table(OUT, lines, "candidate", names, table, "shapes")


if __name__ == "__main__":
    main()
