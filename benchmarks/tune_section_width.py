"""Choose the wrap's template diameter for a flattened upright object: synthetic flattened
bottles and standing boxes, never a reported object.

An upright cylinder is wrapped from the side, first across its section's thin direction
(the palm on a flattened bottle's wide face), and its template diameter is the held part's
depth along the approach (``PlacementRules.diameter_along_approach``): the grip closes
across the thin direction. Along the fingers such a section is wider than that: the shipped
mustard bottle is 5.8 cm deep and 9.7 cm wide, and the fingers, curling onto the 5.8 cm
circle, meet its far end with their middle phalanges before the thumb arrives and push it
2-6 cm along the palm towards the wrist (vmgrasp objects run's trials, traced). The
candidate rule ``PlacementRules.section_width_share`` adds that share of the section's width
across the approach beyond its depth to the diameter (up to the wrap's largest, 8.5 cm), so
the fingers are planned round more of the section; the second, ``section_far_share``, keeps
the diameter and moves the wrap towards its fingers' side by that share of how far the
section reaches beyond the template's circle there, so the far end lies where the fingers
curl and the object nearer the palm's heel.

The shapes are generated here (SHAPES: upright elliptic prisms 7-10 cm wide and 4.5-6.5 cm
deep, standing boxes 7-9.5 cm wide and 3-5 cm deep, mugs 6-8 cm across with a handle, and
round cylinders as guards, whose diameter the rule leaves as it is), loaded as a user's mesh (a bottle's density, 700
kg/m^3, or a packaged box's, 400; friction 1.0), each grasped as in ``vmgrasp objects
run``: placed and planned once, then executed at the nominal placement and at 4 jittered
ones (seed 0); a candidate's score is its successful trials, and a shape is held when 3 or
more of its 5 succeed. The first run had the first ten shapes, the three round guards and
four candidates (a quarter of the excess width held 12 against 10, 56 of 65 trials against
55); the six shapes after
the first four boxes and the shares between were added to tell that from noise, and with
them no share of the width holds both more shapes and more trials than the depth alone.
The second family was added after that: moved by 0.25-0.6 of the far end's excess, 17 of
the 19 shapes were held in 85-86 trials (against 16 in 82). The three mugs were added last,
because that rule follows the section's farthest point, which on a mug is its handle's (the
table as committed is of all 22). Stop 40 adopted the far share at 0.5 (19 of 22 shapes in
96 of 110 trials against 18 in 89); every candidate here is over stop 39's rule, the far
share off unless it sets it (``STOP40_PINNED``), so the search reruns as recorded.

    python benchmarks/tune_section_width.py [--workers 2] [--density KG_M3]

writes benchmarks/results/tuning/section_width/scores.md; with ``--density`` every shape is
simulated at that density instead of its category's (a filled bottle's 1000 kg/m^3: the
shipped bleach bottle is 1.1 kg), into scores_density_<KG_M3>.md. Measured at stop 40, after
the far share was adopted: at 1000 kg/m^3 it no longer gains (that file).
"""

from __future__ import annotations

import argparse
import dataclasses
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
from tune_large_sphere import score, write_held_table
from tune_pipeline import export_pieces, slug

import vmgrasp
from vmgrasp.objects import EverydayObject
from vmgrasp.sweeps.placement import PlacementRules

SHAPES = (
    # (shape, width, depth, height) [m], standing upright (width along x)
    ("ellipse", 0.08, 0.05, 0.15),
    ("ellipse", 0.09, 0.055, 0.17),
    ("ellipse", 0.075, 0.05, 0.13),
    ("ellipse", 0.10, 0.06, 0.18),
    ("ellipse", 0.085, 0.065, 0.14),
    ("ellipse", 0.07, 0.045, 0.12),
    ("box", 0.09, 0.04, 0.17),
    ("box", 0.08, 0.035, 0.15),
    ("box", 0.085, 0.045, 0.16),
    ("box", 0.07, 0.04, 0.12),
    ("ellipse", 0.09, 0.06, 0.16),
    ("ellipse", 0.08, 0.055, 0.12),
    ("ellipse", 0.095, 0.05, 0.20),
    ("box", 0.095, 0.045, 0.19),
    ("box", 0.075, 0.03, 0.14),
    ("box", 0.08, 0.05, 0.13),
    ("mug", 0.07, 0.07, 0.09),
    ("mug", 0.06, 0.06, 0.10),
    ("mug", 0.08, 0.08, 0.095),
    ("round", 0.05, 0.05, 0.14),
    ("round", 0.065, 0.065, 0.12),
    ("round", 0.075, 0.075, 0.15),
)
"""The generated upright shapes: an elliptic prism (a flattened bottle), a box standing on
its end (a sugar or a cereal box), a mug (a round cylinder with a handle on one side,
HANDLE_REACH beyond its wall: the farthest point of its section is the handle's), a round
cylinder (a guard: its width is its depth)."""
CATEGORY = {"ellipse": "bottle", "box": "box", "mug": "mug", "round": "bottle"}
HANDLE_REACH = 0.025
"""[m] how far a mug's handle (a loop of 1 cm bars, 0.6 of the mug's height) reaches beyond its wall."""
"""Each shape's category (its density, vmgrasp.objects.catalog.DENSITY)."""
CANDIDATES = {
    "the depth alone, centred (stop 39's rule)": {},
    "0.1 of the excess width": {"section_width_share": 0.1},
    "0.15 of the excess width": {"section_width_share": 0.15},
    "0.2 of the excess width": {"section_width_share": 0.2},
    "a quarter of the excess width": {"section_width_share": 0.25},
    "0.3 of the excess width": {"section_width_share": 0.3},
    "0.35 of the excess width": {"section_width_share": 0.35},
    "half the excess width": {"section_width_share": 0.5},
    "three quarters of the excess width": {"section_width_share": 0.75},
    "moved a quarter of the far end's excess towards the fingers": {"section_far_share": 0.25},
    "moved 0.4 of it": {"section_far_share": 0.4},
    "moved half of it": {"section_far_share": 0.5},
    "moved 0.6 of it": {"section_far_share": 0.6},
    "moved three quarters of it": {"section_far_share": 0.75},
    "moved all of it": {"section_far_share": 1.0},
}
"""Candidate ``PlacementRules`` fields over stop 39's rule (none: that rule):
``section_width_share``, the share of the section's excess width added to the diameter, and
(added with the first family's scores in hand) ``section_far_share``, the share of the far
end's excess over the circle by which the wrap is moved towards its fingers' side (stop 40
adopted "moved half of it")."""
OUT = Path(__file__).parent / "results" / "tuning" / "section_width" / "scores.md"


