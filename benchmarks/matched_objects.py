"""Lift and shake6 outcomes of the nine matched objects (template = object).

Run: python benchmarks/matched_objects.py [lift|shake6] [NAME=VALUE ...] [--planner vmc|interp]
Plans each template with the defaults (or the given parameter overrides), executes it
on the object that matches it exactly, and prints one line per case.
"""

from __future__ import annotations

import sys
import time

import vmgrasp
from vmgrasp.execution import evaluate
from vmgrasp.overrides import param_overrides

TEMPLATES = (
    [vmgrasp.Cylinder(diameter=d) for d in (0.03, 0.05, 0.07)]
    + [vmgrasp.Sphere(diameter=d) for d in (0.05, 0.07, 0.09)]
    + [vmgrasp.FlatBox(thickness=t) for t in (0.01, 0.02, 0.03)]
)


def main(protocol: str, overrides: dict[str, float], planner: str = "vmc") -> None:
    start = time.perf_counter()
    passed = 0
    for template in TEMPLATES:
        plan = vmgrasp.plan(template, overrides=overrides, planner=planner)
        outcome = evaluate(plan, protocol=protocol)
        passed += outcome.success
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
