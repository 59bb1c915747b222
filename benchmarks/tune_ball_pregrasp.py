"""Choose where a ball on a table lies along the open hand's fingers: synthetic balls and
round shapes, never a reported object.

The power sphere's pre-grasp puts the sphere's centre ``centre_height`` along the fingers
(palm z; vmgrasp.grasps.power_sphere), 8 cm in the registry, chosen on balls on a bead
stand, where the fingers reach under the ball. On a table they cannot: from above, a
4-5 cm ball 8 cm along the fingers lies under the palm, and the closing fingers curl
onto the table beyond it. Each candidate is a ``PlacementRules.ball_centre_height`` (0:
the registry's): the centre further out along the fingers, where they close round a
small ball, applied below a diameter (``ball_centre_below``): a large ball, tilted first,
is reached round from the registry's place. The balls are icospheres generated here
(BALLS, the same generator as benchmarks/tune_large_sphere.py); beside them, ROUND:
generated round objects that are not balls but are fitted as spheres under 8 cm (open
cups of convex wall pieces, straight and tapered; bulbs and a knob of a ball and a
cylinder; an egg, an oblate and a lying spheroid), so that the rule is not chosen on
perfect balls alone. Each rests on the table, loaded as a user's mesh (default density
700 kg/m^3, friction 1.0), and is grasped as in ``vmgrasp objects run``: placed and
planned once, then executed at the nominal placement and at 4 jittered ones (seed 0); a
candidate's score is its successful trials. A sphere on a wide cylinder's top keeps the
registry's pre-grasp (its drop was chosen with it: benchmarks/tune_top_sphere.py).

    python benchmarks/tune_ball_pregrasp.py [--workers 2]

writes benchmarks/results/tuning/ball_pregrasp/scores.md (about 8 minutes on two cores).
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
    STOP40_PINNED,
    STOP43_PINNED,
    STOP45_PINNED,
)
from tune_large_sphere import ball, score
from tune_pipeline import export_pieces

import vmgrasp
from vmgrasp.atomic import write_text_atomic
from vmgrasp.objects import EverydayObject, load
from vmgrasp.sweeps.placement import PlacementRules

BALLS = (0.035, 0.04, 0.045, 0.05, 0.055, 0.06, 0.07, 0.08, 0.09, 0.10, 0.11)
"""[m] the synthetic balls' diameters."""
ROUND = {
    # name: (shape, sizes [m]); cups: diameter, height (3 mm walls, open top); tapered cups (a stacking cup's,
    # wider at the top): top and bottom diameters, height; bulbs: the ball's diameter, the neck's diameter and
    # length (lying); the knob: the ball's diameter on an upright stem (diameter, length)
    "cup 6 x 5.5 cm": ("cup", (0.06, 0.055)),
    "cup 7 x 6 cm": ("cup", (0.07, 0.06)),
    "cup 5 x 4 cm": ("cup", (0.05, 0.04)),
    "tapered cup 6 / 4.5 x 5.5 cm": ("tapered", (0.06, 0.045, 0.055)),
    "tapered cup 7 / 5.5 x 6 cm": ("tapered", (0.07, 0.055, 0.06)),
    "tapered cup 5 / 3.8 x 4.5 cm": ("tapered", (0.05, 0.038, 0.045)),
    "bulb 6 cm": ("bulb", (0.06, 0.03, 0.04)),
    "bulb 5 cm": ("bulb", (0.05, 0.025, 0.03)),
    "knob 5.5 cm": ("knob", (0.055, 0.02, 0.03)),
    "egg 5.5 x 4.5 cm": ("ellipsoid", (0.055, 0.045, 0.045)),
    "oblate 6 x 5 cm": ("ellipsoid", (0.06, 0.06, 0.05)),
    "spheroid 7 x 5.5 cm": ("ellipsoid", (0.07, 0.055, 0.055)),
}
"""Generated round objects that are not balls (the fit's best candidate a sphere of 4.6-8 cm)."""
CANDIDATES = {
    "the registry's 8 cm": (0.0, 0.08),
    "10 cm below 8 cm": (0.10, 0.08),
    "10.5 cm below 8 cm": (0.105, 0.08),
    "11 cm below 8 cm (chosen)": (0.11, 0.08),
    "11.5 cm below 8 cm": (0.115, 0.08),
    "12 cm below 8 cm": (0.12, 0.08),
    "13 cm below 8 cm": (0.13, 0.08),
    "11 cm below 10 cm": (0.11, 0.10),
    "11 cm at every size": (0.11, 1.0),
    "9 cm at every size": (0.09, 1.0),
}
"""Candidate (``ball_centre_height`` [m], ``ball_centre_below`` [m]): the centre's place
along the fingers (0: the registry's ``centre_height``) and the diameter below which it
applies."""
OUT = Path(__file__).parent / "results" / "tuning" / "ball_pregrasp" / "scores.md"


