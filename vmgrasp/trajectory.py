"""Trajectory: the raw result of a planning simulation (plain data)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Trajectory:
    """The states of the coupled model, sampled every 1 / ``sample_rate`` of the simulation.

    Attributes:
        times: sample times [s], shape (T,): the simulation's, or the plan's where
            ``Params.pace_floor`` paced its slow stretches (vmgrasp.planning.planner.
            paced_trajectory; the states stay the simulation's).
        qpos: full coupled-model positions, shape (T, nq).
        qvel: full coupled-model velocities, shape (T, nv).
        settled: whether the settling criterion was met before the time limit.
        steps: simulation steps taken.
        wall_time: wall-clock time [s] of the stepping alone.
    """

    times: np.ndarray
    qpos: np.ndarray
    qvel: np.ndarray
    settled: bool
    steps: int
    wall_time: float
