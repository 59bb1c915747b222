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


def total_energy(coupled: CoupledModel, data: mujoco.MjData) -> float:
    """Kinetic energy plus every spring potential [J] at the state in ``data`` (after mj_forward)."""
    return float(data.energy[0] + data.energy[1]) + repulsion_energy(coupled, data)


def compute_diagnostics(coupled: CoupledModel, traj: Trajectory, *, backend: str) -> Diagnostics:
    """Replay the trajectory and measure it."""
    model = coupled.model
    data = mujoco.MjData(model)
    parts = coupled.parts
    core = parts.core
    att_sites = [model.site(a.site).id for a in parts.attractions]
    att_skin = np.array([a.skin for a in parts.attractions])
    rep_sites = coupled.table.rep_site
    rep_rest = coupled.table.rep_rest
    energies = np.zeros(len(traj.times))
    arrival: dict[str, float | None] = {a.site: None for a in parts.attractions}
    violation = 0.0
    for k, t in enumerate(traj.times):
        data.qpos[:] = traj.qpos[k]
        data.qvel[:] = traj.qvel[k]
        mujoco.mj_fwdPosition(model, data)
        mujoco.mj_fwdVelocity(model, data)
        mujoco.mj_energyPos(model, data)
        mujoco.mj_energyVel(model, data)
        energies[k] = total_energy(coupled, data)
        gaps = core.distance(data.site_xpos[att_sites]) - core.surface - att_skin
        for a, gap in zip(parts.attractions, gaps, strict=True):
            if arrival[a.site] is None and gap <= ARRIVAL_GAP:
                arrival[a.site] = float(t)
        rep_dist = core.distance(data.site_xpos[rep_sites])
        violation = max(violation, float(np.max(rep_rest - rep_dist, initial=0.0)))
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
