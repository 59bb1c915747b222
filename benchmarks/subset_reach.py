"""Which tuning-subset objects a change of the placement rule's template order reaches.

Run: python benchmarks/subset_reach.py FIELD=VALUE [FIELD=VALUE ...]
     [--search benchmarks/tuning/objects/placement.toml]

For every candidate of the objects' search and every object of the tuning subset (as
shipped, at its nominal pose: the trials' jitter moves the object after the placement is
made), it compares the templates the placement rule tries, in order
(vmgrasp.sweeps.placement.placement_candidates), under the candidate's rules and under the
same rules with the given ``PlacementRules`` fields set to the given values (JSON: ``false``,
``0.0``). Where no list differs, every candidate's placements, plans and trials on the
subset are those the search recorded before the fields existed, and only a change of the
templates' order is covered: a field that acts on the approaches needs the search rerun.

Stop 34: ``python benchmarks/subset_reach.py standing_box_wrap=false long_box_ratio=0.0``
(20 objects x 46 candidates, 15 s): none differs.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import json
import tomllib
from pathlib import Path

from tune_objects import _rules  # benchmarks/ is on the path when this file is run as a script

from vmgrasp.objects import fit_template, load
from vmgrasp.poses import Pose
from vmgrasp.sweeps.object_run import tuning_subset
from vmgrasp.sweeps.placement import placement_candidates

SEARCH = Path(__file__).resolve().parent / "tuning" / "objects" / "placement.toml"


@functools.lru_cache(maxsize=1)
def _subset_fits() -> dict:
    """The tuning subset's fits, by name (fitted once per process)."""
    return {name: fit_template(load(name).mesh()) for name in tuning_subset()}


def reach(search: Path, changes: dict) -> list[tuple[str, str]]:
    """The (candidate, object) pairs whose template lists differ with ``changes`` applied."""
    spec = tomllib.loads(search.read_text())
    fits = _subset_fits()
    out = []
    for cname, cand in spec["candidate"].items():
        rules = _rules(cand.get("rules", {}))
        other = dataclasses.replace(rules, **changes)
        for name, fit in fits.items():
            a = [(c.kind, c.sizes) for c in placement_candidates(fit, Pose(), rules)]
            b = [(c.kind, c.sizes) for c in placement_candidates(fit, Pose(), other)]
            if a != b:
                out.append((cname, name))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("changes", nargs="+", help="FIELD=VALUE (VALUE as JSON)")
    ap.add_argument("--search", type=Path, default=SEARCH)
    args = ap.parse_args()
    changes = {}
    for item in args.changes:
        field, _, value = item.partition("=")
        changes[field] = json.loads(value)
    found = reach(args.search, changes)
    n = len(tuning_subset()) * len(tomllib.loads(args.search.read_text())["candidate"])
    for cname, name in found:
        print(f"differs: {cname} on {name}")
    print(f"{n} candidate x object pairs compared, {len(found)} differ")


if __name__ == "__main__":
    main()
