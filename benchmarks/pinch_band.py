"""How thick the camera's pinch band is, against the real object's, on objects kept apart from the reported ones.

For each of the pipeline's tuning objects and generated shapes (benchmarks/tune_pipeline.py) at
the search's seeds (100 to 104), the pipeline's perception and placement run as in a trial, up to
the placement (nothing is executed). Where the placement pinches a flat box at a table's edge,
the box's thickness over the band the pinch closes on (PlacementRules.pinch_band) is measured
three ways: from the completed cloud's hull ("hull", stop 30), from the camera's points and
their shadows ("cloud", PipelineSettings.seen_pinch_surface since stop 31), and from the real
object's collision hulls over the same band ("truth", known in simulation, never seen by the
pipeline). Both seen ways start from the same fit and the same placement rule; each chooses its
own end.

    python benchmarks/pinch_band.py

writes benchmarks/results/pinch_band.md.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib.util
import statistics
import sys
import tempfile
import time
from pathlib import Path

import mujoco

from vmgrasp.objects import load
from vmgrasp.perception.cloud_fit import fit_cloud
from vmgrasp.perception.scene import camera_scene
from vmgrasp.perception.segmentation import segment
from vmgrasp.sweeps.pipeline import PipelineSettings, place_seen, trial_pose
from vmgrasp.sweeps.placement import _sized_at_pinch, object_surface
from vmgrasp.templates import FlatBox

HERE = Path(__file__).parent
OUT = HERE / "results" / "pinch_band.md"


@functools.cache
def _search():
    spec = importlib.util.spec_from_file_location("tune_pipeline", HERE / "tune_pipeline.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["tune_pipeline"] = module
    spec.loader.exec_module(module)
    return module


def seen_pinch(obj, seed: int, surface: str) -> tuple[float, float] | None:
    """(seen thickness, true thickness) [m] of the pinch band of one trial's placement, or
    None when the placement is not a flat box at a table's edge."""
    # (the cloud fit's stop-41 cap on a seen sphere and the stop-42 choices off: with the cap the
    # thick-box rule takes some of these trials from above, and the record's trials are those
    # pinched when it was measured)
    s = dataclasses.replace(_search()._before_stop41(PipelineSettings()), seen_pinch_surface=surface)
    pose, _ = trial_pose(seed, None, s.shift)
    real = obj.real_object(pose, friction=s.friction)
    camera = dataclasses.replace(s.camera, target=(*s.segmentation.centre, 0.0))
    depth = camera.capture(camera_scene([real]), s.noise, seed=seed)
    seg = segment(camera.points(depth), dataclasses.replace(s.segmentation, seed=seed))
    fit = fit_cloud(seg, settings=s.fit, viewpoint=camera.position)
    placement = place_seen(seg, fit, s)
    if placement is None or not isinstance(placement.template, FlatBox) or placement.support is None:
        return None
    _, truth = _sized_at_pinch(placement.template, object_surface(real), s.rules.pinch_band)
    return placement.template.thickness, truth


def main() -> None:
    tp = _search()
    start = time.perf_counter()
    rows = []
    with tempfile.TemporaryDirectory(prefix="vmgrasp-shapes-") as tmp:
        objs = [load(n) for n in tp.objects()] + tp.shape_objects(Path(tmp))
        for obj in objs:
            for seed in tp.SEEDS:
                both = {surface: seen_pinch(obj, seed, surface) for surface in ("hull", "cloud")}
                if any(v is not None for v in both.values()):
                    rows.append((obj.name, seed, both["hull"], both["cloud"]))
                    print(obj.name, seed, both, flush=True)
    wall = time.perf_counter() - start

    def errors(i: int) -> list[float]:
        return [(r[i][0] - r[i][1]) * 1000 for r in rows if r[i] is not None]

    lines = [
        "# The camera's pinch band against the real object's",
        "",
        f"`python benchmarks/pinch_band.py` ({wall:.0f} s, MuJoCo {mujoco.__version__}): the pipeline's tuning "
        f"objects and generated shapes (benchmarks/tune_pipeline.py) at seeds {', '.join(map(str, tp.SEEDS))}, "
        "perception and placement only; every trial placed as a flat box at a table's edge by either way. "
        "Thickness of the band the pinch closes on, seen minus true (the real object's collision hulls over the "
        "same band) [mm].",
        "",
        "| sized from | trials | median | median abs | max abs |",
        "|---|---:|---:|---:|---:|",
    ]
    for i, label in ((2, "the completed cloud's hull (stop 30)"), (3, "the camera's points and shadows (stop 31)")):
        e = errors(i)
        lines.append(f"| {label} | {len(e)} | {statistics.median(e):+.1f} | "
                     f"{statistics.median(abs(x) for x in e):.1f} | {max(abs(x) for x in e):.1f} |")  # fmt: skip
    lines += ["", "| object | seed | hull: seen / true [mm] | cloud: seen / true [mm] |", "|---|---:|---|---|"]
    for name, seed, hull, cloud in rows:
        cells = [f"{v[0] * 1000:.1f} / {v[1] * 1000:.1f}" if v is not None else "not a pinch" for v in (hull, cloud)]
        lines.append(f"| {name} | {seed} | {cells[0]} | {cells[1]} |")
    OUT.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
