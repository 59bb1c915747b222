"""The pipeline batch: ``trials`` pipeline trials (vmgrasp.sweeps.pipeline) per object,
each at its own seeded random pose and camera noise. Trials are appended to results.csv
as they finish (in any order when run in parallel), a rerun resumes, and report.md with
its picture is written at the end (pipeline_report).

Trial ``t`` of a run with seed ``s`` has the trial seed ``s * 1000 + t`` (TRIAL_SEED_STRIDE):
the same object, seed and index always give the same pose and noise, whatever else is
in the run, and runs of different seeds share no trial while they have under 1000 trials
per object.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from contextlib import closing
from dataclasses import dataclass
from pathlib import Path

import mujoco

from vmgrasp import __version__
from vmgrasp.errors import ParameterError
from vmgrasp.objects import load
from vmgrasp.sweeps.backends import TRIAL_BACKENDS, RayBackend, check_backend, started_backend
from vmgrasp.sweeps.object_run import ObjectRunOutputs
from vmgrasp.sweeps.pipeline import PipelineSettings, PipelineTrial, run_trial
from vmgrasp.sweeps.table import ResultsTable, SweepError, SweepLock, check_planner


@dataclass(frozen=True)
class PaperObject:
    """One of the paper's pipeline objects and the shipped object standing for it.

    Attributes:
        name: the shipped object run for it.
        paper: the paper's object.
        grasp: the grasp type the paper used on it.
        successes: the paper's successful trials.
        trials: the paper's trials.
    """

    name: str
    paper: str
    grasp: str
    successes: int
    trials: int = 5


PAPER_OBJECTS = (
    # medium wrap
    PaperObject("ycb_mustard_bottle", "mustard bottle", "medium_wrap", 5),
    PaperObject("ycb_chips_can", "Pringles can", "medium_wrap", 5),
    PaperObject("cdb_water_bottle", "bottle", "medium_wrap", 5),
    PaperObject("ycb_tomato_soup_can", "pepper mill (stand-in: the set has none)", "medium_wrap", 5),
    # power sphere
    PaperObject("ycb_apple", "apple", "power_sphere", 5),
    PaperObject("ycb_orange", "orange", "power_sphere", 4),
    PaperObject("ycb_pear", "pear", "power_sphere", 3),
    PaperObject("ycb_stacking_cup_e", "green cup", "power_sphere", 4),
    # lateral pinch
    PaperObject("ycb_gelatin_box", "Jell-O box", "lateral_pinch", 5),
    PaperObject("ycb_sugar_box", "Domino sugar box", "lateral_pinch", 3),
    PaperObject("ycb_sponge", "soap (stand-in: the set has none)", "lateral_pinch", 5),
    PaperObject("ycb_padlock", "ball-shaped toy (stand-in: the set has none)", "lateral_pinch", 5),
)
"""The paper's twelve pipeline objects, four per grasp type, with its counts (54 of 60)."""

PAPER_SET = tuple(p.name for p in PAPER_OBJECTS)
"""The shipped objects of the paper's pipeline experiment (PAPER_OBJECTS), the default run."""

PAPER_SUCCESSES = sum(p.successes for p in PAPER_OBJECTS)
"""The paper's successful pipeline trials (54)."""
PAPER_TRIALS = sum(p.trials for p in PAPER_OBJECTS)
"""The paper's pipeline trials (60)."""
AIM_SUCCESSES = 57
"""The issue's aim: 57 of the 60 trials."""

TRIAL_SEED_STRIDE = 1000
"""Trial ``t`` of a run with seed ``s`` is seeded ``s * TRIAL_SEED_STRIDE + t``."""
MAX_TRIALS = TRIAL_SEED_STRIDE - 1
"""The most trials per object (more would share seeds with the next run seed)."""

COLUMNS = (
    "trial_id", "object", "trial", "trial_seed", "protocol", "seed", "perception", "yaw", "dx", "dy", "template",
    "sizes", "residual", "approach", "support", "stage", "status", "success", "reason", "height_gained", "centre_error",
    "size_errors", "axis_error", "cloud_points", "seconds", "vmgrasp_version", "mujoco_version",
)  # fmt: skip
"""Columns of a pipeline run's results.csv (lengths [m], angles [deg], times [s])."""


@dataclass(frozen=True)
class PipelineRunOutputs(ObjectRunOutputs):
    """What a pipeline run wrote (the fields of an object run's outputs; rows are trials,
    in the run's order: object, then trial)."""

    @property
    def successes(self) -> int:
        """Trials that held the object."""
        return sum(r["success"] == "1" for r in self.rows)


