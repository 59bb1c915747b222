"""What the camera sees: the objects on a table, with no hand (the arm waits outside the
view while the picture is taken, as a real setup would retract it)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco

from vmgrasp.errors import TemplateError
from vmgrasp.execution.objects import RealObject
from vmgrasp.execution.world import add_object_body


@dataclass(frozen=True)
class Table:
    """The table the objects stand on.

    Attributes:
        centre: [m] (x, y) of the table top's centre.
        size: [m] (x, y) of the table top.
        height: [m] world z of the table top (default: the lowest object's lowest point).
    """

    centre: tuple[float, float] = (0.0, 0.0)
    size: tuple[float, float] = (1.2, 0.8)
    height: float | None = None


def camera_scene(objects: Sequence[RealObject], table: Table | None = None) -> mujoco.MjModel:
    """Compile a scene of ``objects`` (each at its pose) on ``table``, for ray casting.

    Raises:
        TemplateError: when an object cannot be compiled (a degenerate mesh, say).
    """
    table = table or Table()
    spec = mujoco.MjSpec()
    spec.modelname = "vmgrasp_camera_scene"
    for k, obj in enumerate(objects):
        add_object_body(spec, obj, name=f"object{k}" if k else "object")
    z_top = table.height
    if z_top is None:
        z_top = min((obj.shape.lowest_z() for obj in objects), default=0.0)
    spec.worldbody.add_geom(
        name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=[table.size[0] / 2, table.size[1] / 2, 0.02],
        pos=[table.centre[0], table.centre[1], z_top - 0.02],
    )  # fmt: skip
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05], pos=[0, 0, z_top - 0.75])
    try:
        return spec.compile()
    except ValueError as exc:
        raise TemplateError(f"the scene cannot be compiled: {str(exc).splitlines()[0]}") from None

