"""The contact-point baseline as a planner: a synthesised static grasp, executed as D(R,O)
Grasp's evaluation and its authors' real-robot script execute theirs.

The grasp (vmgrasp.planning.contact_synthesis) fixes the palm pose and a posture ``q_g``
whose contact points lie on the template. Its plan moves the hand, at that palm pose,
through four postures by straight joint-space interpolation:

1. the grasp type's open pre-grasp posture (the same open hand as the VMC plan's start),
2. the outer posture, ``q_g`` opened by ``outer_fraction`` (25 %) of each joint's distance
   to its open limit, reached over ``reach_time``;
3. the grasp ``q_g``, over ``grasp_time`` (1 s);
4. the inner posture, ``q_g`` closed by ``inner_fraction`` (15 %) of each joint's distance
   to its close limit, over ``squeeze_time`` (1 s): the squeeze that makes the position
   servos press.

A joint's close direction is the direction it travels from the open pre-grasp to the grasp
(its open limit is the limit behind it). D(R,O) takes each link's direction towards the
object instead; on a closing hand the two agree. Joints that travel less than
``min_motion`` and the placing joints (finger abduction J4, the little finger's LFJ5, the
thumb's rotation THJ5 and abduction THJ4) keep the grasp's angle in both postures, as
D(R,O) leaves its abduction joints alone. DexGraspBench's pregrasp -> grasp -> squeeze
execution is the same scheme under other names.

The diagnostics are measured on this path by the VMC plan's own replay
(vmgrasp.planning.measure) in the grasp type's coupled model built at the grasp's palm:
arrival times, final gaps and penetration against the template, J1 - J2. Its terminals
stay where they start, so its energy figures describe the virtual mechanism along this
path, not a passive simulation.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from vmgrasp.grasps import GraspType, PregraspConfig
from vmgrasp.hand import JOINT_NAMES
from vmgrasp.params import Params
from vmgrasp.plan_file import Plan
from vmgrasp.planning.contact_synthesis import ContactGrasp, ContactSettings, synthesise
from vmgrasp.planning.coupled_model import CoupledModel, build_coupled_model
from vmgrasp.planning.measure import compute_diagnostics
from vmgrasp.templates import Template
from vmgrasp.trajectory import Trajectory

PLACING_JOINTS = ("rh_FFJ4", "rh_MFJ4", "rh_RFJ4", "rh_LFJ4", "rh_LFJ5", "rh_THJ5", "rh_THJ4")
"""Joints that place a finger rather than close it: the outer and inner postures keep them."""


@dataclass(frozen=True)
class ContactExecution:
    """How a contact-point grasp is executed (module docstring).

    Attributes:
        outer_fraction: the outer posture opens each joint by this share of its distance
            to the open limit.
        inner_fraction: the inner posture closes each joint by this share of its distance
            to the close limit.
        reach_time: [s] from the open pre-grasp posture to the outer posture.
        grasp_time: [s] from the outer posture to the grasp.
        squeeze_time: [s] from the grasp to the inner posture.
        min_motion: [rad] joints that travel less from the pre-grasp to the grasp keep
            the grasp's angle in the outer and inner postures.
    """

    outer_fraction: float = 0.25
    inner_fraction: float = 0.15
    reach_time: float = 1.0
    grasp_time: float = 1.0
    squeeze_time: float = 1.0
    min_motion: float = 0.02


def outer_inner(coupled: CoupledModel, q_open: np.ndarray, q_grasp: np.ndarray,
                execution: ContactExecution) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """The outer and inner postures (24 joints, JOINT_NAMES order) of a grasp."""
    model = coupled.model
    outer, inner = q_grasp.copy(), q_grasp.copy()
    for j, name in enumerate(JOINT_NAMES):
        travel = q_grasp[j] - q_open[j]
        if coupled.hand_qpos[j] < 0 or name in PLACING_JOINTS or abs(travel) < execution.min_motion:
            continue
        lo, hi = model.jnt_range[model.joint(name).id]
        open_limit, close_limit = (lo, hi) if travel > 0 else (hi, lo)
        outer[j] = q_grasp[j] + execution.outer_fraction * (open_limit - q_grasp[j])
        inner[j] = q_grasp[j] + execution.inner_fraction * (close_limit - q_grasp[j])
    return outer, inner


def contact_path(coupled: CoupledModel, grasp: ContactGrasp, execution: ContactExecution) -> Trajectory:
    """The executed path in the coupled model's coordinates (the hand's joints move, the
    rest keeps its start), sampled at the parameters' sample rate."""
    q_open = coupled.hand_q(coupled.qpos0)[0]
    outer, inner = outer_inner(coupled, q_open, grasp.q, execution)
    knots_t = np.cumsum([0.0, execution.reach_time, execution.grasp_time, execution.squeeze_time])
    knots_q = np.array([q_open, outer, grasp.q, inner])
    n = int(round(knots_t[-1] * coupled.params.sample_rate))
    times = np.linspace(0.0, knots_t[-1], n + 1)
    q = np.column_stack([np.interp(times, knots_t, knots_q[:, j]) for j in range(len(JOINT_NAMES))])
    qpos = coupled.qpos_of(q)
    qvel = np.zeros((len(times), coupled.model.nv))
    speed = np.gradient(q, times, axis=0)
    qvel[:, coupled.hand_dofs()] = speed[:, coupled.hand_qpos >= 0]
    return Trajectory(times, qpos, qvel, True, 0, 0.0)


def contact_plan(
    template: Template,
    entry: GraspType,
    params: Params,
    config: PregraspConfig | None,
    *,
    variant: int = 0,
    settings: ContactSettings | None = None,
    execution: ContactExecution | None = None,
    backend: str = "native",
) -> tuple[Plan, CoupledModel, Trajectory, ContactGrasp]:
    """Synthesise the contact-point grasp of one seeded start and make its plan.

    Returns:
        (the plan, the coupled model at the grasp's palm, the path in its coordinates,
        the synthesised grasp).

    Raises:
        PlanningError: the open hand at the grasp's palm touches the template.
        ParameterError: a negative variant.
    """
    start = time.perf_counter()
    execution = execution or ContactExecution()
    nominal = build_coupled_model(template, entry, params, config)
    grasp = synthesise(nominal, variant, settings)
    coupled = build_coupled_model(template, entry, params, config, palm_offset=grasp.palm_offset)
    path = contact_path(coupled, grasp, execution)
    diagnostics = compute_diagnostics(coupled, path, backend=backend)
    diagnostics = diagnostics.with_compute_time(time.perf_counter() - start)
    return coupled.to_plan(path, diagnostics, planner="contact", variant=int(variant)), coupled, path, grasp
