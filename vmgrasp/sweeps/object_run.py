"""The everyday-object run: every object of a set fitted, placed, planned once and
executed at its nominal placement and at seeded jittered ones; held when the majority
succeed (as in the size sweep). Trials are appended to results.csv as they finish, a
rerun resumes, and report.md with its pictures is written at the end (object_report).

A jitter is a perception error: the object (and its table) lies shifted and turned
about the vertical through the template's centre, relative to where the plan was made
for it, by up to ``Jitter.shift`` along each horizontal axis and ``Jitter.yaw``; the
table stays.
"""

from __future__ import annotations

import json
import time
import zlib
from collections.abc import Callable, Sequence
from contextlib import closing
from dataclasses import dataclass, replace
from pathlib import Path

import mujoco
import numpy as np

from vmgrasp import __version__
from vmgrasp.errors import PlanningError
from vmgrasp.execution import Case, evaluate_many, get_protocol
from vmgrasp.execution.objects import jittered
from vmgrasp.objects import EverydayObject, load, load_set, names
from vmgrasp.outcome import Outcome
from vmgrasp.plan_file import Plan
from vmgrasp.sweeps.object_grasp import ObjectGrasp, prepare
from vmgrasp.sweeps.placement import PlacementRules, PlanSettings
from vmgrasp.sweeps.table import ResultsTable, SweepLock, check_planner
from vmgrasp.sweeps.variants import unplanned, variants_for, vote

COLUMNS = (
    "trial_id", "object", "category", "source", "subset", "trial", "dx", "dy", "yaw", "protocol", "seed",
    "template", "sizes", "pose", "approach", "support", "status", "success", "reason", "height_gained", "drift",
    "rotation", "shakes_passed", "normal_force", "vmgrasp_version", "mujoco_version",
)  # fmt: skip
"""Columns of an object run's results.csv."""

TUNING_EVERY = 4
"""The tuning subset: every fourth shipped object in the manifest's order (the first,
fifth, ...). Placement and planner choices for objects are made on it alone; the report
gives the success on the other objects separately."""


def tuning_subset() -> tuple[str, ...]:
    """The shipped objects any object tuning may look at (TUNING_EVERY)."""
    return names()[::TUNING_EVERY]


@dataclass(frozen=True)
class Jitter:
    """The jittered placements of an object run.

    Attributes:
        count: jittered trials per object, besides the nominal one.
        shift: [m] largest shift of the object along each horizontal axis.
        yaw: [deg] largest turn of the object about the vertical.
    """

    count: int = 4
    shift: float = 0.01
    yaw: float = 15.0

    def offsets(self, name: str, seed: int) -> list[tuple[float, float, float]]:
        """(dx [m], dy [m], yaw [deg]) of each trial, the nominal one first; seeded by the
        run's seed and the object's name (the same whatever else is in the run)."""
        rng = np.random.default_rng([seed, zlib.crc32(name.encode())])
        draws = rng.uniform(-1.0, 1.0, size=(self.count, 3)) * np.array([self.shift, self.shift, self.yaw])
        return [(0.0, 0.0, 0.0)] + [tuple(float(v) for v in row) for row in draws]


@dataclass(frozen=True)
class ObjectRunOutputs:
    """What an object run wrote (a pipeline run's outputs extend it: pipeline_run.PipelineRunOutputs).

    Attributes:
        folder: the output folder.
        rows: the results table's rows.
        report: report.md.
        pictures: the PNGs written.
        wall_time: [s] of this invocation (not of earlier, resumed ones).
    """

    folder: Path
    rows: list[dict[str, str]]
    report: Path
    pictures: tuple[Path, ...]
    wall_time: float


