"""Open-loop execution of plans on the physical world, judged under a protocol
(vmgrasp.execution.protocols: the phases and limits as data).

Batches run as open-loop rollouts (mujoco.rollout, C threads) in chunks, never a Python
loop per step; cases that share a plan and model sizes share one rollout call.
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np
from mujoco import rollout

from vmgrasp.errors import UnknownNameError
from vmgrasp.execution.objects import RealObject, object_from_template
from vmgrasp.execution.protocols import LiftTest, Protocol, ShakeTest, get_protocol
from vmgrasp.execution.world import World, build_world
from vmgrasp.hand import COUPLED_FINGERS, JOINT_NAMES
from vmgrasp.mujoco_warnings import captured_warnings
from vmgrasp.outcome import Outcome
from vmgrasp.plan_file import Plan

GRAVITY = 9.81
"""[m/s^2] one g, the unit of a shake's push."""
CHUNK_STEPS = 1000
"""Steps per rollout call."""

_CONTROL_SPEC = mujoco.mjtState.mjSTATE_CTRL | mujoco.mjtState.mjSTATE_MOCAP_POS | mujoco.mjtState.mjSTATE_MOCAP_QUAT
_STATE_SPEC = mujoco.mjtState.mjSTATE_FULLPHYSICS


@dataclass(frozen=True)
class Case:
    """One evaluation: a plan executed against a real object."""

    plan: Plan
    obj: RealObject


class Schedule:
    """Servo and arm commands of the protocol, per simulation step, for cases that share
    one joint trajectory (their arm poses may differ)."""

    def __init__(self, plan: Plan, worlds: Sequence[World], protocol: Protocol) -> None:
        world = worlds[0]
        dt = world.model.opt.timestep
        self.dt = dt
        self.settle = round(protocol.settle_time / dt)
        self.close = int(np.ceil(plan.times[-1] / dt))
        self.closed = round(protocol.closed_time / dt)
        test = protocol.test
        self.lift_height = test.height if isinstance(test, LiftTest) else 0.0
        self.lift = round(test.duration / dt) if isinstance(test, LiftTest) else 0
        self.hold = round(test.hold / dt) if isinstance(test, LiftTest) else 0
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
        """Steps of settling, closure and holding the final posture."""
        return self.settle + self.close + self.closed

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
            pos[:, :, 2] += self.lift_height * (3 * s**2 - 2 * s**3)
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
    hand, other, dist = start_clearance(world, plan.q[0], 0.01)
    return (f"{hand} in {other}", -dist) if dist < 0 else None


def start_clearance(
    world: World, q0: np.ndarray, reach: float, others: Sequence[int] | None = None
) -> tuple[str, str, float]:
    """The open hand's closest approach to the object or its support at the start.

    Args:
        world: the world.
        q0: the 24 joint angles [rad] of the open hand (JOINT_NAMES order).
        reach: [m] distances beyond this are not resolved (reported as ``reach``).
        others: the geoms to measure to (default: the object's and the support's).

    Returns:
        (hand geom name, other geom name, signed distance [m]; negative: overlap depth);
        empty names when nothing is within ``reach``.
    """
    model = world.model
    data = mujoco.MjData(model)
    for j, name in enumerate(JOINT_NAMES):
        data.qpos[model.joint(name).qposadr[0]] = q0[j]
    mujoco.mj_kinematics(model, data)
    fromto = np.zeros(6)
    worst = ("", "", reach)
    for g in world.hand_geoms:
        for other in world.object_geoms + world.support_geoms if others is None else others:
            dist = mujoco.mj_geomDistance(model, data, g, other, reach, fromto)
            if dist < worst[2]:
                worst = (model.geom(g).name, model.geom(other).name, float(dist))
    return worst


def _relative_motion(sensors: np.ndarray, slices: dict[str, slice], ref: np.ndarray) -> tuple[float, float]:
    """Largest displacement [m] and rotation [deg] of the object relative to the palm over
    ``sensors`` rows, from the reference row ``ref``."""
    pos = sensors[:, slices["obj_rel_pos"]]
    quat = sensors[:, slices["obj_rel_quat"]]
    drift = float(np.max(np.linalg.norm(pos - ref[slices["obj_rel_pos"]], axis=1)))
    dots = np.clip(np.abs(quat @ ref[slices["obj_rel_quat"]]), 0.0, 1.0)
    return drift, float(np.degrees(np.max(2 * np.arccos(dots))))


