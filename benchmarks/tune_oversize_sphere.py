"""Choose whether a sphere just wider than the power sphere's largest is planned at the
largest: generated shapes, never a reported object.

The power sphere plans balls up to 12 cm (``Sphere.limits``); the fit of a larger one is
"not graspable" and the object is not tried. The shipped set's mini soccer ball fits
12.6 cm. The candidate rule ``PlacementRules.oversize_sphere`` plans a fitted sphere, or
the sphere on a wide upright can's top (``top_sphere``), up to that much over 12 cm at
12 cm: the fingers then close a few millimetres deeper into the object than the squeeze
asks, as they do into a ball fitted a few millimetres small. Stop 44's candidates keep that
rule (15 mm) and plan such a sphere with its centre further out along the open fingers than
the registry's 8 cm (``PlacementRules.oversize_centre_height``), so that the open thumb
clears a ball wider than the 12 cm the pre-grasp opens for; stop 43's pin it at 8 cm.

The shapes are generated here (SHAPES: balls, flattened and tall spheroids and upright
round jars 12.2-13.5 cm across, with masses of 0.1-0.35 kg, as hollow balls and light
jars have; none the size and mass of a shipped object), loaded as a user's mesh with that
mass (friction 1.0), each grasped as in ``vmgrasp objects run``: placed and planned once,
then executed at the nominal placement and at 4 jittered ones (seed 0); a candidate's
score is its successful trials, and a shape is held when 3 or more of its 5 succeed.

    python benchmarks/tune_oversize_sphere.py [--workers 2]

writes benchmarks/results/tuning/oversize_sphere/scores.md (about 130 s on two cores).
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
from pinned import STOP44_PINNED, STOP45_PINNED  # benchmarks/ is on the path
from tune_large_sphere import score, write_held_table
from tune_pipeline import slug

import vmgrasp
from vmgrasp.objects import EverydayObject
from vmgrasp.sweeps.placement import PlacementRules

SHAPES = {
    # name: (shape, sizes [m]: (x, y, z) of a spheroid or (diameter, height) of a jar, mass [kg], category)
    "ball 12.2 cm, 0.15 kg": ("spheroid", (0.122, 0.122, 0.122), 0.15, "toy"),
    "ball 12.4 cm, 0.3 kg": ("spheroid", (0.124, 0.124, 0.124), 0.30, "toy"),
    "ball 12.8 cm, 0.1 kg": ("spheroid", (0.128, 0.128, 0.128), 0.10, "toy"),
    "ball 13.2 cm, 0.2 kg": ("spheroid", (0.132, 0.132, 0.132), 0.20, "toy"),
    "ball 13.5 cm, 0.12 kg": ("spheroid", (0.135, 0.135, 0.135), 0.12, "toy"),
    "flattened spheroid 13 x 13 x 11 cm, 0.35 kg": ("spheroid", (0.13, 0.13, 0.11), 0.35, "fruit"),
    "tall spheroid 12.3 x 12.3 x 13.5 cm, 0.25 kg": ("spheroid", (0.123, 0.123, 0.135), 0.25, "fruit"),
    "jar 12.2 x 10 cm, 0.25 kg": ("jar", (0.122, 0.10), 0.25, "kitchen"),
    "jar 12.7 x 14 cm, 0.3 kg": ("jar", (0.127, 0.14), 0.30, "kitchen"),
    "jar 13.2 x 8 cm, 0.2 kg": ("jar", (0.132, 0.08), 0.20, "kitchen"),
}
"""The generated shapes."""
CANDIDATES = {
    "off (not tried: too large for the hand)": {"oversize_sphere": 0.0, **STOP44_PINNED},
    "up to 5 mm over planned at 12 cm": {"oversize_sphere": 0.005, **STOP44_PINNED},
    "up to 10 mm over": {"oversize_sphere": 0.01, **STOP44_PINNED},
    "up to 15 mm over (chosen at stop 43)": {"oversize_sphere": 0.015, **STOP44_PINNED},
    "up to 15 mm over, after every candidate within the hand's sizes": {"oversize_sphere": 0.015,
                                                                       "oversize_sphere_ranked": False,
                                                                       **STOP44_PINNED},
    # stop 44: the oversize sphere's centre further out along the open fingers than the registry's 8 cm
    "up to 15 mm over, its centre 8.25 cm along the fingers": {"oversize_sphere": 0.015,
                                                              "oversize_centre_height": 0.0825},
    "up to 15 mm over, its centre 8.5 cm along the fingers": {"oversize_sphere": 0.015,
                                                             "oversize_centre_height": 0.085},
    "up to 15 mm over, its centre 8.75 cm along the fingers (chosen)": {"oversize_sphere": 0.015,
                                                              "oversize_centre_height": 0.0875},
    "up to 15 mm over, its centre 9 cm along the fingers": {"oversize_sphere": 0.015,
                                                           "oversize_centre_height": 0.09},
}
"""Candidate ``PlacementRules`` changes (``oversize_sphere`` [m]; ``oversize_sphere_ranked``
False: the sphere tried after every candidate within the hand's sizes, not in the fit's ranking;
``oversize_centre_height`` [m], stop 44: the oversize sphere's centre along the open fingers,
0 the registry's 8 cm, pinned so for stop 43's candidates)."""
OUT = Path(__file__).parent / "results" / "tuning" / "oversize_sphere" / "scores.md"


def shape(folder: Path, name: str, kind: str, sizes: tuple[float, ...], mass: float, category: str) -> EverydayObject:
    """One of SHAPES as an OBJ in ``folder``, resting on z = 0, with its ``mass`` [kg]."""
    if kind == "spheroid":
        mesh = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
        mesh.apply_scale(np.asarray(sizes) / 2)
    else:
        mesh = trimesh.creation.cylinder(radius=sizes[0] / 2, height=sizes[1], sections=64)
    mesh.apply_translation((0.0, 0.0, -mesh.bounds[0, 2]))
    path = folder / f"{slug(name)}.obj"
    mesh.export(path)
    return EverydayObject(name=slug(name), pieces=(path,), category=category, source="generated", mass=mass)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    rules = {name: dataclasses.replace(PlacementRules(), **STOP45_PINNED, **change)
             for name, change in CANDIDATES.items()}  # fmt: skip
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="vmgrasp-oversize-") as tmp:
        objects = [shape(Path(tmp), name, *spec) for name, spec in SHAPES.items()]
        table = score(objects, rules, args.workers)
    wall = time.perf_counter() - start
    lines = [
        "# A sphere just over the power sphere's largest, planned at it: generated shapes",
        "",
        f"vmgrasp {vmgrasp.__version__}, MuJoCo {mujoco.__version__}; `python benchmarks/tune_oversize_sphere.py "
        f"--workers {args.workers}`, {wall:.0f} s. Shapes generated by the script (balls, spheroids and upright "
        "jars on the table, a user's mesh with the mass in its name, friction 1.0), each placed and planned once "
        "and executed at its nominal placement and 4 jittered ones (seed 0); successful trials of 5 per shape, "
        "and shapes held (3 or more of 5).",
        "",
    ]
    write_held_table(OUT, lines, "candidate", list(SHAPES), table, "shapes")


if __name__ == "__main__":
    main()
