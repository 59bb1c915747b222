"""Choose from which diameter a sphere on a table is approached tilted first: synthetic
balls, never a reported object.

A ball on a table is grasped from above (vmgrasp.sweeps.placement). From straight above,
the open hand's fingers close on a large ball's upper half; tilted 30 deg, towards the
thumb's side, they reach round it. Each candidate is a ``PlacementRules.large_sphere``
threshold: spheres of at least that diameter try ``large_sphere_tilts`` (30 deg first),
the others ``sphere_tilts`` (straight above first). The balls are icospheres generated
here (BALLS), resting on the table, loaded as a user's mesh (default density 700 kg/m^3,
friction 1.0), each grasped as in ``vmgrasp objects run``: placed and planned once, then
executed at the nominal placement and at 4 jittered ones (seed 0); a candidate's score is
its successful trials.

    python benchmarks/tune_large_sphere.py [--workers 2]

writes benchmarks/results/tuning/large_sphere/scores.md (about 5 minutes on two cores).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import mujoco
import trimesh
from pinned import STOP45_PINNED  # benchmarks/ is on the path

import vmgrasp
from vmgrasp.atomic import write_text_atomic
from vmgrasp.objects import EverydayObject, load
from vmgrasp.sweeps.object_run import Jitter, run_object_trials
from vmgrasp.sweeps.placement import PlacementRules, PlanSettings

BALLS = (0.05, 0.06, 0.07, 0.08, 0.085, 0.09, 0.095, 0.10, 0.105, 0.11)
"""[m] the synthetic balls' diameters."""
CANDIDATES = {
    "never (straight above first at every size)": 1.0,
    "from 8 cm (chosen)": 0.08,
    "from 8.5 cm": 0.085,
    "from 9 cm": 0.09,
    "always (30 deg first at every size)": 0.0,
}
"""Candidate ``large_sphere`` thresholds [m]."""
OUT = Path(__file__).parent / "results" / "tuning" / "large_sphere" / "scores.md"


def ball(folder: Path, diameter: float) -> Path:
    """An icosphere of ``diameter`` [m] resting on the table, as an STL in ``folder``."""
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=diameter / 2)
    mesh.apply_translation((0.0, 0.0, diameter / 2))
    path = folder / f"ball_{diameter * 100:g}cm.stl"
    mesh.export(path)
    return path


def score(
    objects: list[EverydayObject],
    candidates: dict[str, PlacementRules | PlanSettings | tuple[PlacementRules, PlanSettings]],
    workers: int,
) -> dict[str, list[int]]:
    """Each candidate's successful trials per object, as in ``vmgrasp objects run`` (placed
    and planned once, executed at the nominal placement and 4 jittered ones, seed 0, lift);
    a candidate is placement rules or planning settings (the other at its default) or both;
    progress on stderr. Shared with benchmarks/tune_lying_cylinder.py and tune_thumb_sync.py."""
    table: dict[str, list[int]] = {}
    for name, choice in candidates.items():
        if isinstance(choice, tuple):
            rules, settings = choice
        else:
            rules = choice if isinstance(choice, PlacementRules) else None
            settings = choice if isinstance(choice, PlanSettings) else None
        row = []
        for obj in objects:
            _, trials = run_object_trials(obj, protocol="lift", jitter=Jitter(), seed=0, workers=workers, rules=rules,
                                          settings=settings)  # fmt: skip
            row.append(sum(o.success for _, o in trials))
        table[name] = row
        print(f"{name}: {sum(row)} of {5 * len(objects)}  {row}", file=sys.stderr, flush=True)
    return table


