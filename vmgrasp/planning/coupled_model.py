"""Compiling the coupled system: the virtual hand plus one grasp type's virtual mechanism."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from vmgrasp.diagnostics import Diagnostics
from vmgrasp.errors import PlanningError
from vmgrasp.grasps import GraspType, PregraspConfig
from vmgrasp.hand import COUPLED_FINGERS, HAND_NAME, JOINT_NAMES, ROOT_BODY, WRIST_JOINTS, lock_wrist, place_hand
from vmgrasp.params import Params
from vmgrasp.plan_file import Plan
from vmgrasp.planning.element_table import ElementTable
from vmgrasp.planning.mechanisms.base import MechanismParts, PreGrasp
from vmgrasp.poses import Pose
from vmgrasp.resources import mechanism_skeleton_path
from vmgrasp.templates import Template
from vmgrasp.trajectory import Trajectory

START_CLEARANCE = 0.002
"""Smallest allowed distance [m] between the open hand's skin and the template at the start."""


@dataclass
class CoupledModel:
    """A compiled coupled model and everything needed to simulate and read it.

    Attributes:
        spec: the MjSpec it was compiled from (for MJCF export).
        model: the compiled model.
        grasp: grasp type.
        template: the template.
        params: parameters used.
        config: the pre-grasp configuration used.
        pregrasp: palm pose relative to the template and open posture.
        palm: the palm frame's pose in the world.
        parts: the mechanism's named elements.
        table: the same elements as arrays for the callback.
        hand_qpos: qpos address of each of the 24 hand joints (-1 for locked wrist joints).
        qpos0: the initial state (open posture, terminals at their start).
    """

    spec: mujoco.MjSpec
    model: mujoco.MjModel
    grasp: str
    template: Template
    params: Params
    config: PregraspConfig
    pregrasp: PreGrasp
    palm: Pose
    parts: MechanismParts
    table: ElementTable
    hand_qpos: np.ndarray
    qpos0: np.ndarray

    def hand_q(self, qpos: np.ndarray) -> np.ndarray:
        """The 24 hand joint angles [rad] (the wrist at its held angles) from a qpos vector or rows of them."""
        qpos = np.atleast_2d(qpos)
        out = np.zeros((qpos.shape[0], len(JOINT_NAMES)))
        for name, angle in self.pregrasp.wrist.items():
            out[:, JOINT_NAMES.index(name)] = angle
        ok = self.hand_qpos >= 0
        out[:, ok] = qpos[:, self.hand_qpos[ok]]
        return out

    def qpos_of(self, q: np.ndarray) -> np.ndarray:
        """The model's qpos vectors (rows, like ``q``) with the hand at the 24 joint angles
        ``q`` [rad] (the locked wrist ignored) and everything else at :attr:`qpos0`; the
        inverse of :meth:`hand_q`."""
        q = np.asarray(q)
        qpos = np.tile(self.qpos0, (*q.shape[:-1], 1))
        ok = self.hand_qpos >= 0
        qpos[..., self.hand_qpos[ok]] = q[..., ok]
        return qpos

    def hand_dofs(self) -> np.ndarray:
        """The qvel address of each hand joint that has a qpos address (``hand_qpos >= 0``, in order)."""
        joint_of = {int(self.model.jnt_qposadr[j]): j for j in range(self.model.njnt)}
        return np.array([self.model.jnt_dofadr[joint_of[int(a)]] for a in self.hand_qpos[self.hand_qpos >= 0]],
                        dtype=np.int64)  # fmt: skip

    def to_plan(self, traj: Trajectory, diagnostics: Diagnostics, planner: str = "vmc", variant: int = 0) -> Plan:
        """The plan of a path of this model's states: its hand joints over time, at this
        model's palm, with this model's template, parameters and pre-grasp."""
        return Plan(hand=HAND_NAME, grasp=self.grasp, template=self.template, palm_pose=self.palm,
                    joint_names=JOINT_NAMES, times=traj.times, q=self.hand_q(traj.qpos), params=self.params,
                    diagnostics=diagnostics, pregrasp=self.config.to_dict(), planner=planner,
                    variant=variant)  # fmt: skip


def _strip_to_virtual_hand(spec: mujoco.MjSpec, params: Params, wrist: dict[str, float]) -> None:
    """Replace what belongs to the physical hand: passive joint losses, wrist motion (the
    wrist is locked at the pre-grasp's angles), contacts.

    The virtual hand keeps only a light viscous joint damping (c_joint), which lets the
    plan settle once the terminals stop sliding.
    """
    lock_wrist(spec, wrist)
    for joint in spec.joints:
        joint.damping[0] = params.c_joint
        joint.armature = 0.0
        joint.frictionloss = 0.0
    for geom in spec.geoms:
        geom.contype = 0
        geom.conaffinity = 0


