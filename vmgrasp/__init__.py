"""vmgrasp: robust closing motions for the Shadow Hand by grasping by interconnection.

The virtual hand is coupled to a virtual mechanism built from a coarse template
(cylinder, sphere, flat box); simulating the coupled system in MuJoCo gives the joint
trajectory q(t) that the real hand tracks without feedback.
"""

from __future__ import annotations

__version__ = "0.1.0"

from vmgrasp.errors import (
    ParameterError,
    PlanFileError,
    PlanningError,
    TemplateError,
    UnknownNameError,
    VmgraspError,
)
from vmgrasp.execution import Case, evaluate, evaluate_many
from vmgrasp.objects import MeshShape, RealObject, object_from_template
from vmgrasp.outcome import Outcome
from vmgrasp.params import GRASP_TYPES, Params, default_params
from vmgrasp.plan import Plan
from vmgrasp.planner import plan
from vmgrasp.poses import Pose
from vmgrasp.templates import Cylinder, FlatBox, Sphere, Template, make_template

load_plan = Plan.load

__all__ = [
    "GRASP_TYPES",
    "Case",
    "Cylinder",
    "FlatBox",
    "MeshShape",
    "Outcome",
    "ParameterError",
    "Params",
    "Plan",
    "PlanFileError",
    "PlanningError",
    "Pose",
    "RealObject",
    "Sphere",
    "Template",
    "TemplateError",
    "UnknownNameError",
    "VmgraspError",
    "__version__",
    "default_params",
    "evaluate",
    "evaluate_many",
    "load_plan",
    "make_template",
    "object_from_template",
    "plan",
]
