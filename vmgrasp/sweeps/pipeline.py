"""The autonomous pipeline, one trial: depth camera -> point cloud -> segmentation ->
template fit -> placement (pre-grasp) -> reach -> plan -> grasp.

Nothing passes from the simulator's ground truth to the planner but what the camera sees:

1. **Scene**: the object at a seeded random pose on a table (a turn about the vertical
   by ``yaw``, a shift of up to ``shift`` along each horizontal axis), resting as shipped.
2. **Camera** (vmgrasp.perception.camera): one noisy depth image from a fixed tripod
   pose, turned into a world-frame cloud with the camera's known extrinsics.
3. **Segmentation** (vmgrasp.perception.segmentation): table plane, clusters, the object.
4. **Fit** (vmgrasp.perception.cloud_fit): the template kind and sizes from the partial
   cloud.
5. **Placement** (vmgrasp.sweeps.placement) on the *perceived* object: the convex hull of
   the completed cloud, on the perceived table, and its centre of mass from a height field
   of the cloud (vmgrasp.perception.seen_mass), kept ``seen_com_margin`` behind a table's
   edge (then ``seen_com_fallbacks``, where the held part is too short for it). Its
   clearance checks are the robot's own, against what it believes is there.
6. **Plan** on the fitted template.
7. **Reach** (vmgrasp.execution.reach) in the real world: the open hand carried from
   ``reach.distance`` away to the pre-grasp; a collision with the real object or table
   is a failure.
8. **Execution**: the lift protocol on the real mesh, as everywhere else (a flat box's
   table edge is where the placement asked for it, relative to the perceived object:
   a fit error shifts the real overhang).

A trial reports the stage it stopped at, the judge's outcome, the fitted template and
the fit errors against the ground truth (the everyday-objects fit of the real mesh at
its real pose, same kind), which the pipeline itself never sees.
"""

from __future__ import annotations

import dataclasses
import math
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from vmgrasp.errors import PlanningError, SegmentationError, TemplateError
from vmgrasp.execution import ExecutionTrace, MeshShape, RealObject, evaluate, evaluate_traced
from vmgrasp.execution.protocols import ShakeTest, get_protocol
from vmgrasp.execution.reach import ReachSettings, reach_collision
from vmgrasp.execution.world import build_world
from vmgrasp.objects import EverydayObject, TemplateCandidate, fit_template, load
from vmgrasp.outcome import Outcome
from vmgrasp.perception.camera import DepthCamera
from vmgrasp.perception.cloud_fit import CloudFit, CloudFitSettings, completed_cloud, fit_cloud
from vmgrasp.perception.noise import DepthNoise
from vmgrasp.perception.scene import camera_scene
from vmgrasp.perception.seen_mass import seen_centre_of_mass
from vmgrasp.perception.segmentation import Segmentation, SegmentationSettings, segment
from vmgrasp.plan_file import Plan
from vmgrasp.poses import Pose, quat_from_axis_angle
from vmgrasp.sweeps.placement import Placement, PlacementRules, PlanSettings, place, top_sphere

STAGES = ("segmentation", "fit", "placement", "plan", "reach", "execution")
"""The stages a trial can stop at, in order ("execution": it ran to the judge's outcome)."""


