"""Rerun recordings of executions on the physical world.

Entity paths:
    world/hand/<body>, world/object, world/support/<geom>  geometry over time
    world/contacts/points, world/contacts/forces          contact points and force arrows [N -> m]
    outcome                                               the outcome as text
Time runs on the timeline ``time`` (simulated seconds).
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import rerun as rr

from vmgrasp.execution.evaluate import ExecutionTrace
from vmgrasp.viz.geometry import HAND_COLOR, log_geom, shape_of, write_recording, xyzw

FORCE_SCALE = 0.01
"""[m/N] length of a contact force arrow per newton."""
OBJECT_COLOR = (240, 160, 50)
CONTACT_COLOR = (250, 230, 30)


def record_execution(trace: ExecutionTrace, path: str | Path) -> Path:
    """Write a Rerun recording of an execution (vmgrasp.execution.evaluate_traced) to
    ``path`` (an .rrd file), atomically."""
    return write_recording(path, "execution", lambda rec: log_execution(rec, trace))


def log_execution(rec: rr.RecordingStream, trace: ExecutionTrace) -> None:
    """Log an execution's geometry, contacts and outcome to ``rec`` (entity paths above)."""
    world, states, dt, outcome = trace.world, trace.states, trace.dt, trace.outcome
    model = world.model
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
            columns=rr.Transform3D.columns(translation=xpos[:, b], quaternion=xyzw(xquat[:, b])),
        )
        color = OBJECT_COLOR if b == world.object_body else HAND_COLOR
        for g in range(model.ngeom):
            if model.geom_bodyid[g] == b:
                log_geom(rec, f"world/{name}/{model.geom(g).name}", model, g, color)
    for g in world.support_geoms:
        rec.log(
            f"world/support/{model.geom(g).name}",
            rr.Transform3D(translation=model.geom_pos[g], quaternion=xyzw(model.geom_quat[g])[0]),
            static=True,
        )
        shape = shape_of(model, g, (120, 120, 130))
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
