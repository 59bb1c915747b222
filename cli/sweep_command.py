"""``vmgrasp sweep``: the robustness sweeps, with progress, resumable."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from vmgrasp.cli.options import BackendOpt, PlannerOpt, ProtocolOpt, RayAddressOpt, check_out_folder, check_planner


def sweep_command(
    which: Annotated[str, typer.Argument(help="size, pose, params or all.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Output folder (results.csv, charts, report.md).")],
    grasp: Annotated[list[str] | None, typer.Option("--grasp", help="Grasp types to include (repeatable).")] = None,
    protocol: ProtocolOpt = "lift",
    workers: Annotated[int, typer.Option(help="Rollout threads.")] = 2,
    quick: Annotated[bool, typer.Option("--quick", help="A reduced grid, well under a minute.")] = False,
    seed: Annotated[int, typer.Option(help="Seed of the size sweep's placement jitter.")] = 0,
    planner: PlannerOpt = "vmc",
    backend: BackendOpt = "threads",
    ray_address: RayAddressOpt = None,
) -> None:
    """Robustness sweeps: object size, pose errors and parameter changes.

    Results are appended as trials finish; rerunning the same command resumes, skipping
    what is done. Writes results.csv, size_tolerance.png, pose_tolerance.png, report.md.
    """
    import time

    from vmgrasp.cli.progress import ResumableProgress
    from vmgrasp.sweeps import sweep
    from vmgrasp.sweeps.backends import check_backend

    check_planner(planner)
    check_out_folder(out)
    check_backend(backend, workers, ray_address)
    start: list[tuple[float, int]] = []

    with ResumableProgress(f"sweep {which}", out / "results.csv", "trials") as progress:

        def update(done: int, total: int) -> None:
            now = time.perf_counter()
            if not start:
                start.append((now, done))
            t0, d0 = start[0]
            rate = f"{(done - d0) / (now - t0):.2f} trials/s" if now > t0 and done > d0 else ""
            progress.update(done, total, rate)

        result = sweep(which, out, grasp_names=tuple(grasp) if grasp else None, protocol=protocol,
                       workers=workers, quick=quick, seed=seed, on_progress=update, planner=planner,
                       backend=backend, ray_address=ray_address)  # fmt: skip
    _print_sweep_summary(result)


def _print_sweep_summary(result) -> None:
    import csv

    from rich.console import Console
    from rich.table import Table

    from vmgrasp import grasps
    from vmgrasp.sweeps.tolerance import pose_intervals, shared_ranges, size_intervals

    rows = list(csv.DictReader(result.results.open()))
    table = Table(title="tolerance")
    for col in ("grasp", "case", "interval"):
        table.add_column(col)
    for (grasp, t), interval in size_intervals(rows).items():
        text = "none" if interval is None else f"{interval.lo * 100:g}-{interval.hi * 100:g} cm"
        table.add_row(grasp, f"size, template {t * 100:g} cm", text)
    for (grasp, axis), interval in shared_ranges(pose_intervals(rows)).items():
        kind = grasps.get(grasp).sweep.axis(axis).kind
        scale, unit = (1.0, "deg") if kind == "rotation" else (100.0, "cm")
        text = "none" if interval is None else f"{interval.lo * scale:+g} to {interval.hi * scale:+g} {unit}"
        table.add_row(grasp, f"pose {axis}, shared", text)
    failed = sum(1 for r in rows if r["sweep"] == "params" and r["success"] != "1")
    if any(r["sweep"] == "params" for r in rows):
        table.add_row("all", "params failures", str(failed))
    Console().print(table)
    typer.echo(f"results: {result.results}\nreport: {result.report}")
    for chart in (result.size_chart, result.pose_chart):
        if chart is not None:
            typer.echo(f"chart: {chart}")


def compare_command(
    which: Annotated[str, typer.Argument(help="pose, size, all (pose and size) or objects (the everyday objects).")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Output folder (one run per planner, comparison*).")],
    planner: Annotated[
        list[str] | None,
        typer.Option("--planner", help="Planners to compare (repeatable; default: vmc, interp and contact)."),
    ] = None,
    protocol: ProtocolOpt = "lift",
    workers: Annotated[int, typer.Option(help="Rollout threads.")] = 2,
    quick: Annotated[bool, typer.Option("--quick", help="The sweeps' reduced grid.")] = False,
    seed: Annotated[int, typer.Option(help="Seed of the size sweep's placement jitter.")] = 0,
    backend: BackendOpt = "threads",
    ray_address: RayAddressOpt = None,
) -> None:
    """Run the same sweep grid (or the everyday-object run) for each planner (DIR/<planner>/,
    resumable) and compare: per combination the succeeding intervals (comparison.csv, .md,
    .png), or per object which planner holds it (comparison_objects.csv, .md)."""
    from vmgrasp.cli.progress import ResumableProgress
    from vmgrasp.sweeps.backends import BACKENDS, TRIAL_BACKENDS, check_backend
    from vmgrasp.sweeps.compare import compare

    check_out_folder(out)
    check_backend(backend, workers, ray_address, TRIAL_BACKENDS if which == "objects" else BACKENDS)
    planners = tuple(planner) if planner else ("vmc", "interp", "contact")
    with ResumableProgress(f"compare {which}", out, "trials") as progress:
        paths = compare(which, out, planners=planners, protocol=protocol, workers=workers, quick=quick, seed=seed,
                        on_progress=lambda done, total: progress.update(done, total, ""), backend=backend,
                        ray_address=ray_address)  # fmt: skip
    for path in paths:
        typer.echo(f"written: {path}")
