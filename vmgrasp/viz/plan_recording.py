"""Rerun recordings of plans.

Entity paths:
    world/template                the template (static)
    world/hand/<body>             each hand body's pose over time; its geoms as children (static)
    world/terminals               the sliding terminals' sites over time
    world/elements/contractive    one line per contractive spring, hand site -> terminal (red)
    world/elements/repulsive      one line per repelled point, core -> site (blue)
    joints/<joint>                joint angles [rad] over time
    forces/contractive/<name>     tension [N] of each contractive spring (positive: pulling)
    forces/repulsive/<site>       push [N] of each repelled point's ReLU spring and damper
Time runs on the timeline ``time``: the plan's seconds (the simulated ones, or the paced
ones where ``Params.pace_floor`` ran slow stretches faster; the forces are the simulation's).
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import rerun as rr

from vmgrasp.hand import JOINT_NAMES, ROOT_BODY
from vmgrasp.planning import force_laws
from vmgrasp.planning.coupled_model import CoupledModel
from vmgrasp.planning.mechanisms.base import CORE_LINE, CORE_PLANE, CORE_POINT
from vmgrasp.planning.numpy_callback import repulsion_geometry
from vmgrasp.planning.planner import PlanningRun
from vmgrasp.trajectory import Trajectory
from vmgrasp.viz.geometry import HAND_COLOR, log_geom, write_recording, xyzw

CONTRACTIVE_COLOR = (230, 40, 40)
REPULSIVE_COLOR = (40, 90, 230)
TEMPLATE_COLOR = (240, 160, 50, 90)
TERMINAL_COLOR = (30, 200, 60)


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


def record_plan(run: PlanningRun, path: str | Path) -> Path:
    """Write a Rerun recording of a plan to ``path`` (an .rrd file), atomically.

    Args:
        run: the plan with its coupled model and trajectory (vmgrasp.planning.plan_run).
        path: output file.
    """
    return write_recording(path, f"plan-{run.plan.grasp}", lambda rec: _write(rec, run))


def _write(rec: rr.RecordingStream, run: PlanningRun) -> None:
    plan, coupled, traj = run.plan, run.coupled, run.trajectory
    model = coupled.model
    times = rr.TimeColumn("time", duration=traj.times)
    n = len(traj.times)

    template_geom = model.geom("template_geom").id
    tpose = coupled.template.pose
    rec.log(
        "world/template", rr.Transform3D(translation=tpose.position, quaternion=xyzw(tpose.quaternion)[0]), static=True
    )
    log_geom(rec, "world/template/shape", model, template_geom, TEMPLATE_COLOR)

    replay = _replay(coupled, traj)
    root = model.body(ROOT_BODY).id
    hand_bodies = [b for b in range(model.nbody) if model.body_rootid[b] == root]
    for b in hand_bodies:
        name = model.body(b).name
        rec.send_columns(
            f"world/hand/{name}",
            indexes=[times],
            columns=rr.Transform3D.columns(translation=replay["xpos"][:, b], quaternion=xyzw(replay["xquat"][:, b])),
        )
        for g in range(model.ngeom):
            if model.geom_bodyid[g] == b:
                log_geom(rec, f"world/hand/{name}/{model.geom(g).name}", model, g, HAND_COLOR)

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
