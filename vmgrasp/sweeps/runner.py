"""Running sweeps: plan once per template and parameter set, evaluate in batches, append
every finished trial to the results table, resume by skipping what is done."""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import mujoco

from vmgrasp import __version__, grasps
from vmgrasp.errors import ParameterError, PlanningError
from vmgrasp.execution import Case, object_from_template, perturbation
from vmgrasp.outcome import Outcome
from vmgrasp.plan_file import Plan
from vmgrasp.planning import plan as make_plan
from vmgrasp.poses import Pose
from vmgrasp.sweeps.backends import Backend, ThreadBackend
from vmgrasp.sweeps.table import ResultsTable
from vmgrasp.sweeps.trials import Trial, pose_series
from vmgrasp.sweeps.variants import deciding, unplanned, variants_for, vote

BATCH = 8
"""Cases per rollout thread in one evaluate_many call: a batch is BATCH x workers trials,
appended to the table when it finishes (what an interruption can lose)."""

WORKERS_PER_CORE = 4
"""At most this many rollout threads per CPU core: more only costs memory (one MjData per
thread) and makes a batch, and so what an interruption loses, larger."""


def check_workers(workers: int) -> int:
    """Validate a rollout thread count: 1 to WORKERS_PER_CORE x the machine's cores.

    Raises:
        ParameterError: outside that range.
    """
    cores = os.cpu_count() or 1
    top = WORKERS_PER_CORE * cores
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= top:
        raise ParameterError(
            f"workers must be 1 to {top} ({WORKERS_PER_CORE} per core on {cores} cores), got {workers}"
        )
    return workers


def moved_plan(plan: Plan, delta: Pose) -> Plan:
    """The plan made for a template displaced so that the true object (at the plan's
    template pose) lies at ``delta`` in the displaced template's frame. The joint
    trajectory is unchanged (planning is invariant to the template's pose); only the
    template and palm poses move."""
    template_pose = plan.template.pose.compose(delta.inverse())
    palm_in_template = plan.template.pose.inverse().compose(plan.palm_pose)
    return dataclasses.replace(
        plan, template=plan.template.with_pose(template_pose), palm_pose=template_pose.compose(palm_in_template)
    )