def _row(obj: EverydayObject, subset: str, trial: int, offset, protocol: str, seed: int, grasp: ObjectGrasp,
         outcome: Outcome) -> dict[str, object]:  # fmt: skip
    placement = grasp.placement
    template = placement.template if placement is not None else None
    return {
        "trial_id": f"{obj.name}/{trial}",
        "object": obj.name,
        "category": obj.category,
        "source": obj.name.split("_")[0] if subset != "user" else "user",
        "subset": subset,
        "trial": trial,
        "dx": f"{offset[0]:.5f}",
        "dy": f"{offset[1]:.5f}",
        "yaw": f"{offset[2]:.3f}",
        "protocol": protocol,
        "seed": seed,
        "template": grasp.template.kind,
        "sizes": json.dumps({k: round(v, 5) for k, v in template.sizes.items()}) if template else "",
        "pose": json.dumps([*template.pose.position, *template.pose.quaternion]) if template else "",
        "approach": placement.approach if placement is not None else "",
        "support": ("table edge" if placement.support is not None else "table") if placement is not None else "",
        "status": outcome.status,
        "success": int(outcome.success),
        "reason": outcome.reason,
        "height_gained": _num(outcome.height_gained),
        "drift": _num(outcome.drift),
        "rotation": _num(outcome.rotation),
        "shakes_passed": "" if outcome.shakes_passed is None else outcome.shakes_passed,
        "normal_force": json.dumps({k: round(v, 3) for k, v in outcome.normal_force.items()}),
        "vmgrasp_version": __version__,
        "mujoco_version": mujoco.__version__,
    }


def _num(value: float | None) -> str:
    return "" if value is None else f"{value:.5g}"


def run_object_trials(
    obj: EverydayObject,
    *,
    protocol: str,
    jitter: Jitter,
    seed: int,
    workers: int,
    friction: float = 1.0,
    rules: PlacementRules | None = None,
    settings: PlanSettings | None = None,
) -> tuple[ObjectGrasp, list[tuple[tuple[float, float, float], Outcome]]]:
    """One object: fit, place and plan once, then every trial (nominal first). For the
    contact-point planner each trial tries its three generated grasps and succeeds when
    two do (vmgrasp.sweeps.variants)."""
    settings = settings or PlanSettings()
    variants = variants_for(settings.planner)
    first = replace(settings, variant=variants[0])
    done, candidate, placement, plan, real = prepare(obj, protocol=protocol, friction=friction, rules=rules,
                                                     settings=first)  # fmt: skip
    offsets = jitter.offsets(obj.name, seed)
    if done is not None and (placement is None or len(variants) == 1):
        return done, [(o, done.outcome) for o in offsets]
    assert placement is not None
    # the contact planner's other generated grasps; a variant it cannot plan is a failed grasp
    plans: dict[int, Plan | str] = {variants[0]: plan if plan is not None else done.outcome.reason}  # type: ignore[union-attr]
    for v in variants[1:]:
        try:
            plans[v] = placement.plan(settings, variant=v)
        except PlanningError as exc:
            plans[v] = f"no plan: {exc}"
    centre = placement.template.pose.position
    jobs = [(v, k) for v, p in plans.items() if isinstance(p, Plan) for k in range(len(offsets))]
    cases = [Case(plans[v], jittered(real, centre, *offsets[k])) for v, k in jobs]  # type: ignore[arg-type]
    found = dict(zip(jobs, evaluate_many(cases, protocol=protocol, nthread=workers), strict=True))
    outcomes = []
    for k in range(len(offsets)):
        tried = [found[(v, k)] if (v, k) in found else unplanned(protocol, str(plans[v]).removeprefix("no plan: "))
                 for v in variants]  # fmt: skip
        outcomes.append(vote(tried))
    shown = next((p for p in plans.values() if isinstance(p, Plan)), None)
    grasp = ObjectGrasp(obj.name, candidate, placement, shown, outcomes[0])
    return grasp, list(zip(offsets, outcomes, strict=True))


def object_rows(
    obj: EverydayObject | str,
    subset: str,
    protocol: str,
    jitter: Jitter,
    seed: int,
    rules: PlacementRules | None,
    settings: PlanSettings | None,
    *,
    workers: int = 1,
) -> list[dict[str, object]]:
    """One object's results rows (nominal trial first): :func:`run_object_trials` with
    ``workers`` rollout threads. A plain function of picklable values: a Ray task runs it
    (``obj`` a shipped object's name, loaded where the task runs, or the object itself,
    whose mesh files every node must then see at the same paths)."""
    obj = load(obj) if isinstance(obj, str) else obj
    grasp, results = run_object_trials(obj, protocol=protocol, jitter=jitter, seed=seed, workers=workers,
                                       rules=rules, settings=settings)  # fmt: skip
    return [_row(obj, subset, t, o, protocol, seed, grasp, outcome) for t, (o, outcome) in enumerate(results)]


