"""The control callback in plain numpy: every element evaluated at once per step.

This is the readable reference of what the native callback (vmgrasp.native_callback)
computes; both write the same two MuJoCo inputs: ``ctrl`` of the contractive tendons'
actuators and ``xfrc_applied`` of the bodies that carry repelled points. MuJoCo then
applies J^T F for both.
"""

from __future__ import annotations

import mujoco
import numpy as np

from vmgrasp.planning import force_laws
from vmgrasp.planning.element_table import ElementTable
from vmgrasp.planning.mechanisms.base import CORE_LINE, CORE_POINT


def repulsion_geometry(
    table: ElementTable, data: mujoco.MjData
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Positions, unit directions n = z/|z|, distances |z| and rates d|z|/dt of the repelled points."""
    p = data.site_xpos[table.rep_site]
    rel = p - table.rep_origin
    along = np.einsum("ij,ij->i", rel, table.rep_dir)
    line = rel - along[:, None] * table.rep_dir
    plane = along[:, None] * table.rep_dir
    kind = table.rep_kind[:, None]
    z = np.where(kind == CORE_POINT, rel, np.where(kind == CORE_LINE, line, plane))
    dist = np.linalg.norm(z, axis=1)
    n = z / np.maximum(dist, 1e-12)[:, None]
    cvel = data.cvel[table.rep_body]
    arm = p - data.subtree_com[table.rep_root]
    vel = cvel[:, 3:] + np.cross(cvel[:, :3], arm)
    rate = np.einsum("ij,ij->i", vel, n)
    return p, n, dist, rate


def apply_virtual_forces(model: mujoco.MjModel, data: mujoco.MjData, table: ElementTable) -> None:
    """Write the nonlinear parts of every element's force into ``data`` (ctrl, xfrc_applied)."""
    length = data.ten_length[table.att_tendon]
    velocity = data.ten_velocity[table.att_tendon]
    data.ctrl[table.att_actuator] = -table.att_c1 * np.exp(-length / table.att_tau) * velocity
    if table.n_repulsions == 0:
        return
    p, n, dist, rate = repulsion_geometry(table, data)
    f = force_laws.repulsive_force(dist, rate, table.rep_rest, table.rep_k, table.rep_cmax, table.rep_gamma)
    force = f[:, None] * n
    torque = np.cross(p - data.xipos[table.rep_body], force)
    data.xfrc_applied[table.rep_body] = 0.0
    np.add.at(data.xfrc_applied, table.rep_body, np.hstack([force, torque]))


def make_numpy_callback(table: ElementTable):
    """A Python callable ``cb(model, data)`` for ``mujoco.set_mjcb_control``."""

    def callback(model: mujoco.MjModel, data: mujoco.MjData) -> None:
        apply_virtual_forces(model, data, table)

    return callback