@dataclass(frozen=True)
class PipelineSettings:
    """Everything a trial is run with.

    Attributes:
        camera: the depth camera (its target is the table's centre).
        noise: the camera's faults (None: an ideal camera).
        segmentation: the segmentation's numbers.
        fit: the partial-cloud fit's numbers.
        rules: the placement rule's numbers.
        plan: per grasp type, pre-grasp fields and parameters to plan with.
        reach: the reach's numbers.
        shift: [m] the object's random shift along each horizontal axis is within +-shift.
        protocol: the judge's protocol.
        friction: the object's friction coefficient.
        ground_truth: skip perception: the real mesh's own fit (vmgrasp.objects.fit_template)
            at its real pose, placed against the real object, as the everyday-objects run
            does; the same poses, plan, reach and judge. Comparing the two measures what
            perception costs.
        com_cell: [m] the perceived object's centre of mass (for a lying handle at a
            table's edge) is a height field of the cloud in columns this wide
            (vmgrasp.perception.seen_mass); 0: the centroid of the completed cloud's hull.
        seen_com_margin: [m] how far behind a table's edge the perceived centre of mass
            stays (the placement rule's ``com_margin`` for what the camera saw; the ground
            truth keeps ``rules.com_margin``): one view misplaces a real object's centre of
            mass by a centimetre or two (chosen in benchmarks/tune_pipeline.py).
        seen_com_fallbacks: [m] smaller margins for what the camera saw, tried after every
            edge at ``seen_com_margin`` (the placement rule's ``com_margin_fallbacks``): a
            short lying handle (a 12 cm marker) has no grasp on its held part with its
            centre of mass 3 cm behind the edge, and on the table the fingers cannot get
            under it; 0.01: the everyday objects' margin, as the ground truth uses (1.5 cm
            before it measured at stop 42 and not adopted: docs/decisions.md).
        seen_large_sphere: [m] the placement rule's ``large_sphere`` for what the camera
            saw (the ground truth keeps ``rules.large_sphere``): one view fits a cup or a
            mug as a sphere of 8.5-9.5 cm, which the hand holds more often from straight
            above than tilted 30 deg; 1.0: every seen sphere straight from above first
            (chosen in benchmarks/tune_pipeline.py: 37 of 90 against 33 for the objects'
            8 cm).
        seen_pinch_surface: what a flat box's pinch band is sized from (the placement
            rule's ``pinch_band``) for what the camera saw: "hull", samples on the
            completed cloud's convex hull, or "cloud", the camera's points and their
            shadows on the table (vmgrasp.perception.cloud_fit.completed_cloud). The hull of
            a flat tool spans its thick part and its thin one, and its top slopes between
            them: at the ContactDB scissors' end it stood 15.3-15.9 mm where the real band
            is 11.3 mm, the points 13.6-14.0 (chosen on the band's measured thickness:
            benchmarks/pinch_band.py).
    """

    camera: DepthCamera = field(default_factory=DepthCamera)
    noise: DepthNoise | None = field(default_factory=DepthNoise)
    segmentation: SegmentationSettings = field(default_factory=SegmentationSettings)
    fit: CloudFitSettings = field(default_factory=CloudFitSettings)
    rules: PlacementRules = field(default_factory=PlacementRules)
    plan: PlanSettings = field(default_factory=PlanSettings)
    reach: ReachSettings = field(default_factory=ReachSettings)
    shift: float = 0.05
    protocol: str = "lift"
    friction: float = 1.0
    ground_truth: bool = False
    com_cell: float = 0.005
    seen_com_margin: float = 0.03
    seen_com_fallbacks: tuple[float, ...] = (0.01,)
    seen_large_sphere: float = 1.0
    seen_pinch_surface: str = "cloud"

    def __post_init__(self) -> None:
        if self.seen_pinch_surface not in ("hull", "cloud"):
            raise ValueError(f"seen_pinch_surface must be 'hull' or 'cloud', not {self.seen_pinch_surface!r}")


@dataclass(frozen=True)
class FitErrors:
    """The fitted template against the ground truth's template of the same kind.

    Attributes:
        kind: the template kind compared.
        centre: [m] distance between the two centres.
        sizes: [m] fitted minus true, per size.
        axis: [deg] angle between the axes (a cylinder's axis, a box's normal; 0 for a sphere).
    """

    kind: str
    centre: float
    sizes: dict[str, float]
    axis: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        return {"kind": self.kind, "centre": self.centre, "sizes": dict(self.sizes), "axis": self.axis}


@dataclass(frozen=True)
class PipelineTrial:
    """One trial's result.

    Attributes:
        name: the object's name.
        seed: the trial's seed (pose and camera noise).
        pose: the object's real pose in the world.
        yaw: [deg] its turn about the vertical.
        stage: where the trial stopped (STAGES; "execution" when the judge ran).
        outcome: the outcome (a stage that stops the trial gives a failure or invalid with its reason).
        template: the fitted candidate planned for (None when nothing was fitted).
        placement: the placement (None when none was made).
        fit_errors: the fit's errors against the ground truth (None when nothing was fitted).
        cloud_points: how many points the object's cluster had.
        seconds: wall time per stage [s].
    """

    name: str
    seed: int
    pose: Pose
    yaw: float
    stage: str
    outcome: Outcome
    template: TemplateCandidate | None
    placement: Placement | None
    fit_errors: FitErrors | None
    cloud_points: int
    seconds: dict[str, float]

    @property
    def success(self) -> bool:
        """Whether the object was held under the protocol."""
        return self.outcome.success

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: the outcome's fields, the stage, the fitted template and its errors."""
        return {
            "object": self.name,
            "seed": self.seed,
            "yaw": self.yaw,
            "position": list(self.pose.position),
            "stage": self.stage,
            **self.outcome.to_dict(),
            "template": self.template.to_dict() if self.template is not None else None,
            "placement": self.placement.to_dict() if self.placement is not None else None,
            "fit_errors": self.fit_errors.to_dict() if self.fit_errors is not None else None,
            "cloud_points": self.cloud_points,
            "seconds": dict(self.seconds),
        }


