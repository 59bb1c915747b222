"""Planning speed per grasp type, against MuJoCo's own stepping of the same model.

Run: python benchmarks/bench_plan.py
Prints, per template: compute time per plan (whole plan() call, warm), simulated
seconds per wall second, and the ratio of the planner's stepping time per step to the
floor: mj_step of the same coupled model with no callback installed (the same number
of steps from the same start, in one mj_step call).
"""

from __future__ import annotations

import statistics
import time

import mujoco

import vmgrasp
from vmgrasp import grasps
from vmgrasp.planning.coupled_model import build_coupled_model

CASES = [vmgrasp.Cylinder(diameter=0.05), vmgrasp.Sphere(diameter=0.07), vmgrasp.FlatBox(thickness=0.02)]


def main(repeats: int = 5) -> None:
    vmgrasp.plan(CASES[0])  # load the compiled callback once
    print(f"mujoco {mujoco.__version__}, {repeats} repeats, median")
    print(f"{'template':<22}{'plan [s]':>10}{'sim s / wall s':>16}{'us/step':>10}{'floor us/step':>15}{'ratio':>8}")
    for template in CASES:
        plans = [vmgrasp.plan(template) for _ in range(repeats)]
        compute = statistics.median(p.diagnostics.compute_time for p in plans)
        step_time = statistics.median(p.diagnostics.step_time for p in plans)
        steps = plans[0].diagnostics.steps
        entry = grasps.for_template(template.kind)
        coupled = build_coupled_model(template, entry, entry.default_params())
        floors = []
        for _ in range(repeats):
            data = mujoco.MjData(coupled.model)
            data.qpos[:] = coupled.qpos0
            start = time.perf_counter()
            mujoco.mj_step(coupled.model, data, steps)
            floors.append(time.perf_counter() - start)
        floor = statistics.median(floors)
        name = f"{template.kind} {template.sizes}"[:21]
        print(
            f"{name:<22}{compute:>10.3f}{steps * plans[0].params.timestep / compute:>16.1f}"
            f"{step_time / steps * 1e6:>10.1f}{floor / steps * 1e6:>15.1f}{step_time / floor:>8.2f}"
        )


if __name__ == "__main__":
    main()
