"""Evaluation speed: one plan against many objects, batched through mujoco.rollout.

Run: python benchmarks/bench_evaluate.py [n_objects]
Prints evaluations per second with 1 and 2 threads under the lift protocol, and the
stepping cost per step against MuJoCo's own mj_step of the same world model (the floor:
one mj_step call over the same number of steps, no rollout, no Python).
"""

from __future__ import annotations

import sys
import time

import mujoco
import numpy as np

import vmgrasp
from vmgrasp.execution import Case, evaluate_many, get_protocol, object_from_template
from vmgrasp.execution.evaluate import Schedule, initial_state
from vmgrasp.execution.world import build_world


def main(n: int = 16) -> None:
    plan = vmgrasp.plan(vmgrasp.Cylinder(diameter=0.05))
    rng = np.random.default_rng(0)
    objects = [
        object_from_template(
            plan.template,
            sizes={"diameter": float(rng.uniform(0.04, 0.06))},
            offset=tuple(rng.uniform(-0.005, 0.005, 3)),
        )
        for _ in range(n)
    ]
    cases = [Case(plan, o) for o in objects]
    world = build_world(plan.palm_pose, objects[0])
    schedule = Schedule(plan, [world], get_protocol("lift"))
    steps = schedule.grasp_steps + schedule.lift + schedule.hold
    print(
        f"mujoco {mujoco.__version__}; plan of {plan.times[-1]:.1f} s; {steps} steps per lift evaluation; {n} objects"
    )
    for nthread in (1, 2):
        start = time.perf_counter()
        outcomes = evaluate_many(cases, nthread=nthread)
        wall = time.perf_counter() - start
        ok = sum(o.success for o in outcomes)
        print(f"threads {nthread}: {n / wall:.2f} evaluations/s ({wall / n * 1e6 / steps:.1f} us/step incl. setup), "
              f"{ok}/{n} lifted")  # fmt: skip
    data = mujoco.MjData(world.model)
    mujoco.mj_setState(world.model, data, initial_state(plan, world), mujoco.mjtState.mjSTATE_FULLPHYSICS)
    data.ctrl[:] = schedule.targets(np.array([steps]))[0]
    start = time.perf_counter()
    mujoco.mj_step(world.model, data, steps)
    floor = (time.perf_counter() - start) / steps * 1e6
    print(f"floor (mj_step of the world model, hand closing on the object): {floor:.1f} us/step")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 16)
