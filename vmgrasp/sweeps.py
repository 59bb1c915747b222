"""``vmgrasp sweep``: run a sweep into a folder (resumable), then write plots and report."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import mujoco

from vmgrasp import __version__
from vmgrasp.errors import UnknownNameError
from vmgrasp.execution import PROTOCOLS
from vmgrasp.params import GRASP_TYPES
from vmgrasp.sweep_plots import pose_chart, size_chart
from vmgrasp.sweep_report import write_report
from vmgrasp.sweep_runner import ResultsTable, TrialRunner, run_sweep
from vmgrasp.sweep_trials import SWEEPS, check_grasps, params_trials, pose_series, size_trials
from vmgrasp.tolerance import pose_intervals, shared_ranges, size_intervals, size_points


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
    grasps: tuple[str, ...] = GRASP_TYPES,
    protocol: str = "lift",
    workers: int = 2,
    quick: bool = False,
    seed: int = 0,
    on_progress: Callable[[int, int], None] | None = None,
) -> SweepOutputs:
    """Run (or resume) a sweep and write results.csv, the charts and report.md into ``out``.

    Args:
        which: "size", "pose", "params" or "all".
        out: output folder (created).
        grasps: grasp types to include.
        protocol: "lift" or "shake6".
        workers: rollout threads.
        quick: the reduced grid (well under a minute).
        seed: seed of the size sweep's placement jitter.
        on_progress: called with (trials done, estimated total) after each batch.

    Raises:
        UnknownNameError: unknown sweep, grasp type or protocol.
        SweepError: the folder holds a table of another protocol or seed.
    """
    if which not in (*SWEEPS, "all"):
        raise UnknownNameError("sweep", which, (*SWEEPS, "all"))
    if protocol not in PROTOCOLS:
        raise UnknownNameError("protocol", protocol, PROTOCOLS)
    grasps = check_grasps(tuple(grasps))
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    kinds = SWEEPS if which == "all" else (which,)
    fixed = []
    if "size" in kinds:
        fixed += size_trials(grasps, quick)
    if "params" in kinds:
        fixed += params_trials(grasps, quick)
    pose_grasps = grasps if "pose" in kinds else ()
    table = ResultsTable.open(folder, protocol, seed)
    runner = TrialRunner(protocol, seed, workers)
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
    versions = f"vmgrasp {__version__}, MuJoCo {mujoco.__version__}, seed {seed}" + (", quick grid" if quick else "")
    report = write_report(rows, folder / "report.md", protocol=protocol, versions=versions)
    return SweepOutputs(table.path, size_png, pose_png, report)
