"""Rerun recordings of plans and executions: the only subpackage that imports rerun."""

from __future__ import annotations

from vmgrasp.viz.execution_recording import record_execution
from vmgrasp.viz.pipeline_recording import record_pipeline
from vmgrasp.viz.plan_recording import record_plan

__all__ = ["record_execution", "record_pipeline", "record_plan"]
