"""The ``vmgrasp`` command line (Typer). Thin: it parses options and calls the library."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer

from vmgrasp.errors import VmgraspError

app = typer.Typer(
    help="Plan robust closing motions for the Shadow Hand from coarse object templates.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
plan_app = typer.Typer(help="Plan the closing motion for a template.", no_args_is_help=True)
export_app = typer.Typer(help="Write the coupled planning model of a template as MJCF.", no_args_is_help=True)
app.add_typer(plan_app, name="plan")
app.add_typer(export_app, name="export-mjcf")

Position = Annotated[str, typer.Option("--position", help="Template centre x,y,z [m] in the world.")]
Orientation = Annotated[
    str,
    typer.Option("--orientation", help="Template orientation: quaternion w,x,y,z or rotations like 'x:90,z:30' [deg]."),
]
ParamOpt = Annotated[
    list[str] | None, typer.Option("--param", help="Override a planner parameter, NAME=VALUE (repeatable).")
]
OutOpt = Annotated[Path | None, typer.Option("--out", "-o", help="Write the plan (JSON) to this file.")]
RrdOpt = Annotated[Path | None, typer.Option("--rrd", help="Write a Rerun recording of the plan to this file.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")]


def _fail(message: str) -> None:
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code=2)


def _template(kind: str, position: str, orientation: str, **sizes: float):
    from vmgrasp.poses import Pose, parse_orientation, parse_vector
    from vmgrasp.templates import make_template

    pose = Pose(parse_vector(position, 3, "--position"), parse_orientation(orientation))
    return make_template(kind, pose, **sizes)


EvaluateOpt = Annotated[bool, typer.Option("--evaluate", help="Also execute the plan on the matched object.")]
ProtocolOpt = Annotated[str, typer.Option("--protocol", help="Evaluation protocol: lift or shake6.")]


def _run_plan(
    template,
    params: list[str] | None,
    out: Path | None,
    rrd: Path | None,
    as_json: bool,
    evaluate: bool = False,
    protocol: str = "lift",
) -> None:
    from vmgrasp.params import parse_overrides
    from vmgrasp.planner import plan
    from vmgrasp.summary import plan_summary, render_summary

    for path in (out, rrd):
        if path is not None and not path.parent.exists():
            _fail(f"directory {path.parent} does not exist")
    overrides = parse_overrides(params or [])
    if evaluate:
        _check_protocol(protocol)
    result = plan(template, overrides=overrides, rrd=rrd)
    if out is not None:
        result.save(out)
    summary = plan_summary(result)
    evaluation = _evaluate(result, {}, (0.0, 0.0, 0.0), (), protocol, 400.0, 1.0) if evaluate else None
    if as_json:
        typer.echo(json.dumps(summary if evaluation is None else {**summary, "evaluation": evaluation}, indent=1))
    else:
        typer.echo(render_summary(summary))
        if out is not None:
            typer.echo(f"plan written to {out}")
        if rrd is not None:
            typer.echo(f"Rerun recording written to {rrd} (open with: rerun {rrd})")
        if evaluation is not None:
            from vmgrasp.summary import render_outcome

            typer.echo(render_outcome(evaluation))


def _check_protocol(protocol: str) -> None:
    from vmgrasp.errors import UnknownNameError
    from vmgrasp.execution import PROTOCOLS

    if protocol not in PROTOCOLS:
        raise UnknownNameError("protocol", protocol, PROTOCOLS)


def _evaluate(plan_obj, sizes, offset, rotations, protocol, density, friction, rrd=None) -> dict:
    from vmgrasp.execution import evaluate
    from vmgrasp.objects import object_from_template
    from vmgrasp.summary import outcome_summary

    obj = object_from_template(
        plan_obj.template, sizes=sizes, offset=offset, rotations=rotations, density=density, friction=friction
    )
    outcome = evaluate(plan_obj, obj, protocol=protocol, rrd=rrd)
    return outcome_summary(outcome, obj.shape.to_dict())


@plan_app.command("cylinder")
def plan_cylinder(
    diameter: Annotated[float, typer.Option(help="Cylinder diameter [m].")] = 0.05,
    height: Annotated[float, typer.Option(help="Cylinder height [m].")] = 0.15,
    position: Position = "0,0,0",
    orientation: Orientation = "1,0,0,0",
    param: ParamOpt = None,
    out: OutOpt = None,
    rrd: RrdOpt = None,
    json_: JsonOpt = False,
    evaluate: EvaluateOpt = False,
    protocol: ProtocolOpt = "lift",
) -> None:
    """Medium wrap of a cylinder (axis along the template's z)."""
    template = _template("cylinder", position, orientation, diameter=diameter, height=height)
    _run_plan(template, param, out, rrd, json_, evaluate, protocol)


@plan_app.command("sphere")
def plan_sphere(
    diameter: Annotated[float, typer.Option(help="Sphere diameter [m].")] = 0.07,
    position: Position = "0,0,0",
    orientation: Orientation = "1,0,0,0",
    param: ParamOpt = None,
    out: OutOpt = None,
    rrd: RrdOpt = None,
    json_: JsonOpt = False,
    evaluate: EvaluateOpt = False,
    protocol: ProtocolOpt = "lift",
) -> None:
    """Power sphere grasp of a sphere."""
    _run_plan(_template("sphere", position, orientation, diameter=diameter), param, out, rrd, json_, evaluate, protocol)


@plan_app.command("box")
def plan_box(
    thickness: Annotated[float, typer.Option(help="Box thickness [m] (local z).")] = 0.02,
    width: Annotated[float, typer.Option(help="Box width [m] (local x).")] = 0.06,
    length: Annotated[float, typer.Option(help="Box length [m] (local y).")] = 0.10,
    position: Position = "0,0,0",
    orientation: Orientation = "1,0,0,0",
    param: ParamOpt = None,
    out: OutOpt = None,
    rrd: RrdOpt = None,
    json_: JsonOpt = False,
    evaluate: EvaluateOpt = False,
    protocol: ProtocolOpt = "lift",
) -> None:
    """Lateral pinch of a flat box."""
    sizes = dict(thickness=thickness, width=width, length=length)
    _run_plan(_template("box", position, orientation, **sizes), param, out, rrd, json_, evaluate, protocol)


def _export(template, params: list[str] | None, output: Path) -> None:
    from vmgrasp.export import export_mjcf
    from vmgrasp.params import parse_overrides

    if not output.parent.exists():
        _fail(f"directory {output.parent} does not exist")
    export_mjcf(template, output, overrides=parse_overrides(params or []))
    typer.echo(f"coupled model written to {output} (open with: python -m mujoco.viewer --mjcf {output})")


OutputOpt = Annotated[Path, typer.Option("--output", "-o", help="MJCF file to write.")]


@export_app.command("cylinder")
def export_cylinder(
    output: OutputOpt,
    diameter: Annotated[float, typer.Option(help="Cylinder diameter [m].")] = 0.05,
    height: Annotated[float, typer.Option(help="Cylinder height [m].")] = 0.15,
    position: Position = "0,0,0",
    orientation: Orientation = "1,0,0,0",
    param: ParamOpt = None,
) -> None:
    """Export the medium-wrap coupled model of a cylinder."""
    _export(_template("cylinder", position, orientation, diameter=diameter, height=height), param, output)


@export_app.command("sphere")
def export_sphere(
    output: OutputOpt,
    diameter: Annotated[float, typer.Option(help="Sphere diameter [m].")] = 0.07,
    position: Position = "0,0,0",
    orientation: Orientation = "1,0,0,0",
    param: ParamOpt = None,
) -> None:
    """Export the power-sphere coupled model of a sphere."""
    _export(_template("sphere", position, orientation, diameter=diameter), param, output)


@export_app.command("box")
def export_box(
    output: OutputOpt,
    thickness: Annotated[float, typer.Option(help="Box thickness [m].")] = 0.02,
    width: Annotated[float, typer.Option(help="Box width [m].")] = 0.06,
    length: Annotated[float, typer.Option(help="Box length [m].")] = 0.10,
    position: Position = "0,0,0",
    orientation: Orientation = "1,0,0,0",
    param: ParamOpt = None,
) -> None:
    """Export the lateral-pinch coupled model of a flat box."""
    sizes = dict(thickness=thickness, width=width, length=length)
    _export(_template("box", position, orientation, **sizes), param, output)


@app.command("evaluate")
def evaluate_command(
    plan_file: Annotated[Path, typer.Argument(help="A plan file written by 'vmgrasp plan --out'.")],
    diameter: Annotated[float | None, typer.Option(help="Object diameter [m] (cylinder, sphere).")] = None,
    height: Annotated[float | None, typer.Option(help="Object height [m] (cylinder).")] = None,
    thickness: Annotated[float | None, typer.Option(help="Object thickness [m] (box).")] = None,
    width: Annotated[float | None, typer.Option(help="Object width [m] (box).")] = None,
    length: Annotated[float | None, typer.Option(help="Object length [m] (box).")] = None,
    offset: Annotated[str, typer.Option(help="Object offset dx,dy,dz [m] in the template frame.")] = "0,0,0",
    rotate: Annotated[
        list[str] | None, typer.Option(help="Object rotation AXIS:DEG about the template's axes (repeatable).")
    ] = None,
    protocol: ProtocolOpt = "lift",
    density: Annotated[float, typer.Option(help="Object density [kg/m^3].")] = 400.0,
    friction: Annotated[float, typer.Option(help="Object friction coefficient.")] = 1.0,
    rrd: Annotated[Path | None, typer.Option("--rrd", help="Write a Rerun recording of the execution.")] = None,
    json_: JsonOpt = False,
) -> None:
    """Execute a plan open-loop on the simulated physical hand and judge the grasp.

    The object defaults to the template exactly; sizes and pose errors change it. The exit
    code is 0 whatever the outcome (a failed grasp is a result).
    """
    from vmgrasp.objects import parse_rotations
    from vmgrasp.plan import Plan
    from vmgrasp.poses import parse_vector
    from vmgrasp.summary import render_outcome

    _check_protocol(protocol)
    if rrd is not None and not rrd.parent.exists():
        _fail(f"directory {rrd.parent} does not exist")
    loaded = Plan.load(plan_file)
    given = dict(diameter=diameter, height=height, thickness=thickness, width=width, length=length)
    sizes = {k: v for k, v in given.items() if v is not None}
    result = _evaluate(
        loaded,
        sizes,
        parse_vector(offset, 3, "--offset"),
        parse_rotations(rotate or []),
        protocol,
        density,
        friction,
        rrd,
    )
    typer.echo(json.dumps(result, indent=1) if json_ else render_outcome(result))
    if rrd is not None and not json_:
        typer.echo(f"Rerun recording written to {rrd} (open with: rerun {rrd})")


@app.command("sweep")
def sweep_command(
    which: Annotated[str, typer.Argument(help="size, pose, params or all.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Output folder (results.csv, charts, report.md).")],
    grasp: Annotated[list[str] | None, typer.Option("--grasp", help="Grasp types to include (repeatable).")] = None,
    protocol: ProtocolOpt = "lift",
    workers: Annotated[int, typer.Option(help="Rollout threads.")] = 2,
    quick: Annotated[bool, typer.Option("--quick", help="A reduced grid, well under a minute.")] = False,
    seed: Annotated[int, typer.Option(help="Seed of the size sweep's placement jitter.")] = 0,
) -> None:
    """Robustness sweeps: object size, pose errors and parameter changes.

    Results are appended as trials finish; rerunning the same command resumes, skipping
    what is done. Writes results.csv, size_tolerance.png, pose_tolerance.png, report.md.
    """
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    from vmgrasp.params import GRASP_TYPES
    from vmgrasp.sweeps import sweep

    if workers < 1:
        _fail("--workers must be at least 1")
    console = Console(stderr=True)
    columns = (TextColumn("sweep {task.description}"), BarColumn(), MofNCompleteColumn(),
               TextColumn("{task.fields[rate]}"), TimeElapsedColumn(), TimeRemainingColumn())  # fmt: skip
    with Progress(*columns, console=console, transient=False) as progress:
        task = progress.add_task(which, total=None, rate="")
        start = [None]

        def update(done: int, total: int) -> None:
            import time

            now = time.perf_counter()
            if start[0] is None:
                start[0] = (now, done)
            t0, d0 = start[0]
            rate = f"{(done - d0) / (now - t0):.2f} trials/s" if now > t0 and done > d0 else ""
            progress.update(task, completed=done, total=total, rate=rate)

        try:
            result = sweep(which, out, grasps=tuple(grasp or GRASP_TYPES), protocol=protocol, workers=workers,
                           quick=quick, seed=seed, on_progress=update)  # fmt: skip
        except KeyboardInterrupt:
            console.print(
                f"interrupted: finished trials are in {out / 'results.csv'}; rerun the same command to resume"
            )
            raise typer.Exit(code=130) from None
    _print_sweep_summary(result)


def _print_sweep_summary(result) -> None:
    import csv

    from rich.console import Console
    from rich.table import Table

    from vmgrasp.sweep_trials import POSE_AXES
    from vmgrasp.tolerance import pose_intervals, shared_ranges, size_intervals

    rows = list(csv.DictReader(result.results.open()))
    table = Table(title="tolerance")
    for col in ("grasp", "case", "interval"):
        table.add_column(col)
    for (grasp, t), interval in size_intervals(rows).items():
        text = "none" if interval is None else f"{interval.lo * 100:g}-{interval.hi * 100:g} cm"
        table.add_row(grasp, f"size, template {t * 100:g} cm", text)
    for (grasp, axis), interval in shared_ranges(pose_intervals(rows)).items():
        scale, unit = (1.0, "deg") if dict(POSE_AXES[grasp])[axis] == "rotation" else (100.0, "cm")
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


def main() -> None:
    """Entry point: run the app, turning every VmgraspError into one line and exit code 2."""
    try:
        code = app(standalone_mode=False)
        if isinstance(code, int) and code:
            sys.exit(code)
    except VmgraspError as exc:
        typer.echo(f"error: {exc}", err=True)
        sys.exit(2)
    except typer.Exit as exc:
        sys.exit(exc.exit_code)
    except (typer.Abort, KeyboardInterrupt):
        typer.echo("aborted", err=True)
        sys.exit(130)
    except Exception as exc:  # Typer's (vendored click) usage errors
        if hasattr(exc, "show") and hasattr(exc, "exit_code"):
            exc.show()
            sys.exit(2)
        raise


if __name__ == "__main__":
    main()
