"""Choose when a thick flat object lying on a table is taken from above by the power sphere
instead of pinched at a table's edge: synthetic thick flat shapes, never a reported object.

The fit calls an object with two dominant dimensions and a thin third a flat box (a
computer mouse, a padlock, a clamp, a soap bar lying flat). The placement rule puts a flat
box at a table's edge, its grasped end overhanging, and pinches that end, the thumb on top
and the index under it: the pinch holds 0.3 kg of a 2 cm box at friction 0.7
(benchmarks/results/payload.md), and it left the shipped mouse and large clamp, 3.7-3.9
cm thick, on the table or let them slide out. A person takes such an object from above with the whole hand.
``PlacementRules.thick_box_sphere`` moves the fit's sphere ahead of a flat box lying flat
at least that thick, when the sphere is graspable and smaller than
``thick_box_sphere_below``; each candidate is a thickness (0: off, the pinch first) and
that diameter, and (stop 39) ``thick_box_sphere_least``: a sphere smaller than that is
enlarged to it (the shipped padlock's fitted sphere, 4.8 cm, is smaller than its 5.5 x 7.1
cm footprint).

The shapes are generated here (SHAPES: boxes, flattened ellipsoids and pucks 5.5-12 cm
long and 2.5-4.5 cm thick, lying flat; a few near the sizes of shipped objects' fits, the
mouse's and the padlock's, but plain generated meshes, not those objects), loaded as a
user's mesh (each twice: a packaged box's density and a tool's, CATEGORIES; friction
1.0), each grasped as in ``vmgrasp objects run``: placed and planned once, then executed
at the nominal placement and at 4 jittered ones (seed 0); a candidate's score is its
successful trials, and a shape is held when 3 or more of its 5 succeed. Beside them,
GUARDS: the pipeline search's flat shapes. A shape whose placement candidates a
candidate orders as an earlier one did (thinner than its threshold, say, or its sphere
too large) is not rerun: its trials are that candidate's, which it then is, placement
for placement.

    python benchmarks/tune_thick_box.py [--workers 2]

writes benchmarks/results/tuning/thick_box/scores.md.
"""

from __future__ import annotations

import argparse
import functools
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
from tune_large_sphere import score_by_placement, write_held_table
from tune_pipeline import export_pieces, shape_objects, slug

import vmgrasp
from vmgrasp.objects import EverydayObject, TemplateFit
from vmgrasp.poses import Pose
from vmgrasp.sweeps.placement import PlacementRules, placement_candidates

SHAPES = (
    # (shape, length, width, thickness) [m], lying flat (length along x)
    ("box", 0.06, 0.045, 0.025),
    ("box", 0.07, 0.055, 0.03),
    ("box", 0.08, 0.06, 0.035),
    ("box", 0.09, 0.07, 0.04),
    ("box", 0.10, 0.065, 0.03),
    ("box", 0.11, 0.075, 0.04),
    ("box", 0.12, 0.08, 0.045),
    ("box", 0.085, 0.05, 0.028),
    ("ellipsoid", 0.10, 0.06, 0.035),
    ("ellipsoid", 0.11, 0.065, 0.038),
    ("ellipsoid", 0.085, 0.075, 0.033),
    ("ellipsoid", 0.07, 0.06, 0.028),
    ("puck", 0.065, 0.065, 0.03),
    ("puck", 0.075, 0.075, 0.035),
    ("puck", 0.055, 0.055, 0.025),
    ("puck", 0.09, 0.09, 0.04),
)
"""The generated thick flat shapes: a box, a flattened ellipsoid (a mouse, a soap bar), a
puck (a short upright cylinder: a tin, a padlock's body)."""
GUARDS = ("box_2x7x12cm_flat", "paddle_1.5x7x15cm_flat", "plate_with_block_12x7cm_flat")
"""The pipeline search's flat shapes (benchmarks/tune_pipeline.py SHAPES, at their own
categories): a plain box, a paddle and a plate with a block on it."""
CANDIDATES = {
    "off: the pinch first (before)": (0.0, 0.08, 0.0),
    "2.5 cm, any sphere": (0.025, 1.0, 0.0),
    "3 cm, any sphere": (0.03, 1.0, 0.0),
    "3.5 cm, any sphere": (0.035, 1.0, 0.0),
    "2.5 cm, sphere under 8 cm (chosen)": (0.025, 0.08, 0.0),
    "3 cm, sphere under 8 cm": (0.03, 0.08, 0.0),
    "2.5 cm, sphere under 7 cm": (0.025, 0.07, 0.0),
    "2.5 cm, sphere under 9 cm": (0.025, 0.09, 0.0),
    "2 cm, sphere under 8 cm": (0.02, 0.08, 0.0),
    "2.5 cm, sphere under 8 cm, at least 5 cm": (0.025, 0.08, 0.05),
    "2.5 cm, sphere under 8 cm, at least 5.5 cm": (0.025, 0.08, 0.055),
    "2.5 cm, sphere under 8 cm, at least 6 cm": (0.025, 0.08, 0.06),
    "2.5 cm, sphere under 8 cm, at least 6.5 cm": (0.025, 0.08, 0.065),
}
"""Candidate ``PlacementRules.thick_box_sphere``, ``thick_box_sphere_below`` and
``thick_box_sphere_least`` [m] (0: off; the last added at stop 39)."""
CATEGORIES = ("box", "tool")
"""Each shape twice: as a packaged box (400 kg/m^3: a soap bar, a small carton) and as a
tool (1200 kg/m^3: a padlock, a clamp), vmgrasp.objects.catalog.DENSITY."""
OUT = Path(__file__).parent / "results" / "tuning" / "thick_box" / "scores.md"


