"""Measuring a plan: replay the sampled states through MuJoCo and compute its diagnostics."""

from __future__ import annotations

from typing import TYPE_CHECKING

import mujoco
import numpy as np

from vmgrasp.diagnostics import Diagnostics
from vmgrasp.hand import COUPLED_FINGERS, JOINT_NAMES
from vmgrasp.planning import force_laws
from vmgrasp.trajectory import Trajectory

if TYPE_CHECKING:
    from vmgrasp.planning.coupled_model import CoupledModel

ARRIVAL_GAP = 0.001
"""An attracted point has arrived when its skin is within this distance [m] of the surface."""


def repulsion_energy(coupled: CoupledModel, data: mujoco.MjData) -> float:
    """Potential [J] stored in the virtual object's ReLU springs."""
    table = coupled.table
    dist = coupled.parts.core.distance(data.site_xpos[table.rep_site])
    return float(np.sum(force_laws.relu_spring_energy(dist, table.rep_rest, table.rep_k)))


def compute_diagnostics(coupled: CoupledModel, traj: Trajectory, *, backend: str) -> Diagnostics:
    """Replay the trajectory and measure it.

    Only the MuJoCo calls run per sample (kinematics, energies); the site positions are
    gathered and every distance, gap and energy is computed on all samples at once.
    """
    model = coupled.model
    data = mujoco.MjData(model)
    parts = coupled.parts
    core = parts.core
    table = coupled.table
    att_sites = np.array([model.site(a.site).id for a in parts.attractions], dtype=np.int64)
    att_skin = np.array([a.skin for a in parts.attractions])
    rep_sites = table.rep_site
    n = len(traj.times)
    att_pos = np.zeros((n, len(att_sites), 3))
    rep_pos = np.zeros((n, len(rep_sites), 3))
    mujoco_energy = np.zeros(n)
    for k in range(n):
        data.qpos[:] = traj.qpos[k]
        data.qvel[:] = traj.qvel[k]
        mujoco.mj_fwdPosition(model, data)
        mujoco.mj_fwdVelocity(model, data)
        mujoco.mj_energyPos(model, data)
        mujoco.mj_energyVel(model, data)
        mujoco_energy[k] = data.energy[0] + data.energy[1]
        att_pos[k] = data.site_xpos[att_sites]
        rep_pos[k] = data.site_xpos[rep_sites]
    rep_dist = core.distance(rep_pos)  # (n, nrep)
    energies = mujoco_energy + np.sum(force_laws.relu_spring_energy(rep_dist, table.rep_rest, table.rep_k), axis=1)
    all_gaps = core.distance(att_pos) - core.surface - att_skin  # (n, natt)
    arrived = all_gaps <= ARRIVAL_GAP
    first = np.argmax(arrived, axis=0)
    arrival: dict[str, float | None] = {
        a.site: float(traj.times[first[i]]) if arrived[first[i], i] else None for i, a in enumerate(parts.attractions)
    }
    violation = max(0.0, float(np.max(table.rep_rest - rep_dist, initial=0.0)))
    gaps, rep_dist = all_gaps[-1], rep_dist[-1]
    final_gap = {a.site: float(g) for a, g in zip(parts.attractions, gaps, strict=True)}
    penetration: dict[str, float] = {}
    for rep, dist in zip(parts.repulsions, rep_dist, strict=True):
        depth = max(0.0, core.surface + rep.skin - float(dist))
        penetration[rep.finger] = max(penetration.get(rep.finger, 0.0), depth)
    q = coupled.hand_q(traj.qpos)
    idx = {n: i for i, n in enumerate(JOINT_NAMES)}
    j1_over_j2 = max(float(np.max(q[:, idx[f"rh_{f}J1"]] - q[:, idx[f"rh_{f}J2"]])) for f in COUPLED_FINGERS)
    growth = float(np.max(np.diff(energies), initial=0.0))
    return Diagnostics(
        settled=traj.settled,
        closure_time=float(traj.times[-1]),
        compute_time=0.0,
        step_time=traj.wall_time,
        steps=traj.steps,
        final_gap=final_gap,
        penetration=penetration,
        rest_violation=violation,
        arrival_time=arrival,
        energy_initial=float(energies[0]),
        energy_final=float(energies[-1]),
        energy_growth=growth,
        j1_over_j2=j1_over_j2,
        backend=backend,
    )
