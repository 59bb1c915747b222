"""The straight-closing ablation: the VMC plan's final posture, reached from the same open
hand by straight joint-space interpolation over the same duration.

It keeps what the final posture contributes (where the fingers end, the squeeze) and
removes what the closing motion does: the simultaneous arrival the virtual springs
produce, the sliding terminals, the compliant virtual object. Each joint moves at constant
speed, ``q(t) = q(0) + (t / T) (q(T) - q(0))``, with ``T`` the VMC plan's closure time;
the wrist stays at its held angles as in every plan.

The diagnostics are measured on the interpolated path by the VMC plan's own replay
(vmgrasp.planning.measure): arrival times, final gaps and penetration (the same final
posture, so the same final numbers), J1 - J2. The mechanism's terminals, which the
ablation has no use for, keep the VMC plan's states in that replay, so its energy figures
describe the virtual mechanism along this path, not a passive simulation.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from vmgrasp.planning.measure import compute_diagnostics
from vmgrasp.planning.planner import PlanningRun


def interpolated(run: PlanningRun, *, backend: str = "native") -> PlanningRun:
    """The straight-closing ablation of a VMC planning run (module docstring)."""
    start = time.perf_counter()
    coupled, traj = run.coupled, run.trajectory
    hand = coupled.hand_qpos[coupled.hand_qpos >= 0]
    times = traj.times
    s = times / times[-1]
    qpos = np.array(traj.qpos, copy=True)
    q0, q1 = traj.qpos[0, hand], traj.qpos[-1, hand]
    qpos[:, hand] = q0 + s[:, None] * (q1 - q0)
    qvel = np.array(traj.qvel, copy=True)
    qvel[:, coupled.hand_dofs()] = (q1 - q0) / times[-1]
    path = dataclasses.replace(traj, qpos=qpos, qvel=qvel)
    diagnostics = compute_diagnostics(coupled, path, backend=backend)
    compute = run.plan.diagnostics.compute_time + time.perf_counter() - start
    plan = dataclasses.replace(run.plan, q=coupled.hand_q(qpos), diagnostics=diagnostics.with_compute_time(compute),
                               planner="interp")  # fmt: skip
    return PlanningRun(plan, coupled, path)
