"""Planning: simulate the virtual hand coupled to the virtual mechanism until it settles."""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np
from mujoco import rollout

from vmgrasp import grasps
from vmgrasp.diagnostics import Diagnostics
from vmgrasp.errors import ParameterError, PlanningError, UnknownNameError
from vmgrasp.grasps import GraspType, PregraspConfig
from vmgrasp.hand import JOINT_NAMES
from vmgrasp.mujoco_warnings import captured_warnings
from vmgrasp.params import Params
from vmgrasp.plan_file import PLANNERS, Plan
from vmgrasp.planning.callback import virtual_forces_installed
from vmgrasp.planning.coupled_model import CoupledModel, build_coupled_model
from vmgrasp.planning.measure import ARRIVAL_GAP, compute_diagnostics
from vmgrasp.retiming import paced_times, thumb_synced
from vmgrasp.templates import Template
from vmgrasp.trajectory import Trajectory

CHUNK_TIME = 0.25
"""Simulated time [s] stepped per mujoco.rollout call between settling checks."""

ENERGY_TOLERANCE = 1e-6
"""Allowed growth [J] of the total energy over a plan before it counts as diverging."""

MIN_FINGERS_REACHED = 2
"""A plan must bring at least this many fingers (the thumb counts as one) to the template:
an attracted point of each within ARRIVAL_GAP of the surface. Fewer is no grasp (a pinch
needs two; with k0 = 0 no finger moves at all)."""


@dataclass(frozen=True)
class PlanningRun:
    """A plan with what produced it, for inspection and recording (vmgrasp.viz).

    Attributes:
        plan: the plan.
        coupled: the compiled coupled model.
        trajectory: the full sampled states of the coupled model.
    """

    plan: Plan
    coupled: CoupledModel
    trajectory: Trajectory


def resolve_params(grasp: GraspType, params: Params | None, overrides: dict[str, float] | None) -> Params:
    """The grasp type's defaults (or ``params``) with ``overrides`` applied."""
    base = params if params is not None else grasp.default_params()
    return base.replace(**overrides) if overrides else base


def resolve_grasp(template: Template, grasp: str | None) -> GraspType:
    """The registry entry of ``grasp``, or the default grasp type of the template's kind.

    Raises:
        UnknownNameError: for an unknown grasp type.
    """
    return grasps.get(grasp) if grasp is not None else grasps.for_template(template.kind)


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
    with virtual_forces_installed(model, data, coupled.table, backend), captured_warnings() as warnings:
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


def paced_trajectory(coupled: CoupledModel, traj: Trajectory) -> Trajectory:
    """The trajectory with the plan's times: its slow stretches paced at the parameters'
    ``pace_floor`` (vmgrasp.retiming.paced_times; unchanged at 0), then its last state held
    for ``final_hold`` [s] (samples at ``sample_rate``). The states stay the simulation's,
    and so do ``steps`` (the simulated time is ``steps * timestep``)."""
    p = coupled.params
    if p.pace_floor > 0:
        traj = dataclasses.replace(traj, times=paced_times(traj.times, coupled.hand_q(traj.qpos), p.pace_floor))
    n = math.ceil(p.final_hold * p.sample_rate - 1e-9)
    if n == 0:
        return traj
    held = traj.times[-1] + np.minimum(np.arange(1, n + 1) / p.sample_rate, p.final_hold)
    return dataclasses.replace(
        traj,
        times=np.concatenate([traj.times, held]),
        qpos=np.vstack([traj.qpos, np.repeat(traj.qpos[-1:], n, axis=0)]),
        qvel=np.vstack([traj.qvel, np.zeros((n, traj.qvel.shape[1]))]),
    )


def _calm_runs(moving: np.ndarray, calm_before: int) -> np.ndarray:
    """For each sample, how many consecutive samples up to it were calm (not moving),
    counting ``calm_before`` calm samples before the first."""
    index = np.arange(len(moving))
    last_moving = np.maximum.accumulate(np.where(moving, index, -1))
    return np.where(last_moving >= 0, index - last_moving, index + 1 + calm_before)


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


def plan_run(
    template: Template,
    *,
    grasp: str | None = None,
    params: Params | None = None,
    overrides: dict[str, float] | None = None,
    pregrasp: PregraspConfig | Mapping[str, Any] | None = None,
    backend: str = "native",
    planner: str = "vmc",
    variant: int = 0,
) -> PlanningRun:
    """Plan, and keep the coupled model and the full trajectory (see :func:`plan`)."""
    if planner not in PLANNERS:
        raise UnknownNameError("planner", str(planner), PLANNERS)
    if variant and planner != "contact":
        raise ParameterError(f"variant is the contact-point planner's; the {planner} planner has none")
    start = time.perf_counter()
    entry = resolve_grasp(template, grasp)
    params = resolve_params(entry, params, overrides)
    if planner == "contact":
        from vmgrasp.planning.contact import contact_plan

        result, coupled, path, _ = contact_plan(template, entry, params, entry.pregrasp_from(pregrasp),
                                                variant=variant, backend=backend)  # fmt: skip
        return PlanningRun(result, coupled, path)
    coupled = build_coupled_model(template, entry, params, entry.pregrasp_from(pregrasp))
    traj = paced_trajectory(coupled, simulate(coupled, backend=backend))
    diagnostics: Diagnostics = compute_diagnostics(coupled, traj, backend=backend)
    if diagnostics.energy_growth > ENERGY_TOLERANCE:
        raise PlanningError(
            f"the planning simulation gained {diagnostics.energy_growth:.3g} J of energy (it must be passive)"
        )
    _check_reached(diagnostics)
    diagnostics = diagnostics.with_compute_time(time.perf_counter() - start)
    run = PlanningRun(thumb_synced(coupled.to_plan(traj, diagnostics), params.thumb_sync), coupled, traj)
    if planner == "interp":
        from vmgrasp.planning.interp import interpolated

        return interpolated(run, backend=backend)
    return run