@dataclass(frozen=True, eq=False)
class PipelineTrace:
    """What a trial saw and did, for a recording (vmgrasp.viz).

    Attributes:
        camera: the camera.
        depth: the noisy depth image [m].
        cloud: the whole cloud [m] (world frame).
        segmentation: the segmentation (None if it failed).
        cloud_fit: the fit (None if it failed).
        plan: the plan (None if none was made).
        real: the real object, on its support.
        execution: the execution's trace (None unless asked for and executed).
    """

    camera: DepthCamera
    depth: np.ndarray
    cloud: np.ndarray
    segmentation: Segmentation | None
    cloud_fit: CloudFit | None
    plan: Plan | None
    real: RealObject
    execution: ExecutionTrace | None = None


def trial_pose(seed: int, yaw: float | None, shift: float) -> tuple[Pose, float]:
    """The object's seeded random pose on the table: (pose, yaw [deg])."""
    rng = np.random.default_rng([seed, 12])
    drawn_yaw = float(rng.uniform(0.0, 360.0))
    dx, dy = (float(v) for v in rng.uniform(-shift, shift, size=2))
    yaw = drawn_yaw if yaw is None else float(yaw)
    quat = quat_from_axis_angle((0.0, 0.0, 1.0), math.radians(yaw))
    return Pose((dx, dy, 0.0), tuple(float(v) for v in quat)), yaw


def fit_errors(
    obj: EverydayObject, pose: Pose, fitted: TemplateCandidate, rules: PlacementRules | None = None
) -> FitErrors:
    """The fitted candidate (world frame) against the real mesh's own fit of that kind at
    ``pose``; a candidate derived by a placement rule (the sphere on a wide can's top)
    against the same rule (``rules``) applied to the mesh's own fit of the kind it came from,
    or against that fit itself where the rule does not apply to it (a ball's 12.6 cm cylinder)."""
    truth = fit_template(obj.mesh(), kind=fitted.derived_from or fitted.kind).best
    if fitted.derived_from:
        truth = top_sphere(truth, pose, rules or PlacementRules()) or truth
    true_pose = pose.compose(truth.pose)
    centre = float(np.linalg.norm(np.asarray(fitted.pose.position) - np.asarray(true_pose.position)))
    sizes = {k: float(fitted.sizes[k] - truth.sizes[k]) for k in fitted.sizes}
    if fitted.kind == "sphere":
        axis = 0.0
    else:
        a, b = fitted.pose.rotation[:, 2], true_pose.rotation[:, 2]
        axis = float(np.degrees(np.arccos(min(1.0, abs(float(a @ b))))))
    return FitErrors(fitted.kind, centre, sizes, axis)


def retreat_direction(placement: Placement, palm: Pose) -> np.ndarray:
    """Where the reach comes from: away from the template's centre through the palm; for
    an object at a table's edge, horizontally from beyond the edge."""
    if placement.support is not None:
        out = np.asarray(placement.support.outward)
        return np.array([out[0], out[1], 0.0])
    d = np.asarray(palm.position) - np.asarray(placement.template.pose.position)
    return d / np.linalg.norm(d)


def capture(real: RealObject, settings: PipelineSettings, seed: int) -> tuple[DepthCamera, np.ndarray, np.ndarray]:
    """The trial's camera (aimed at the table's centre), its noisy depth image [m] of
    ``real`` on the table and the world-frame cloud [m] from it."""
    camera = dataclasses.replace(settings.camera, target=(*settings.segmentation.centre, 0.0))
    depth = camera.capture(camera_scene([real]), settings.noise, seed=seed)
    return camera, depth, camera.points(depth)


def place_seen(
    seg: Segmentation, fit: CloudFit, settings: PipelineSettings, *, kind: str | None = None
) -> Placement | None:
    """The placement rule run on what the camera saw: the completed cloud's hull standing on
    the seen table, its centre of mass from the cloud (``com_cell``), the pinch's band from
    the camera's points (``seen_pinch_surface``) and the seen-object margins of ``settings``
    (vmgrasp.sweeps.placement.place; None when no candidate is graspable)."""
    import trimesh

    s = settings
    with tempfile.TemporaryDirectory(prefix="vmgrasp-seen-") as tmp:
        hull_path = Path(tmp) / "seen.obj"
        trimesh.Trimesh(fit.hull_vertices, fit.hull_faces).export(hull_path)
        seen = RealObject(shape=MeshShape(pieces=(str(hull_path),)), friction=s.friction)
        com = seen_centre_of_mass(seg, s.com_cell) if s.com_cell > 0 else None
        rules = dataclasses.replace(s.rules, com_margin=s.seen_com_margin, large_sphere=s.seen_large_sphere,
                                    com_margin_fallbacks=s.seen_com_fallbacks)  # fmt: skip
        surface = completed_cloud(seg) if s.seen_pinch_surface == "cloud" else None
        return place(fit.fit, seen, kind=kind, rules=rules, settings=s.plan, com=com, surface=surface)


