"""How the rules do on objects none of them was chosen on: everyday-like shapes drawn at
random sizes from a seed that no search uses, run as a user's folder of objects.

Every tuned number of the placement rule and the planner was chosen on generated shapes
(benchmarks/tune_*.py) or on the objects' tuning subset, and the shipped set's other 57
objects are reported apart from those. This benchmark asks the question a user with their
own objects asks: on shapes like the everyday ones, at sizes and turns nobody looked at,
how many are held? FAMILIES are ten kinds of everyday object (cans, bottles, flattened
bottles, fruit, handles, hammers, flat boxes, standing cartons, mugs, soap bars), each
drawn ``--per-family`` times at sizes uniform over its ranges (within what the hand's
templates take: a user brings what a hand can hold) and turned about the vertical by a
random angle, from ``--seed`` (2027: no search and no reported run uses it). Each is
written as a mesh file into a folder with a ``manifest.csv`` giving its category (the
category's density, vmgrasp.objects.catalog.DENSITY; the mugs and the bottles solid, as the
shipped ones are simulated), then ``vmgrasp.run_objects(out, objects_dir=folder)`` runs
it exactly as ``vmgrasp objects run --objects FOLDER --out OUT`` does: fitted, placed,
planned once, executed at the nominal placement and at 4 jittered ones (seed 0), held
when 3 or more of the 5 succeed. The shapes are drawn the same way on every run (the
folder is rebuilt from the seed each time; an interrupted run resumes from OUT/results.csv).

    python benchmarks/unseen_shapes.py [--workers 2] [--seed 2027] [--per-family 10] [--protocol lift|shake6]

writes benchmarks/results/unseen_shapes/ (unseen_shapes_shake6/ for shake6; or ``--out``): results.csv, report.md, the
contact sheet, and shapes.md (what was drawn, and what was held per family).
"""

from __future__ import annotations

import argparse
import collections
import csv
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import mujoco
import numpy as np
import trimesh

import vmgrasp

OUT = Path(__file__).parent / "results" / "unseen_shapes"


def _upright(d: float, h: float):
    return trimesh.creation.cylinder(radius=d / 2, height=h, sections=48)


def can(r: np.random.Generator) -> tuple[dict, list]:
    """An upright can: diameter 5-8 cm, height 7-15 cm."""
    d, h = r.uniform(0.05, 0.08), r.uniform(0.07, 0.15)
    return {"diameter": d, "height": h}, [_upright(d, h)]


def bottle(r: np.random.Generator) -> tuple[dict, list]:
    """A bottle: a round body 5-7.5 cm across, 15-24 cm tall, its shoulder tapering over
    the top 25-35 % to a 2.2-3 cm neck."""
    d, h, shoulder, neck = r.uniform(0.05, 0.075), r.uniform(0.15, 0.24), r.uniform(0.25, 0.35), r.uniform(0.022, 0.03)
    body = (1 - shoulder) * h
    profile = [(0.0, 0.0), (d / 2, 0.0), (d / 2, body), (neck / 2, h - 0.03), (neck / 2, h), (0.0, h)]
    return {"diameter": d, "height": h, "neck": neck}, [trimesh.creation.revolve(np.array(profile), sections=48)]


def flat_bottle(r: np.random.Generator) -> tuple[dict, list]:
    """A flattened bottle (an elliptic prism standing): 6-9 cm wide, 3.5-5.5 cm deep, 12-20 cm tall."""
    w, dp, h = r.uniform(0.06, 0.09), r.uniform(0.035, 0.055), r.uniform(0.12, 0.20)
    mesh = trimesh.creation.cylinder(radius=1.0, height=h, sections=64)
    mesh.apply_scale((w / 2, dp / 2, 1.0))
    return {"width": w, "depth": dp, "height": h}, [mesh]


def fruit(r: np.random.Generator) -> tuple[dict, list]:
    """A round fruit or ball: 4.5-10 cm across, each axis 0.88-1.12 times that."""
    d = r.uniform(0.045, 0.10)
    axes = d * r.uniform(0.88, 1.12, size=3)
    mesh = trimesh.creation.icosphere(subdivisions=3)
    mesh.apply_scale(axes / 2)
    return {"diameter": d, "axes": axes.tolist()}, [mesh]


def handle(r: np.random.Generator) -> tuple[dict, list]:
    """A lying rod or handle (a marker, a rolling pin, a tool's grip): 1.6-3.5 cm across, 12-22 cm long."""
    d, length = r.uniform(0.016, 0.035), r.uniform(0.12, 0.22)
    mesh = _upright(d, length)
    mesh.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0.0, 1.0, 0.0]))
    return {"diameter": d, "length": length}, [mesh]