def run_objects(
    out: str | Path,
    *,
    objects_dir: str | Path | None = None,
    only: Sequence[str] | None = None,
    protocol: str = "lift",
    workers: int = 2,
    seed: int = 0,
    jitter: Jitter | None = None,
    rules: PlacementRules | None = None,
    settings: PlanSettings | None = None,
    on_progress: Callable[[int, int, str], None] | None = None,
    backend: str = "threads",
    ray_address: str | None = None,
) -> ObjectRunOutputs:
    """Run (or resume) the object run into ``out`` and write its report.

    Args:
        out: the output folder (created).
        objects_dir: a folder of the user's objects (vmgrasp.objects.load_set) instead of the shipped set.
        only: object names to run (default: all of the set).
        protocol: "lift" or "shake6".
        workers: rollout threads (threads backend), or Ray CPUs / tasks in flight (ray backend).
        seed: seed of the jittered placements.
        jitter: the jittered placements.
        rules: the placement rule's numbers.
        settings: per grasp type, pre-grasp fields and parameters to plan with (a tuning candidate).
        on_progress: called with (objects done, objects in the run, last object's name);
            first, on a resumed run, with the objects found done.
        backend: "threads" (the objects one after another, each object's trials in rollout
            threads) or "ray" (one Ray task per object; vmgrasp.sweeps.backends). The
            results table is the same.
        ray_address: for the ray backend, "auto" or "HOST:PORT" of a running cluster
            (default: a local instance with ``workers`` CPUs).

    Raises:
        UnknownNameError: an unknown protocol, object name or backend.
        ParameterError: a bad worker count, or a Ray cluster that cannot be reached (nothing
            is written then).
        SweepError: the folder holds a run of another protocol or seed, or is being written.
        TemplateError: a bad objects folder.
    """
    from vmgrasp.sweeps.backends import TRIAL_BACKENDS, RayBackend, check_backend, started_backend
    from vmgrasp.sweeps.object_report import write_report

    start = time.perf_counter()
    get_protocol(protocol)
    check_backend(backend, workers, ray_address, TRIAL_BACKENDS)
    jitter = jitter or Jitter()
    if objects_dir is not None:
        objs = load_set(objects_dir)
        subsets = {o.name: "user" for o in objs}
    else:
        objs = [load(n) for n in names()]
        tuning = set(tuning_subset())
        subsets = {o.name: "tuning" if o.name in tuning else "reported" for o in objs}
    if only:
        by_name = {o.name: o for o in objs}
        picked = [by_name[n] if n in by_name else load(n) for n in only]
        objs = list({o.name: o for o in picked}.values())  # an object given twice runs once
        subsets = {o.name: subsets.get(o.name, "user") for o in objs}
    folder = Path(out)
    trials = jitter.count + 1
    # the backend first (a Ray instance that cannot start leaves no folder behind)
    with started_backend(backend, workers, ray_address, TRIAL_BACKENDS) as evaluator:
        folder.mkdir(parents=True, exist_ok=True)
        with SweepLock(folder):
            table = ResultsTable.open(folder, protocol, seed, COLUMNS)
            check_planner(folder, (settings or PlanSettings()).planner, bool(table.rows))
            todo = [o for o in objs if not all(f"{o.name}/{t}" in table.rows for t in range(trials))]
            done = len(objs) - len(todo)
            if done and on_progress is not None:
                on_progress(done, len(objs), f"{done} done before")
            if isinstance(evaluator, RayBackend):  # a shipped object travels by name: each node loads it itself
                calls = [(o.name if subsets[o.name] != "user" else o, subsets[o.name], protocol, jitter, seed, rules,
                          settings) for o in todo]  # fmt: skip
                finished = evaluator.map_unordered(object_rows, calls)
            else:
                finished = (object_rows(o, subsets[o.name], protocol, jitter, seed, rules, settings, workers=workers)
                            for o in todo)  # fmt: skip
            with closing(finished):
                for object_done in finished:
                    table.append(object_done)
                    done += 1
                    if on_progress is not None:
                        on_progress(done, len(objs), str(object_done[0]["object"]))
            order = [f"{o.name}/{t}" for o in objs for t in range(trials)]
            table.rewrite_sorted(order)
            rows = [table.rows[i] for i in order if i in table.rows]
            wall = time.perf_counter() - start
            report, pictures = write_report(folder, rows, objs, protocol=protocol, seed=seed, jitter=jitter,
                                            wall_time=wall)  # fmt: skip
    return ObjectRunOutputs(folder, rows, report, pictures, wall)
