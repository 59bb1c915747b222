"""Rerun an everyday-object tuning search from its record: the object tuning as code.

Run: python benchmarks/tune_objects.py benchmarks/tuning/objects/placement.toml [--workers 2] [--out DIR]
     [--only NAME ...]

The search file (TOML) names the protocol, seed and jitter count and the candidates that
were compared, each a change to today's defaults:

* ``rules``: fields of vmgrasp.sweeps.placement.PlacementRules;
* ``pregrasp.<grasp type>``: pre-grasp fields; ``params.<grasp type>``: Params fields;
* ``note``: the score recorded when it was compared; ``chosen = true`` marks the
  candidate that is today's default (its changes are empty when the defaults are it).

Every candidate runs `vmgrasp objects run` on the tuning subset only
(vmgrasp.sweeps.object_run.tuning_subset(): every fourth shipped object), never on the
reported objects, into OUT/<candidate>-<key>/ (resumable: each is an ordinary object run;
the key hashes the resolved rules, the plan settings and the registry's defaults, so a
folder is only resumed by the same configuration).
OUT/scores.md gets the held objects and trials per candidate, which is also printed.
OUT defaults to benchmarks/results/tuning/objects/.
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import time
import tomllib
from pathlib import Path

from vmgrasp import grasps
from vmgrasp.atomic import write_text_atomic
from vmgrasp.sweeps.object_report import held_by_object
from vmgrasp.sweeps.object_run import Jitter, run_objects, tuning_subset
from vmgrasp.sweeps.placement import PlacementRules, PlanSettings

RESULTS = Path(__file__).resolve().parent / "results" / "tuning" / "objects"


def _rules(changes: dict) -> PlacementRules:
    fields = {f.name for f in dataclasses.fields(PlacementRules)}
    unknown = set(changes) - fields
    if unknown:
        raise SystemExit(f"error: unknown placement rule field(s) {sorted(unknown)}")
    return dataclasses.replace(PlacementRules(), **{k: tuple(v) if isinstance(v, list) else v
                                                     for k, v in changes.items()})  # fmt: skip


UNKEYED = (", long_box_span=0.0", ", jitter_shift=0.0, jitter_yaw=0.0", ", jitter_search=True, jitter_thumb=0.0",
           ", thick_box_sphere=0.0, thick_box_sphere_below=0.08", ", thick_box_sphere_least=0.0",
           ", section_width_share=0.0", ", section_far_share=0.0", ", oversize_sphere_ranked=True",
           ", oversize_sphere=0.0", ", thick_box_centre_height=0.0", ", oversize_centre_height=0.0",
           ", top_sphere_from=0.0, top_sphere_tilts=()")  # fmt: skip
"""Placement-rule fields at the value that keeps the behaviour from before they existed
(stop 35's span, stop 36's jitter clearance, stop 37's search switch and wider thumb, stop
38's thick flat box taken from above, off, stop 39's floor on its sphere and the wrap's
share of a section's width, off, stop 43's oversize sphere, off, and in the fit's
ranking, stop 44's centre heights of the thick-box rule's sphere and of the oversize
sphere, off, and stop 45's sphere on the top of an upright cylinder from 7.6 cm and its
tilts, off), left out of the key: the runs made before them still resume."""


def config_key(rules: PlacementRules, settings: PlanSettings, protocol: str, seed: int, jitters: int) -> str:
    """A short hash of everything a candidate's run depends on (but the code itself), less
    ``UNKEYED``."""
    registry = [(e.name, repr(e.pregrasp), repr(e.default_params())) for e in (grasps.get(n) for n in grasps.names())]
    text = repr((rules, dict(settings.pregrasp), dict(settings.overrides), protocol, seed, jitters, registry))
    for part in UNKEYED:
        text = text.replace(part, "")
    return hashlib.sha1(text.encode()).hexdigest()[:8]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("search", type=Path, help="a search's .toml (e.g. benchmarks/tuning/objects/placement.toml)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=RESULTS)
    parser.add_argument("--only", nargs="*", help="candidates to run (default: all)")
    args = parser.parse_args()
    if not args.search.is_file():
        parser.error(f"no search file {args.search} (give a .toml, e.g. benchmarks/tuning/objects/placement.toml)")
    spec = tomllib.loads(args.search.read_text())
    subset = tuning_subset()
    jitter = Jitter(count=int(spec.get("jitters", 4)))
    lines = [
        f"# Object tuning: {args.search.name}",
        "",
        f"Tuning subset ({len(subset)} objects, every fourth shipped one), protocol {spec['protocol']}, "
        f"seed {spec['seed']}, {jitter.count} jittered trials per object.",
        "",
        "| candidate | held | trials | recorded | wall of this invocation [s] (resumed: ~1) |",
        "|---|---:|---:|---|---:|",
    ]
    for name, cand in spec["candidate"].items():
        if args.only and name not in args.only:
            continue
        start = time.perf_counter()
        settings = PlanSettings(pregrasp=cand.get("pregrasp", {}), overrides=cand.get("params", {}))
        rules = _rules(cand.get("rules", {}))
        key = config_key(rules, settings, spec["protocol"], int(spec["seed"]), jitter.count)
        out = run_objects(args.out / f"{name}-{key}", only=subset, protocol=spec["protocol"], workers=args.workers,
                          seed=int(spec["seed"]), jitter=jitter, rules=rules, settings=settings)  # fmt: skip
        per = held_by_object(out.rows)
        held = sum(e["held"] for e in per.values())
        ok = sum(r["success"] == "1" for r in out.rows)
        mark = " (chosen)" if cand.get("chosen") else ""
        wall = time.perf_counter() - start
        lines.append(f"| {name}{mark} | {held}/{len(per)} | {ok}/{len(out.rows)} | {cand.get('note', '')} | "
                     f"{wall:.0f} |")  # fmt: skip
        print(lines[-1], flush=True)
    args.out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(args.out / "scores.md", "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