def _contact_summary(
    world: World, state: np.ndarray, controls: np.ndarray
) -> tuple[dict[str, int], dict[str, float], float]:
    """Per finger, hand-object contacts and their total normal force [N], and the deepest
    penetration [m], at a simulated state with the controls that act on it (servo targets,
    arm pose: without them the servos would not press and the forces would be wrong)."""
    model = world.model
    data = mujoco.MjData(model)
    mujoco.mj_setState(model, data, state, _STATE_SPEC)
    mujoco.mj_setState(model, data, controls, _CONTROL_SPEC)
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


def _shake_models(world: World, test: ShakeTest) -> list[mujoco.MjModel]:
    out = []
    for direction in test.directions:
        m = copy.deepcopy(world.model)
        m.opt.gravity[:] = GRAVITY * test.acceleration * np.asarray(direction, dtype=float)
        for g in world.support_geoms:
            m.geom_contype[g] = 0
            m.geom_conaffinity[g] = 0
        out.append(m)
    return out


BACKENDS = ("cpu", "warp")
"""Simulation backends of :func:`evaluate_many`: C MuJoCo rollouts (the default) or MuJoCo
Warp worlds (vmgrasp.execution.warp_runner; needs ``pip install ".[gpu]"``)."""


def evaluate_many(
    cases: Sequence[Case], *, protocol: str = "lift", nthread: int = 1, backend: str = "cpu"
) -> list[Outcome]:
    """Evaluate (plan, object) cases; outcomes in the order of ``cases``.

    Args:
        cases: the plans and objects.
        protocol: a protocol name (vmgrasp.execution.protocols.PROTOCOLS).
        nthread: rollout threads.
        backend: "cpu" (C MuJoCo) or "warp" (MuJoCo Warp, on a GPU when one is seen).

    Raises:
        UnknownNameError: for an unknown protocol or backend.
        WarpUnavailableError: for the warp backend without mujoco-warp installed.
    """
    if backend not in BACKENDS:
        raise UnknownNameError("evaluation backend", backend, BACKENDS)
    proto = get_protocol(protocol)
    outcomes: list[Outcome | None] = [None] * len(cases)
    worlds = [build_world(c.plan.palm_pose, c.obj, c.plan.wrist()) for c in cases]
    groups: dict[tuple, list[int]] = {}
    for i, (case, world) in enumerate(zip(cases, worlds, strict=True)):
        with captured_warnings() as warnings:
            overlap = start_overlap(case.plan, world)
        if warnings:
            outcomes[i] = _fixed_outcome(case, proto, "unstable", f"MuJoCo warned at the start: {warnings[0]}")
            continue
        if overlap is not None:
            outcomes[i] = _fixed_outcome(case, proto, "invalid", f"the open hand starts inside: {overlap[0]} "
                                         f"by {overlap[1] * 1000:.1f} mm")  # fmt: skip
            continue
        m = world.model
        # cases share a rollout when they share the joint trajectory (a plan moved to another
        # palm pose keeps its q(t)) and the model sizes
        key = (id(case.plan.q), id(case.plan.times), m.nq, m.nv, m.nu, m.nbody, m.ngeom, m.nsensordata, m.nmesh)
        groups.setdefault(key, []).append(i)
    if backend == "warp":
        from vmgrasp.execution.warp_runner import WarpRunner

        runner = WarpRunner(nthread)
    else:
        runner = _Runner(nthread)
    try:
        for indices in groups.values():
            judged = _judge_watching_warnings([cases[i] for i in indices], [worlds[i] for i in indices], proto, runner)
            for i, outcome in zip(indices, judged, strict=True):
                outcomes[i] = outcome
    finally:
        runner.close()
    return outcomes  # type: ignore[return-value]