def thick_shape(folder: Path, name: str, shape: str, length: float, width: float, thickness: float,
                category: str) -> EverydayObject:  # fmt: skip
    """A ``shape`` ``length`` x ``width`` x ``thickness`` [m] lying flat on the table, as an
    OBJ in ``folder``, of ``category`` (its density)."""
    if shape == "box":
        mesh = trimesh.creation.box((length, width, thickness))
    elif shape == "ellipsoid":
        mesh = trimesh.creation.icosphere(subdivisions=3)
        mesh.apply_scale((length / 2, width / 2, thickness / 2))
    else:  # a puck: a short cylinder standing on its face
        mesh = trimesh.creation.cylinder(radius=length / 2, height=thickness, sections=48)
    mesh.apply_translation((0.0, 0.0, thickness / 2))
    return export_pieces(folder, slug(name), [mesh], category)


def thick_objects(folder: Path, *, guards: bool = True) -> tuple[list[str], list[EverydayObject]]:
    """SHAPES, each as a packaged box and as a tool (CATEGORIES), as OBJs in ``folder``, then
    (``guards``) GUARDS: the scores' column names and the objects. Shared with
    benchmarks/tune_thick_centre.py and the pipeline search's ``--set thick`` (no guards)."""
    cases = [(f"{cat} {shape} {a * 100:g} x {b * 100:g} x {c * 100:g} cm", (shape, a, b, c), cat)
             for cat in CATEGORIES for shape, a, b, c in SHAPES]  # fmt: skip
    names = [name for name, _, _ in cases]
    objects = [thick_shape(folder, f"thick {name}", *sizes, category=cat) for name, sizes, cat in cases]
    if guards:
        extra = [o for o in shape_objects(folder) if o.name in GUARDS]
        names += [o.name for o in extra]
        objects += extra
    return names, objects


@functools.cache
def _fitted(obj: EverydayObject) -> tuple[TemplateFit, Pose]:
    """``obj``'s fit and its pose on the table, once per shape (every candidate orders them)."""
    return vmgrasp.fit_template(obj.mesh()), obj.real_object(Pose()).pose


def order(obj: EverydayObject, rules: PlacementRules) -> tuple:
    """What the thick-box rule changes for ``obj``: its placement candidates' order (kinds and
    sizes). Two candidates that order them alike place, plan and execute alike."""
    fit, pose = _fitted(obj)
    return tuple((c.kind, c.derived_from, repr(c.sizes)) for c in placement_candidates(fit, pose, rules))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="vmgrasp-thick-") as tmp:
        names, objects = thick_objects(Path(tmp))
        rules = {name: PlacementRules(thick_box_sphere=thick, thick_box_sphere_below=below,
                                      thick_box_sphere_least=least, **STOP40_PINNED, **STOP43_PINNED,
                                      **STOP45_PINNED)
                 for name, (thick, below, least) in CANDIDATES.items()}  # fmt: skip
        table, reran = score_by_placement(objects, rules, order, args.workers)
    wall = time.perf_counter() - start
    lines = [
        "# When a thick flat object is taken from above by the power sphere: synthetic thick flat shapes",
        "",
        f"vmgrasp {vmgrasp.__version__}, MuJoCo {mujoco.__version__}; `python benchmarks/tune_thick_box.py "
        f"--workers {args.workers}`, {wall:.0f} s. Shapes (length x width x thickness) generated by the script, "
        "lying flat on the table (a user's mesh, as a box and as a tool: 400 and 1200 kg/m^3; friction 1.0), "
        "each placed and planned once and executed at its nominal placement and 4 jittered ones (seed 0); "
        "successful trials of 5 per shape, and shapes held (3 or more of 5); the last three are the pipeline "
        "search's flat shapes. A candidate is `PlacementRules.thick_box_sphere`: the fit's sphere first for a "
        "lying flat box at least that thick, when that sphere is smaller than `thick_box_sphere_below`, "
        'enlarged to at least `thick_box_sphere_least` ("at least"; none if not named). Shapes run '
        "per candidate (the others' placement candidates are ordered as for an earlier candidate, whose trials "
        "they share): " + ", ".join(f"{n} {k}" for n, k in reran.items()) + ".",
        "",
    ]
    write_held_table(OUT, lines, "candidate", names, table, "shapes")


if __name__ == "__main__":
    main()
