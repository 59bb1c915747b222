"""``vmgrasp sweep``: run a sweep into a folder (resumable), then write plots and report."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import mujoco

from vmgrasp import __version__, grasps
from vmgrasp.errors import UnknownNameError
from vmgrasp.execution import get_protocol
from vmgrasp.plan_file import PLANNERS
from vmgrasp.sweeps.backends import check_backend, started_backend
from vmgrasp.sweeps.plots import pose_chart, size_chart
from vmgrasp.sweeps.report import write_report
from vmgrasp.sweeps.runner import TrialRunner, run_sweep
from vmgrasp.sweeps.table import ResultsTable, SweepLock, check_physics, check_planner
from vmgrasp.sweeps.tolerance import pose_intervals, shared_ranges, size_intervals, size_points
from vmgrasp.sweeps.trials import SWEEPS, check_grasps, params_trials, pose_series, size_trials


@dataclass(frozen=True)
class SweepOutputs:
    """Files a sweep leaves in its folder."""

    results: Path
    size_chart: Path | None
    pose_chart: Path | None
    report: Path


def sweep(
    which: str,
    out: str | Path,
    *,
    grasp_names: tuple[str, ...] | None = None,
    protocol: str = "lift",
    workers: int = 2,
    quick: bool = False,
    seed: int = 0,
    on_progress: Callable[[int, int], None] | None = None,
    planner: str = "vmc",
    backend: str = "threads",
    ray_address: str | None = None,
) -> SweepOutputs:
    """Run (or resume) a sweep and write results.csv, the charts and report.md into ``out``.

    Args:
        which: "size", "pose", "params" or "all".
        out: output folder (created).
        grasp_names: grasp types to include (default: every registered one).
        protocol: "lift" or "shake6".
        workers: rollout threads.
        quick: the reduced grid (well under a minute).
        seed: seed of the size sweep's placement jitter.
        on_progress: called with (trials done, estimated total) after each batch.
        planner: what makes the plans: "vmc", the "interp" ablation or the "contact"
            baseline, whose cases each try three generated grasps and succeed when two do
            (a folder holds one planner's sweep: vmgrasp.sweeps.table.PLANNER_FILE records it).
        backend: "threads" (rollout threads here), "ray" (Ray tasks) or "warp" (MuJoCo Warp
            worlds; vmgrasp.sweeps.backends). The driver appends every batch to the table
            either way; threads and Ray give the same table, and a folder judged by MuJoCo
            Warp records it (vmgrasp.sweeps.table.PHYSICS_FILE) and takes no other backend.
        ray_address: for "ray": None starts a local instance with ``workers`` CPUs,
            "auto" or "HOST:PORT" joins a cluster (``workers`` tasks per batch).

    Raises:
        UnknownNameError: unknown sweep, grasp type or protocol.
        SweepError: the folder holds a table of another protocol or seed, or another
            sweep is writing it.
        ParameterError: for a worker count out of range.
    """
    if which not in (*SWEEPS, "all"):
        raise UnknownNameError("sweep", which, (*SWEEPS, "all"))
    get_protocol(protocol)
    check_backend(backend, workers, ray_address)
    names = check_grasps(tuple(grasp_names) if grasp_names is not None else grasps.names())
    if planner not in PLANNERS:
        raise UnknownNameError("planner", str(planner), PLANNERS)
    # the backend first (a Ray instance that cannot start leaves no folder behind)
    with started_backend(backend, workers, ray_address) as evaluator:
        return _run(which, Path(out), names, protocol, workers, quick, seed, on_progress, planner, evaluator)


def _run(which, folder, names, protocol, workers, quick, seed, on_progress, planner, evaluator) -> SweepOutputs:
    """The body of :func:`sweep`, its inputs checked and its backend started."""
    folder.mkdir(parents=True, exist_ok=True)
    kinds = SWEEPS if which == "all" else (which,)
    fixed = []
    if "size" in kinds:
        fixed += size_trials(names, quick)
    if "params" in kinds:
        fixed += params_trials(names, quick)
    pose_grasps = names if "pose" in kinds else ()
    with SweepLock(folder):
        table = ResultsTable.open(folder, protocol, seed)
        check_planner(folder, planner, bool(table.rows))
        check_physics(folder, "mujoco-warp" if evaluator.name == "warp" else "mujoco", bool(table.rows))
        runner = TrialRunner(protocol, seed, workers, planner=planner, backend=evaluator)
        run_sweep(table, runner, fixed, pose_grasps, quick, on_progress)
        order = [t.trial_id for t in fixed] + [t.trial_id for zero, steps in pose_series(pose_grasps, quick)
                                               for t in (zero, *steps)]  # fmt: skip
        table.rewrite_sorted(order)
        rows = list(table.rows.values())
        if on_progress is not None:
            on_progress(len(rows), len(rows))
        size_png = pose_png = None
        if any(r["sweep"] == "size" for r in rows):
            size_png = size_chart(size_points(rows), size_intervals(rows), folder / "size_tolerance.png")
        if any(r["sweep"] == "pose" for r in rows):
            intervals = pose_intervals(rows)
            pose_png = pose_chart(intervals, shared_ranges(intervals), folder / "pose_tolerance.png")
        versions = f"vmgrasp {__version__}, MuJoCo {mujoco.__version__}, seed {seed}"
        versions += f", planner {planner}" if planner != "vmc" else ""
        versions += ", quick grid" if quick else ""
        versions += ", judged by MuJoCo Warp (float32)" if evaluator.name == "warp" else ""
        report = write_report(rows, folder / "report.md", protocol=protocol, versions=versions)
    return SweepOutputs(table.path, size_png, pose_png, report)