def _check_reached(diagnostics: Diagnostics) -> None:
    """Raise PlanningError if fewer than MIN_FINGERS_REACHED fingers reached the template."""
    arrived = {site.removeprefix("rh_att_")[:2] for site, t in diagnostics.arrival_time.items() if t is not None}
    if len(arrived) >= MIN_FINGERS_REACHED:
        return
    gaps = [g for site, g in diagnostics.final_gap.items() if site.removeprefix("rh_att_")[:2] not in arrived]
    which = f"only {', '.join(sorted(arrived))} came" if arrived else "no finger came"
    raise PlanningError(
        f"the hand never reached the template: {which} within {ARRIVAL_GAP * 1000:g} mm of its surface in "
        f"{diagnostics.closure_time:.1f} s (the other attracted points end {min(gaps) * 1000:.0f}-"
        f"{max(gaps) * 1000:.0f} mm away); give it more time (max_time) or stronger springs (k0)"
    )


def plan(
    template: Template,
    *,
    grasp: str | None = None,
    params: Params | None = None,
    overrides: dict[str, float] | None = None,
    pregrasp: PregraspConfig | Mapping[str, Any] | None = None,
    backend: str = "native",
    planner: str = "vmc",
    variant: int = 0,
) -> Plan:
    """Plan the closing motion of the hand for a template.

    Args:
        template: the coarse object template and its pose.
        grasp: grasp type; defaults to the registry's for the template's kind
            (cylinder -> medium_wrap, sphere -> power_sphere, box -> lateral_pinch).
        params: all parameters; defaults to the grasp type's table.
        overrides: parameter values to change, by name.
        pregrasp: the pre-grasp configuration (vmgrasp.grasps), or a mapping of the
            fields to change in the grasp type's default one.
        backend: control callback implementation, "native" (compiled) or "numpy".
        planner: "vmc" (the virtual-mechanism closure) or "interp" (its ablation: the
            same final posture reached by straight joint interpolation over the same
            time; vmgrasp.planning.interp) or "contact" (the contact-point baseline: a
            static grasp synthesised on the template, executed through its outer, grasp
            and inner postures; vmgrasp.planning.contact).
        variant: the contact-point planner's seeded start (0: from the pre-grasp itself;
            the comparison uses 0, 1 and 2). Other planners take only 0.

    Returns:
        The plan: joint trajectory q(t) of all 24 joints, its diagnostics, and the
        parameters and pre-grasp it was made with. Recording it is the caller's step
        (:func:`plan_run` and vmgrasp.viz.record_plan).

    Raises:
        VmgraspError: for invalid input, a hand that starts in contact, or a
            simulation that diverges.
    """
    return plan_run(template, grasp=grasp, params=params, overrides=overrides, pregrasp=pregrasp,
                    backend=backend, planner=planner, variant=variant).plan  # fmt: skip


def replan(plan_: Plan, *, backend: str = "native") -> Plan:
    """Plan again from what a plan (or its file) records: template, grasp type,
    parameters, pre-grasp and planner. Files written before the pre-grasp was recorded replan
    with the grasp type's current default pre-grasp.

    Raises:
        VmgraspError: for a recorded grasp type or pre-grasp this version does not know, or
            a grasp type that does not plan for the recorded template.
    """
    entry, config = recorded_inputs(plan_)
    return plan(plan_.template, grasp=entry.name, params=plan_.params, pregrasp=config, backend=backend,
                planner=plan_.planner, variant=plan_.variant)  # fmt: skip


def recorded_inputs(plan_: Plan, source: str = "plan") -> tuple[GraspType, PregraspConfig | None]:
    """The grasp type a plan records, checked against its template, and its pre-grasp
    (None for files written before the pre-grasp was recorded).

    Raises:
        VmgraspError: an unknown grasp type, one that plans for another template kind, or
            a pre-grasp record this version does not know (``source`` names the file).
    """
    entry = grasps.for_plan(plan_.grasp, plan_.template.kind, source)
    return entry, None if plan_.pregrasp is None else type(entry.pregrasp).from_dict(plan_.pregrasp)
