"""Whether an object rests on its support unaided: the object alone in the judge's world
(the same physics, its support, the hand out of reach), simulated for a moment.

The placement rule puts objects at a table's edge, one end overhanging it; whether that
holds without the hand is physics the judge's engine answers best (an object of several
convex pieces rests on the pieces that touch the table, not on its overall hull).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from vmgrasp.execution.objects import RealObject
from vmgrasp.execution.world import build_world
from vmgrasp.poses import Pose

AWAY = Pose((0.0, 0.0, 2.0))
"""Where the (contact-less) hand waits while the object rests: 2 m above the origin."""


@dataclass(frozen=True)
class RestMotion:
    """How an object moved, left alone on its support.

    Attributes:
        displacement: [m] of its frame's origin (a mesh's own origin) after the time.
        rotation: [deg] after the time.
    """

    displacement: float
    rotation: float


def rest_motion(obj: RealObject, seconds: float = 1.0) -> RestMotion:
    """Simulate ``obj`` on its support (``obj.support``, or its table) for ``seconds`` [s],
    with gravity and nothing else touching it, in the judge's world.

    Raises:
        TemplateError: MuJoCo refuses the object (vmgrasp.execution.world.build_world).
    """
    world = build_world(AWAY, obj)
    model = world.model
    for g in world.hand_geoms:
        model.geom_contype[g] = 0
        model.geom_conaffinity[g] = 0
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    body = world.object_body
    p0, q0 = data.xpos[body].copy(), data.xquat[body].copy()
    mujoco.mj_step(model, data, nstep=max(1, round(seconds / model.opt.timestep)))
    turn = np.zeros(3)
    mujoco.mju_subQuat(turn, data.xquat[body], q0)
    return RestMotion(float(np.linalg.norm(data.xpos[body] - p0)), float(np.degrees(np.linalg.norm(turn))))
