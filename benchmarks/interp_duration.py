"""Does the straight-closing ablation owe its robustness to its slowness?

The ablation (planner "interp") reaches the VMC plan's final posture over the VMC plan's
whole duration (3-6 s today; 14-24 s before the pace search), so its fingers approach the
object slowly. Here the same straight path is also run over a short time (SHORT seconds,
then the final posture is held until the VMC plan's end), and the three are judged on the
nine matched templates at fixed pose offsets along every pose axis of the sweeps
(OFFSETS_CM / OFFSETS_DEG), under lift.

    python benchmarks/interp_duration.py [--workers 2]

writes benchmarks/results/interp_duration.md.
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from pathlib import Path

import numpy as np

import vmgrasp
from vmgrasp import grasps
from vmgrasp.execution import Case, evaluate_many, object_from_template, perturbation
from vmgrasp.sweeps.runner import moved_plan

SHORT = 2.0
"""[s] the short straight closure."""
OFFSETS_CM = (-2.0, -1.0, 1.0, 2.0)
OFFSETS_DEG = (-20.0, -10.0, 10.0, 20.0)
OUT = Path(__file__).parent / "results" / "interp_duration.md"


def short_interp(vmc: vmgrasp.Plan, duration: float) -> vmgrasp.Plan:
    """The straight path from the VMC plan's first to its last posture over ``duration``,
    then held to the plan's end."""
    s = np.clip(vmc.times / duration, 0.0, 1.0)
    q = vmc.q[0] + s[:, None] * (vmc.q[-1] - vmc.q[0])
    return dataclasses.replace(vmc, q=q, planner="interp")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    start = time.perf_counter()
    planners = ("vmc", "interp (same duration)", f"interp ({SHORT:g} s)")
    tally = {p: [0, 0] for p in planners}
    rows = []
    for entry in grasps.entries():
        for size in entry.sweep.template_sizes:
            template = entry.template_for(size)
            vmc = vmgrasp.plan(template)
            plans = {planners[0]: vmc, planners[1]: vmgrasp.plan(template, planner="interp"),
                     planners[2]: short_interp(vmc, SHORT)}  # fmt: skip
            for axis in entry.sweep.pose_axes:
                values = OFFSETS_DEG if axis.kind == "rotation" else OFFSETS_CM
                for v in values:
                    if axis.kind == "rotation":
                        delta = perturbation(rotations=[(axis.template_axis, v)])
                    else:
                        delta = perturbation(offset=[v / 100 if a == axis.template_axis else 0.0 for a in "xyz"])
                    cases = [Case(moved_plan(plans[p], delta), object_from_template(template)) for p in planners]
                    outcomes = evaluate_many(cases, nthread=args.workers)
                    for p, o in zip(planners, outcomes, strict=True):
                        tally[p][0] += o.success
                        tally[p][1] += 1
                    rows.append((entry.name, size, axis.name, v, [o.success for o in outcomes]))
    wall = time.perf_counter() - start
    lines = [
        "# The straight-closing ablation at two durations",
        "",
        f"The nine matched templates at fixed pose offsets ({', '.join(f'{v:+g}' for v in OFFSETS_CM)} cm, "
        f"{', '.join(f'{v:+g}' for v in OFFSETS_DEG)} deg) along each grasp type's sweep axes, lift protocol; "
        f"{len(rows)} cases per planner in {wall:.0f} s (`python benchmarks/interp_duration.py`).",
        "",
        "| planner | cases held |",
        "|---|---:|",
    ]
    lines += [f"| {p} | {ok} of {n} |" for p, (ok, n) in tally.items()]
    lines += ["", "| grasp | template | axis | offset | " + " | ".join(planners) + " |",
              "|---|---|---|---:|" + "---|" * len(planners)]  # fmt: skip
    for grasp, size, axis, v, ok in rows:
        lines.append(f"| {grasp} | {size * 100:g} cm | {axis} | {v:+g} | " + " | ".join("y" if x else "-" for x in ok)
                     + " |")  # fmt: skip
    OUT.write_text("\n".join(lines) + "\n")
    print("\n".join(lines[:10]))


if __name__ == "__main__":
    main()
