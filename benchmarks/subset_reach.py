"""Which tuning-subset objects a change of the placement rule's template order, or of the
fit, reaches.

Run: python benchmarks/subset_reach.py FIELD=VALUE [FIELD=VALUE ...]
     [--search benchmarks/tuning/objects/placement.toml]

For every candidate of the objects' search and every object of the tuning subset (as
shipped, at its nominal pose: the trials' jitter moves the object after the placement is
made), it compares the templates the placement rule tries, in order
(vmgrasp.sweeps.placement.placement_candidates), under the candidate's rules and under the
same rules with the given ``PlacementRules`` fields set to the given values (JSON: ``false``,
``0.0``); a FIELD ``fit.NAME`` sets the fit's constant ``vmgrasp.objects.fit.NAME`` instead
(the subset refitted with it). Where no list differs, every candidate's placements, plans and trials on the
subset are those the search recorded before the fields existed, and only a change of the
templates' order is covered: a field that acts on the approaches needs the search rerun.

Stop 34: ``python benchmarks/subset_reach.py standing_box_wrap=false long_box_ratio=0.0``
(20 objects x 46 candidates, 15 s): none differs.
Stop 35: ``python benchmarks/subset_reach.py fit.THIN_HANDLE=0 fit.THIN_ROD=false``: none differs.
Stop 38: ``python benchmarks/subset_reach.py thick_box_sphere=0.0`` (19 s): 119 of 1240 pairs differ,
all on the padlock and the large clamp.

``--pipeline``: the pipeline search's objects instead (benchmarks/tune_pipeline.py: its
tuning objects and its SHAPES, at its seeds), each seen by the camera and fitted from the
cloud under today's settings (its adopted candidate), the fits' candidates compared with
the fit's constants changed (only ``fit.NAME`` fields). Where none differs, that search's
cached trials of today's settings stand after the fit change.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import functools
import json
import tomllib
from pathlib import Path
from unittest import mock

from tune_objects import _rules  # benchmarks/ is on the path when this file is run as a script

from vmgrasp.objects import fit, fit_template, load
from vmgrasp.poses import Pose
from vmgrasp.sweeps.object_run import tuning_subset
from vmgrasp.sweeps.placement import placement_candidates

SEARCH = Path(__file__).resolve().parent / "tuning" / "objects" / "placement.toml"


@functools.lru_cache(maxsize=2)
def _subset_fits(constants: tuple[tuple[str, object], ...] = ()) -> dict:
    """The tuning subset's fits, by name, with the fit's ``constants`` set (fitted once per
    process)."""
    with _constants(constants):
        return {name: fit_template(load(name).mesh()) for name in tuning_subset()}


def reach(search: Path, changes: dict) -> list[tuple[str, str]]:
    """The (candidate, object) pairs whose template lists differ with ``changes`` applied
    (``fit.NAME`` keys: the fit's constants)."""
    spec = tomllib.loads(search.read_text())
    constants = tuple(sorted((k.removeprefix("fit."), v) for k, v in changes.items() if k.startswith("fit.")))
    changes = {k: v for k, v in changes.items() if not k.startswith("fit.")}
    fits, refits = _subset_fits(), _subset_fits(constants)
    out = []
    for cname, cand in spec["candidate"].items():
        rules = _rules(cand.get("rules", {}))
        other = dataclasses.replace(rules, **changes)
        for name, fitted in fits.items():
            a = [(c.kind, c.sizes) for c in placement_candidates(fitted, Pose(), rules)]
            b = [(c.kind, c.sizes) for c in placement_candidates(refits[name], Pose(), other)]
            if a != b:
                out.append((cname, name))
    return out


@contextlib.contextmanager
def _constants(constants: tuple[tuple[str, object], ...]):
    """The fit's ``constants`` set, for the duration."""
    with contextlib.ExitStack() as stack:
        for name, value in constants:
            if not hasattr(fit, name):
                raise SystemExit(f"error: vmgrasp.objects.fit has no constant {name!r}")
            stack.enter_context(mock.patch.object(fit, name, value))
        yield


def pipeline_reach(changes: dict) -> tuple[int, list[tuple[str, int]]]:
    """How many (object, seed) views of the pipeline search were compared, and those whose
    cloud fit's candidates differ with the fit's ``changes`` (``fit.NAME`` keys) applied."""
    import tempfile

    from tune_pipeline import SEEDS, objects, shape_objects

    from vmgrasp.perception.cloud_fit import fit_cloud
    from vmgrasp.perception.segmentation import segment
    from vmgrasp.sweeps.pipeline import PipelineSettings, capture, trial_pose

    constants = tuple(sorted((k.removeprefix("fit."), v) for k, v in changes.items()))
    s = PipelineSettings()
    out, n = [], 0
    with tempfile.TemporaryDirectory(prefix="vmgrasp-reach-") as tmp:
        for obj in [load(name) for name in objects()] + shape_objects(Path(tmp)):
            for seed in SEEDS:
                pose, _ = trial_pose(seed, None, s.shift)
                cam, _, cloud = capture(obj.real_object(pose, friction=s.friction), s, seed)
                seg = segment(cloud, dataclasses.replace(s.segmentation, seed=seed))
                lists = []
                for consts in ((), constants):
                    with _constants(consts):
                        seen = fit_cloud(seg, settings=s.fit, viewpoint=cam.position).fit
                    lists.append([(c.kind, c.sizes) for c in seen.candidates])
                n += 1
                if lists[0] != lists[1]:
                    out.append((obj.name, seed))
    return n, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("changes", nargs="+", help="FIELD=VALUE (VALUE as JSON)")
    ap.add_argument("--search", type=Path, default=SEARCH)
    ap.add_argument("--pipeline", action="store_true", help="the pipeline search's views instead (fit.NAME only)")
    args = ap.parse_args()
    changes = {}
    for item in args.changes:
        field, _, value = item.partition("=")
        changes[field] = json.loads(value)
    if args.pipeline:
        if any(not k.startswith("fit.") for k in changes):
            raise SystemExit("error: --pipeline compares the fit's constants only (fit.NAME=VALUE)")
        n, views = pipeline_reach(changes)
        for name, seed in views:
            print(f"differs: {name} seed {seed}")
        print(f"{n} views compared, {len(views)} differ")
        return
    found = reach(args.search, changes)
    n = len(tuning_subset()) * len(tomllib.loads(args.search.read_text())["candidate"])
    for cname, name in found:
        print(f"differs: {cname} on {name}")
    print(f"{n} candidate x object pairs compared, {len(found)} differ")


if __name__ == "__main__":
    main()
