"""The reach: the open hand carried by the arm from a retracted pose to the pre-grasp.

The judge starts every execution at the plan's pre-grasp; a real arm must first get the
open hand there. The reach is a straight line of the hand's root (the welded forearm),
the hand in the plan's open posture, from ``distance`` back along ``direction`` to the
pre-grasp, checked in ``step`` increments against the object and its support: a hand geom
closer than ``contact`` to either is a collision, and a reach that collides fails.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from vmgrasp.execution.world import World
from vmgrasp.hand import JOINT_NAMES


@dataclass(frozen=True)
class ReachSettings:
    """The reach's numbers.

    Attributes:
        distance: [m] how far back along the approach the reach starts (the retracted pose).
        step: [m] spacing of the checked poses along the path.
        contact: [m] a hand geom nearer than this to the object or support collides.
    """

    distance: float = 0.15
    step: float = 0.005
    contact: float = 0.0


@dataclass(frozen=True)
class ReachCollision:
    """The first collision along a reach.

    Attributes:
        hand_geom: the hand geom that collides.
        other_geom: the object's or the support's geom it meets.
        before: [m] how far before the pre-grasp it happens.
        depth: [m] the overlap there (negative distance).
    """

    hand_geom: str
    other_geom: str
    before: float
    depth: float

    def describe(self) -> str:
        """One line."""
        return (f"the reach collides {self.before * 100:.1f} cm before the pre-grasp: {self.hand_geom} "
                f"meets {self.other_geom} ({self.depth * 1000:.1f} mm)")  # fmt: skip


def reach_collision(
    world: World, q0: Sequence[float], direction: Sequence[float], settings: ReachSettings | None = None
) -> ReachCollision | None:
    """The first collision of the open hand on its way to the pre-grasp, or None.

    Args:
        world: the physical world, its hand at the pre-grasp.
        q0: the open hand's 24 joint angles [rad] (JOINT_NAMES order).
        direction: the approach's retreat direction in the world (from the pre-grasp
            towards the retracted pose; normalised here).
        settings: the reach's numbers.

    Returns:
        The collision nearest to the retracted pose (the first met), or None. The
        pre-grasp itself is not checked here: the judge's start check does that.
    """
    s = settings or ReachSettings()
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    model = world.model
    data = mujoco.MjData(model)
    for j, name in enumerate(JOINT_NAMES):
        data.qpos[model.joint(name).qposadr[0]] = q0[j]
    root = model.joint("rh_root").qposadr[0]
    start = data.qpos[root : root + 3].copy()
    fromto = np.zeros(6)
    others = world.object_geoms + world.support_geoms
    for before in np.arange(s.distance, s.step / 2, -s.step):
        data.qpos[root : root + 3] = start + before * d
        mujoco.mj_kinematics(model, data)
        for g in world.hand_geoms:
            for other in others:
                dist = mujoco.mj_geomDistance(model, data, g, other, s.contact + 0.001, fromto)
                if dist < s.contact:
                    return ReachCollision(model.geom(g).name, model.geom(other).name, float(before), float(-dist))
    return None
