"""Planning: simulate the virtual hand coupled to the virtual mechanism until it settles."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from vmgrasp.callback import virtual_forces_installed
from vmgrasp.coupled_model import CoupledModel, build_coupled_model
from vmgrasp.diagnostics import Diagnostics, compute_diagnostics
from vmgrasp.errors import PlanningError
from vmgrasp.hand import HAND_NAME, JOINT_NAMES
from vmgrasp.params import Params, default_params
from vmgrasp.plan import Plan
from vmgrasp.templates import Template

ENERGY_TOLERANCE = 1e-6
"""Allowed growth [J] of the total energy over a plan before it counts as diverging."""


@dataclass(frozen=True)
class Trajectory:
    """The raw result of the planning simulation, sampled at the plan's sample rate.

    Attributes:
        times: sample times [s], shape (T,).
        qpos: full coupled-model positions, shape (T, nq).
        qvel: full coupled-model velocities, shape (T, nv).
        settled: whether the settling criterion was met before the time limit.
        steps: simulation steps taken.
        wall_time: wall-clock time [s] of the stepping alone.
    """

    times: np.ndarray
    qpos: np.ndarray
    qvel: np.ndarray
    settled: bool
    steps: int
    wall_time: float


def resolve_params(grasp: str, params: Params | None, overrides: dict[str, float] | None) -> Params:
    """The grasp type's defaults (or ``params``) with ``overrides`` applied."""
    base = params if params is not None else default_params(grasp)
    return base.replace(**overrides) if overrides else base


def simulate(coupled: CoupledModel, *, backend: str = "native") -> Trajectory:
    """Step the coupled model from the pre-grasp state until it settles or hits max_time.

    Settling criterion: every hand joint moves slower than ``settle_speed`` [rad/s] for
    ``settle_window`` [s] without interruption (sampled at ``sample_rate``).

    Raises:
        PlanningError: if the state becomes non-finite or MuJoCo raises a warning.
    """
    p = coupled.params
    model = coupled.model
    data = mujoco.MjData(model)
    data.qpos[:] = coupled.qpos0
    steps_per_sample = max(1, round(1.0 / (p.sample_rate * p.timestep)))
    n_samples = math.ceil(p.max_time / (steps_per_sample * p.timestep))
    window = max(1, math.ceil(p.settle_window * p.sample_rate))
    hand_dofs = np.array([model.jnt_dofadr[model.joint(n).id] for n in JOINT_NAMES if n in _joint_names(model)])
    times = np.zeros(n_samples + 1)
    qpos = np.zeros((n_samples + 1, model.nq))
    qvel = np.zeros((n_samples + 1, model.nv))
    qpos[0] = data.qpos
    calm = 0
    settled = False
    k = 0
    start = time.perf_counter()
    with virtual_forces_installed(model, data, coupled.table, backend):
        mujoco.mj_forward(model, data)
        for k in range(1, n_samples + 1):
            mujoco.mj_step(model, data, steps_per_sample)
            times[k] = data.time
            qpos[k] = data.qpos
            qvel[k] = data.qvel
            if k % 10 == 0 or k == n_samples:
                _check_health(model, data, qpos[k - 9 : k + 1], qvel[k - 9 : k + 1])
            calm = calm + 1 if np.max(np.abs(qvel[k, hand_dofs])) < p.settle_speed else 0
            if calm >= window:
                settled = True
                _check_health(model, data, qpos[: k + 1], qvel[: k + 1])
                break
    wall = time.perf_counter() - start
    n = k + 1
    return Trajectory(times[:n].copy(), qpos[:n].copy(), qvel[:n].copy(), settled, k * steps_per_sample, wall)


def _check_health(model: mujoco.MjModel, data: mujoco.MjData, qpos: np.ndarray, qvel: np.ndarray) -> None:
    """Raise PlanningError if the recent samples are non-finite or MuJoCo raised a warning."""
    if not (np.isfinite(qpos).all() and np.isfinite(qvel).all()):
        raise PlanningError(f"the planning simulation diverged (non-finite state by t={data.time:.3f} s)")
    warned = [w for w in range(mujoco.mjtWarning.mjNWARNING) if data.warning[w].number > 0]
    if warned:
        names = ", ".join(mujoco.mjtWarning(w).name for w in warned)
        raise PlanningError(f"the planning simulation went unstable (MuJoCo warning {names} by t={data.time:.3f} s)")


def _joint_names(model: mujoco.MjModel) -> set[str]:
    return {model.joint(i).name for i in range(model.njnt)}


def plan(
    template: Template,
    *,
    grasp: str | None = None,
    params: Params | None = None,
    overrides: dict[str, float] | None = None,
    backend: str = "native",
    rrd: str | Path | None = None,
) -> Plan:
    """Plan the closing motion of the hand for a template.

    Args:
        template: the coarse object template and its pose.
        grasp: grasp type; defaults to the template's (cylinder -> medium_wrap,
            sphere -> power_sphere, box -> lateral_pinch).
        params: all parameters; defaults to the grasp type's table.
        overrides: parameter values to change, by name.
        backend: control callback implementation, "native" (compiled) or "numpy".
        rrd: if given, write a Rerun recording of the plan (hand, template, terminals,
            virtual elements, joint angles and element forces over time) to this file.

    Returns:
        The plan: joint trajectory q(t) of all 24 joints and its diagnostics.

    Raises:
        VmgraspError: for invalid input, a hand that starts in contact, or a
            simulation that diverges.
    """
    start = time.perf_counter()
    grasp = grasp or template.grasp
    params = resolve_params(grasp, params, overrides)
    coupled = build_coupled_model(template, grasp, params)
    traj = simulate(coupled, backend=backend)
    diagnostics: Diagnostics = compute_diagnostics(coupled, traj, backend=backend)
    if diagnostics.energy_growth > ENERGY_TOLERANCE:
        raise PlanningError(
            f"the planning simulation gained {diagnostics.energy_growth:.3g} J of energy (it must be passive)"
        )
    diagnostics = diagnostics.with_compute_time(time.perf_counter() - start)
    result = Plan(
        hand=HAND_NAME,
        grasp=grasp,
        template=template,
        palm_pose=coupled.palm,
        joint_names=JOINT_NAMES,
        times=traj.times,
        q=coupled.hand_q(traj.qpos),
        params=params,
        diagnostics=diagnostics,
    )
    if rrd is not None:
        from vmgrasp.recording import record_plan  # Rerun is loaded only when recording

        record_plan(result, coupled, traj, rrd)
    return result
