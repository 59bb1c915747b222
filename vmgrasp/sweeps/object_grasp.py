"""One everyday object grasped end to end: fit a template to its mesh, plan for the
template, execute the plan on the mesh (not the template) and judge it.

This composes the stages, so it lives above them: vmgrasp.objects (meshes, fitting) never
plans, and the judge knows only the plan and the object.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from vmgrasp.errors import PlanningError
from vmgrasp.execution import ExecutionTrace, evaluate, evaluate_traced
from vmgrasp.execution.protocols import ShakeTest, get_protocol
from vmgrasp.objects import EverydayObject, TemplateCandidate, fit_template, load
from vmgrasp.outcome import Outcome
from vmgrasp.plan_file import Plan
from vmgrasp.planning import plan as make_plan
from vmgrasp.poses import Pose


@dataclass(frozen=True)
class ObjectGrasp:
    """The result of :func:`grasp_object`.

    Attributes:
        name: the object's name.
        template: the fitted template candidate that was planned for.
        plan: the plan (None when no plan could be made: the reason is the outcome's).
        outcome: the judge's outcome on the mesh.
    """

    name: str
    template: TemplateCandidate
    plan: Plan | None
    outcome: Outcome

    @property
    def success(self) -> bool:
        """Whether the object was held under the protocol."""
        return self.outcome.success

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: the object, the fitted template, and the outcome's fields."""
        return {"object": self.name, "template": self.template.to_dict(), **self.outcome.to_dict()}


def grasp_object(
    obj: EverydayObject | str | Path,
    *,
    kind: str | None = None,
    protocol: str = "lift",
    pose: Pose | None = None,
    friction: float = 1.0,
) -> ObjectGrasp:
    """Fit, plan and execute one object (as shipped, resting on a table at ``pose``).

    Args:
        obj: a shipped object's name, a mesh file or folder of pieces, or a loaded object.
        kind: force the template kind (default: the fit's best).
        protocol: the judge's protocol.
        pose: the object's frame in the world (default: as shipped, at the origin).
        friction: the object's friction coefficient.

    Returns:
        The result. A template the hand cannot grasp is a ``failure``, and a plan that
        cannot be made (the open hand would start inside the template) is ``invalid``,
        each with its reason: the judge says no, it does not refuse to look.
    """
    return grasp_object_traced(obj, kind=kind, protocol=protocol, pose=pose, friction=friction, trace=False)[0]


def grasp_object_traced(
    obj: EverydayObject | str | Path,
    *,
    kind: str | None = None,
    protocol: str = "lift",
    pose: Pose | None = None,
    friction: float = 1.0,
    trace: bool = True,
) -> tuple[ObjectGrasp, ExecutionTrace | None]:
    """As :func:`grasp_object`, with the execution's trace for a recording (None when
    nothing was executed, or when ``trace`` is False)."""
    proto = get_protocol(protocol)
    if not isinstance(obj, EverydayObject):
        obj = load(obj)
    pose = pose if pose is not None else Pose()
    candidate = fit_template(obj.mesh(), kind=kind).best
    shakes = 0 if isinstance(proto.test, ShakeTest) else None

    def refused(status: str, reason: str) -> tuple[ObjectGrasp, None]:
        outcome = Outcome(protocol=proto.name, status=status, reason=reason, shakes_passed=shakes)
        return ObjectGrasp(obj.name, candidate, None, outcome), None

    if not candidate.graspable:
        why = candidate.reason.split("; ")[-1].removeprefix("not graspable: ")
        return refused("failure", f"the fitted {candidate.kind} is outside what the hand can grasp: {why}")
    template = candidate.template()
    template = template.with_pose(pose.compose(template.pose))
    try:
        plan = make_plan(template)
    except PlanningError as exc:
        return refused("invalid", f"no plan: {exc}")
    real = obj.real_object(pose, friction=friction)
    if not trace:
        return ObjectGrasp(obj.name, candidate, plan, evaluate(plan, real, protocol=protocol)), None
    run = evaluate_traced(plan, real, protocol=protocol)
    return ObjectGrasp(obj.name, candidate, plan, run.outcome), run
