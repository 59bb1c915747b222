"""``vmgrasp pipeline``: depth camera -> segmentation -> fit -> placement -> reach -> plan -> grasp."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer
from typer.core import TyperGroup

from vmgrasp.cli.options import (
    BackendOpt,
    CategoryOpt,
    JsonOpt,
    MassOpt,
    PlannerOpt,
    RayAddressOpt,
    check_parent,
    check_planner,
)


class _TrialByDefault(TyperGroup):
    """``vmgrasp pipeline NAME ...`` runs one trial: a first word that is not a subcommand
    is the object of the ``trial`` command."""

    def parse_args(self, ctx, args):  # noqa: D102 (click's)
        if args and args[0] not in self.commands and not args[0].startswith("-"):
            args = ["trial", *args]
        return super().parse_args(ctx, args)


pipeline_app = typer.Typer(
    cls=_TrialByDefault,
    help="The autonomous pipeline: a simulated depth camera sees the object; segmentation, template fit, "
    "placement, reach, plan and grasp follow. 'vmgrasp pipeline NAME' runs one trial.",
    no_args_is_help=True,
    rich_markup_mode=None,
)


@pipeline_app.command("trial")
def pipeline_trial(
    name: Annotated[str, typer.Argument(help="A shipped object's name, a mesh file or a folder of pieces.")],
    seed: Annotated[int, typer.Option(help="Seed of the object's random placement and of the camera's noise.")] = 0,
    yaw: Annotated[float | None, typer.Option(help="The object's turn about the vertical [deg] (default: drawn).")] = (
        None
    ),
    template: Annotated[str | None, typer.Option("--template", help="Force the template kind.")] = None,
    ideal: Annotated[bool, typer.Option("--ideal-camera", help="No depth noise or missing pixels.")] = False,
    rrd: Annotated[Path | None, typer.Option("--rrd", help="Write a Rerun recording of the trial.")] = None,
    png: Annotated[Path | None, typer.Option("--png", help="Write a picture of the trial (depth, fit, outcome).")] = (
        None
    ),
    truth: Annotated[
        bool, typer.Option("--truth", help="Skip perception: the real mesh's own fit at its real pose.")
    ] = False,
    planner: PlannerOpt = "vmc",
    mass: MassOpt = None,
    category: CategoryOpt = None,
    json_: JsonOpt = False,
) -> None:
    """One trial: the object at a seeded random pose on a table, seen by one depth camera.

    The exit code is 0 whatever the outcome; the stage the trial stopped at is printed.
    """
    import dataclasses
    import math

    from vmgrasp import objects
    from vmgrasp.errors import ParameterError
    from vmgrasp.objects.fit import KINDS
    from vmgrasp.sweeps.pipeline import PipelineSettings, run_trial_traced

    check_parent(rrd, png)
    if yaw is not None and not math.isfinite(yaw):
        raise ParameterError(f"--yaw must be a finite number of degrees, got {yaw}")
    if template is not None and template not in KINDS:
        from vmgrasp.errors import UnknownNameError

        raise UnknownNameError("template kind", template, KINDS)
    from vmgrasp.sweeps.placement import PlanSettings

    check_planner(planner)
    settings = dataclasses.replace(PipelineSettings(), plan=PlanSettings(planner=planner))
    if ideal:
        settings = dataclasses.replace(settings, noise=None)
    if truth:
        settings = dataclasses.replace(settings, ground_truth=True)
    obj = objects.with_properties(objects.load(name), mass=mass, category=category)
    trial, trace = run_trial_traced(obj, seed=seed, yaw=yaw, kind=template, settings=settings,
                                   trace_execution=rrd is not None)  # fmt: skip
    if rrd is not None:
        from vmgrasp.viz import record_pipeline

        record_pipeline(trial, trace, rrd)
    if png is not None:
        from vmgrasp.sweeps.pipeline_figure import trial_figure

        trial_figure(trial, trace, png)
    if json_:
        typer.echo(json.dumps(trial.to_dict(), indent=1))
        return
    x, y, _ = trial.pose.position
    seen = "perception skipped (--truth)" if truth else f"the camera saw {trial.cloud_points} points of it"
    typer.echo(f"{trial.name}: at ({x * 100:+.1f}, {y * 100:+.1f}) cm, turned {trial.yaw:.0f} deg; {seen}")
    if trial.template is not None:
        t = trial.template
        sizes = ", ".join(f"{k} {v * 100:.1f} cm" for k, v in t.sizes.items())
        typer.echo(f"fit: {t.kind} ({sizes}), residual {t.residual * 1000:.1f} mm")
    if trial.fit_errors is not None:
        e = trial.fit_errors
        sizes = ", ".join(f"{k} {v * 1000:+.1f} mm" for k, v in e.sizes.items())
        typer.echo(f"fit error against the truth: centre {e.centre * 1000:.1f} mm, {sizes}, axis {e.axis:.1f} deg")
    if trial.placement is not None:
        p = trial.placement
        typer.echo(f"placement: {p.approach}, {'at a table edge' if p.support is not None else 'on the table'}")
    o = trial.outcome
    typer.echo(f"stopped at: {trial.stage}; {o.protocol}: {o.status.upper()}" + (f" ({o.reason})" if o.reason else ""))
    if rrd is not None:
        typer.echo(f"Rerun recording written to {rrd} (open with: rerun {rrd})")
    if png is not None:
        typer.echo(f"picture written to {png}")


@pipeline_app.command("run")
def pipeline_run(
    out: Annotated[Path, typer.Option("--out", "-o", help="Output folder (results.csv, report.md, pipeline.png).")],
    only: Annotated[
        list[str] | None, typer.Option("--object", help="Run this object (repeatable; default: the paper's twelve).")
    ] = None,
    all_: Annotated[bool, typer.Option("--all", help="Run every shipped object.")] = False,
    trials: Annotated[int, typer.Option(help="Trials per object.")] = 5,
    seed: Annotated[int, typer.Option(help="Seed of the run; trial t is seeded seed x 1000 + t.")] = 0,
    workers: Annotated[
        int, typer.Option(help="Worker processes (1: in this process); with --backend ray, Ray CPUs or tasks.")
    ] = 2,
    truth: Annotated[
        bool, typer.Option("--truth", help="Skip perception: the real mesh's own fit at its real pose.")
    ] = False,
    compare: Annotated[
        Path | None, typer.Option("--compare", help="A run of the other perception to set beside this one.")
    ] = None,
    planner: PlannerOpt = "vmc",
    backend: BackendOpt = "threads",
    ray_address: RayAddressOpt = None,
) -> None:
    """Many trials: each object of the set at seeded random poses, seen by the depth camera,
    fitted, placed, planned and grasped.

    The default set is the paper's twelve pipeline objects (stand-ins where the shipped set
    lacks one). Trials are appended as they finish; rerunning the same command resumes.
    Writes results.csv, report.md and pipeline.png.
    """
    import time

    from vmgrasp import objects
    from vmgrasp.cli.options import check_out_folder, fail
    from vmgrasp.cli.progress import ResumableProgress
    from vmgrasp.errors import VmgraspError
    from vmgrasp.sweeps.backends import TRIAL_BACKENDS, check_backend
    from vmgrasp.sweeps.pipeline_run import MAX_TRIALS, PAPER_SET, PAPER_SUCCESSES, PAPER_TRIALS, run_pipeline

    if all_ and only:
        fail("give --all or --object, not both")
    if not 1 <= trials <= MAX_TRIALS:
        fail(f"--trials must be 1 to {MAX_TRIALS}, got {trials}")
    names = list(objects.names()) if all_ else list(only) if only else list(PAPER_SET)
    try:
        check_backend(backend, workers, ray_address, TRIAL_BACKENDS)
        for name in names:
            objects.load(name)
    except VmgraspError as exc:
        fail(str(exc))
    check_out_folder(out)
    if compare is not None and not (compare / "results.csv").is_file():
        fail(f"--compare: no pipeline results in {compare}")
    import dataclasses

    from vmgrasp.sweeps.pipeline import PipelineSettings
    from vmgrasp.sweeps.placement import PlanSettings

    check_planner(planner)
    settings = dataclasses.replace(PipelineSettings(), ground_truth=truth, plan=PlanSettings(planner=planner))
    start = time.perf_counter()
    with ResumableProgress("pipeline", out / "results.csv", "trials") as progress:
        result = run_pipeline(out, objects=names, trials=trials, seed=seed, workers=workers, settings=settings,
                              on_progress=progress.update, compare=compare, backend=backend,
                              ray_address=ray_address)  # fmt: skip
    n, ok = len(result.rows), result.successes
    typer.echo(f"succeeded {ok} of {n} trials ({100 * ok / max(1, n):.1f} %; the paper: {PAPER_SUCCESSES} of "
               f"{PAPER_TRIALS}), in {time.perf_counter() - start:.0f} s; report: {result.report}")  # fmt: skip
