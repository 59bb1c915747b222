"""vmgrasp: robust closing motions for the Shadow Hand by grasping by interconnection.

The virtual hand is coupled to a virtual mechanism built from a coarse template
(cylinder, sphere, flat box); simulating the coupled system in MuJoCo gives the joint
trajectory q(t) that the real hand tracks without feedback.

The public names below are loaded lazily (PEP 562), so that importing one subpackage
(``vmgrasp.execution``, the judge) loads nothing of another (``vmgrasp.planning``).

Subpackages:
    vmgrasp.grasps      the registry: one entry per grasp type, pre-grasp configurations
    vmgrasp.planning    coupled model, mechanisms, force laws, callbacks, the planner
    vmgrasp.execution   physical hand, world, objects, protocols, evaluation
    vmgrasp.sweeps      robustness sweeps: trials, resumable runner, tolerances, report
    vmgrasp.viz         Rerun recordings of plans and executions
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

_EXPORTS = {
    "VmgraspError": "vmgrasp.errors",
    "TemplateError": "vmgrasp.errors",
    "ParameterError": "vmgrasp.errors",
    "PlanFileError": "vmgrasp.errors",
    "PlanningError": "vmgrasp.errors",
    "UnknownNameError": "vmgrasp.errors",
    "Pose": "vmgrasp.poses",
    "Template": "vmgrasp.templates",
    "Cylinder": "vmgrasp.templates",
    "Sphere": "vmgrasp.templates",
    "FlatBox": "vmgrasp.templates",
    "make_template": "vmgrasp.templates",
    "Params": "vmgrasp.params",
    "Plan": "vmgrasp.plan_file",
    "load_plan": "vmgrasp.plan_file",
    "retimed": "vmgrasp.retiming",
    "paced": "vmgrasp.retiming",
    "Outcome": "vmgrasp.outcome",
    "GRASP_TYPES": "vmgrasp.grasps",
    "default_params": "vmgrasp.grasps",
    "plan": "vmgrasp.planning",
    "replan": "vmgrasp.planning",
    "Case": "vmgrasp.execution",
    "evaluate": "vmgrasp.execution",
    "evaluate_many": "vmgrasp.execution",
    "MeshShape": "vmgrasp.execution",
    "RealObject": "vmgrasp.execution",
    "object_from_template": "vmgrasp.execution",
    "TableEdge": "vmgrasp.execution",
    "fit_template": "vmgrasp.objects",
    "grasp_object": "vmgrasp.sweeps.object_grasp",
    "place": "vmgrasp.sweeps.placement",
    "run_objects": "vmgrasp.sweeps.object_run",
    "run_trial": "vmgrasp.sweeps.pipeline",
    "DepthCamera": "vmgrasp.perception",
    "fit_cloud": "vmgrasp.perception",
}

__all__ = sorted([*_EXPORTS, "__version__"])


_SUBPACKAGES = ("execution", "grasps", "objects", "perception", "planning", "sweeps", "viz")
"""Subpackages reachable as attributes (``vmgrasp.objects.load``), imported on first use."""


def __getattr__(name: str) -> Any:
    if name in _SUBPACKAGES:
        value = importlib.import_module(f"vmgrasp.{name}")
        globals()[name] = value
        return value
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'vmgrasp' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_EXPORTS])
