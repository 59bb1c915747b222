"""Rerun recordings of plans: the only module that imports rerun.

Entity paths:
    world/template                the template (static)
    world/hand/<body>             each hand body's pose over time; its geoms as children (static)
    world/terminals               the sliding terminals' sites over time
    world/elements/contractive    one line per contractive spring, hand site -> terminal (red)
    world/elements/repulsive      one line per repelled point, core -> site (blue)
    joints/<joint>                joint angles [rad] over time
    forces/contractive/<name>     tension [N] of each contractive spring (positive: pulling)
    forces/repulsive/<site>       push [N] of each repelled point's ReLU spring and damper
Time runs on the timeline ``time`` (simulated seconds).

Executions on the physical world (:func:`record_execution`) use:
    world/hand/<body>, world/object, world/support/<geom>  geometry over time
    world/contacts/points, world/contacts/forces          contact points and force arrows [N -> m]
    outcome                                               the outcome as text
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import rerun as rr

from vmgrasp import force_laws
from vmgrasp.coupled_model import CoupledModel
from vmgrasp.hand import JOINT_NAMES, ROOT_BODY
from vmgrasp.mechanisms.base import CORE_LINE, CORE_PLANE, CORE_POINT
from vmgrasp.outcome import Outcome
from vmgrasp.plan import Plan
from vmgrasp.planner import Trajectory
from vmgrasp.world import World

CONTRACTIVE_COLOR = (230, 40, 40)
REPULSIVE_COLOR = (40, 90, 230)
HAND_COLOR = (200, 200, 205)
TEMPLATE_COLOR = (240, 160, 50, 90)
TERMINAL_COLOR = (30, 200, 60)


def _xyzw(wxyz: np.ndarray) -> np.ndarray:
    """MuJoCo quaternions (w, x, y, z) to Rerun's (x, y, z, w), row-wise."""
    q = np.atleast_2d(wxyz)
    return np.column_stack([q[:, 1:], q[:, :1]])


def _shape(model: mujoco.MjModel, g: int, color) -> rr.AsComponents | None:
    kind = model.geom_type[g]
    size = model.geom_size[g]
    if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
        return rr.Capsules3D(lengths=[2 * size[1]], radii=[size[0]], translations=[[0, 0, -size[1]]], colors=[color])
    if kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
        return rr.Cylinders3D(lengths=[2 * size[1]], radii=[size[0]], colors=[color])
    if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
        return rr.Ellipsoids3D(half_sizes=[[size[0]] * 3], colors=[color], fill_mode="solid")
    if kind == mujoco.mjtGeom.mjGEOM_BOX:
        return rr.Boxes3D(half_sizes=[size], colors=[color], fill_mode="solid")
    return None


def _log_geom(rec: rr.RecordingStream, path: str, model: mujoco.MjModel, g: int, color) -> None:
    shape = _shape(model, g, color)
    if shape is None:
        return
    rec.log(path, rr.Transform3D(translation=model.geom_pos[g], quaternion=_xyzw(model.geom_quat[g])[0]), static=True)
    rec.log(path, shape, static=True)


def _replay(coupled: CoupledModel, traj: Trajectory) -> dict[str, np.ndarray]:
    """Body poses, site positions, tendon lengths and velocities at every sample."""
    model = coupled.model
    data = mujoco.MjData(model)
    n = len(traj.times)
    out = {
        "xpos": np.zeros((n, model.nbody, 3)),
        "xquat": np.zeros((n, model.nbody, 4)),
        "site": np.zeros((n, model.nsite, 3)),
        "ten_length": np.zeros((n, model.ntendon)),
        "ten_velocity": np.zeros((n, model.ntendon)),
        "rate": np.zeros((n, coupled.table.n_repulsions)),
    }
    from vmgrasp.numpy_callback import repulsion_geometry

    for k in range(n):
        data.qpos[:] = traj.qpos[k]
        data.qvel[:] = traj.qvel[k]
        mujoco.mj_fwdPosition(model, data)
        mujoco.mj_fwdVelocity(model, data)
        out["xpos"][k] = data.xpos
        out["xquat"][k] = data.xquat
        out["site"][k] = data.site_xpos
        out["ten_length"][k] = data.ten_length
        out["ten_velocity"][k] = data.ten_velocity
        out["rate"][k] = repulsion_geometry(coupled.table, data)[3]
    return out