def hammer(r: np.random.Generator) -> tuple[dict, list]:
    """A hammer-like tool lying flat, two convex pieces: a round handle 2.2-3.2 cm across and
    18-28 cm long, a head block 7-11 cm across its end, as thick as the handle."""
    d, length, head = r.uniform(0.022, 0.032), r.uniform(0.18, 0.28), r.uniform(0.07, 0.11)
    grip = _upright(d, length)
    grip.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0.0, 1.0, 0.0]))
    block = trimesh.creation.box(extents=(d * 1.2, head, d))
    block.apply_translation([length / 2 + 0.6 * d - 0.002, 0.0, 0.0])
    return {"diameter": d, "length": length, "head": head}, [grip, block]


def flat_box(r: np.random.Generator) -> tuple[dict, list]:
    """A flat box lying flat (a phone, a soap box, a book of matches): 1-2.5 cm thick, 5-8 cm wide, 8-15 cm long."""
    t, w, length = r.uniform(0.01, 0.025), r.uniform(0.05, 0.08), r.uniform(0.08, 0.15)
    return {"thickness": t, "width": w, "length": length}, [trimesh.creation.box(extents=(length, w, t))]


def carton(r: np.random.Generator) -> tuple[dict, list]:
    """A carton standing on its end: 3.5-5.5 cm thick, 7-10 cm wide, 12-20 cm tall."""
    t, w, h = r.uniform(0.035, 0.055), r.uniform(0.07, 0.10), r.uniform(0.12, 0.20)
    return {"thickness": t, "width": w, "height": h}, [trimesh.creation.box(extents=(w, t, h))]


def mug(r: np.random.Generator) -> tuple[dict, list]:
    """A mug, two convex pieces: a body 7-8.5 cm across and 8-10 cm tall, a handle 1.2 cm
    thick reaching 2.5-3 cm out over the middle 60 % of its height."""
    d, h, reach = r.uniform(0.07, 0.085), r.uniform(0.08, 0.10), r.uniform(0.025, 0.03)
    grip = trimesh.creation.box(extents=(reach + 0.01, 0.012, 0.6 * h))
    grip.apply_translation([d / 2 + reach / 2 - 0.005, 0.0, 0.0])
    return {"diameter": d, "height": h, "handle": reach}, [_upright(d, h), grip]


def soap(r: np.random.Generator) -> tuple[dict, list]:
    """A soap bar or a computer mouse lying flat (a flattened ellipsoid): 8-11 cm long, 5-7 cm wide, 2.5-4 cm thick."""
    axes = np.array([r.uniform(0.08, 0.11), r.uniform(0.05, 0.07), r.uniform(0.025, 0.04)])
    mesh = trimesh.creation.icosphere(subdivisions=3)
    mesh.apply_scale(axes / 2)
    return {"length": axes[0], "width": axes[1], "thickness": axes[2]}, [mesh]


FAMILIES: dict[str, tuple[Callable[[np.random.Generator], tuple[dict, list]], str]] = {
    "can": (can, "can"),
    "bottle": (bottle, "bottle"),
    "flat_bottle": (flat_bottle, "bottle"),
    "fruit": (fruit, "fruit"),
    "handle": (handle, "tool"),
    "hammer": (hammer, "tool"),
    "flat_box": (flat_box, "box"),
    "carton": (carton, "box"),
    "mug": (mug, "mug"),
    "soap": (soap, "toy"),
}
"""Family -> (its generator, its category: the density, vmgrasp.objects.catalog.DENSITY)."""


def draw(folder: Path, seed: int, per_family: int) -> list[dict]:
    """Draw ``per_family`` shapes of each family from ``seed`` into ``folder`` (one mesh file,
    or a sub-folder of pieces, per shape, and a manifest.csv of their categories); returns
    what was drawn, one dict per shape."""
    rng = np.random.default_rng(seed)
    drawn = []
    for family, (make, category) in FAMILIES.items():
        for k in range(per_family):
            sizes, parts = make(rng)
            yaw = float(rng.uniform(0.0, 360.0))
            turn = trimesh.transformations.rotation_matrix(np.radians(yaw), [0.0, 0.0, 1.0])
            low = min(float(p.bounds[0, 2]) for p in parts)
            name = f"{family}_{k}"
            if len(parts) == 1:
                paths = [folder / f"{name}.obj"]
            else:
                (folder / name).mkdir()
                paths = [folder / name / f"collision_{i:03d}.obj" for i in range(len(parts))]
            for part, path in zip(parts, paths, strict=True):
                part.apply_translation([0.0, 0.0, -low])  # resting on the table at z = 0
                part.apply_transform(turn)
                part.export(path)
            drawn.append({"name": name, "family": family, "category": category, "yaw": yaw, "sizes": sizes})
    with (folder / "manifest.csv").open("w", newline="") as fh:
        writer = csv.writer(fh, lineterminator="\n")
        writer.writerow(["name", "category", "mass_kg"])
        writer.writerows([d["name"], d["category"], ""] for d in drawn)
    return drawn


