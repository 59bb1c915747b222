"""Planning: simulate the virtual hand coupled to the virtual mechanism until it settles."""

from __future__ import annotations

import math
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
from mujoco import rollout

from vmgrasp.callback import virtual_forces_installed
from vmgrasp.coupled_model import CoupledModel, build_coupled_model
from vmgrasp.diagnostics import Diagnostics, compute_diagnostics
from vmgrasp.errors import PlanningError
from vmgrasp.hand import HAND_NAME, JOINT_NAMES
from vmgrasp.params import Params, default_params
from vmgrasp.plan import Plan
from vmgrasp.templates import Template

CHUNK_TIME = 0.25
"""Simulated time [s] stepped per mujoco.rollout call between settling checks."""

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
    state_spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    chunk_samples = max(1, round(CHUNK_TIME * p.sample_rate))
    state = np.zeros(mujoco.mj_stateSize(model, state_spec))
    buffer = np.zeros((1, chunk_samples * steps_per_sample, len(state)))
    picks = np.arange(steps_per_sample - 1, buffer.shape[1], steps_per_sample)
    samples = [np.concatenate([[0.0], data.qpos, data.qvel])]
    calm = 0
    settled = False
    start = time.perf_counter()
    with virtual_forces_installed(model, data, coupled.table, backend), _captured_warnings() as warnings:
        mujoco.mj_forward(model, data)
        mujoco.mj_getState(model, data, state, state_spec)
        while len(samples) <= n_samples and not settled:
            # one chunk of open-loop steps in C (mujoco.rollout), no Python per step
            rollout.rollout(model, data, state[None], nstep=buffer.shape[1], state=buffer,
                            initial_warmstart=data.qacc_warmstart[None].copy())  # fmt: skip
            state = buffer[0, -1].copy()
            chunk = buffer[0, picks, : 1 + model.nq + model.nv]
            _check_health(data, chunk, warnings, float(samples[-1][0]))
            chunk = chunk[: n_samples + 1 - len(samples)]
            speed = np.max(np.abs(chunk[:, 1 + model.nq + hand_dofs]), axis=1)
            calm_run = _calm_runs(speed >= p.settle_speed, calm)
            hits = np.nonzero(calm_run >= window)[0]
            if len(hits):
                chunk = chunk[: hits[0] + 1]
                settled = True
            samples.extend(chunk)
            calm = int(calm_run[len(chunk) - 1])
    wall = time.perf_counter() - start
    rows = np.array(samples)
    nq = model.nq
    return Trajectory(
        rows[:, 0], rows[:, 1 : 1 + nq], rows[:, 1 + nq :], settled, (len(rows) - 1) * steps_per_sample, wall
    )


def _calm_runs(moving: np.ndarray, calm_before: int) -> np.ndarray:
    """For each sample, how many consecutive samples up to it were calm (not moving),
    counting ``calm_before`` calm samples before the first."""
    index = np.arange(len(moving))
    last_moving = np.maximum.accumulate(np.where(moving, index, -1))
    return np.where(last_moving >= 0, index - last_moving, index + 1 + calm_before)


@contextmanager
def _captured_warnings() -> Iterator[list[str]]:
    """Collect MuJoCo's warning texts instead of printing them; restore the handler after."""
    previous = mujoco.get_mju_user_warning()
    texts: list[str] = []
    mujoco.set_mju_user_warning(lambda text: texts.append(str(text).strip()))
    try:
        yield texts
    finally:
        mujoco.set_mju_user_warning(previous)


def _check_health(data: mujoco.MjData, chunk: np.ndarray, warnings: list[str], t: float) -> None:
    """Raise PlanningError if a chunk's samples are non-finite or MuJoCo raised a warning
    (``t``: time [s] of the last sample before the chunk)."""
    if not np.isfinite(chunk).all():
        raise PlanningError(f"the planning simulation diverged (non-finite state after t={t:.2f} s)")
    warned = [w for w in range(mujoco.mjtWarning.mjNWARNING) if data.warning[w].number > 0]
    if warned or warnings:
        names = ", ".join(mujoco.mjtWarning(w).name for w in warned)
        detail = f": {warnings[0]}" if warnings else ""
        raise PlanningError(f"the planning simulation went unstable after t={t:.2f} s ({names}{detail})")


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