def _core_points(coupled: CoupledModel, points: np.ndarray) -> np.ndarray:
    """The foot of each point on the template core (centre, axis or mid-plane)."""
    core = coupled.parts.core
    if core.kind == CORE_POINT:
        return np.broadcast_to(core.origin, points.shape)
    offset = core.offset(points)
    assert core.kind in (CORE_LINE, CORE_PLANE)
    return points - offset


def record_plan(plan: Plan, coupled: CoupledModel, traj: Trajectory, path: str | Path) -> Path:
    """Write a Rerun recording of a plan to ``path`` (an .rrd file).

    Args:
        plan: the plan (for joint angles and metadata).
        coupled: the coupled model it was planned with.
        traj: the planning simulation's samples.
        path: output file.
    """
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        _write(rr.RecordingStream("vmgrasp", recording_id=f"plan-{plan.grasp}"), tmp, plan, coupled, traj)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    tmp.replace(path)
    return path


def _write(rec: rr.RecordingStream, tmp: Path, plan: Plan, coupled: CoupledModel, traj: Trajectory) -> None:
    model = coupled.model
    rec.save(str(tmp))
    times = rr.TimeColumn("time", duration=traj.times)
    n = len(traj.times)

    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    template_geom = model.geom("template_geom").id
    tpose = coupled.template.pose
    rec.log(
        "world/template", rr.Transform3D(translation=tpose.position, quaternion=_xyzw(tpose.quaternion)[0]), static=True
    )
    _log_geom(rec, "world/template/shape", model, template_geom, TEMPLATE_COLOR)

    replay = _replay(coupled, traj)
    root = model.body(ROOT_BODY).id
    hand_bodies = [b for b in range(model.nbody) if model.body_rootid[b] == root]
    for b in hand_bodies:
        name = model.body(b).name
        rec.send_columns(
            f"world/hand/{name}",
            indexes=[times],
            columns=rr.Transform3D.columns(translation=replay["xpos"][:, b], quaternion=_xyzw(replay["xquat"][:, b])),
        )
        for g in range(model.ngeom):
            if model.geom_bodyid[g] == b:
                _log_geom(rec, f"world/hand/{name}/{model.geom(g).name}", model, g, HAND_COLOR)

    parts = coupled.parts
    term_sites = [model.site(a.terminal_site).id for a in parts.attractions]
    hand_sites = [model.site(a.site).id for a in parts.attractions]
    rec.send_columns(
        "world/terminals",
        indexes=[times],
        columns=rr.Points3D.columns(positions=replay["site"][:, term_sites].reshape(-1, 3)).partition(
            [len(term_sites)] * n
        ),
    )
    rec.log("world/terminals", rr.Points3D.from_fields(colors=[TERMINAL_COLOR], radii=[0.003]), static=True)
    strips = np.stack([replay["site"][:, hand_sites], replay["site"][:, term_sites]], axis=2)  # (n, na, 2, 3)
    rec.send_columns(
        "world/elements/contractive",
        indexes=[times],
        columns=rr.LineStrips3D.columns(strips=list(strips.reshape(-1, 2, 3))).partition([len(hand_sites)] * n),
    )
    rec.log("world/elements/contractive", rr.LineStrips3D.from_fields(colors=[CONTRACTIVE_COLOR]), static=True)
    rep_sites = coupled.table.rep_site
    rep_pos = replay["site"][:, rep_sites]
    feet = _core_points(coupled, rep_pos.reshape(-1, 3)).reshape(rep_pos.shape)
    rstrips = np.stack([feet, rep_pos], axis=2)
    rec.send_columns(
        "world/elements/repulsive",
        indexes=[times],
        columns=rr.LineStrips3D.columns(strips=list(rstrips.reshape(-1, 2, 3))).partition([len(rep_sites)] * n),
    )
    rec.log("world/elements/repulsive", rr.LineStrips3D.from_fields(colors=[REPULSIVE_COLOR]), static=True)

    for j, name in enumerate(JOINT_NAMES):
        rec.send_columns(f"joints/{name}", indexes=[times], columns=rr.Scalars.columns(scalars=plan.q[:, j]))
    p = coupled.params
    for a in parts.attractions:
        t = model.tendon(a.name).id
        tension = -force_laws.contractive_force(
            replay["ten_length"][:, t], replay["ten_velocity"][:, t], a.stiffness, p.c0, p.c1, p.d
        )
        rec.send_columns(f"forces/contractive/{a.name}", indexes=[times], columns=rr.Scalars.columns(scalars=tension))
    table = coupled.table
    dist = np.linalg.norm(rep_pos - feet, axis=2)
    push = force_laws.repulsive_force(
        dist, replay["rate"], table.rep_rest, table.rep_k, table.rep_cmax, table.rep_gamma
    )
    for j, rep in enumerate(parts.repulsions):
        rec.send_columns(
            f"forces/repulsive/{rep.site}", indexes=[times], columns=rr.Scalars.columns(scalars=push[:, j])
        )
    rec.flush()


