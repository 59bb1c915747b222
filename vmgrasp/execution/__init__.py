"""Execution: the physical world that judges a plan (real hand with servos, real object,
its support), the protocols, and batched open-loop evaluation.

It knows only the plan file's contents, the hand and the object: it imports nothing of
vmgrasp.planning or vmgrasp.grasps (a test and an import contract check this), so a
planner bug cannot hide in the judge.
"""

from __future__ import annotations

from vmgrasp.execution.closure import ClosureMotion, closure_motion
from vmgrasp.execution.evaluate import Case, ExecutionTrace, evaluate, evaluate_many, evaluate_traced
from vmgrasp.execution.objects import MeshShape, RealObject, TableEdge, object_from_template, perturbation
from vmgrasp.execution.protocols import PROTOCOLS, Protocol, get_protocol

__all__ = [
    "PROTOCOLS",
    "Case",
    "ClosureMotion",
    "ExecutionTrace",
    "MeshShape",
    "Protocol",
    "RealObject",
    "TableEdge",
    "closure_motion",
    "evaluate",
    "evaluate_many",
    "evaluate_traced",
    "get_protocol",
    "object_from_template",
    "perturbation",
]