def _judge_watching_warnings(cases: list[Case], worlds: list[World], protocol: Protocol, runner: _Runner):
    """Judge a group; a case whose simulation raised a MuJoCo warning is ``unstable``, with
    the warning in its reason. A group that warned is judged again case by case, so that
    the warning is charged to the case that raised it."""
    with captured_warnings() as warnings:
        outcomes = _evaluate_group(cases, worlds, protocol, runner)
    if not warnings:
        return outcomes
    if len(cases) > 1:
        return [_judge_watching_warnings([c], [w], protocol, runner)[0] for c, w in zip(cases, worlds, strict=True)]
    return [dataclasses.replace(outcomes[0], status="unstable",
                                reason=f"MuJoCo warned during the simulation: {warnings[0]}")]  # fmt: skip


def _j1_over_j2(plan: Plan) -> float:
    """The plan's largest J1 - J2 [rad], measured on its trajectory (not its diagnostics)."""
    index = {n: i for i, n in enumerate(plan.joint_names)}
    return max(float(np.max(plan.q[:, index[f"rh_{f}J1"]] - plan.q[:, index[f"rh_{f}J2"]])) for f in COUPLED_FINGERS)


def _fixed_outcome(case: Case, protocol: Protocol, status: str, reason: str) -> Outcome:
    """The outcome of a case that was not simulated."""
    return Outcome(
        protocol=protocol.name,
        status=status,
        reason=reason,
        shakes_passed=0 if isinstance(protocol.test, ShakeTest) else None,
        plan_j1_over_j2=_j1_over_j2(case.plan),
    )


def _evaluate_group(cases: list[Case], worlds: list[World], protocol: Protocol, runner: _Runner) -> list[Outcome]:
    plan = cases[0].plan
    schedule = Schedule(plan, worlds, protocol)
    slices = worlds[0].sensor_slices()
    nsens = worlds[0].model.nsensordata
    models = [w.model for w in worlds]
    states = np.array([initial_state(c.plan, w) for c, w in zip(cases, worlds, strict=True)])
    grasped, sens_grasp = runner.run(models, states, schedule, 0, schedule.grasp_steps, False, nsens)
    last = schedule.controls(schedule.grasp_steps - 1, 1, lift=False)[:, 0]  # the controls of the last grasp step
    summaries = [_contact_summary(w, s, c) for w, s, c in zip(worlds, grasped, last, strict=True)]
    settle_z = sens_grasp[:, schedule.settle - 1, slices["obj_pos"]][:, 2]
    limits = protocol.limits
    results: list[Outcome] = []
    if isinstance(protocol.test, LiftTest):
        final, sens_lift = runner.run(models, grasped, schedule, schedule.grasp_steps,
                                      schedule.lift + schedule.hold, True, nsens)  # fmt: skip
        for i, case in enumerate(cases):
            counts, forces, deepest = summaries[i]
            allsens = np.concatenate([sens_grasp[i], sens_lift[i]])
            hold = sens_lift[i, schedule.lift - 1 :]
            drift, rotation = _relative_motion(hold, slices, hold[0])
            gained = float(sens_lift[i, -1, slices["obj_pos"]][2] - settle_z[i])
            if _unstable(allsens, slices, schedule.dt, limits.speed):
                status, reason = "unstable", "object speeds no real grasp produces (or a non-finite state)"
            elif gained < limits.rise_min:
                status, reason = (
                    "failure",
                    f"the object rose {gained * 100:.1f} cm of the {schedule.lift_height * 100:.0f} cm lift",
                )
            elif drift >= limits.drift or rotation >= limits.rotation:
                status, reason = (
                    "failure",
                    f"the object slipped during the hold ({drift * 100:.1f} cm, {rotation:.0f} deg)",
                )
            else:
                status, reason = "success", ""
            results.append(Outcome(protocol=protocol.name, status=status, reason=reason, height_gained=gained,
                                   drift=drift, rotation=rotation, contacts=counts, normal_force=forces,
                                   deepest_penetration=deepest, plan_j1_over_j2=_j1_over_j2(case.plan)))  # fmt: skip
        return results
    # shake: one fresh run per direction from the grasped state of every case
    test = protocol.test
    npush = len(test.directions)
    shake_models = [m for w in worlds for m in _shake_models(w, test)]
    shake_states = np.repeat(grasped, npush, axis=0)
    steps = round(test.duration / schedule.dt)
    _, sens_shake = runner.run(
        shake_models, shake_states, schedule, schedule.grasp_steps, steps, False, nsens, repeat=npush
    )
    for i, case in enumerate(cases):
        counts, forces, deepest = summaries[i]
        rows = sens_shake[i * npush : (i + 1) * npush]
        ref = sens_grasp[i, -1]
        motions = [_relative_motion(r, slices, ref) for r in rows]
        passed = [d < limits.drift and r < limits.rotation for d, r in motions]
        drift = max(d for d, _ in motions)
        rotation = max(r for _, r in motions)
        if _unstable(sens_grasp[i], slices, schedule.dt, limits.speed) or any(
            _unstable(r, slices, schedule.dt, None) for r in rows
        ):
            status, reason = "unstable", "object speeds no real grasp produces (or a non-finite state)"
        elif all(passed):
            status, reason = "success", ""
        else:
            failed = ", ".join(_direction_name(d) for d, ok in zip(test.directions, passed, strict=True) if not ok)
            status, reason = "failure", f"the object was pushed out along {failed}"
        results.append(Outcome(protocol=protocol.name, status=status, reason=reason, drift=drift, rotation=rotation,
                               shakes_passed=int(sum(passed)), contacts=counts, normal_force=forces,
                               deepest_penetration=deepest, plan_j1_over_j2=_j1_over_j2(case.plan)))  # fmt: skip
    return results


