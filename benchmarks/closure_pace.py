"""Where does a closure's time go? The closure time of each grasp type's matched middle
template, and what each element of the mechanism does to it.

For each grasp type (5 cm cylinder, 7 cm sphere, 2 cm box) the plan is made with the
current defaults, with the defaults the project had before the closures were made faster
(EARLIER), and with the current defaults with one element changed at a time (ABLATIONS).
Each row gives the plan's duration (the closure the hand runs), the simulated time of the
planning simulation (until the settle rule fires; it differs from the plan's duration where
Params.pace_floor paced the slow stretches and Params.final_hold appended a hold of the
final posture), the plan times at which 50 / 90 / 99 % of the joints' total travel is
done, and the plan's compute time.

    python benchmarks/closure_pace.py

writes benchmarks/results/closure_pace.md.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

import vmgrasp
from vmgrasp import grasps
from vmgrasp.errors import VmgraspError

EARLIER = {
    "medium_wrap": {"c_joint": 1e-4, "settle_speed": 0.02, "k0": 0.05},
    "power_sphere": {"c_joint": 1e-4, "settle_speed": 0.02, "c0": 0.15, "pace_floor": 0.0, "final_hold": 0.0},
    "lateral_pinch": {"c_joint": 1e-4, "settle_speed": 0.02, "k0": 0.1},
}
"""Per grasp type, the Params the project used before the pace search
(benchmarks/tuning/*_pace.toml) where they differ from today's."""
MATCHED = {"medium_wrap": 0.05, "power_sphere": 0.07, "lateral_pinch": 0.02}
"""[m] the shaping size of each grasp type's middle matched template."""
ABLATIONS = {
    "joint damping c_joint x 5": lambda p: {"c_joint": 5 * p.c_joint},
    "joint damping c_joint / 2": lambda p: {"c_joint": p.c_joint / 2},
    "contractive damping c0, c1 / 2": lambda p: {"c0": p.c0 / 2, "c1": p.c1 / 2},
    "no distance-dependent damping (c1 = 0)": lambda p: {"c1": 0.0},
    "pull k0 x 2": lambda p: {"k0": 2 * p.k0},
    "pull k0 / 2": lambda p: {"k0": p.k0 / 2},
    "squeeze / 2": lambda p: {"squeeze": p.squeeze / 2},
    "settle speed x 2": lambda p: {"settle_speed": 2 * p.settle_speed},
    "settle speed / 2": lambda p: {"settle_speed": p.settle_speed / 2},
    "not paced, no final hold (pace_floor 0, final_hold 0)": lambda p: {"pace_floor": 0.0, "final_hold": 0.0},
    "paced at 1 rad/s, no final hold": lambda p: {"pace_floor": 1.0, "final_hold": 0.0},
    "paced at 1 rad/s, final posture held 2 s": lambda p: {"pace_floor": 1.0, "final_hold": 2.0},
}
OUT = Path(__file__).parent / "results" / "closure_pace.md"


def pace(plan: vmgrasp.Plan) -> tuple[float, float, float, float]:
    """(closure time, times at 50 / 90 / 99 % of the total joint travel) [s]."""
    travel = np.abs(np.diff(plan.q, axis=0)).sum(axis=1)
    done = np.concatenate([[0.0], np.cumsum(travel)]) / max(travel.sum(), 1e-12)
    at = [float(plan.times[np.searchsorted(done, f)]) for f in (0.5, 0.9, 0.99)]
    return float(plan.times[-1]), *at


def row(label: str, template, grasp: str, params) -> str:
    start = time.perf_counter()
    try:
        plan = vmgrasp.plan(template, grasp=grasp, params=params)
    except VmgraspError as exc:
        return f"| {label} | no plan: {str(exc).splitlines()[0]} | | | | | |"
    wall = time.perf_counter() - start
    total, p50, p90, p99 = pace(plan)
    simulated = plan.diagnostics.steps * plan.params.timestep
    return f"| {label} | {total:.2f} | {simulated:.2f} | {p50:.2f} | {p90:.2f} | {p99:.2f} | {wall:.2f} |"


def main() -> None:
    start = time.perf_counter()
    lines = [
        "# Closure pace: where the time goes",
        "",
        "`python benchmarks/closure_pace.py`. Plan: the duration of the plan the hand runs; simulated: the",
        "planning simulation's seconds until the settle rule fires (every joint slower than settle_speed for",
        "settle_window), longer than the plan where Params.pace_floor ran its slow stretches at that speed",
        "(the plan then ends with its final posture held for Params.final_hold);",
        "50 / 90 / 99 %: plan time at which that share of the joints' total travel is done; compute: wall",
        "time of the whole plan on this machine (one run, not a median).",
        "",
    ]
    for entry in grasps.entries():
        template = entry.template_for(MATCHED[entry.name])
        current = entry.default_params()
        earlier = current.replace(**EARLIER[entry.name])
        vmgrasp.plan(template, grasp=entry.name)  # warm-up: the first plan loads the compiled callback
        sizes = ", ".join(f"{k} {v * 100:g} cm" for k, v in template.sizes.items())
        lines += [f"## {entry.name}: {template.kind}, {sizes}", "",
                  "| parameters | plan [s] | simulated [s] | 50 % | 90 % | 99 % | compute [s] |",
                  "|---|---|---|---|---|---|---|",
                  row("current defaults", template, entry.name, current),
                  row("earlier defaults (before the pace search)", template, entry.name, earlier)]  # fmt: skip
        lines += [row(label, template, entry.name, current.replace(**change(current)))
                  for label, change in ABLATIONS.items()]  # fmt: skip
        lines.append("")
        print("\n".join(lines[-len(ABLATIONS) - 5 :]), flush=True)
    lines.append(f"Wall time {time.perf_counter() - start:.0f} s.")
    OUT.write_text("\n".join(lines) + "\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