def _add_j1_j2_coupling(spec: mujoco.MjSpec, params: Params) -> None:
    """The real hand drives J1 and J2 of each finger through one tendon: they move
    together when unobstructed and J1 never exceeds J2.

    The virtual hand gets a spring on J1 - J2 (a fixed tendon of rest length 0), so the
    planned J1 and J2 stay together. A plan with J1 well below J2 would leave the real
    finger free to curl its distal phalanx further at the same J0 = J1 + J2 command
    instead of pressing (measured: the planned squeeze was then absorbed).
    """
    for finger in COUPLED_FINGERS:
        tendon = spec.add_tendon(name=f"vm_coupling_{finger}", default=spec.find_default("deadzone"))
        tendon.wrap_joint(f"rh_{finger}J1", 1.0)
        tendon.wrap_joint(f"rh_{finger}J2", -1.0)
        tendon.stiffness[0] = params.k_coupling
        tendon.springlength = [0.0, 0.0]


def _site_positions(model: mujoco.MjModel, posture: dict[str, float]) -> dict[str, np.ndarray]:
    data = mujoco.MjData(model)
    for name, value in posture.items():
        data.qpos[model.joint(name).qposadr[0]] = value
    mujoco.mj_kinematics(model, data)
    return {model.site(i).name: data.site_xpos[i].copy() for i in range(model.nsite)}


def build_coupled_model(
    template: Template,
    grasp: GraspType,
    params: Params,
    config: PregraspConfig | None = None,
    palm_offset: Pose | None = None,
) -> CoupledModel:
    """Build and compile the coupled model of ``template`` for ``grasp``.

    Args:
        template: the template and its pose.
        grasp: the grasp type's registry entry.
        params: the parameters.
        config: the pre-grasp configuration (default: the entry's).
        palm_offset: a rigid offset of the palm from the pre-grasp palm, in the palm's
            frame (the contact-point baseline moves the palm; vmgrasp.planning.contact).

    Raises:
        PlanningError: the grasp type does not take this template, or the open hand
            touches the template at the start.
    """
    if grasp.template.kind != template.kind:
        raise PlanningError(f"grasp type {grasp.name} plans for a {grasp.template.kind}, not a {template.kind}")
    config = grasp.pregrasp_from(config)
    mechanism = grasp.load_mechanism()
    pregrasp = mechanism.pregrasp(template, params, config)
    palm = template.pose.compose(pregrasp.palm)
    if palm_offset is not None:
        palm = palm.compose(palm_offset)

    spec = mujoco.MjSpec.from_file(str(mechanism_skeleton_path(grasp.name)))
    spec.compiler.degree = False
    spec.option.timestep = params.timestep
    place_hand(spec, palm, pregrasp.wrist)
    _strip_to_virtual_hand(spec, params, pregrasp.wrist)
    tbody = spec.body("template")
    tbody.pos = np.asarray(template.pose.position)
    tbody.quat = np.asarray(template.pose.quaternion)

    sites = _site_positions(spec.compile(), pregrasp.posture)
    parts = mechanism.build(spec, template, params, config, sites)
    _add_j1_j2_coupling(spec, params)
    model = spec.compile()

    qpos0 = model.qpos0.copy()
    for name, value in {**pregrasp.posture, **parts.terminal_qpos}.items():
        qpos0[model.joint(name).qposadr[0]] = value
    spec.add_key(name="pregrasp", qpos=qpos0, time=0.0)
    model = spec.compile()
    hand_qpos = np.array(
        [model.joint(n).qposadr[0] if n not in WRIST_JOINTS else -1 for n in JOINT_NAMES], dtype=np.int64
    )
    table = ElementTable.build(model, parts, params)
    coupled = CoupledModel(
        spec=spec,
        model=model,
        grasp=grasp.name,
        template=template,
        params=params,
        config=config,
        pregrasp=pregrasp,
        palm=palm,
        parts=parts,
        table=table,
        hand_qpos=hand_qpos,
        qpos0=qpos0,
    )
    check_start_clearance(coupled)
    return coupled


def skin_gaps(coupled: CoupledModel, data: mujoco.MjData) -> dict[str, float]:
    """Distance [m] from each repelled point's skin to the template surface (negative: inside)."""
    core = coupled.parts.core
    out = {}
    for rep in coupled.parts.repulsions:
        dist = float(core.distance(data.site(rep.site).xpos))
        out[rep.site] = dist - core.surface - rep.skin
    return out


def check_start_clearance(coupled: CoupledModel) -> None:
    """The open hand must not touch the template: every collision geom of the hand and every
    repelled point's skin must be at least START_CLEARANCE from the template surface.

    Raises:
        PlanningError: naming the closest part.
    """
    model = coupled.model
    data = mujoco.MjData(model)
    data.qpos[:] = coupled.qpos0
    mujoco.mj_kinematics(model, data)
    template_geom = model.geom("template_geom").id
    worst_name, worst = "", np.inf
    fromto = np.zeros(6)
    for g in range(model.ngeom):
        if (
            model.geom_bodyid[g] == model.geom_bodyid[template_geom]
            or model.body_rootid[model.geom_bodyid[g]] != model.body_rootid[model.body(ROOT_BODY).id]
        ):
            continue
        dist = mujoco.mj_geomDistance(model, data, g, template_geom, 0.05, fromto)
        if dist < worst:
            worst_name, worst = model.geom(g).name, dist
    for site, gap in skin_gaps(coupled, data).items():
        if gap < worst:
            worst_name, worst = site, gap
    if worst < START_CLEARANCE:
        raise PlanningError(
            f"the open hand touches the {coupled.template.kind} template at the start "
            f"({worst_name} is {worst * 1000:.1f} mm from its surface)"
        )
