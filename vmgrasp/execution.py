"""Open-loop execution of plans on the physical world, and the grasp protocols.

Protocols (times in simulated seconds, at the world's 2 ms step):

* lift (the paper's): the object settles for SETTLE_TIME with the hand open at q(0);
  the servos track the plan's commands (linear interpolation of the 100 Hz samples);
  the final posture is held for SQUEEZE_TIME; the arm lifts the palm LIFT_HEIGHT in
  LIFT_TIME (smooth step) and holds HOLD_TIME. Success: the object rose by at least
  RISE_MIN and, during the hold, moved less than DRIFT_LIMIT and turned less than
  ROTATION_LIMIT relative to the palm.
* shake6 (DexGraspBench-like): after the same settling, closure and squeeze, six fresh
  runs from that state with the supports removed, each pushing the object with its own
  weight (1 g, through a gravity vector that only the object feels: the hand has
  gravcomp) along +x, -x, +y, -y, +z, -z of the world for SHAKE_TIME. A push is passed if
  the object moved less than DRIFT_LIMIT and turned less than ROTATION_LIMIT relative to
  the palm; success means all six.

Batches run as open-loop rollouts (mujoco.rollout, C threads) in chunks, never a Python
loop per step; cases that share a plan and model sizes share one rollout call.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
from mujoco import rollout

from vmgrasp.errors import UnknownNameError
from vmgrasp.hand import COUPLED_FINGERS, JOINT_NAMES
from vmgrasp.objects import RealObject, object_from_template
from vmgrasp.outcome import Outcome
from vmgrasp.plan import Plan
from vmgrasp.world import World, build_world

PROTOCOLS = ("lift", "shake6")

SETTLE_TIME = 0.5
SQUEEZE_TIME = 0.5
LIFT_HEIGHT = 0.10
LIFT_TIME = 1.0
HOLD_TIME = 5.0
SHAKE_TIME = 2.0
RISE_MIN = 0.08
"""[m] the object must rise at least this much of the 0.10 m lift."""
DRIFT_LIMIT = 0.02
"""[m] largest allowed object displacement relative to the palm."""
ROTATION_LIMIT = 15.0
"""[deg] largest allowed object rotation relative to the palm."""
SPEED_LIMIT = 6.0
"""[m/s] object speeds above this are no grasp: the simulation is unstable (lift, and the
grasp phase of shake6; a pushed-out object in free flight during a shake is a failure)."""
CHUNK_STEPS = 1000
"""Steps per rollout call."""

_CONTROL_SPEC = mujoco.mjtState.mjSTATE_CTRL | mujoco.mjtState.mjSTATE_MOCAP_POS | mujoco.mjtState.mjSTATE_MOCAP_QUAT
_STATE_SPEC = mujoco.mjtState.mjSTATE_FULLPHYSICS
SHAKE_DIRECTIONS = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=float)


@dataclass(frozen=True)
class Case:
    """One evaluation: a plan executed against a real object."""

    plan: Plan
    obj: RealObject


class Schedule:
    """Servo and arm commands of the protocol, per simulation step, for cases that share
    one joint trajectory (their arm poses may differ)."""

    def __init__(self, plan: Plan, worlds: Sequence[World]) -> None:
        world = worlds[0]
        dt = world.model.opt.timestep
        self.dt = dt
        self.settle = round(SETTLE_TIME / dt)
        self.close = int(np.ceil(plan.times[-1] / dt))
        self.squeeze = round(SQUEEZE_TIME / dt)
        self.lift = round(LIFT_TIME / dt)
        self.hold = round(HOLD_TIME / dt)
        names, commands = plan.commanded()
        order = [names.index(j) for j in world.actuator_joints]
        self.times = plan.times
        self.commands = commands[:, order]
        lo, hi = world.model.actuator_ctrlrange.T
        self.lo, self.hi = lo, hi
        self.arm_pos = np.array([w.arm_pose.position for w in worlds])
        self.arm_quat = np.array([w.arm_pose.quaternion for w in worlds])

    @property
    def grasp_steps(self) -> int:
        """Steps of settling, closure and squeeze."""
        return self.settle + self.close + self.squeeze

    def targets(self, steps: np.ndarray) -> np.ndarray:
        """Servo targets (n, nu) at the given step indices (step k acts from k*dt)."""
        t = steps * self.dt - self.settle * self.dt
        t = np.clip(t, 0.0, self.times[-1])
        out = np.column_stack([np.interp(t, self.times, self.commands[:, j]) for j in range(self.commands.shape[1])])
        return np.clip(out, self.lo, self.hi)

    def controls(self, first: int, count: int, lift: bool, repeat: int = 1) -> np.ndarray:
        """Control rows (ncase * repeat, count, nu + 7) from step ``first``: servo targets,
        arm position and quaternion (each case's rows repeated ``repeat`` times)."""
        steps = np.arange(first, first + count)
        ncase = len(self.arm_pos)
        pos = np.repeat(self.arm_pos[:, None, :], count, axis=1)
        if lift:
            s = np.clip((steps - self.grasp_steps + 1) / self.lift, 0.0, 1.0)
            pos[:, :, 2] += LIFT_HEIGHT * (3 * s**2 - 2 * s**3)
        targets = np.broadcast_to(self.targets(steps), (ncase, count, self.commands.shape[1]))
        quat = np.repeat(self.arm_quat[:, None, :], count, axis=1)
        return np.repeat(np.concatenate([targets, pos, quat], axis=2), repeat, axis=0)


def initial_state(plan: Plan, world: World) -> np.ndarray:
    """The world's state at the start: hand at q(0), servos at q(0), object at its pose."""
    model = world.model
    data = mujoco.MjData(model)
    for j, name in enumerate(JOINT_NAMES):
        data.qpos[model.joint(name).qposadr[0]] = plan.q[0, j]
    mujoco.mj_forward(model, data)
    state = np.zeros(mujoco.mj_stateSize(model, _STATE_SPEC))
    mujoco.mj_getState(model, data, state, _STATE_SPEC)
    return state


def start_overlap(plan: Plan, world: World) -> tuple[str, float] | None:
    """(geom name, depth [m]) of the worst overlap of the open hand with the object or its
    support at the start, or None if the hand is clear."""
    model = world.model
    data = mujoco.MjData(model)
    mujoco.mj_setState(model, data, initial_state(plan, world), _STATE_SPEC)
    mujoco.mj_kinematics(model, data)
    fromto = np.zeros(6)
    worst = None
    for g in world.hand_geoms:
        for other in world.object_geoms + world.support_geoms:
            dist = mujoco.mj_geomDistance(model, data, g, other, 0.01, fromto)
            if dist < 0 and (worst is None or dist < -worst[1]):
                worst = (f"{model.geom(g).name} in {model.geom(other).name}", -dist)
    return worst


def _relative_motion(sensors: np.ndarray, slices: dict[str, slice], ref: np.ndarray) -> tuple[float, float]:
    """Largest displacement [m] and rotation [deg] of the object relative to the palm over
    ``sensors`` rows, from the reference row ``ref``."""
    pos = sensors[:, slices["obj_rel_pos"]]
    quat = sensors[:, slices["obj_rel_quat"]]
    drift = float(np.max(np.linalg.norm(pos - ref[slices["obj_rel_pos"]], axis=1)))
    dots = np.clip(np.abs(quat @ ref[slices["obj_rel_quat"]]), 0.0, 1.0)
    return drift, float(np.degrees(np.max(2 * np.arccos(dots))))


def _contact_summary(world: World, state: np.ndarray) -> tuple[dict[str, int], dict[str, float], float]:
    model = world.model
    data = mujoco.MjData(model)
    mujoco.mj_setState(model, data, state, _STATE_SPEC)
    mujoco.mj_forward(model, data)
    counts: dict[str, int] = {}
    forces: dict[str, float] = {}
    deepest = 0.0
    hand = set(world.hand_geoms)
    obj = set(world.object_geoms)
    wrench = np.zeros(6)
    for i in range(data.ncon):
        c = data.contact[i]
        if c.geom1 in hand and c.geom2 in obj:
            hand_geom = c.geom1
        elif c.geom2 in hand and c.geom1 in obj:
            hand_geom = c.geom2
        else:
            continue
        finger = world.finger_of_body[int(model.geom_bodyid[hand_geom])]
        mujoco.mj_contactForce(model, data, i, wrench)
        counts[finger] = counts.get(finger, 0) + 1
        forces[finger] = forces.get(finger, 0.0) + float(wrench[0])
        deepest = max(deepest, -float(c.dist))
    return counts, forces, deepest


class _Runner:
    """Chunked open-loop rollouts of a group of cases that share a plan and model sizes."""

    def __init__(self, nthread: int, record_stride: int | None = None) -> None:
        self.nthread = max(1, nthread)
        self.pool = rollout.Rollout(nthread=self.nthread) if self.nthread > 1 else None
        self.record_stride = record_stride
        self.recorded: list[np.ndarray] = []
        """With a record stride: every stride-th state of every run, (nbatch, nstate) each."""

    def run(self, models, states, schedule: Schedule, first: int, count: int, lift: bool, nsens: int, repeat=1):
        """Roll ``count`` steps from ``states`` (nbatch, nstate); return final states and sensors."""
        nb = len(models)
        datas = [mujoco.MjData(models[0]) for _ in range(self.nthread)]
        sensors = np.zeros((nb, count, nsens))
        done = 0
        while done < count:
            n = min(CHUNK_STEPS, count - done)
            ctrl = schedule.controls(first + done, n, lift, repeat)
            out_state = np.zeros((nb, n, states.shape[1]))
            out_sens = np.zeros((nb, n, nsens))
            kwargs = dict(control_spec=_CONTROL_SPEC, state=out_state, sensordata=out_sens)
            if self.pool is None:
                rollout.rollout(models, datas[0], states, ctrl, **kwargs)
            else:
                self.pool.rollout(models, datas, states, ctrl, **kwargs)
            states = out_state[:, -1].copy()
            sensors[:, done : done + n] = out_sens
            if self.record_stride:
                self.recorded.extend(out_state[:, self.record_stride - 1 :: self.record_stride].transpose(1, 0, 2))
            done += n
        return states, sensors

    def close(self) -> None:
        if self.pool is not None:
            self.pool.close()


def _unstable(sensors: np.ndarray, slices: dict[str, slice], dt: float, speed_limit: float | None) -> bool:
    """Non-finite values, object jumps its own velocity cannot explain (MuJoCo resets an
    unstable state), or (if given) speeds above ``speed_limit`` [m/s]."""
    if not np.isfinite(sensors).all():
        return True
    speed = np.linalg.norm(sensors[:, slices["obj_linvel"]], axis=1)
    jumps = np.linalg.norm(np.diff(sensors[:, slices["obj_pos"]], axis=0), axis=1)
    explained = np.maximum(speed[:-1], speed[1:]) * dt * 1.5 + 0.002
    if np.any(jumps > explained):
        return True
    return speed_limit is not None and bool(speed.max(initial=0.0) > speed_limit)


def _shake_models(world: World) -> list[mujoco.MjModel]:
    out = []
    for direction in SHAKE_DIRECTIONS:
        m = copy.deepcopy(world.model)
        m.opt.gravity[:] = 9.81 * direction
        for g in world.support_geoms:
            m.geom_contype[g] = 0
            m.geom_conaffinity[g] = 0
        out.append(m)
    return out


def evaluate_many(cases: Sequence[Case], *, protocol: str = "lift", nthread: int = 1) -> list[Outcome]:
    """Evaluate (plan, object) cases; outcomes in the order of ``cases``.

    Raises:
        UnknownNameError: for an unknown protocol.
    """
    if protocol not in PROTOCOLS:
        raise UnknownNameError("protocol", protocol, PROTOCOLS)
    outcomes: list[Outcome | None] = [None] * len(cases)
    worlds = [build_world(c.plan.palm_pose, c.obj, c.plan.wrist()) for c in cases]
    groups: dict[tuple, list[int]] = {}
    for i, (case, world) in enumerate(zip(cases, worlds, strict=True)):
        overlap = start_overlap(case.plan, world)
        if overlap is not None:
            outcomes[i] = _fixed_outcome(case, protocol, "invalid", f"the open hand starts inside: {overlap[0]} "
                                         f"by {overlap[1] * 1000:.1f} mm")  # fmt: skip
            continue
        m = world.model
        # cases share a rollout when they share the joint trajectory (a plan moved to another
        # palm pose keeps its q(t)) and the model sizes
        key = (id(case.plan.q), id(case.plan.times), m.nq, m.nv, m.nu, m.nbody, m.ngeom, m.nsensordata, m.nmesh)
        groups.setdefault(key, []).append(i)
    runner = _Runner(nthread)
    try:
        for indices in groups.values():
            for i, outcome in zip(indices, _evaluate_group([cases[i] for i in indices], [worlds[i] for i in indices],
                                                           protocol, runner), strict=True):  # fmt: skip
                outcomes[i] = outcome
    finally:
        runner.close()
    return outcomes  # type: ignore[return-value]


def _j1_over_j2(plan: Plan) -> float:
    """The plan's largest J1 - J2 [rad], measured on its trajectory (not its diagnostics)."""
    index = {n: i for i, n in enumerate(plan.joint_names)}
    return max(float(np.max(plan.q[:, index[f"rh_{f}J1"]] - plan.q[:, index[f"rh_{f}J2"]])) for f in COUPLED_FINGERS)


def _fixed_outcome(case: Case, protocol: str, status: str, reason: str) -> Outcome:
    return Outcome(protocol, status, reason, 0.0, 0.0, 0.0, None if protocol == "lift" else 0, {}, {}, 0.0,
                   _j1_over_j2(case.plan))  # fmt: skip


def _evaluate_group(cases: list[Case], worlds: list[World], protocol: str, runner: _Runner) -> list[Outcome]:
    plan = cases[0].plan
    schedule = Schedule(plan, worlds)
    slices = worlds[0].sensor_slices()
    nsens = worlds[0].model.nsensordata
    models = [w.model for w in worlds]
    states = np.array([initial_state(c.plan, w) for c, w in zip(cases, worlds, strict=True)])
    grasped, sens_grasp = runner.run(models, states, schedule, 0, schedule.grasp_steps, False, nsens)
    summaries = [_contact_summary(w, s) for w, s in zip(worlds, grasped, strict=True)]
    settle_z = sens_grasp[:, schedule.settle - 1, slices["obj_pos"]][:, 2]
    results: list[Outcome] = []
    if protocol == "lift":
        final, sens_lift = runner.run(models, grasped, schedule, schedule.grasp_steps,
                                      schedule.lift + schedule.hold, True, nsens)  # fmt: skip
        for i, case in enumerate(cases):
            counts, forces, deepest = summaries[i]
            allsens = np.concatenate([sens_grasp[i], sens_lift[i]])
            hold = sens_lift[i, schedule.lift - 1 :]
            drift, rotation = _relative_motion(hold, slices, hold[0])
            gained = float(sens_lift[i, -1, slices["obj_pos"]][2] - settle_z[i])
            if _unstable(allsens, slices, schedule.dt, SPEED_LIMIT):
                status, reason = "unstable", "object speeds no real grasp produces (or a non-finite state)"
            elif gained < RISE_MIN:
                status, reason = (
                    "failure",
                    f"the object rose {gained * 100:.1f} cm of the {LIFT_HEIGHT * 100:.0f} cm lift",
                )
            elif drift >= DRIFT_LIMIT or rotation >= ROTATION_LIMIT:
                status, reason = (
                    "failure",
                    f"the object slipped during the hold ({drift * 100:.1f} cm, {rotation:.0f} deg)",
                )
            else:
                status, reason = "success", ""
            results.append(Outcome("lift", status, reason, gained, drift, rotation, None, counts, forces, deepest,
                                   _j1_over_j2(case.plan)))  # fmt: skip
        return results
    # shake6: six fresh runs from the grasped state of every case
    shake_models = [m for w in worlds for m in _shake_models(w)]
    shake_states = np.repeat(grasped, len(SHAKE_DIRECTIONS), axis=0)
    steps = round(SHAKE_TIME / schedule.dt)
    _, sens_shake = runner.run(
        shake_models, shake_states, schedule, schedule.grasp_steps, steps, False, nsens, repeat=len(SHAKE_DIRECTIONS)
    )
    for i, case in enumerate(cases):
        counts, forces, deepest = summaries[i]
        rows = sens_shake[i * 6 : (i + 1) * 6]
        ref = sens_grasp[i, -1]
        motions = [_relative_motion(r, slices, ref) for r in rows]
        passed = [d < DRIFT_LIMIT and r < ROTATION_LIMIT for d, r in motions]
        drift = max(d for d, _ in motions)
        rotation = max(r for _, r in motions)
        if _unstable(sens_grasp[i], slices, schedule.dt, SPEED_LIMIT) or any(
            _unstable(r, slices, schedule.dt, None) for r in rows
        ):
            status, reason = "unstable", "object speeds no real grasp produces (or a non-finite state)"
        elif all(passed):
            status, reason = "success", ""
        else:
            failed = ", ".join(f"{'+-'[k % 2]}{'xyz'[k // 2]}" for k, ok in enumerate(passed) if not ok)
            status, reason = "failure", f"the object was pushed out along {failed}"
        results.append(Outcome("shake6", status, reason, 0.0, drift, rotation, int(sum(passed)), counts, forces,
                               deepest, _j1_over_j2(case.plan)))  # fmt: skip
    return results


RECORD_RATE = 50.0
"""[Hz] rate of the states written to a Rerun recording of an execution."""


def evaluate(
    plan: Plan, obj: RealObject | None = None, *, protocol: str = "lift", rrd: str | Path | None = None
) -> Outcome:
    """Execute ``plan`` open-loop on the physical world with ``obj`` (default: the object
    that matches the template exactly) and judge the grasp under ``protocol``.

    Args:
        plan: the plan.
        obj: the real object.
        protocol: "lift" or "shake6".
        rrd: if given, write a Rerun recording of the execution (hand, object, support,
            contact points and forces over time, the outcome) to this file.
    """
    obj = obj if obj is not None else object_from_template(plan.template)
    if rrd is None:
        return evaluate_many([Case(plan, obj)], protocol=protocol)[0]
    if protocol not in PROTOCOLS:
        raise UnknownNameError("protocol", protocol, PROTOCOLS)
    case = Case(plan, obj)
    world = build_world(plan.palm_pose, obj, plan.wrist())
    overlap = start_overlap(plan, world)
    stride = max(1, round(1.0 / (RECORD_RATE * world.model.opt.timestep)))
    runner = _Runner(1, record_stride=stride)
    if overlap is not None:
        outcome = _fixed_outcome(case, protocol, "invalid", f"the open hand starts inside: {overlap[0]}")
        runner.recorded = [initial_state(plan, world)[None]]
    else:
        outcome = _evaluate_group([case], [world], protocol, runner)[0]
    from vmgrasp.recording import record_execution  # Rerun is loaded only when recording

    # the grasp (and lift) run has one trajectory; shake6's pushes follow it one after another
    single = [r[0] for r in runner.recorded if r.shape[0] == 1]
    pushes = [r for r in runner.recorded if r.shape[0] > 1]
    states = single + ([p[k] for k in range(pushes[0].shape[0]) for p in pushes] if pushes else [])
    record_execution(world, np.array(states), stride * world.model.opt.timestep, outcome, rrd)
    return outcome
