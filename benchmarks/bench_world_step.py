"""Where the physical world's step goes, and what MuJoCo's options would save.

Run: python benchmarks/bench_world_step.py

One lift evaluation of each matched middle plan (5 cm cylinder, 7 cm sphere, 2 cm box) on
its matched object, stepped with mj_step (best of three runs): the cost per step and its
split into collision, constraint solver and the rest (MuJoCo's own timers); then the same
run with one option changed at a time, with the object's final position in the palm frame
against the unchanged run (a change that moves it at all can change an outcome: the
sweeps are then the judge, benchmarks/README.md).

writes benchmarks/results/world_step.md.
"""

from __future__ import annotations

import copy
import time
from collections.abc import Callable
from pathlib import Path

import mujoco
import numpy as np

import vmgrasp
from vmgrasp import grasps
from vmgrasp.execution import get_protocol, object_from_template
from vmgrasp.execution.evaluate import Schedule, initial_state
from vmgrasp.execution.world import World, build_world

MATCHED = {"medium_wrap": 0.05, "power_sphere": 0.07, "lateral_pinch": 0.02}
OUT = Path(__file__).parent / "results" / "world_step.md"


def _no_finger_pairs(world: World) -> Callable[[mujoco.MjModel], None]:
    """Hand geoms collide with the object and the support only (no hand-hand contacts)."""

    def change(m: mujoco.MjModel) -> None:
        hand = set(world.hand_geoms)
        for g in range(m.ngeom):
            m.geom_contype[g], m.geom_conaffinity[g] = (1, 2) if g in hand else (2, 3)

    return change


VARIANTS: dict[str, Callable[[World], Callable[[mujoco.MjModel], None]]] = {
    "sparse Jacobian": lambda w: lambda m: setattr(m.opt, "jacobian", mujoco.mjtJacobian.mjJAC_SPARSE),
    "solver tolerance 1e-6 (1e-8)": lambda w: lambda m: setattr(m.opt, "tolerance", 1e-6),
    "no constraint islands": lambda w: lambda m: setattr(
        m.opt, "disableflags", m.opt.disableflags | mujoco.mjtDisableBit.mjDSBL_ISLAND
    ),
    "sleeping bodies": lambda w: lambda m: setattr(
        m.opt, "enableflags", m.opt.enableflags | mujoco.mjtEnableBit.mjENBL_SLEEP
    ),
    "ccd iterations 10 (35)": lambda w: lambda m: setattr(m.opt, "ccd_iterations", 10),
    "no hand-hand contacts": _no_finger_pairs,
}


def run(model: mujoco.MjModel, world: World, state: np.ndarray, controls: np.ndarray) -> tuple[float, dict, np.ndarray]:
    """(us per step, us per step by stage, object position in the palm frame at the end), best of three."""
    best, stages, rel = np.inf, {}, None
    for _ in range(3):
        data = mujoco.MjData(model)
        mujoco.mj_setState(model, data, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        nu = model.nu
        start = time.perf_counter()
        for row in controls:
            data.ctrl[:] = row[:nu]
            data.mocap_pos[0] = row[nu : nu + 3]
            data.mocap_quat[0] = row[nu + 3 :]
            mujoco.mj_step(model, data)
        wall = (time.perf_counter() - start) / len(controls) * 1e6
        if wall < best:
            best = wall

            def per(t: mujoco.mjtTimer, d=data) -> float:
                timer = d.timer[t]
                return timer.duration / max(timer.number, 1) * 1e6

            stages = {"collision": per(mujoco.mjtTimer.mjTIMER_POS_COLLISION),
                      "constraint": per(mujoco.mjtTimer.mjTIMER_CONSTRAINT)}  # fmt: skip
            palm = data.body("rh_palm")
            rel = palm.xmat.reshape(3, 3).T @ (data.xpos[world.object_body] - palm.xpos)
    return best, stages, rel


def main() -> None:
    lines = ["# The physical world's step", "", "`python benchmarks/bench_world_step.py`: one lift evaluation of each",
             "matched middle plan on its matched object, mj_step in a Python loop, best of three runs. 'moved': the",
             "object's final position in the palm frame against the unchanged options.", ""]  # fmt: skip
    for name, size in MATCHED.items():
        plan = vmgrasp.plan(grasps.get(name).template_for(size))
        world = build_world(plan.palm_pose, object_from_template(plan.template), plan.wrist())
        schedule = Schedule(plan, [world], get_protocol("lift"))
        steps = schedule.grasp_steps + schedule.lift + schedule.hold
        controls = schedule.controls(0, steps, True)[0]
        state = initial_state(plan, world)
        base, stages, ref = run(world.model, world, state, controls)
        lines += [f"## {name}: {steps} steps ({plan.times[-1]:.1f} s closure)", "",
                  f"{base:.1f} us per step: collision {stages['collision']:.1f}, constraint solver "
                  f"{stages['constraint']:.1f}, the rest {base - stages['collision'] - stages['constraint']:.1f}.", "",
                  "| option changed | us per step | against unchanged | moved [mm] |", "|---|---|---|---|"]  # fmt: skip
        for label, make in VARIANTS.items():
            model = copy.deepcopy(world.model)
            make(world)(model)
            cost, _, rel = run(model, world, state, controls)
            lines.append(f"| {label} | {cost:.1f} | {cost / base:.2f} | {np.linalg.norm(rel - ref) * 1000:.3f} |")
        lines.append("")
        print("\n".join(lines[-len(VARIANTS) - 6 :]), flush=True)
    OUT.write_text("\n".join(lines) + "\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
