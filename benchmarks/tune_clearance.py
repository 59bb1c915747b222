"""Choose how much clearance the open hand should have before an approach is taken:
synthetic shapes, never a reported object.

The placement rule (vmgrasp.sweeps.placement) tries each object's approaches in a fixed
order of preference and takes the first whose open hand clears the table and the object
(by ``table_clearance`` and ``object_clearance``). The plan is made once, for the
perceived pose; in ``vmgrasp objects run`` (and on a real robot) the object then lies up
to 1 cm and 15 deg away from it, and an open hand that cleared the template's pose by a
fraction of a millimetre starts inside the object. ``PlacementRules.preferred_clearance``
keeps searching past such a narrow approach: the first approach that clears by it wins;
when none does, the first that clears at all (today's choice), else the one with the most
clearance. Each candidate is a ``preferred_clearance`` (0: the first that clears, today's
rule). None was adopted: no candidate held more trials than the first that clears.

The shapes are generated (none a reported object): the pipeline search's SHAPES
(benchmarks/tune_pipeline.py: balls, spheroids, cans, bottles, lying rods and handles,
flat boxes and plates), the round shapes of benchmarks/tune_ball_pregrasp.py (cups,
bulbs, a knob, an egg), and, generated here, MUGS (a solid body and a handle of three
convex pieces) and UPRIGHT_BOXES (standing on an end face, as a cereal or a sugar box
does). Each rests on the table, loaded as a user's mesh (default density by category,
friction 1.0), and is grasped as in ``vmgrasp objects run``: placed and planned once, then
executed at the nominal placement and at 4 jittered ones (seed 0); a candidate's score is
its successful trials.

    python benchmarks/tune_clearance.py [--workers 2]

writes benchmarks/results/tuning/clearance/scores.md (about 10 minutes on two cores).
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
    STOP38_PINNED,
    STOP40_PINNED,
    STOP43_PINNED,
    STOP45_PINNED,
)
from tune_ball_pregrasp import ROUND, round_object
from tune_large_sphere import score, write_held_table
from tune_pipeline import export_pieces, shape_objects, slug

import vmgrasp
from vmgrasp.objects import EverydayObject
from vmgrasp.sweeps.placement import PlacementRules

MUGS = {
    # name: (body diameter, body height, handle reach beyond the body) [m]
    "mug 7.5 x 9 cm": (0.075, 0.09, 0.03),
    "mug 8 x 8 cm": (0.08, 0.08, 0.025),
    "mug 6.5 x 10 cm": (0.065, 0.10, 0.03),
}
"""Generated mugs: a solid cylinder and a C-shaped handle on its +x side."""
UPRIGHT_BOXES = {
    # name: (width, depth, height) [m], standing on the table
    "box 8 x 4 x 15 cm": (0.08, 0.04, 0.15),
    "box 10 x 5 x 19 cm": (0.10, 0.05, 0.19),
    "box 7 x 3.5 x 12 cm": (0.07, 0.035, 0.12),
    "box 13 x 5.5 x 18 cm": (0.13, 0.055, 0.18),
}
"""Generated boxes standing on an end face."""
CANDIDATES = {
    "first that clears (today)": 0.0,
    "2 mm preferred": 0.002,
    "3 mm preferred": 0.003,
    "5 mm preferred": 0.005,
    "8 mm preferred": 0.008,
}
"""Candidate ``PlacementRules.preferred_clearance`` [m]."""
PINNED = {"standing_box_wrap": False, "long_box_ratio": 0.0, "jitter_shift": 0.0, "jitter_yaw": 0.0,
          "jitter_thumb": 0.0, **STOP38_PINNED, **STOP40_PINNED, **STOP43_PINNED, **STOP45_PINNED}  # fmt: skip
"""Rules pinned to what they were when the search was run (stop 34, before a box standing
on edge and a long flat box were wrapped first: benchmarks/tune_standing_box.py,
tune_long_box.py; before stop 37's open thumb turned out: tune_thumb_open.py; before stop
38's thick flat box rule, stop 40's wrap moved for a flattened section and stop 43's
oversize sphere: benchmarks/pinned.py), so that it reruns as recorded."""
OUT = Path(__file__).parent / "results" / "tuning" / "clearance" / "scores.md"


def mug(folder: Path, name: str, diameter: float, height: float, reach: float) -> EverydayObject:
    """A mug on the table: a solid body and a handle (two bars out from the body, 1 cm
    square, at a quarter and three quarters of its height, and an upright bar joining
    their ends), as convex pieces in ``folder``."""
    r, bar = diameter / 2, 0.01
    body = trimesh.creation.cylinder(radius=r, height=height, sections=48)
    body.apply_translation((0.0, 0.0, height / 2))
    parts = [body]
    for z in (0.25 * height, 0.75 * height):
        arm = trimesh.creation.box((reach + 0.004, bar, bar))
        arm.apply_translation((r + reach / 2 - 0.002, 0.0, z))
        parts.append(arm)
    upright = trimesh.creation.box((bar, bar, 0.5 * height + bar))
    upright.apply_translation((r + reach - bar / 2, 0.0, height / 2))
    parts.append(upright)
    return export_pieces(folder, slug(name), parts, "kitchen")


def upright_box(folder: Path, name: str, width: float, depth: float, height: float) -> EverydayObject:
    """A box ``width`` x ``depth`` x ``height`` [m] standing on the table, as an OBJ in ``folder``."""
    mesh = trimesh.creation.box((width, depth, height))
    mesh.apply_translation((0.0, 0.0, height / 2))
    return export_pieces(folder, slug(name), [mesh], "box")


def clearance_shapes(folder: Path) -> list[EverydayObject]:
    """This search's shapes, as meshes in ``folder``: the pipeline search's SHAPES, the ball
    pre-grasp search's round shapes, MUGS and UPRIGHT_BOXES. Shared with
    benchmarks/tune_jitter_clearance.py."""
    objects = shape_objects(folder)
    objects += [round_object(folder, name, shape, sizes) for name, (shape, sizes) in ROUND.items()]
    objects += [mug(folder, name, *sizes) for name, sizes in MUGS.items()]
    objects += [upright_box(folder, name, *sizes) for name, sizes in UPRIGHT_BOXES.items()]
    return objects


def run_shape_search(candidates: dict, workers: int, *, script: str, title: str, candidate: str, first: str,
                     out: Path) -> None:  # fmt: skip
    """Score ``candidates`` (:func:`tune_large_sphere.score`'s) on :func:`clearance_shapes` and
    write the table to ``out``: ``title`` its heading, ``script`` the command's file name,
    ``candidate`` a sentence saying what a candidate is, ``first`` the first column's heading.
    Shared with benchmarks/tune_jitter_clearance.py and tune_thumb_open.py."""
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="vmgrasp-shapes-") as tmp:
        objects = clearance_shapes(Path(tmp))
        table = score(objects, candidates, workers)
    wall = time.perf_counter() - start
    lines = [
        f"# {title}",
        "",
        f"vmgrasp {vmgrasp.__version__}, MuJoCo {mujoco.__version__}; `python benchmarks/{script} "
        f"--workers {workers}`, {wall:.0f} s. benchmarks/tune_clearance.py's shapes (resting on the table, a "
        "user's mesh, friction 1.0), each placed and planned once and executed at its nominal placement and 4 "
        f"jittered ones (seed 0); successful trials of 5 per shape, and shapes held (3 or more of 5). {candidate}",
        "",
    ]
    write_held_table(out, lines, first, [o.name for o in objects], table, "shapes")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    rules = {name: dataclasses.replace(PlacementRules(), preferred_clearance=c, **PINNED)
             for name, c in CANDIDATES.items()}  # fmt: skip
    run_shape_search(rules, args.workers, script="tune_clearance.py",
                     title="How much clearance the open hand should have before an approach is taken: synthetic "
                     "shapes", candidate="A candidate is `PlacementRules.preferred_clearance` [m].",
                     first="`preferred_clearance`", out=OUT)


if __name__ == "__main__":
    main()
