"""Choose whether an upright cylinder near the wrap's largest diameter is taken from above
as the sphere on its top, and at which tilts that sphere is approached: generated shapes,
never a reported object.

The medium wrap closes on cylinders up to 8.5 cm across, and an upright cylinder too wide
for it is taken from above as a sphere on its top (``PlacementRules.top_sphere``,
benchmarks/tune_top_sphere.py). Stop 45's unseen shapes (benchmarks/unseen_shapes.py) showed
mugs of 7.2-8.4 cm wrapped from the side and left on the table; on upright cylinders drawn
here from another seed, 7.6-8.5 cm across and 7-20 cm tall, half of them with a mug's handle,
at a can's, a mug's and a bottle's density (DEV), the side wrap holds few, and a sphere on the
top approached straight down holds most. ``top_sphere_from`` tries the sphere on the top of
an upright cylinder at least that wide before its wrap; ``top_sphere_tilts`` orders the
tilts that sphere is approached at (empty: as a ball of its size is, a sphere of 8 cm or
more tilted 30 deg first). Beside DEV, GUARDS: the top-sphere search's wide cylinders and
square blocks, and the pipeline search's wide set (benchmarks/tune_pipeline.py WIDE: boxes,
oval tins and cans near the wrap's largest), whose placements the tilts can change.

Each shape is grasped as in ``vmgrasp objects run``: placed and planned once, then
executed at the nominal placement and at 4 jittered ones (seed 0); a candidate's score is
its successful trials, and a shape is held when 3 or more of its 5 succeed. A shape whose
placements a candidate leaves as an earlier candidate's (the same candidates in the same
order and, where a top's sphere is among them, the same tilts) is not rerun.

    python benchmarks/tune_top_sphere_from.py [--workers 2]

writes benchmarks/results/tuning/top_sphere_from/scores.md.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np
import trimesh
from tune_large_sphere import score_by_placement, write_held_table  # benchmarks/ is on the path
from tune_pipeline import export_pieces, slug, wide_objects
from tune_top_sphere import BLOCK_HEIGHTS, BLOCK_SIDES, DIAMETERS, HEIGHTS, square_block, upright_cylinder

import vmgrasp
from vmgrasp.objects import EverydayObject, TemplateFit, load
from vmgrasp.poses import Pose
from vmgrasp.sweeps.placement import PlacementRules, placement_candidates

DEV_SEED = 12
"""Seed of the DEV shapes (not the unseen shapes' 2027)."""
DEV_COUNT = 24
"""How many DEV shapes are drawn."""
STRAIGHT_FIRST = (0.0, 15.0, -15.0, 30.0, -30.0, 45.0, -45.0)
"""Tilts [deg] from straight down first (a ball under 8 cm's ``sphere_tilts``)."""
CANDIDATES = {
    "off (before)": {"top_sphere_from": 0.0, "top_sphere_tilts": ()},
    "straight down first, tops over 8.5 cm only": {"top_sphere_from": 0.0, "top_sphere_tilts": STRAIGHT_FIRST},
    "from 7.6 cm, a ball's tilts": {"top_sphere_from": 0.076, "top_sphere_tilts": ()},
    "from 7.6 cm, straight down first (chosen)": {"top_sphere_from": 0.076, "top_sphere_tilts": STRAIGHT_FIRST},
    "from 7.2 cm, straight down first": {"top_sphere_from": 0.072, "top_sphere_tilts": STRAIGHT_FIRST},
    "from 8 cm, straight down first": {"top_sphere_from": 0.08, "top_sphere_tilts": STRAIGHT_FIRST},
}
"""Candidate ``PlacementRules`` changes (each names both fields: stop 45 made the chosen's tilts the
default, and its 7.6 cm, first adopted, was lowered to 7 cm by benchmarks/tune_top_sphere_narrow.py)."""
OUT = Path(__file__).parent / "results" / "tuning" / "top_sphere_from" / "scores.md"


def dev_objects(
    folder: Path,
    seed: int = DEV_SEED,
    widths: tuple[float, float] = (0.076, 0.085),
    count: int = DEV_COUNT,
    prefix: str = "dev",
) -> list[EverydayObject]:
    """``count`` upright cylinders drawn from ``seed``: ``widths`` [m] across (DEV: 7.6-8.5 cm),
    7-20 cm tall, every second one with a mug's handle (a 1.2 cm thick bar reaching 2-3 cm out
    over the middle 60 % of its height), a can's, a mug's and a bottle's density in turn,
    turned at random about the vertical; as OBJ pieces in ``folder``, named ``prefix`` and
    their number (the name seeds their jittered trials)."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(count):
        d, h = rng.uniform(*widths), rng.uniform(0.07, 0.20)
        handle, category = k % 2 == 0, ("can", "mug", "bottle")[k % 3]
        parts = [trimesh.creation.cylinder(radius=d / 2, height=h, sections=48)]
        if handle:
            reach = rng.uniform(0.02, 0.03)
            grip = trimesh.creation.box(extents=(reach + 0.01, 0.012, 0.6 * h))
            grip.apply_translation([d / 2 + reach / 2 - 0.005, 0.0, 0.0])
            parts.append(grip)
        turn = trimesh.transformations.rotation_matrix(np.radians(rng.uniform(0.0, 360.0)), [0.0, 0.0, 1.0])
        low = min(float(p.bounds[0, 2]) for p in parts)
        for part in parts:
            part.apply_translation([0.0, 0.0, -low])
            part.apply_transform(turn)
        name = f"{prefix} {k} {category} {d * 100:.1f} x {h * 100:.1f} cm" + (" handle" if handle else "")
        out.append(export_pieces(folder, slug(name), parts, category))
    return out


@functools.cache
def _fitted(obj: EverydayObject) -> tuple[TemplateFit, Pose]:
    return vmgrasp.fit_template(obj.mesh()), obj.real_object(Pose()).pose


def order(obj: EverydayObject, rules: PlacementRules) -> tuple:
    """What the candidates change for ``obj``: its placement candidates in order, and the
    tilts of a top's sphere when one is among them."""
    fit, pose = _fitted(obj)
    cands = placement_candidates(fit, pose, rules)
    tops = any(c.derived_from for c in cands)
    return tuple((c.kind, c.derived_from, repr(c.sizes)) for c in cands), rules.top_sphere_tilts if tops else ()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="vmgrasp-top-from-") as tmp:
        folder = Path(tmp)
        objects = dev_objects(folder)
        n_dev = len(objects)
        guards = [load(upright_cylinder(folder, d, h)) for d in DIAMETERS for h in HEIGHTS]
        guards += [load(square_block(folder, a, h)) for a in BLOCK_SIDES for h in BLOCK_HEIGHTS]
        guards += wide_objects(folder)
        objects += guards
        names = [o.name for o in objects]
        rules = {name: dataclasses.replace(PlacementRules(), **change) for name, change in CANDIDATES.items()}
        table, reran = score_by_placement(objects, rules, order, args.workers)
    wall = time.perf_counter() - start
    sums = "; ".join(f"{n}: DEV {sum(v >= 3 for v in r[:n_dev])} held in {sum(r[:n_dev])} of {5 * n_dev}, "
                     f"guards {sum(v >= 3 for v in r[n_dev:])} in {sum(r[n_dev:])} of {5 * (len(r) - n_dev)}"
                     for n, r in table.items())  # fmt: skip
    lines = [
        "# Whether an upright cylinder near the wrap's largest is taken by its top: generated shapes",
        "",
        f"vmgrasp {vmgrasp.__version__}, MuJoCo {mujoco.__version__}; `python benchmarks/tune_top_sphere_from.py "
        f"--workers {args.workers}`, {wall:.0f} s. The first {n_dev} shapes (DEV) are upright cylinders drawn "
        f"from seed {DEV_SEED} (diameter x height; 'handle': a mug's; a can's, a mug's and a bottle's density in "
        "turn); the others are guards: the top-sphere search's wide cylinders and square blocks (700 kg/m^3) and "
        "the pipeline search's wide set. Each placed and planned once and executed at its nominal placement and 4 "
        "jittered ones (seed 0; friction 1.0); successful trials of 5 per shape, and shapes held (3 or more of "
        "5). Shapes run per candidate (the others' placements are an earlier candidate's): "
        + ", ".join(f"{n} {k}" for n, k in reran.items()) + ".",
        "",
        f"Totals: {sums}.",
        "",
    ]
    write_held_table(OUT, lines, "candidate", names, table, "shapes")


if __name__ == "__main__":
    main()