def _direction_name(direction: tuple[float, float, float]) -> str:
    """'+x', '-z' ... for an axis direction; the vector itself otherwise."""
    d = np.asarray(direction, dtype=float)
    axis = int(np.argmax(np.abs(d)))
    if np.count_nonzero(d) == 1:
        return f"{'+' if d[axis] > 0 else '-'}{'xyz'[axis]}"
    return "(" + ", ".join(f"{v:g}" for v in d) + ")"


RECORD_RATE = 50.0
"""[Hz] default rate of the states kept by :func:`evaluate_traced`."""


@dataclass(frozen=True)
class ExecutionTrace:
    """The states of one execution, for inspection and recording (vmgrasp.viz).

    Attributes:
        world: the world it ran in.
        states: full physics states (T, nstate), one every ``dt`` seconds; for shake6
            the grasp run is followed by each push's run in turn.
        dt: time between states [s].
        outcome: the outcome.
    """

    world: World
    states: np.ndarray
    dt: float
    outcome: Outcome


def evaluate(plan: Plan, obj: RealObject | None = None, *, protocol: str = "lift") -> Outcome:
    """Execute ``plan`` open-loop on the physical world with ``obj`` (default: the object
    that matches the template exactly) and judge the grasp under ``protocol``.

    Args:
        plan: the plan.
        obj: the real object.
        protocol: "lift" or "shake6" (vmgrasp.execution.protocols).
    """
    obj = obj if obj is not None else object_from_template(plan.template)
    return evaluate_many([Case(plan, obj)], protocol=protocol)[0]


def evaluate_traced(
    plan: Plan, obj: RealObject | None = None, *, protocol: str = "lift", rate: float = RECORD_RATE
) -> ExecutionTrace:
    """As :func:`evaluate`, keeping the states at ``rate`` [Hz] (the same outcome)."""
    proto = get_protocol(protocol)
    obj = obj if obj is not None else object_from_template(plan.template)
    case = Case(plan, obj)
    world = build_world(plan.palm_pose, obj, plan.wrist())
    overlap = start_overlap(plan, world)
    stride = max(1, round(1.0 / (rate * world.model.opt.timestep)))
    runner = _Runner(1, record_stride=stride)
    if overlap is not None:
        outcome = _fixed_outcome(case, proto, "invalid", f"the open hand starts inside: {overlap[0]} "
                                 f"by {overlap[1] * 1000:.1f} mm")  # fmt: skip
        runner.recorded = [initial_state(plan, world)[None]]
    else:
        outcome = _judge_watching_warnings([case], [world], proto, runner)[0]
    # the grasp (and lift) run has one trajectory; shake6's pushes follow it one after another
    single = [r[0] for r in runner.recorded if r.shape[0] == 1]
    pushes = [r for r in runner.recorded if r.shape[0] > 1]
    states = single + ([p[k] for k in range(pushes[0].shape[0]) for p in pushes] if pushes else [])
    return ExecutionTrace(world, np.array(states), stride * world.model.opt.timestep, outcome)
