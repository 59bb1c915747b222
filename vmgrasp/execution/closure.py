"""How the closing hand moves the object: the evaluation's grasp phase replayed, and watched.

The paper's principle for the closure is that the fingers reach the object's surface nearly
together, so that no finger presses alone: a finger that arrives early pushes the object
(against its support, or, if nothing opposes it, out of the hand) before the others can hold
it. :func:`closure_motion` measures that on the physical world: it plays the grasp phase as
the evaluation does (the protocol's settle with the hand open at q(0), then the plan's
commands on the servos, the evaluation's :class:`~vmgrasp.execution.evaluate.Schedule`; the
arm held still at its start pose; no squeeze hold, no lift) and records the object's
displacement and rotation over the closure and the time each finger first touches it.

Two conditions: ``supported`` (the world as built: the object on its support, gravity on),
and free (:func:`free_model`: gravity off, the support and the floor without contacts), in
which nothing but the hand holds the object, so that any push of the closure shows in full.

One Python loop of ``mj_step`` (with a contact scan per step), not a batched rollout: this is
a measurement, not part of the judge's outcome.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from vmgrasp.execution.evaluate import Schedule, initial_state
from vmgrasp.execution.objects import RealObject, object_from_template
from vmgrasp.execution.protocols import LIFT
from vmgrasp.execution.world import World, build_world
from vmgrasp.hand import FINGERS
from vmgrasp.plan_file import Plan

PARTS = (*FINGERS, "palm")
"""The hand parts whose contacts are recorded: the five fingers and the palm."""

_STATE_SPEC = mujoco.mjtState.mjSTATE_FULLPHYSICS


@dataclass(frozen=True)
class ClosureMotion:
    """The object's motion during a plan's closure (:func:`closure_motion`).

    Times are closure times: 0 at the start of the closure (the end of the settle).

    Attributes:
        times: closure time [s] of each sample, one per simulation step, from 0 to the end
            of the closure (both included).
        displacement: distance [m] of the object's centre (its body frame's origin) from
            its position at closure time 0, per sample.
        rotation: the object's rotation [deg] from its orientation at closure time 0, per
            sample.
        speed: the object's speed [m/s] (of its centre), per sample.
        first_contact: per hand part (ff, mf, rf, lf, th, palm), the closure time [s] of
            its first contact with the object (distance <= 0); parts that never touch are
            absent; a contact already during the settle has a negative time.
        last_contact: closure time [s] of the last hand-object contact (None: never).
        touching_end: the hand parts touching the object at the end of the closure (PARTS
            order).
    """

    times: np.ndarray
    displacement: np.ndarray
    rotation: np.ndarray
    speed: np.ndarray
    first_contact: dict[str, float]
    last_contact: float | None
    touching_end: tuple[str, ...]

    @property
    def spread(self) -> float:
        """Last minus first [s] of the five fingers' (not the palm's) first-contact times;
        ``math.inf`` if a finger never touches (it never arrives, the worst spread)."""
        if self.untouched:
            return math.inf
        arrivals = [self.first_contact[f] for f in FINGERS]
        return max(arrivals) - min(arrivals)

    @property
    def untouched(self) -> tuple[str, ...]:
        """The fingers (of the five) that never touch the object during the closure."""
        return tuple(f for f in FINGERS if f not in self.first_contact)

    def displacement_at(self, t: float) -> float:
        """Displacement [m] at closure time ``t`` [s] (interpolated; the last sample after the end)."""
        return float(np.interp(t, self.times, self.displacement))


def free_model(world: World) -> mujoco.MjModel:
    """A copy of the world's model with gravity off and the support's geoms and the floor
    without contacts: only the hand can move or hold the object (the world is untouched)."""
    model = copy.deepcopy(world.model)
    model.opt.gravity[:] = 0.0
    for g in (*world.support_geoms, model.geom("floor").id):
        model.geom_contype[g] = 0
        model.geom_conaffinity[g] = 0
    return model


def closure_motion(
    plan: Plan, obj: RealObject | None = None, *, supported: bool = True, duration: float | None = None
) -> ClosureMotion:
    """Replay the plan's grasp phase (settle, then closure; arm still, no lift) and measure
    how the object moves and when each finger first touches it.

    Args:
        plan: the plan.
        obj: the real object (default: the one that matches the template exactly, as
            :func:`~vmgrasp.execution.evaluate.evaluate` takes).
        supported: the world as built (True), or :func:`free_model` (False).
        duration: closure time [s] to simulate (default: the plan's whole closure); a
            longer one holds the final command.
    """
    obj = obj if obj is not None else object_from_template(plan.template)
    world = build_world(plan.palm_pose, obj, plan.wrist())
    model = world.model if supported else free_model(world)
    schedule = Schedule(plan, [world], LIFT)  # the settle is the same under every protocol
    dt = schedule.dt
    settle = schedule.settle
    close = schedule.close if duration is None else round(duration / dt)
    steps = settle + close
    controls = schedule.controls(0, steps, lift=False)[0]
    nu = model.nu

    # the object's free joint: its qpos is the body's position and quaternion, its first
    # three dofs the linear velocity of the body's origin (world frame)
    joint = model.body_jntadr[world.object_body]
    qadr, vadr = model.jnt_qposadr[joint], model.jnt_dofadr[joint]
    # per geom: the bit of its hand part (0 for geoms not of the hand); per geom, whether of the object
    part_bit = np.zeros(model.ngeom, dtype=np.int64)
    for g in world.hand_geoms:
        part_bit[g] = 1 << PARTS.index(world.finger_of_body[int(model.geom_bodyid[g])])
    is_obj = np.zeros(model.ngeom, dtype=bool)
    is_obj[list(world.object_geoms)] = True

    data = mujoco.MjData(model)
    mujoco.mj_setState(model, data, initial_state(plan, world), _STATE_SPEC)
    pose = np.zeros((close + 1, 7))  # the object's qpos at closure times 0 ... close * dt
    vel = np.zeros((close + 1, 3))
    touching = np.zeros(steps + 1, dtype=np.int64)  # per state k * dt: the bits of the parts touching
    if settle == 0:
        pose[0], vel[0] = data.qpos[qadr : qadr + 7], data.qvel[vadr : vadr + 3]
    for k in range(steps):
        data.ctrl[:] = controls[k, :nu]
        data.mocap_pos[0] = controls[k, nu : nu + 3]
        data.mocap_quat[0] = controls[k, nu + 3 :]
        mujoco.mj_step(model, data)  # its collision pass sees the state at k * dt, it leaves (k + 1) * dt
        touching[k] = _touching(data, part_bit, is_obj)
        if k + 1 >= settle:
            pose[k + 1 - settle] = data.qpos[qadr : qadr + 7]
            vel[k + 1 - settle] = data.qvel[vadr : vadr + 3]
    mujoco.mj_forward(model, data)  # the contacts of the final state
    touching[steps] = _touching(data, part_bit, is_obj)

    dots = np.clip(np.abs(pose[:, 3:] @ pose[0, 3:]), 0.0, 1.0)
    contact_times = (np.arange(steps + 1) - settle) * dt
    first = {}
    for i, part in enumerate(PARTS):
        hits = np.flatnonzero(touching & (1 << i))
        if hits.size:
            first[part] = float(contact_times[hits[0]])
    any_hit = np.flatnonzero(touching)
    return ClosureMotion(
        times=_frozen(np.arange(close + 1) * dt),
        displacement=_frozen(np.linalg.norm(pose[:, :3] - pose[0, :3], axis=1)),
        rotation=_frozen(np.degrees(2 * np.arccos(dots))),
        speed=_frozen(np.linalg.norm(vel, axis=1)),
        first_contact=first,
        last_contact=float(contact_times[any_hit[-1]]) if any_hit.size else None,
        touching_end=tuple(p for i, p in enumerate(PARTS) if touching[steps] & (1 << i)),
    )


def _touching(data: mujoco.MjData, part_bit: np.ndarray, is_obj: np.ndarray) -> int:
    """The bits (PARTS order) of the hand parts in contact (distance <= 0) with the object."""
    n = data.ncon
    if not n:
        return 0
    geoms = data.contact.geom[:n]
    a, b = geoms[:, 0], geoms[:, 1]
    close = data.contact.dist[:n] <= 0.0
    bits = np.where(close & is_obj[b], part_bit[a], 0) | np.where(close & is_obj[a], part_bit[b], 0)
    return int(np.bitwise_or.reduce(bits))


def _frozen(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)
    return array
