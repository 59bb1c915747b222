"""Choices of the pipeline's perception, compared on objects kept apart from the reported ones.

The tuning objects are the everyday objects' tuning subset (vmgrasp.sweeps.object_run.tuning_subset)
less the paper set the pipeline reports on (vmgrasp.sweeps.pipeline_run.PAPER_SET); the trial
seeds (100 to 104) are not the batch's. Each candidate is a change of PipelineSettings.

    python benchmarks/tune_pipeline.py [--workers 2] [--only NAME ...]

writes benchmarks/results/tuning/pipeline/scores.md (trials succeeded per candidate, and per object).
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from vmgrasp.sweeps.object_run import tuning_subset
from vmgrasp.sweeps.pipeline import PipelineSettings, run_trial
from vmgrasp.sweeps.pipeline_run import PAPER_SET

SEEDS = (100, 101, 102, 103, 104)
OUT = Path(__file__).parent / "results" / "tuning" / "pipeline"


def _fit(**changes):
    base = PipelineSettings(com_cell=0.0, seen_com_margin=0.01)  # (the hull's centre of mass 1 cm behind an edge,
    # as these were compared)
    return dataclasses.replace(base, fit=dataclasses.replace(base.fit, **changes))


def _field_fit(cell: float) -> PipelineSettings:
    base = PipelineSettings()
    return dataclasses.replace(base, fit=dataclasses.replace(base.fit, fit_surface="height_field", field_cell=cell))


CANDIDATES = {
    # a cylinder's section: the circle through the seen wall, or the hull's section where the circle is wider
    # (run before the sphere rule existed: 12 / 54 against 16 / 54; hull_caps_circle adopted)
    "circle always": _fit(hull_caps_circle=False, sphere_rms=0.0, along_rays=()),
    "hull caps the circle": _fit(hull_caps_circle=True, sphere_rms=0.0, along_rays=()),
    # then: a graspable sphere fitting the seen points within sphere_rms goes first
    "hull caps, sphere within 2 mm first": _fit(hull_caps_circle=True, sphere_rms=0.002, along_rays=()),
    "hull caps, sphere within 3 mm first": _fit(hull_caps_circle=True, sphere_rms=0.003, along_rays=()),
    # then: circles and spheres refitted along the camera's rays (the depth noise's direction)
    # (90 trials: 21, 24 and 21 against 23; 3 mm adopted; cylinders only 22, spheres only 25: within three
    # trials of each other, both kinds kept for the fit errors they remove, docs/pipeline.md)
    "along the rays, within 4 mm": _fit(ray_shell=0.004),
    "along the rays, within 3 mm": _fit(ray_shell=0.003),
    "along the rays, within 6 mm": _fit(ray_shell=0.006),
    "along the rays, cylinders only": _fit(along_rays=("cylinder",)),
    "along the rays, spheres only": _fit(along_rays=("sphere",)),
    # then (along the rays within 3 mm): the perceived object's centre of mass, for a lying handle at a table's
    # edge, from a height field of the cloud instead of the completed cloud's hull's centroid
    "height-field centre of mass, 5 mm columns": PipelineSettings(com_cell=0.005, seen_com_margin=0.01),
    "height-field centre of mass, 10 mm columns": PipelineSettings(com_cell=0.01, seen_com_margin=0.01),
    # and the perceived centre of mass kept further behind the edge (one view misplaces a real one by 1-2 cm)
    "hull centre of mass, 2 cm behind the edge": PipelineSettings(com_cell=0.0, seen_com_margin=0.02),
    "hull centre of mass, 3 cm behind the edge": PipelineSettings(com_cell=0.0, seen_com_margin=0.03),
    "height-field centre of mass, 2 cm behind the edge": PipelineSettings(com_cell=0.005, seen_com_margin=0.02),
    "height-field centre of mass, 3 cm behind the edge (adopted)": PipelineSettings(com_cell=0.005,
                                                                                     seen_com_margin=0.03),
    "height-field centre of mass, 4 cm behind the edge": PipelineSettings(com_cell=0.005, seen_com_margin=0.04),
    # then (stop 22): the templates first fitted to the cloud's height field instead of the completed cloud's
    # convex hull (vmgrasp.perception.height_field: a lying handle stays apart from its head or bowl); 37, 37 and
    # 32 of 90 against 36: a trial, not adopted
    "height-field fit, 3 mm columns": _field_fit(0.003),
    "height-field fit, 4 mm columns": _field_fit(0.004),
    "height-field fit, 6 mm columns": _field_fit(0.006),
}


def objects() -> list[str]:
    paper = set(PAPER_SET)
    return [n for n in tuning_subset() if n not in paper]


def _one(args: tuple[str, str, int]) -> tuple[str, str, int, bool, str, str]:
    cand, name, seed = args
    t = run_trial(name, seed=seed, settings=CANDIDATES[cand])
    kind = t.template.kind if t.template is not None else "-"
    return cand, name, seed, t.success, t.stage, kind


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--only", nargs="*", help="candidate names to run (default: all)")
    args = ap.parse_args()
    cands = args.only or list(CANDIDATES)
    jobs = [(c, n, s) for c in cands for n in objects() for s in SEEDS]
    start = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(_one, jobs))
    wall = time.perf_counter() - start
    OUT.mkdir(parents=True, exist_ok=True)
    lines = [
        "# Pipeline perception choices, on the tuning objects",
        "",
        f"Objects: {', '.join(objects())} (the everyday objects' tuning subset less the paper set); "
        f"seeds {', '.join(map(str, SEEDS))}; {len(rows)} trials in {wall:.0f} s "
        f"(`python benchmarks/tune_pipeline.py --workers {args.workers}`).",
        "",
        "| candidate | trials succeeded |",
        "|---|---:|",
    ]
    for c in cands:
        ok = sum(r[3] for r in rows if r[0] == c)
        lines.append(f"| {c} | {ok} of {sum(r[0] == c for r in rows)} |")
    lines += ["", "| object | " + " | ".join(cands) + " |", "|---|" + "---:|" * len(cands)]
    for n in objects():
        cells = []
        for c in cands:
            mine = [r for r in rows if r[0] == c and r[1] == n]
            stages = ",".join(sorted({r[4] for r in mine if not r[3]}))
            cells.append(f"{sum(r[3] for r in mine)}/{len(mine)} {mine[0][5]}" + (f" ({stages})" if stages else ""))
        lines.append(f"| {n} | " + " | ".join(cells) + " |")
    (OUT / "scores.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