def upright_shape(folder: Path, name: str, shape: str, width: float, depth: float, height: float) -> EverydayObject:
    """A ``shape`` ``width`` x ``depth`` x ``height`` [m] standing on the table, as an OBJ in
    ``folder``, of its CATEGORY."""
    if shape == "box":
        mesh = trimesh.creation.box((width, depth, height))
    else:  # an elliptic (or round) prism, a mug's body: a cylinder scaled across
        mesh = trimesh.creation.cylinder(radius=0.5, height=height, sections=64)
        mesh.apply_scale((width, depth, 1.0))
    mesh.apply_translation((0.0, 0.0, -mesh.bounds[0][2]))
    pieces = [mesh]
    if shape == "mug":  # the handle: two bars out from the wall (into it by 2 mm) and one upright
        bar, loop, wall = 0.01, 0.6 * height, width / 2 - 0.002
        for z in (height / 2 - loop / 2 + bar / 2, height / 2 + loop / 2 - bar / 2):
            arm = trimesh.creation.box((HANDLE_REACH + 0.002, bar, bar))
            arm.apply_translation((wall + (HANDLE_REACH + 0.002) / 2, 0.0, z))
            pieces.append(arm)
        grip = trimesh.creation.box((bar, bar, loop))
        grip.apply_translation((width / 2 + HANDLE_REACH - bar / 2, 0.0, height / 2))
        pieces.append(grip)
    return export_pieces(folder, slug(name), pieces, CATEGORY[shape])


def at_density(obj: EverydayObject, density: float) -> EverydayObject:
    """``obj`` simulated at ``density`` [kg/m^3]: its mass that density over its pieces' hull
    volume (EverydayObject.density's rule)."""
    return dataclasses.replace(obj, mass=density * sum(float(m.convex_hull.volume) for m in obj.meshes()))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--density", type=float, help="[kg/m^3] every shape at this density (default: its category's)")
    args = ap.parse_args()
    start = time.perf_counter()
    names = [f"{CATEGORY[s]} {s} {w * 100:g} x {d * 100:g} x {h * 100:g} cm" for s, w, d, h in SHAPES]
    with tempfile.TemporaryDirectory(prefix="vmgrasp-section-") as tmp:
        objects = [upright_shape(Path(tmp), name, *shape) for name, shape in zip(names, SHAPES, strict=True)]
        if args.density is not None:
            objects = [at_density(obj, args.density) for obj in objects]
        for obj in objects:
            assert np.isclose(obj.mesh().bounds[0][2], 0.0, atol=1e-9), obj.name
        pins = {**STOP40_PINNED, **STOP43_PINNED, **STOP45_PINNED}
        rules = {name: PlacementRules(**{**pins, **fields}) for name, fields in CANDIDATES.items()}
        table = score(objects, rules, args.workers)
    wall = time.perf_counter() - start
    print(f"{wall:.0f} s", file=sys.stderr)
    flag, out = "", OUT
    densities = ("elliptic prisms and round cylinders at a bottle's density, 700 kg/m^3, boxes at a packaged "
                 "box's, 400, mugs with a handle at a mug's, 1000")  # fmt: skip
    if args.density is not None:
        flag, out = f" --density {args.density:g}", OUT.with_name(f"scores_density_{args.density:g}.md")
        densities = f"every shape at {args.density:g} kg/m^3 ({min(o.mass for o in objects):.2f}-" \
                    f"{max(o.mass for o in objects):.2f} kg)"  # fmt: skip
    lines = [
        "# The wrap's template diameter for a flattened upright object: synthetic upright shapes",
        "",
        f"vmgrasp {vmgrasp.__version__}, MuJoCo {mujoco.__version__}; `python benchmarks/tune_section_width.py "
        f"--workers {args.workers}{flag}`, {wall:.0f} s. Shapes (width x depth x height) generated by the script, "
        f"standing on the table (a user's mesh: {densities}; friction 1.0), each placed "
        "and planned once and executed at its nominal placement and 4 jittered ones (seed 0); successful trials of "
        "5 per shape, and shapes held (3 or more of 5); the round cylinders are guards. A candidate is "
        '`PlacementRules.section_width_share` ("of the excess width"): the share of the held section\'s width '
        "across the approach beyond its depth that is added to the wrap's diameter, or `section_far_share` "
        "(\"moved\"): the share of how far the section reaches beyond the template's circle on the fingers' side "
        "by which the wrap is moved towards it.",
        "",
    ]
    write_held_table(out, lines, "candidate", names, table, "shapes")


if __name__ == "__main__":
    main()
