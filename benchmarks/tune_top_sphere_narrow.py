"""Whether stop 45's top sphere should reach upright cylinders narrower than 7.6 cm:
generated shapes, never a reported object.

Stop 45 adopted ``PlacementRules.top_sphere_from`` = 7.6 cm (benchmarks/tune_top_sphere_from.py),
the narrowest width its DEV cylinders (7.6-8.5 cm) gave evidence for. The fresh unseen draw
run after it (benchmarks/unseen_shapes.py --seed 2028) and the rerun of seed 2027 still lose
mugs of 7.0-7.6 cm, wrapped from the side. This search asks whether the rule should start
lower, on NARROW: upright cylinders drawn from seed 13 (neither the DEV seed 12 nor an unseen
seed), 7.0-7.6 cm across and 7-20 cm tall, every second one with a mug's handle, at a can's,
a mug's and a bottle's density in turn. GUARDS: stop 45's DEV cylinders (the same names and
so the same jittered trials as its search) and the section-width search's 22 upright shapes
(benchmarks/tune_section_width.py: flattened bottles, boxes standing on end, mugs and round
cylinders of 5-10 cm, at their categories' densities), whose fitted cylinders the threshold
can reach.

Each shape is grasped as in ``vmgrasp objects run`` (placed and planned once, executed at its
nominal placement and 4 jittered ones, seed 0); a shape is held when 3 or more of its 5
trials succeed. A shape whose placements a candidate leaves as an earlier candidate's is not
rerun.

    python benchmarks/tune_top_sphere_narrow.py [--workers 2]

writes benchmarks/results/tuning/top_sphere_narrow/scores.md.
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
import time
from pathlib import Path

import mujoco
from tune_large_sphere import score_by_placement, write_held_table  # benchmarks/ is on the path
from tune_section_width import CATEGORY, SHAPES, upright_shape
from tune_top_sphere_from import dev_objects, order

import vmgrasp
from vmgrasp.sweeps.placement import PlacementRules

NARROW_SEED = 13
"""Seed of the NARROW shapes (not DEV's 12, not the unseen shapes' 2027 or 2028)."""
NARROW_WIDTHS = (0.070, 0.076)
"""[m] the NARROW cylinders' diameters are drawn uniformly between these."""
NARROW_COUNT = 24
"""How many NARROW shapes are drawn."""
CANDIDATES = {
    "from 7.6 cm (stop 45's first choice)": {"top_sphere_from": 0.076},
    "from 7.4 cm": {"top_sphere_from": 0.074},
    "from 7.2 cm": {"top_sphere_from": 0.072},
    "from 7.0 cm (chosen)": {"top_sphere_from": 0.070},
}
"""Candidate ``PlacementRules`` changes from today's defaults (each names the field: the chosen is
today's default)."""
OUT = Path(__file__).parent / "results" / "tuning" / "top_sphere_narrow" / "scores.md"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="vmgrasp-top-narrow-") as tmp:
        folder = Path(tmp)
        objects = dev_objects(folder, NARROW_SEED, NARROW_WIDTHS, NARROW_COUNT, prefix="narrow")
        n_narrow = len(objects)
        objects += dev_objects(folder)
        section = [f"{CATEGORY[s]} {s} {w * 100:g} x {d * 100:g} x {h * 100:g} cm" for s, w, d, h in SHAPES]
        objects += [upright_shape(folder, name, *shape) for name, shape in zip(section, SHAPES, strict=True)]
        names = [o.name for o in objects]
        rules = {name: dataclasses.replace(PlacementRules(), **change) for name, change in CANDIDATES.items()}
        table, reran = score_by_placement(objects, rules, order, args.workers)
    wall = time.perf_counter() - start
    n_guard = len(names) - n_narrow
    sums = "; ".join(f"{n}: NARROW {sum(v >= 3 for v in r[:n_narrow])} held in {sum(r[:n_narrow])} of "
                     f"{5 * n_narrow}, guards {sum(v >= 3 for v in r[n_narrow:])} in {sum(r[n_narrow:])} of "
                     f"{5 * n_guard}" for n, r in table.items())  # fmt: skip
    lines = [
        "# Whether the top sphere should reach upright cylinders under 7.6 cm: generated shapes",
        "",
        f"vmgrasp {vmgrasp.__version__}, MuJoCo {mujoco.__version__}; `python benchmarks/tune_top_sphere_narrow.py "
        f"--workers {args.workers}`, {wall:.0f} s. The first {n_narrow} shapes (NARROW) are upright cylinders "
        f"drawn from seed {NARROW_SEED}, {NARROW_WIDTHS[0] * 100:g}-{NARROW_WIDTHS[1] * 100:g} cm across (diameter "
        "x height; 'handle': a mug's; a can's, a mug's and a bottle's density in turn); the others are guards: "
        "stop 45's DEV cylinders (benchmarks/tune_top_sphere_from.py) and the section-width search's upright "
        "shapes. Each placed and planned once and executed at its nominal placement and 4 jittered ones (seed 0; "
        "friction 1.0); successful trials of 5 per shape, and shapes held (3 or more of 5). Shapes run per "
        "candidate (the others' placements are an earlier candidate's): "
        + ", ".join(f"{n} {k}" for n, k in reran.items()) + ".",
        "",
        f"Totals: {sums}.",
        "",
    ]
    write_held_table(OUT, lines, "candidate", names, table, "shapes")


if __name__ == "__main__":
    main()
