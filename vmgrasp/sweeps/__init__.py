"""Robustness sweeps: the trial grids (from the grasp registry), the resumable runner and
its results table, tolerance intervals, charts and the report."""

from __future__ import annotations

from vmgrasp.sweeps.run import SweepOutputs, sweep
from vmgrasp.sweeps.table import SweepError

__all__ = ["SweepError", "SweepOutputs", "sweep"]