def trial_seed(seed: int, trial: int) -> int:
    """The seed of trial ``trial`` of a run seeded ``seed`` (TRIAL_SEED_STRIDE)."""
    return seed * TRIAL_SEED_STRIDE + trial


def _num(value: float | None, digits: int = 5) -> str:
    return "" if value is None else f"{value:.{digits}g}"


def perception_of(settings: PipelineSettings) -> str:
    """The run's perception column: "camera", or "truth" for the ground-truth fit."""
    return "truth" if settings.ground_truth else "camera"


def trial_row(trial: PipelineTrial, index: int, seed: int, perception: str = "camera") -> dict[str, object]:
    """One results.csv row of a finished trial (index ``index`` of a run seeded ``seed``)."""
    o, t, p, e = trial.outcome, trial.template, trial.placement, trial.fit_errors
    return {
        "trial_id": f"{trial.name}/{index}",
        "object": trial.name,
        "trial": index,
        "trial_seed": trial.seed,
        "protocol": o.protocol,
        "seed": seed,
        "perception": perception,
        "yaw": f"{trial.yaw:.3f}",
        "dx": f"{trial.pose.position[0]:.5f}",
        "dy": f"{trial.pose.position[1]:.5f}",
        "template": t.kind if t is not None else "",
        "sizes": json.dumps({k: round(v, 5) for k, v in t.sizes.items()}) if t is not None else "",
        "residual": _num(t.residual) if t is not None else "",
        "approach": p.approach if p is not None else "",
        "support": ("table edge" if p.support is not None else "table") if p is not None else "",
        "stage": trial.stage,
        "status": o.status,
        "success": int(o.success),
        "reason": o.reason,
        "height_gained": _num(o.height_gained),
        "centre_error": _num(e.centre) if e is not None else "",
        "size_errors": json.dumps({k: round(v, 5) for k, v in e.sizes.items()}) if e is not None else "",
        "axis_error": _num(e.axis, 4) if e is not None else "",
        "cloud_points": trial.cloud_points,
        "seconds": f"{sum(trial.seconds.values()):.2f}",
        "vmgrasp_version": __version__,
        "mujoco_version": mujoco.__version__,
    }


def run_one(name: str, index: int, seed: int, settings: PipelineSettings | None = None) -> dict[str, object]:
    """Run trial ``index`` of object ``name`` in a run seeded ``seed``; its row. A plain
    function of names and numbers, so that a spawned worker process can run it."""
    settings = settings or PipelineSettings()
    trial = run_trial(name, seed=trial_seed(seed, index), settings=settings)
    return trial_row(trial, index, seed, perception_of(settings))