class TrialRunner:
    """Plans (cached) and evaluates trials in batches.

    Args:
        protocol: evaluation protocol name.
        seed: seed of the size sweep's placement jitter.
        workers: rollout threads.
        overrides: parameter overrides applied to every plan (before a params trial's own).
        pregrasp: per grasp type, pre-grasp fields to change in its default configuration
            (a tuning candidate; see benchmarks/tune.py).
        planner: what makes the plans ("vmc", the "interp" ablation, or the "contact"
            baseline, whose trials each try its three generated grasps and succeed when two
            do; vmgrasp.plan_file.PLANNERS).
        backend: where batches are evaluated (vmgrasp.sweeps.backends; default: ``workers``
            rollout threads here).
    """

    def __init__(
        self,
        protocol: str,
        seed: int,
        workers: int,
        *,
        overrides: Mapping[str, float] | None = None,
        pregrasp: Mapping[str, Mapping[str, Any]] | None = None,
        planner: str = "vmc",
        backend: Backend | None = None,
    ) -> None:
        self.protocol = protocol
        self.backend = backend if backend is not None else ThreadBackend(workers)
        self.planner = planner
        self.seed = seed
        self.workers = workers
        self.overrides = dict(overrides or {})
        self.pregrasp = {g: dict(v) for g, v in (pregrasp or {}).items()}
        self.variants = variants_for(planner)
        self._plans: dict[tuple, Plan | PlanningError] = {}
        self._deciding: dict[str, int] = {}

    def plan_for(self, trial: Trial, variant: int = 0) -> Plan:
        """The (cached) plan of a trial's template and parameters (``variant``: the
        contact-point planner's seeded start).

        Raises:
            PlanningError: the planner made no plan (cached: raised again on every call).
        """
        overrides = {**self.overrides, **trial.overrides()}
        key = (trial.grasp, trial.template_size, tuple(sorted(overrides.items())), variant)
        if key not in self._plans:
            entry = grasps.get(trial.grasp)
            try:
                self._plans[key] = make_plan(entry.template_for(trial.template_size), grasp=entry.name,
                                             overrides=overrides, pregrasp=self.pregrasp.get(entry.name),
                                             planner=self.planner, variant=variant)  # fmt: skip
            except PlanningError as exc:
                self._plans[key] = exc
        found = self._plans[key]
        if isinstance(found, PlanningError):
            raise found
        return found

    def case_for(self, trial: Trial, variant: int = 0) -> Case:
        """The plan (moved for a pose trial) and the object of a trial."""
        plan = self.plan_for(trial, variant)
        nominal = plan.template
        if trial.sweep == "pose":
            kind = trial.axis_kind
            axis = grasps.get(trial.grasp).sweep.axis(trial.axis).template_axis
            delta = (
                perturbation(offset=[trial.value if a == axis else 0.0 for a in "xyz"])
                if kind == "translation"
                else perturbation(rotations=[(axis, trial.value)])
            )
            return Case(moved_plan(plan, delta), object_from_template(nominal))
        offset, rotations = trial.jitter(self.seed)
        sizes = {grasps.get(trial.grasp).sweep.shaping_size: trial.object_size}
        return Case(plan, object_from_template(nominal, sizes=sizes, offset=offset, rotations=rotations))

    def run(self, trials: Sequence[Trial]) -> list[tuple[Trial, Outcome]]:
        """Evaluate trials (grouped by plan so each group shares rollouts); a trial of the
        contact-point planner is each of its generated grasps, voted (vmgrasp.sweeps.variants).

        Raises:
            PlanningError: a one-plan planner (vmc, interp) made no plan; a contact
                variant that cannot be planned is instead a failed, "invalid" grasp.
        """
        jobs: list[tuple[int, int]] = []
        cases: list[Case] = []
        found: dict[tuple[int, int], Outcome] = {}
        for i, trial in enumerate(trials):
            for v in self.variants:
                try:
                    cases.append(self.case_for(trial, v))
                    jobs.append((i, v))
                except PlanningError as exc:
                    if len(self.variants) == 1:
                        raise
                    found[(i, v)] = unplanned(self.protocol, str(exc))
        outcomes = self.backend.evaluate(cases, self.protocol)
        found.update(zip(jobs, outcomes, strict=True))
        out = []
        for i, trial in enumerate(trials):
            tried = [found[(i, v)] for v in self.variants]
            self._deciding[trial.trial_id] = self.variants[deciding(tried)]
            out.append((trial, vote(tried)))
        return out

    def row(self, trial: Trial, outcome: Outcome) -> dict[str, object]:
        """A table row: the trial's inputs, the protocol and seed, every outcome value."""
        plan = self._plans_or_none(trial, self._deciding.get(trial.trial_id, 0))
        d = outcome.to_dict()
        return {
            **trial.to_row(),
            "protocol": self.protocol,
            "seed": self.seed,
            "status": outcome.status,
            "success": int(outcome.success),
            "reason": outcome.reason,
            "height_gained": round(outcome.height_gained, 6),
            "drift": round(outcome.drift, 6),
            "rotation": round(outcome.rotation, 4),
            "shakes_passed": "" if outcome.shakes_passed is None else outcome.shakes_passed,
            "contacts": sum(outcome.contacts.values()),
            "normal_force": round(sum(outcome.normal_force.values()), 4),
            "deepest_penetration": round(outcome.deepest_penetration, 6),
            "plan_j1_over_j2": round(d["plan_j1_over_j2"], 6),
            "plan_closure_time": round(plan.diagnostics.closure_time, 3) if plan is not None else "",
            "plan_settled": int(plan.diagnostics.settled) if plan is not None else "",
            "vmgrasp_version": __version__,
            "mujoco_version": mujoco.__version__,
        }

    def _plans_or_none(self, trial: Trial, variant: int) -> Plan | None:
        try:
            return self.plan_for(trial, variant)
        except PlanningError:
            return None


def next_trials(
    all_trials: Sequence[Trial], pose_grasps: tuple[str, ...], quick: bool, done: dict[str, dict]
) -> list[Trial]:
    """Trials still to run: every unfinished size/params trial, and for each pose series
    the next magnitude while all smaller ones (and zero) succeeded."""
    pending = [t for t in all_trials if t.trial_id not in done]
    seen = {t.trial_id for t in pending}
    for zero, steps in pose_series(pose_grasps, quick):
        for trial in (zero, *steps):
            row = done.get(trial.trial_id)
            if row is None:
                if trial.trial_id not in seen:
                    pending.append(trial)
                    seen.add(trial.trial_id)
                break
            if row["success"] != "1":
                break
    return pending


def run_sweep(
    table: ResultsTable,
    runner: TrialRunner,
    fixed_trials: Sequence[Trial],
    pose_grasps: tuple[str, ...],
    quick: bool,
    on_progress: Callable[[int, int], None] | None = None,
) -> None:
    """Run until no trial is pending, appending each batch as it finishes.

    ``on_progress(done, total_estimate)`` is called after each batch.
    """
    pose_bound = sum(1 + len(steps) for _, steps in pose_series(pose_grasps, quick))
    while True:
        pending = next_trials(fixed_trials, pose_grasps, quick, table.rows)
        if not pending:
            break
        # batches of trials that share a plan (the runner plans each group once)
        pending.sort(key=lambda t: (t.grasp, t.template_size, t.param, t.factor, t.trial_id))
        for start in range(0, len(pending), BATCH * max(1, runner.workers)):
            batch = pending[start : start + BATCH * max(1, runner.workers)]
            results = runner.run(batch)
            table.append([runner.row(t, o) for t, o in results])
            if on_progress is not None:
                total = len(fixed_trials) + min(pose_bound, len(table.rows) + len(pending))
                on_progress(len(table.rows), max(total, len(table.rows)))
            if any(t.sweep == "pose" for t in batch):
                break  # the next pose magnitudes depend on these outcomes
