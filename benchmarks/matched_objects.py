"""Lift and shake6 outcomes of the nine matched objects (template = object).

Run: python benchmarks/matched_objects.py [lift|shake6] [NAME=VALUE ...] [--planner vmc|interp|contact]
Plans each template with the defaults (or the given parameter overrides), executes it
on the object that matches it exactly, and prints one line per case. The contact planner
tries its three generated grasps and holds a case when two succeed (the comparison's rule).
"""

from __future__ import annotations

import sys
import time

import vmgrasp
from vmgrasp.errors import PlanningError
from vmgrasp.execution import evaluate
from vmgrasp.outcome import Outcome
from vmgrasp.overrides import param_overrides
from vmgrasp.sweeps.variants import unplanned, variants_for, vote

TEMPLATES = (
    [vmgrasp.Cylinder(diameter=d) for d in (0.03, 0.05, 0.07)]
    + [vmgrasp.Sphere(diameter=d) for d in (0.05, 0.07, 0.09)]
    + [vmgrasp.FlatBox(thickness=t) for t in (0.01, 0.02, 0.03)]
)


def main(protocol: str, overrides: dict[str, float], planner: str = "vmc") -> None:
    start = time.perf_counter()
    passed = 0
    for template in TEMPLATES:
        outcomes: list[Outcome] = []
        for variant in variants_for(planner):
            try:
                plan = vmgrasp.plan(template, overrides=overrides, planner=planner, variant=variant)
            except PlanningError as exc:
                outcomes.append(unplanned(protocol, str(exc)))
                continue
            outcomes.append(evaluate(plan, protocol=protocol))
        outcome = vote(outcomes)
        passed += outcome.success
        if len(outcomes) > 1:
            print(f"  generated grasps: {' '.join(o.status for o in outcomes)}")
        sizes = ", ".join(f"{k} {v * 100:g} cm" for k, v in template.sizes.items())
        extra = f" pushes {outcome.shakes_passed}/6" if outcome.shakes_passed is not None else ""
        forces = " ".join(f"{f} {n:.1f}" for f, n in outcome.normal_force.items())
        print(f"{template.kind:<9} {sizes:<45} {outcome.status:<8}{extra} normal force [N]: {forces} {outcome.reason}")
    print(f"{passed}/{len(TEMPLATES)} succeeded under {protocol} with planner {planner} "
          f"in {time.perf_counter() - start:.0f} s")  # fmt: skip


if __name__ == "__main__":
    args = sys.argv[1:]
    planner = "vmc"
    if "--planner" in args:
        k = args.index("--planner")
        planner = args[k + 1]
        del args[k : k + 2]
    main(args[0] if args else "lift", param_overrides(args[1:]), planner)
