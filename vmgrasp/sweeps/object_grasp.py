"""One everyday object grasped end to end: fit a template to its mesh, place the grasp
(vmgrasp.sweeps.placement), plan for the template, execute the plan on the mesh (not the
template) on its support and judge it.

This composes the stages, so it lives above them: vmgrasp.objects (meshes, fitting) never
plans, and the judge knows only the plan and the object.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from vmgrasp.errors import PlanningError
from vmgrasp.execution import ExecutionTrace, RealObject, evaluate, evaluate_traced
from vmgrasp.execution.protocols import ShakeTest, get_protocol
from vmgrasp.objects import EverydayObject, TemplateCandidate, fit_template, load
from vmgrasp.outcome import Outcome
from vmgrasp.plan_file import Plan
from vmgrasp.poses import Pose
from vmgrasp.sweeps.placement import Placement, PlacementRules, PlanSettings, place


@dataclass(frozen=True)
class ObjectGrasp:
    """The result of :func:`grasp_object`.

    Attributes:
        name: the object's name.
        template: the fit candidate that was planned for (the fit's best when none is graspable).
        placement: where the hand grasped it (None when no candidate is graspable).
        plan: the plan (None when no plan could be made: the reason is the outcome's).
        outcome: the judge's outcome on the mesh.
    """

    name: str
    template: TemplateCandidate
    placement: Placement | None
    plan: Plan | None
    outcome: Outcome

    @property
    def success(self) -> bool:
        """Whether the object was held under the protocol."""
        return self.outcome.success

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: the object, the fitted template, the placement and the outcome's fields."""
        return {
            "object": self.name,
            "template": self.template.to_dict(),
            "placement": self.placement.to_dict() if self.placement is not None else None,
            **self.outcome.to_dict(),
        }


def grasp_object(
    obj: EverydayObject | str | Path,
    *,
    kind: str | None = None,
    protocol: str = "lift",
    pose: Pose | None = None,
    friction: float = 1.0,
    rules: PlacementRules | None = None,
    settings: PlanSettings | None = None,
) -> ObjectGrasp:
    """Fit, place, plan and execute one object (as shipped, resting on a table at ``pose``).

    Args:
        obj: a shipped object's name, a mesh file or folder of pieces, or a loaded object.
        kind: force the template kind (default: the fit's best graspable one).
        protocol: the judge's protocol.
        pose: the object's frame in the world (default: as shipped, at the origin).
        friction: the object's friction coefficient.
        rules: the placement rule's numbers (vmgrasp.sweeps.placement).
        settings: per grasp type, pre-grasp fields and parameters to plan with.

    Returns:
        The result. An object no template of which the hand can grasp is a ``failure``,
        and a plan that cannot be made is ``invalid``, each with its reason: the judge
        says no, it does not refuse to look.
    """
    return grasp_object_traced(
        obj, kind=kind, protocol=protocol, pose=pose, friction=friction, rules=rules, settings=settings, trace=False
    )[0]


def prepare(
    obj: EverydayObject,
    *,
    kind: str | None = None,
    protocol: str = "lift",
    pose: Pose | None = None,
    friction: float = 1.0,
    rules: PlacementRules | None = None,
    settings: PlanSettings | None = None,
) -> tuple[ObjectGrasp | None, TemplateCandidate, Placement | None, Plan | None, RealObject]:
    """Fit, place and plan: (the finished result when nothing can be executed, else None;
    the candidate; the placement; the plan; the real object on its support)."""
    proto = get_protocol(protocol)
    pose = pose if pose is not None else Pose()
    fit = fit_template(obj.mesh(), kind=kind)
    real = obj.real_object(pose, friction=friction)
    settings = settings or PlanSettings()
    placement = place(fit, real, kind=kind, rules=rules, settings=settings)
    candidate = placement.candidate if placement is not None else fit.best
    shakes = 0 if isinstance(proto.test, ShakeTest) else None

    def refused(status: str, reason: str, plan: Plan | None = None) -> ObjectGrasp:
        outcome = Outcome(protocol=proto.name, status=status, reason=reason, shakes_passed=shakes)
        return ObjectGrasp(obj.name, candidate, placement, plan, outcome)

    if placement is None:
        why = candidate.reason.split("; ")[-1].removeprefix("not graspable: ")
        if kind:
            reason = f"the fitted {candidate.kind} is outside what the hand can grasp: {why}"
        else:
            reason = f"no fitted template is within what the hand can grasp (the best, a {candidate.kind}: {why})"
        return refused("failure", reason), candidate, None, None, real
    real = dataclasses.replace(real, support=placement.support)
    try:
        plan = placement.plan(settings)
    except PlanningError as exc:
        return refused("invalid", f"no plan: {exc}"), candidate, placement, None, real
    return None, candidate, placement, plan, real


def grasp_object_traced(
    obj: EverydayObject | str | Path,
    *,
    kind: str | None = None,
    protocol: str = "lift",
    pose: Pose | None = None,
    friction: float = 1.0,
    rules: PlacementRules | None = None,
    settings: PlanSettings | None = None,
    trace: bool = True,
) -> tuple[ObjectGrasp, ExecutionTrace | None]:
    """As :func:`grasp_object`, with the execution's trace for a recording (None when
    nothing was executed, or when ``trace`` is False)."""
    if not isinstance(obj, EverydayObject):
        obj = load(obj)
    done, candidate, placement, plan, real = prepare(
        obj, kind=kind, protocol=protocol, pose=pose, friction=friction, rules=rules, settings=settings
    )
    if done is not None:
        return done, None
    assert plan is not None
    if not trace:
        return ObjectGrasp(obj.name, candidate, placement, plan, evaluate(plan, real, protocol=protocol)), None
    run = evaluate_traced(plan, real, protocol=protocol)
    return ObjectGrasp(obj.name, candidate, placement, plan, run.outcome), run
