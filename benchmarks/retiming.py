"""How fast may the real hand run a closure? Success as a function of the executed duration.

Each VMC plan of the nine matched templates is retimed (vmgrasp.retimed: the same path, uniform
time scaling) to each of DURATIONS and to its own duration, and executed under lift on the
matched object and at fixed pose offsets along every pose axis of the sweeps (the cases of
benchmarks/interp_duration.py: +-1 and +-2 cm, +-10 and +-20 deg).

    python benchmarks/retiming.py [--workers 2]

writes benchmarks/results/retiming.md (cases held per duration, per grasp type).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import vmgrasp
from vmgrasp import grasps
from vmgrasp.execution import Case, evaluate_many, object_from_template, perturbation
from vmgrasp.sweeps.runner import moved_plan

DURATIONS = (0.5, 1.0, 2.0, 3.0, 5.0, 8.0)
"""[s] executed closure durations tried (besides each plan's own)."""
OFFSETS_CM = (-2.0, -1.0, 1.0, 2.0)
OFFSETS_DEG = (-20.0, -10.0, 10.0, 20.0)
OUT = Path(__file__).parent / "results" / "retiming.md"


def deltas(entry) -> list[tuple[str, object]]:
    """(label, object pose relative to the template) of the matched case and the offsets."""
    out = [("matched", None)]
    for axis in entry.sweep.pose_axes:
        for v in OFFSETS_DEG if axis.kind == "rotation" else OFFSETS_CM:
            if axis.kind == "rotation":
                out.append((f"{axis.name} {v:+g} deg", perturbation(rotations=[(axis.template_axis, v)])))
            else:
                offset = [v / 100 if a == axis.template_axis else 0.0 for a in "xyz"]
                out.append((f"{axis.name} {v:+g} cm", perturbation(offset=offset)))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    start = time.perf_counter()
    columns = [*(f"{d:g} s" for d in DURATIONS), "own"]
    held: dict[str, dict[str, list[int]]] = {}
    own_durations = []
    for entry in grasps.entries():
        tally = held.setdefault(entry.name, {c: [0, 0] for c in columns})
        for size in entry.sweep.template_sizes:
            template = entry.template_for(size)
            plan = vmgrasp.plan(template)
            own_durations.append(float(plan.times[-1]))
            plans = {**{f"{d:g} s": vmgrasp.retimed(plan, d) for d in DURATIONS}, "own": plan}
            obj = object_from_template(template)
            for column, p in plans.items():
                cases = [Case(p if d is None else moved_plan(p, d), obj) for _, d in deltas(entry)]
                outcomes = evaluate_many(cases, nthread=args.workers)
                tally[column][0] += sum(o.success for o in outcomes)
                tally[column][1] += len(outcomes)
    wall = time.perf_counter() - start
    total = {c: [sum(t[c][0] for t in held.values()), sum(t[c][1] for t in held.values())] for c in columns}
    lines = [
        "# Success against the executed closure duration (retiming)",
        "",
        f"The VMC plans of the nine matched templates, retimed to each duration (the same path, uniform time "
        f"scaling; the plans' own durations are {min(own_durations):.0f}-{max(own_durations):.0f} s), executed "
        f"under lift on the matched object and at {', '.join(f'{v:+g}' for v in OFFSETS_CM)} cm / "
        f"{', '.join(f'{v:+g}' for v in OFFSETS_DEG)} deg along each sweep axis; "
        f"{total['own'][1]} cases per duration, {wall:.0f} s (`python benchmarks/retiming.py`).",
        "",
        "| grasp type | " + " | ".join(columns) + " |",
        "|---|" + "---:|" * len(columns),
    ]
    for name, tally in held.items():
        lines.append(f"| {name} | " + " | ".join(f"{tally[c][0]}/{tally[c][1]}" for c in columns) + " |")
    lines.append("| all | " + " | ".join(f"**{total[c][0]}/{total[c][1]}**" for c in columns) + " |")
    OUT.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
