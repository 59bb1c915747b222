"""Planning: the coupled model (virtual hand + virtual mechanism), the mechanisms, the
force laws and their callbacks, and the planner that steps the coupled system."""

from __future__ import annotations

from vmgrasp.planning.export import export_mjcf
from vmgrasp.planning.planner import PlanningRun, plan, plan_run, replan

__all__ = ["PlanningRun", "export_mjcf", "plan", "plan_run", "replan"]