def round_object(folder: Path, name: str, shape: str, sizes: tuple[float, ...]) -> EverydayObject:
    """One of ROUND, resting on z = 0, as convex pieces in ``folder``."""
    slug = name.replace(" / ", "-").replace(" ", "_").replace(".", "p")
    if shape == "cup":  # 16 wall boxes around a base disc
        d, h = sizes
        wall, n, r = 0.003, 16, d / 2
        parts = []
        for k in range(n):
            piece = trimesh.creation.box(extents=(wall, 2 * np.pi * r / n * 1.08, h))
            piece.apply_translation([r - wall / 2, 0.0, h / 2])
            piece.apply_transform(trimesh.transformations.rotation_matrix(2 * np.pi * k / n, [0.0, 0.0, 1.0]))
            parts.append(piece)
        base = trimesh.creation.cylinder(radius=r - 0.001, height=wall, sections=32)
        base.apply_translation([0.0, 0.0, wall / 2])
        return export_pieces(folder, slug, (*parts, base), "kitchen")
    if shape == "tapered":  # 16 wall pieces between the bottom's and the top's circles, around a base disc
        top, bottom, h = sizes
        wall, n = 0.003, 16
        parts = []
        for k in range(n):
            a0, a1 = 2 * np.pi * k / n, 2 * np.pi * (k + 1.08) / n
            rims = ((bottom / 2, 0.0), (top / 2, h))
            corners = [((r + dr) * np.cos(a), (r + dr) * np.sin(a), z)
                       for r, z in rims for a in (a0, a1) for dr in (0.0, -wall)]  # fmt: skip
            parts.append(trimesh.convex.convex_hull(np.array(corners)))
        base = trimesh.creation.cylinder(radius=bottom / 2 - 0.001, height=wall, sections=32)
        base.apply_translation([0.0, 0.0, wall / 2])
        return export_pieces(folder, slug, (*parts, base), "kitchen")
    if shape == "bulb":  # a ball with a neck along x (overlapping it by 1 cm), lying
        d, neck_d, neck_l = sizes
        sphere = trimesh.creation.icosphere(subdivisions=3, radius=d / 2)
        neck = trimesh.creation.cylinder(radius=neck_d / 2, height=neck_l, sections=32)
        neck.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0.0, 1.0, 0.0]))
        neck.apply_translation([d / 2 + neck_l / 2 - 0.01, 0.0, 0.0])
        for part in (sphere, neck):
            part.apply_translation([0.0, 0.0, d / 2])
        return export_pieces(folder, slug, (sphere, neck), "other")
    if shape == "knob":  # a ball on an upright stem (sunk 5 mm into it)
        d, stem_d, stem_l = sizes
        stem = trimesh.creation.cylinder(radius=stem_d / 2, height=stem_l, sections=32)
        stem.apply_translation([0.0, 0.0, stem_l / 2])
        sphere = trimesh.creation.icosphere(subdivisions=3, radius=d / 2)
        sphere.apply_translation([0.0, 0.0, stem_l + d / 2 - 0.005])
        return export_pieces(folder, slug, (stem, sphere), "other")
    mesh = trimesh.creation.icosphere(subdivisions=3)
    mesh.apply_scale(np.asarray(sizes) / 2)
    mesh.apply_translation([0.0, 0.0, -mesh.bounds[0, 2]])
    path = folder / f"{slug}.obj"
    mesh.export(path)
    return EverydayObject(name=slug, pieces=(path,), category="fruit", source="generated")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    pins = {**STOP40_PINNED, **STOP43_PINNED, **STOP45_PINNED}
    rules = {name: dataclasses.replace(PlacementRules(**pins), ball_centre_height=h,
                                       ball_centre_below=below)
             for name, (h, below) in CANDIDATES.items()}  # fmt: skip
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="vmgrasp-round-") as tmp:
        folder = Path(tmp)
        objects = [load(ball(folder, d)) for d in BALLS]
        objects += [round_object(folder, name, shape, sizes) for name, (shape, sizes) in ROUND.items()]
        table = score(objects, rules, args.workers)
    wall = time.perf_counter() - start
    names = [f"{d * 100:g} cm" for d in BALLS] + list(ROUND)
    nb = len(BALLS)
    lines = [
        "# Where a ball on a table lies along the open hand's fingers: synthetic balls and round shapes",
        "",
        f"vmgrasp {vmgrasp.__version__}, MuJoCo {mujoco.__version__}; `python benchmarks/tune_ball_pregrasp.py "
        f"--workers {args.workers}`, {wall:.0f} s. Balls and round shapes generated by the script (resting on the "
        "table, a user's mesh: density 700 kg/m^3, friction 1.0), each placed and planned once and executed at "
        "its nominal placement and 4 jittered ones (seed 0); successful trials of 5 per object.",
        "",
        "| `ball_centre_height`, applied below | " + " | ".join(names)
        + f" | balls (of {5 * nb}) | round shapes (of {5 * len(ROUND)}) | all |",
        "|---|" + "---:|" * (len(names) + 3),
    ]
    for name, row in table.items():
        lines.append(f"| {name} | " + " | ".join(map(str, row))
                     + f" | {sum(row[:nb])} | {sum(row[nb:])} | {sum(row)} of {5 * len(row)} |")  # fmt: skip
    OUT.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(OUT, "\n".join(lines) + "\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