def _sizes(sizes: dict) -> str:
    return ", ".join(f"{k} {v * 100:.1f} cm" if isinstance(v, float) else
                     f"{k} " + " x ".join(f"{a * 100:.1f}" for a in v) + " cm" for k, v in sizes.items())  # fmt: skip


def write_shapes(out: Path, drawn: list[dict], rows: list[dict], args: argparse.Namespace, wall: float) -> Path:
    """shapes.md: per family, shapes held and trials succeeded; per shape, its drawn sizes and outcome."""
    by_object = collections.defaultdict(list)
    for row in rows:
        by_object[row["object"]].append(row)
    lines = [
        "# Unseen shapes: everyday-like objects at sizes no search used",
        "",
        f"vmgrasp {vmgrasp.__version__}, MuJoCo {mujoco.__version__}; `python benchmarks/unseen_shapes.py "
        f"--workers {args.workers} --seed {args.seed} --per-family {args.per_family} --protocol {args.protocol}`, "
        f"{wall:.0f} s (this invocation). Shapes drawn by the script (its FAMILIES), written as a user's folder "
        "of objects with their categories and run as `vmgrasp objects run --objects FOLDER` runs it "
        "(report.md beside this file); held when 3 or more of 5 trials succeed.",
        "",
        "| family | category | shapes held | trials succeeded |",
        "|---|---|---:|---:|",
    ]
    total_held = total_trials = total_ok = 0
    for family, (_, category) in FAMILIES.items():
        names = [d["name"] for d in drawn if d["family"] == family]
        ok = [sum(int(r["success"]) for r in by_object[n]) for n in names]
        trials = sum(len(by_object[n]) for n in names)
        held = sum(2 * k > len(by_object[n]) for k, n in zip(ok, names, strict=True))
        total_held, total_trials, total_ok = total_held + held, total_trials + trials, total_ok + sum(ok)
        lines.append(f"| {family} | {category} | {held} of {len(names)} | {sum(ok)} of {trials} |")
    lines += [f"| **all** | | **{total_held} of {len(drawn)}** | **{total_ok} of {total_trials}** |", "",
              "| shape | drawn | turned [deg] | template | succeeded | a failure's reason |",
              "|---|---|---:|---|---:|---|"]  # fmt: skip
    for d in drawn:
        rs = by_object[d["name"]]
        fails = [r["reason"] for r in rs if not int(r["success"])]
        ok = sum(int(r["success"]) for r in rs)
        template = rs[0]["template"] if rs else ""
        lines.append(f"| {d['name']} | {_sizes(d['sizes'])} | {d['yaw']:.0f} | {template} | {ok}/{len(rs)} | "
                     f"{fails[0] if fails else ''} |")  # fmt: skip
    path = out / "shapes.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seed", type=int, default=2027)
    ap.add_argument("--per-family", type=int, default=10)
    ap.add_argument("--protocol", default="lift")
    ap.add_argument("--out", type=Path, default=None, help="default: OUT, or OUT_shake6 for shake6")
    args = ap.parse_args()
    if args.out is None:
        args.out = OUT if args.protocol == "lift" else OUT.with_name(f"{OUT.name}_{args.protocol}")
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="vmgrasp-unseen-") as tmp:
        drawn = draw(Path(tmp), args.seed, args.per_family)
        result = vmgrasp.run_objects(args.out, objects_dir=tmp, protocol=args.protocol, workers=args.workers,
                                     on_progress=lambda k, n, name: print(f"{k}/{n} {name}", file=sys.stderr,
                                                                          flush=True))  # fmt: skip
    rows = [dict(r) for r in result.rows]
    path = write_shapes(args.out, drawn, rows, args, time.perf_counter() - start)
    print(path.read_text().split("\n\n")[2], file=sys.stderr)


if __name__ == "__main__":
    main()