def run_trial(
    obj: EverydayObject | str | Path,
    *,
    seed: int = 0,
    yaw: float | None = None,
    kind: str | None = None,
    settings: PipelineSettings | None = None,
) -> PipelineTrial:
    """One pipeline trial (module docstring)."""
    return run_trial_traced(obj, seed=seed, yaw=yaw, kind=kind, settings=settings)[0]


def run_trial_traced(
    obj: EverydayObject | str | Path,
    *,
    seed: int = 0,
    yaw: float | None = None,
    kind: str | None = None,
    settings: PipelineSettings | None = None,
    trace_execution: bool = False,
) -> tuple[PipelineTrial, PipelineTrace]:
    """As :func:`run_trial`, with what it saw and did (the execution's states too when
    ``trace_execution``).

    Raises:
        TemplateError, UnknownNameError: an object that cannot be loaded or simulated.
    """
    s = settings or PipelineSettings()
    if not isinstance(obj, EverydayObject):
        obj = load(obj)
    proto = get_protocol(s.protocol)
    pose, yaw_deg = trial_pose(seed, yaw, s.shift)
    real = obj.real_object(pose, friction=s.friction)
    seconds: dict[str, float] = {}
    clock = time.perf_counter()

    def lap(stage: str) -> None:
        nonlocal clock
        now = time.perf_counter()
        seconds[stage] = now - clock
        clock = now

    camera, depth, cloud = capture(real, s, seed)
    lap("camera")
    seg = fit = placement = plan = None
    candidate = None
    errors = None
    shakes = 0 if isinstance(proto.test, ShakeTest) else None

    def stopped(stage: str, status: str, reason: str) -> tuple[PipelineTrial, PipelineTrace]:
        outcome = Outcome(protocol=proto.name, status=status, reason=reason, shakes_passed=shakes)
        trial = PipelineTrial(obj.name, seed, pose, yaw_deg, stage, outcome, candidate, placement, errors,
                              len(seg.object_points) if seg is not None else 0, seconds)  # fmt: skip
        return trial, PipelineTrace(camera, depth, cloud, seg, fit, plan, real)

    if s.ground_truth:
        truth = fit_template(obj.mesh(), kind=kind)
        candidate = truth.best
        lap("fit")
        placement = place(truth, real, kind=kind, rules=s.rules, settings=s.plan)
    else:
        try:
            seg = segment(cloud, dataclasses.replace(s.segmentation, seed=seed))
        except SegmentationError as exc:
            lap("segmentation")
            return stopped("segmentation", "failure", f"segmentation: {exc}")
        lap("segmentation")
        try:
            fit = fit_cloud(seg, kind=kind, settings=s.fit, viewpoint=camera.position)
        except (SegmentationError, TemplateError) as exc:
            lap("fit")
            return stopped("fit", "failure", f"fit: {exc}")
        candidate = fit.best
        lap("fit")
        placement = place_seen(seg, fit, s, kind=kind)
    lap("placement")
    if placement is not None:
        candidate = placement.candidate
    if not s.ground_truth:  # measured once, on the candidate planned for (never seen by the pipeline)
        errors = fit_errors(obj, pose, candidate, s.rules)
    if placement is None:
        why = candidate.reason.split("; ")[-1].removeprefix("not graspable: ")
        return stopped("fit", "failure", f"fit: no fitted template is within what the hand can grasp ({why})")
    if not placement.clear:
        short = f"({placement.closest}, {placement.margin * 1000:.1f} mm short)"
        what = "the object" if s.ground_truth else "what the camera saw"
        return stopped("placement", "invalid", f"placement: no approach clears {what} {short}")
    try:
        plan = placement.plan(s.plan)
    except PlanningError as exc:
        lap("plan")
        return stopped("plan", "invalid", f"plan: {exc}")
    lap("plan")
    real = dataclasses.replace(real, support=placement.support)
    world = build_world(plan.palm_pose, real, plan.wrist())
    hit = reach_collision(world, plan.q[0], retreat_direction(placement, plan.palm_pose), s.reach)
    lap("reach")
    if hit is not None:
        return stopped("reach", "failure", f"reach: {hit.describe()}")
    execution = None
    if trace_execution:
        execution = evaluate_traced(plan, real, protocol=proto.name)
        outcome = execution.outcome
    else:
        outcome = evaluate(plan, real, protocol=proto.name)
    lap("execution")
    trial = PipelineTrial(obj.name, seed, pose, yaw_deg, "execution", outcome, candidate, placement, errors,
                          len(seg.object_points) if seg is not None else 0, seconds)  # fmt: skip
    return trial, PipelineTrace(camera, depth, cloud, seg, fit, plan, real, execution)