def _quiet_worker() -> None:
    """A worker ignores Ctrl-C: the parent stops the run and keeps what has finished."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def run_pipeline(
    out: str | Path,
    *,
    objects: Sequence[str] | None = None,
    trials: int = 5,
    seed: int = 0,
    workers: int = 1,
    settings: PipelineSettings | None = None,
    on_progress: Callable[[int, int, str], None] | None = None,
    compare: str | Path | None = None,
    backend: str = "threads",
    ray_address: str | None = None,
) -> PipelineRunOutputs:
    """Run (or resume) a pipeline batch into ``out`` and write its report.

    Args:
        out: the output folder (created).
        objects: shipped object names (or mesh paths) to run (default: PAPER_SET).
        trials: trials per object, 1 to MAX_TRIALS.
        seed: the run's seed; trial ``t`` is seeded ``seed * 1000 + t``.
        workers: worker processes (1: the trials run in this process); with the ray
            backend, the Ray CPUs of a local instance or the tasks in flight on a cluster.
        settings: the pipeline's settings (default: PipelineSettings()).
        on_progress: called with (trials done, trials in the run, last trial's id and outcome);
            first, on a resumed run, with the trials found done.
        compare: the folder of a run of the other perception (camera / truth) over the
            same trials: the report then sets the two side by side, trial by trial.
        backend: "threads" (this machine: ``workers`` processes) or "ray" (one Ray task per
            trial, on a local instance with ``workers`` CPUs or the cluster at
            ``ray_address``; vmgrasp.sweeps.backends). The results table is the same.
        ray_address: for the ray backend, "auto" or "HOST:PORT" of a running cluster.

    Raises:
        ParameterError: a bad trial or worker count, no objects, or a Ray cluster that
            cannot be reached (nothing is written then).
        UnknownNameError: an unknown object name or backend.
        SweepError: the folder holds a run of another seed, protocol or perception, or is being written.
    """
    start = time.perf_counter()
    if isinstance(trials, bool) or not isinstance(trials, int) or not 1 <= trials <= MAX_TRIALS:
        raise ParameterError(f"trials must be 1 to {MAX_TRIALS}, got {trials}")
    check_backend(backend, workers, ray_address, TRIAL_BACKENDS)
    settings = settings or PipelineSettings()
    specs = list(dict.fromkeys(str(o) for o in (objects if objects is not None else PAPER_SET)))
    if not specs:
        raise ParameterError("no objects to run")
    named = {load(s).name: s for s in specs}  # an unknown name is refused before any work
    order = [f"{n}/{t}" for n in named for t in range(trials)]
    # the backend first (a Ray instance that cannot start leaves no folder behind)
    with started_backend(backend, workers, ray_address, TRIAL_BACKENDS) as evaluator:
        ray = evaluator if isinstance(evaluator, RayBackend) else None
        return _run(Path(out), named, order, trials, seed, workers, settings, on_progress, compare, ray, start)


def _run(folder: Path, named: dict[str, str], order: list[str], trials: int, seed: int, workers: int,
         settings: PipelineSettings, on_progress: Callable[[int, int, str], None] | None,
         compare: str | Path | None, ray: RayBackend | None, start: float) -> PipelineRunOutputs:  # fmt: skip
    """run_pipeline's body, once the backend is up: the folder, the trials, the report."""
    from vmgrasp.sweeps.pipeline_report import write_report

    folder.mkdir(parents=True, exist_ok=True)
    with SweepLock(folder):
        table = ResultsTable.open(folder, settings.protocol, seed, COLUMNS)
        check_planner(folder, settings.plan.planner, bool(table.rows))
        mine = perception_of(settings)
        other = {r["perception"] for r in table.rows.values()} - {mine}
        if other:
            raise SweepError(f"{folder / 'results.csv'} holds a run with perception {other.pop()}; "
                             f"use another --out for perception {mine}")  # fmt: skip
        todo = [(s, t) for n, s in named.items() for t in range(trials) if f"{n}/{t}" not in table.rows]
        done = len(order) - len(todo)
        if done and on_progress is not None:
            on_progress(done, len(order), f"{done} done before")

        def finished(row: dict[str, object]) -> None:
            nonlocal done
            table.append([row])
            done += 1
            if on_progress is not None:
                on_progress(done, len(order), f"{row['trial_id']} {row['status']}")

        if ray is not None:
            with closing(ray.map_unordered(run_one, [(name, t, seed, settings) for name, t in todo])) as results:
                for row in results:
                    finished(row)
        elif workers == 1 or len(todo) <= 1:
            for name, t in todo:
                finished(run_one(name, t, seed, settings))
        else:
            _run_parallel(todo, seed, settings, min(workers, len(todo)), finished)
        table.rewrite_sorted(order)
        rows = [table.rows[i] for i in order if i in table.rows]
        wall = time.perf_counter() - start
        others = _compared_rows(compare) if compare is not None else None
        report, pictures = write_report(folder, rows, seed=seed, trials=trials, wall_time=wall, compare=others)
    return PipelineRunOutputs(folder, rows, report, pictures, wall)


def _compared_rows(folder: str | Path) -> list[dict[str, str]]:
    """The rows of another pipeline run's results.csv (for the report's comparison)."""
    import csv

    path = Path(folder) / "results.csv"
    if not path.is_file():
        raise ParameterError(f"no pipeline results to compare with: {path} does not exist")
    with path.open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    if not rows or "perception" not in rows[0]:
        raise ParameterError(f"{path} is not a pipeline run's results table")
    return rows


def _run_parallel(todo: list[tuple[str, int]], seed: int, settings: PipelineSettings, workers: int,
                  finished: Callable[[dict[str, object]], None]) -> None:  # fmt: skip
    """The trials in ``workers`` spawned processes, each row handed to ``finished`` as its
    trial completes. On an interruption or an error, the trials not finished are abandoned
    (the workers are stopped) and the error goes on; the finished rows are already written."""
    import multiprocessing

    pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"), initializer=_quiet_worker)
    try:
        pending: set[Future] = {pool.submit(run_one, name, t, seed, settings) for name, t in todo}
        while pending:
            complete, pending = wait(pending, return_when=FIRST_COMPLETED)
            failed = [f for f in complete if f.exception() is not None]
            for future in complete:
                if future.exception() is None:
                    finished(future.result())
            if failed:
                failed[0].result()  # raises the trial's error
    except BaseException:
        running = list((getattr(pool, "_processes", None) or {}).values())  # shutdown forgets them
        pool.shutdown(wait=False, cancel_futures=True)
        for process in running:
            process.terminate()  # the unfinished trials are lost, and run again on resumption
        raise
    pool.shutdown(wait=True)