FORCE_SCALE = 0.01
"""[m/N] length of a contact force arrow per newton."""
OBJECT_COLOR = (240, 160, 50)
CONTACT_COLOR = (250, 230, 30)


def record_execution(world: World, states: np.ndarray, dt: float, outcome: Outcome, path: str | Path) -> Path:
    """Write a Rerun recording of an execution on the physical world.

    Args:
        world: the world it ran in.
        states: full physics states (T, nstate), one every ``dt`` seconds.
        dt: time between states [s].
        outcome: the outcome, logged as text.
        path: output .rrd file.
    """
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        _write_execution(rr.RecordingStream("vmgrasp", recording_id="execution"), tmp, world, states, dt, outcome)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    tmp.replace(path)
    return path


def _write_execution(
    rec: rr.RecordingStream, tmp: Path, world: World, states: np.ndarray, dt: float, outcome: Outcome
) -> None:
    model = world.model
    rec.save(str(tmp))
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    n = len(states)
    times = rr.TimeColumn("time", duration=np.arange(n) * dt)
    data = mujoco.MjData(model)
    xpos = np.zeros((n, model.nbody, 3))
    xquat = np.zeros((n, model.nbody, 4))
    points: list[np.ndarray] = []
    arrows: list[np.ndarray] = []
    frame = np.zeros(6)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    for k in range(n):
        mujoco.mj_setState(model, data, states[k], spec)
        mujoco.mj_forward(model, data)
        xpos[k], xquat[k] = data.xpos, data.xquat
        pts, vec = [], []
        for i in range(data.ncon):
            c = data.contact[i]
            if world.object_body not in (model.geom_bodyid[c.geom1], model.geom_bodyid[c.geom2]):
                continue
            mujoco.mj_contactForce(model, data, i, frame)
            pts.append(c.pos.copy())
            vec.append(c.frame[:3] * frame[0] * FORCE_SCALE)
        points.append(np.array(pts).reshape(-1, 3))
        arrows.append(np.array(vec).reshape(-1, 3))
    bodies = sorted(set(world.finger_of_body) | {world.object_body})
    for b in bodies:
        name = "object" if b == world.object_body else f"hand/{model.body(b).name}"
        rec.send_columns(
            f"world/{name}",
            indexes=[times],
            columns=rr.Transform3D.columns(translation=xpos[:, b], quaternion=_xyzw(xquat[:, b])),
        )
        color = OBJECT_COLOR if b == world.object_body else HAND_COLOR
        for g in range(model.ngeom):
            if model.geom_bodyid[g] == b:
                _log_geom(rec, f"world/{name}/{model.geom(g).name}", model, g, color)
    for g in world.support_geoms:
        rec.log(
            f"world/support/{model.geom(g).name}",
            rr.Transform3D(translation=model.geom_pos[g], quaternion=_xyzw(model.geom_quat[g])[0]),
            static=True,
        )
        shape = _shape(model, g, (120, 120, 130))
        if shape is not None:
            rec.log(f"world/support/{model.geom(g).name}", shape, static=True)
    counts = [len(p) for p in points]
    rec.send_columns(
        "world/contacts/points",
        indexes=[times],
        columns=rr.Points3D.columns(positions=np.concatenate(points)).partition(counts),
    )
    rec.log("world/contacts/points", rr.Points3D.from_fields(colors=[CONTACT_COLOR], radii=[0.002]), static=True)
    rec.send_columns(
        "world/contacts/forces",
        indexes=[times],
        columns=rr.Arrows3D.columns(vectors=np.concatenate(arrows), origins=np.concatenate(points)).partition(counts),
    )
    rec.log("world/contacts/forces", rr.Arrows3D.from_fields(colors=[CONTACT_COLOR]), static=True)
    text = "\n".join(f"{k}: {v}" for k, v in outcome.to_dict().items())
    rec.log("outcome", rr.TextDocument(text), static=True)
    rec.flush()