def score_by_placement(
    objects: list[EverydayObject],
    candidates: dict[str, PlacementRules],
    order: Callable[[EverydayObject, PlacementRules], tuple],
    workers: int,
) -> tuple[dict[str, list[int]], dict[str, int]]:
    """Each candidate's successful trials per object, as :func:`score` gives them, but an
    object whose ``order(obj, rules)`` (what the candidate changes for it: its placement
    candidates, say) is an earlier candidate's is not rerun; also how many objects each
    candidate ran. Progress on stderr. Shared by tune_thick_box.py, tune_top_sphere_from.py and
    tune_top_sphere_narrow.py."""
    table: dict[str, list[int]] = {}
    done: dict[tuple[int, tuple], int] = {}  # (object, what the candidate changes) -> successful trials
    reran: dict[str, int] = {}
    for name, rules in candidates.items():
        keys = [(k, order(o, rules)) for k, o in enumerate(objects)]
        todo = [key for key in keys if key not in done]
        reran[name] = len(todo)
        if todo:
            part = score([objects[k] for k, _ in todo], {name: rules}, workers)[name]
            done.update(zip(todo, part, strict=True))
        table[name] = [done[key] for key in keys]
        print(f"{name}: {sum(table[name])} of {5 * len(keys)} ({len(todo)} shapes run)", file=sys.stderr, flush=True)
    return table, reran


def write_held_table(out: Path, header: list[str], first: str, names: list[str], table: dict[str, list[int]],
                     what: str) -> None:  # fmt: skip
    """Write ``header`` and a table of ``table`` (:func:`score`'s) to ``out``: a row per
    candidate, its successful trials per shape (column ``names``), the shapes held (3 or more
    of 5; ``what`` names them) and its trials. Shared with the generated-shape searches
    (tune_clearance.py, tune_standing_box.py, tune_long_box.py)."""
    lines = [*header, f"| {first} | " + " | ".join(names) + f" | {what} held | trials |",
             "|---|" + "---:|" * (len(names) + 2)]  # fmt: skip
    for name, row in table.items():
        held = sum(n >= 3 for n in row)
        lines.append(f"| {name} | " + " | ".join(map(str, row)) + f" | {held} of {len(row)} | {sum(row)} of "
                     f"{5 * len(row)} |")  # fmt: skip
    out.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out, "\n".join(lines) + "\n")
    print(f"wrote {out}")


def run_balls(
    balls: tuple[float, ...],
    candidates: dict[str, PlacementRules | PlanSettings],
    *,
    title: str,
    script: str,
    column: str,
    out: Path,
) -> None:
    """Score ``candidates`` on generated balls of the given diameters [m] (:func:`score`)
    and write the table to ``out``: one row per candidate, successful trials of 5 per ball
    and in all. ``--workers`` is read from the command line. Shared with
    benchmarks/tune_thumb_sync.py."""
    ap = argparse.ArgumentParser(description=title)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="vmgrasp-balls-") as tmp:
        objects = [load(ball(Path(tmp), d)) for d in balls]
        table = score(objects, candidates, args.workers)
    wall = time.perf_counter() - start
    head = " | ".join(f"{d * 100:g} cm" for d in balls)
    lines = [
        f"# {title}",
        "",
        f"vmgrasp {vmgrasp.__version__}, MuJoCo {mujoco.__version__}; `python benchmarks/{script} "
        f"--workers {args.workers}`, {wall:.0f} s. Balls generated by the script (icospheres on the table, a "
        "user's mesh: density 700 kg/m^3, friction 1.0), each placed and planned once and executed at its "
        "nominal placement and 4 jittered ones (seed 0); successful trials of 5 per ball.",
        "",
        f"| {column} | {head} | all |",
        "|---|" + "---:|" * (len(balls) + 1),
    ]
    for name, row in table.items():
        lines.append(f"| {name} | " + " | ".join(map(str, row)) + f" | {sum(row)} of {5 * len(balls)} |")
    out.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out, "\n".join(lines) + "\n")
    print(f"wrote {out}", file=sys.stderr)


def main() -> None:
    run_balls(
        BALLS,
        {name: dataclasses.replace(PlacementRules(), large_sphere=t, **STOP45_PINNED)
         for name, t in CANDIDATES.items()},
        title="From which diameter a sphere is approached tilted first: synthetic balls",
        script="tune_large_sphere.py",
        column="`large_sphere`",
        out=OUT,
    )


if __name__ == "__main__":
    main()
