"""The ``vmgrasp`` command line (Typer). Thin: it parses options and calls the library.

The per-kind commands (``plan cylinder``, ``export-mjcf box`` ...) are generated from the
grasp registry and the template classes, so a new template kind or grasp type needs no
new command here.
"""

from __future__ import annotations

import dataclasses
import inspect
import json
import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from vmgrasp import grasps
from vmgrasp.errors import VmgraspError
from vmgrasp.templates import TEMPLATE_KINDS, Template

app = typer.Typer(
    help="Plan robust closing motions for the Shadow Hand from coarse object templates.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)
plan_app = typer.Typer(help="Plan the closing motion for a template.", no_args_is_help=True, rich_markup_mode=None)
export_app = typer.Typer(
    help="Write the coupled planning model of a template as MJCF.", no_args_is_help=True, rich_markup_mode=None
)
objects_app = typer.Typer(help="Everyday objects: the shipped set and your own meshes.", no_args_is_help=True,
                          rich_markup_mode=None)  # fmt: skip
app.add_typer(plan_app, name="plan")
app.add_typer(export_app, name="export-mjcf")
app.add_typer(objects_app, name="objects")

Position = Annotated[str, typer.Option("--position", help="Template centre x,y,z [m] in the world.")]
Orientation = Annotated[
    str,
    typer.Option("--orientation", help="Template orientation: quaternion w,x,y,z or rotations like 'x:90,z:30' [deg]."),
]
ParamOpt = Annotated[
    list[str] | None, typer.Option("--param", help="Override a planner parameter, NAME=VALUE (repeatable).")
]
PregraspOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--pregrasp",
        help="Override a pre-grasp field, NAME=VALUE, NAME.JOINT=VALUE or NAME=V1,V2 (repeatable; "
        "'vmgrasp grasps GRASP' lists the fields).",
    ),
]
PregraspFileOpt = Annotated[
    Path | None, typer.Option("--pregrasp-file", help="TOML file of pre-grasp fields to override.")
]
GraspOpt = Annotated[str | None, typer.Option("--grasp", help="Grasp type (default: the template kind's).")]
OutOpt = Annotated[Path | None, typer.Option("--out", "-o", help="Write the plan (JSON) to this file.")]
RrdOpt = Annotated[Path | None, typer.Option("--rrd", help="Write a Rerun recording of the plan to this file.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")]
EvaluateOpt = Annotated[bool, typer.Option("--evaluate", help="Also execute the plan on the matched object.")]
ViewOpt = Annotated[
    bool, typer.Option("--view", help="Open the Rerun viewer on the recording (written to --rrd, or a temporary file).")
]
ProtocolOpt = Annotated[str, typer.Option("--protocol", help="Evaluation protocol: lift or shake6.")]


def _fail(message: str) -> None:
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code=2)


def _check_parent(*paths: Path | None) -> None:
    """Refuse output files that cannot be written, before any work: a folder, an empty
    name, a missing or unwritable folder."""
    for path in paths:
        if path is None:
            continue
        if str(path) in ("", ".") or path.is_dir():
            _fail(f"{str(path) or repr('')} is a folder; give a file name")
        if not path.parent.exists():
            _fail(f"directory {path.parent} does not exist")
        if not path.parent.is_dir():
            _fail(f"{path.parent} is not a directory")
        _probe_writable(path.parent)


def _check_out_folder(folder: Path) -> None:
    """Refuse an output folder that is a file or cannot be created or written."""
    if folder.exists() and not folder.is_dir():
        _fail(f"{folder} exists and is not a folder")
    existing = folder
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        _fail(f"{existing} is not a directory")
    _probe_writable(existing)


def _probe_writable(folder: Path) -> None:
    """Create and remove a temporary file in ``folder`` (permissions, read-only file systems)."""
    import os
    import tempfile

    try:
        fd, probe = tempfile.mkstemp(prefix=".vmgrasp-probe-", dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        _fail(f"cannot write to {folder}: {exc.strerror}")


def _template(kind: str, position: str, orientation: str, sizes: dict[str, float]) -> Template:
    from vmgrasp.poses import Pose, parse_orientation, parse_vector
    from vmgrasp.templates import make_template

    pose = Pose(parse_vector(position, 3, "--position"), parse_orientation(orientation))
    return make_template(kind, pose, **sizes)


def _planning_inputs(kind, sizes, grasp, position, orientation, param, pregrasp, pregrasp_file):
    """Template, grasp type name, parameter overrides and pre-grasp configuration from the
    options (the defaults, then a TOML file, then ``--pregrasp`` items)."""
    from vmgrasp.grasps.config import assignments_from_items
    from vmgrasp.overrides import param_overrides

    template = _template(kind, position, orientation, sizes)
    overrides = param_overrides(param or [])
    entry = grasps.get(grasp) if grasp is not None else grasps.for_template(template.kind)
    config = entry.pregrasp
    if pregrasp_file is not None:
        config = config.with_toml(pregrasp_file)
    if pregrasp:
        config = config.with_assignments(assignments_from_items(pregrasp))
    return template, entry.name, overrides, config


def _size_parameters(cls: type[Template]) -> list[inspect.Parameter]:
    """One ``--NAME`` option per size of a template class, with its unit and default."""
    out = []
    for f in dataclasses.fields(cls):
        if f.name not in cls.limits:
            continue
        lo, hi = cls.limits[f.name]
        option = typer.Option(f"--{f.name}", help=f"{cls.kind.capitalize()} {f.name} [m], {lo:g} to {hi:g}.")
        out.append(inspect.Parameter(f.name, inspect.Parameter.KEYWORD_ONLY, default=f.default,
                                     annotation=Annotated[float, option]))  # fmt: skip
    return out


def _with_sizes(func, cls: type[Template], doc: str):
    """A copy of ``func`` whose signature also holds ``cls``'s size options; it calls
    ``func(kind, sizes, **other_options)``."""
    sizes = _size_parameters(cls)
    names = {p.name for p in sizes}
    own = [p for p in inspect.signature(func, eval_str=True).parameters.values() if p.name not in ("kind", "sizes")]

    def command(**kwargs: Any) -> None:
        func(cls.kind, {n: kwargs.pop(n) for n in list(kwargs) if n in names}, **kwargs)

    command.__signature__ = inspect.Signature(sizes + own)  # type: ignore[attr-defined]
    command.__doc__ = doc
    command.__name__ = f"{func.__name__}_{cls.kind}"
    return command


def _plan(
    kind: str,
    sizes: dict[str, float],
    *,
    grasp: GraspOpt = None,
    position: Position = "0,0,0",
    orientation: Orientation = "1,0,0,0",
    param: ParamOpt = None,
    pregrasp: PregraspOpt = None,
    pregrasp_file: PregraspFileOpt = None,
    out: OutOpt = None,
    rrd: RrdOpt = None,
    json_: JsonOpt = False,
    evaluate: EvaluateOpt = False,
    protocol: ProtocolOpt = "lift",
    view: ViewOpt = False,
) -> None:
    _check_parent(out, rrd)
    template, grasp_name, overrides, config = _planning_inputs(
        kind, sizes, grasp, position, orientation, param, pregrasp, pregrasp_file
    )
    if evaluate:
        _check_protocol(protocol)
    _run_plan(template, grasp_name, None, overrides, config, out, rrd, json_, evaluate, protocol, view)


def _run_plan(template, grasp_name, params, overrides, config, out, rrd, as_json, evaluate=False,
              protocol="lift", view=False) -> None:  # fmt: skip
    from vmgrasp.cli.summary import plan_summary, render_outcome, render_summary
    from vmgrasp.planning import plan_run

    run = plan_run(template, grasp=grasp_name, params=params, overrides=overrides, pregrasp=config)
    result = run.plan
    if view and rrd is None:
        rrd = _scratch_recording(f"plan-{template.kind}")
    if rrd is not None:
        from vmgrasp.viz import record_plan  # Rerun is loaded only when recording

        record_plan(run, rrd)
    if out is not None:
        result.save(out)
    summary = plan_summary(result)
    evaluation = _evaluate(result, {}, (0.0, 0.0, 0.0), (), protocol, 400.0, 1.0) if evaluate else None
    if as_json:
        typer.echo(json.dumps(summary if evaluation is None else {**summary, "evaluation": evaluation}, indent=1))
        return
    typer.echo(render_summary(summary))
    if out is not None:
        typer.echo(f"plan written to {out}")
    if rrd is not None:
        typer.echo(f"Rerun recording written to {rrd} (open with: rerun {rrd})")
    if out is None and rrd is None:
        typer.echo("nothing written: add --out plan.json to keep the plan, --rrd plan.rrd or --view to watch it")
    if evaluation is not None:
        typer.echo(render_outcome(evaluation))
    if view:
        _spawn_viewer(rrd)


VIEWER_GRACE = 2.0
"""[s] a viewer still running after this long counts as started."""


def _scratch_recording(name: str) -> Path:
    """Where ``--view`` writes a recording when no ``--rrd`` is given: a fresh temporary folder."""
    import tempfile

    return Path(tempfile.mkdtemp(prefix="vmgrasp-")) / f"{name}.rrd"


def _spawn_viewer(path: Path) -> None:
    """Start the Rerun viewer (rerun-sdk's bundled one) on a recording, detached."""
    import subprocess

    try:
        viewer = subprocess.Popen([sys.executable, "-m", "rerun", str(path)], stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL, start_new_session=True)  # fmt: skip
    except OSError as exc:
        _fail(f"cannot start the Rerun viewer: {exc.strerror or exc}; open {path} with: rerun {path}")
    try:
        code = viewer.wait(timeout=VIEWER_GRACE)
    except subprocess.TimeoutExpired:
        typer.echo(f"Rerun viewer started on {path}")
        return
    typer.echo(f"the Rerun viewer exited at once (code {code}; no display?): open {path} with: rerun {path}", err=True)


def _check_protocol(protocol: str) -> None:
    from vmgrasp.execution import get_protocol

    get_protocol(protocol)


def _evaluate(plan_obj, sizes, offset, rotations, protocol, density, friction, rrd=None) -> dict:
    from vmgrasp.cli.summary import outcome_summary
    from vmgrasp.execution import evaluate, evaluate_traced, object_from_template

    obj = object_from_template(
        plan_obj.template, sizes=sizes, offset=offset, rotations=rotations, density=density, friction=friction
    )
    if rrd is None:
        outcome = evaluate(plan_obj, obj, protocol=protocol)
    else:
        from vmgrasp.viz import record_execution  # Rerun is loaded only when recording

        trace = evaluate_traced(plan_obj, obj, protocol=protocol)
        record_execution(trace, rrd)
        outcome = trace.outcome
    return outcome_summary(outcome, obj.shape.to_dict())


def _export(
    kind: str,
    sizes: dict[str, float],
    *,
    out: Annotated[Path, typer.Option("--out", "-o", "--output", help="MJCF file to write.")],
    grasp: GraspOpt = None,
    position: Position = "0,0,0",
    orientation: Orientation = "1,0,0,0",
    param: ParamOpt = None,
    pregrasp: PregraspOpt = None,
    pregrasp_file: PregraspFileOpt = None,
) -> None:
    from vmgrasp.planning import export_mjcf

    _check_parent(out)
    template, grasp_name, overrides, config = _planning_inputs(
        kind, sizes, grasp, position, orientation, param, pregrasp, pregrasp_file
    )
    export_mjcf(template, out, grasp=grasp_name, overrides=overrides, pregrasp=config)
    typer.echo(f"coupled model written to {out} (open with: python -m mujoco.viewer --mjcf {out})")


def _register_kind_commands() -> None:
    """``plan KIND`` and ``export-mjcf KIND`` for every template kind a grasp type plans for."""
    kinds = list(dict.fromkeys(e.template.kind for e in grasps.entries()))
    for kind in kinds:
        cls = TEMPLATE_KINDS[kind]
        titles = ", ".join(e.title for e in grasps.entries() if e.template is cls)
        default = grasps.for_template(kind).name
        plan_app.command(kind)(_with_sizes(_plan, cls, f"Plan the closing motion for a {kind} ({titles}; "
                                                        f"default {default})."))  # fmt: skip
        export_app.command(kind)(_with_sizes(_export, cls, f"Export the coupled model of a {kind} ({titles})."))


_register_kind_commands()


def _object_size_parameters() -> list[inspect.Parameter]:
    """``--NAME`` object size options for every size any template kind has."""
    seen: dict[str, list[str]] = {}
    for cls in TEMPLATE_KINDS.values():
        for name in cls.limits:
            seen.setdefault(name, []).append(cls.kind)
    return [
        inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=None, annotation=Annotated[
            float | None, typer.Option(f"--{name}", help=f"Object {name} [m] ({', '.join(kinds)}; default: the "
                                                          "template's).")])
        for name, kinds in seen.items()
    ]  # fmt: skip


def _evaluate_command(
    plan_file: Annotated[Path, typer.Argument(help="A plan file written by 'vmgrasp plan --out'.")],
    *,
    offset: Annotated[str, typer.Option(help="Object offset dx,dy,dz [m] in the template frame.")] = "0,0,0",
    rotate: Annotated[
        list[str] | None, typer.Option(help="Object rotation AXIS:DEG about the template's axes (repeatable).")
    ] = None,
    protocol: ProtocolOpt = "lift",
    density: Annotated[float, typer.Option(help="Object density [kg/m^3].")] = 400.0,
    friction: Annotated[float, typer.Option(help="Object friction coefficient.")] = 1.0,
    rrd: Annotated[Path | None, typer.Option("--rrd", help="Write a Rerun recording of the execution.")] = None,
    json_: JsonOpt = False,
    view: ViewOpt = False,
    **sizes: float | None,
) -> None:
    """Execute a plan open-loop on the simulated physical hand and judge the grasp.

    The object defaults to the template exactly; sizes and pose errors change it. The exit
    code is 0 whatever the outcome (a failed grasp is a result).
    """
    from vmgrasp.cli.summary import render_outcome
    from vmgrasp.execution.objects import parse_rotations
    from vmgrasp.plan_file import Plan
    from vmgrasp.poses import parse_vector

    _check_protocol(protocol)
    _check_parent(rrd)
    loaded = Plan.load(plan_file)
    grasps.for_plan(loaded.grasp, loaded.template.kind, str(plan_file))
    given = {k: v for k, v in sizes.items() if v is not None}
    if view and rrd is None:
        rrd = _scratch_recording("execution")
    result = _evaluate(loaded, given, parse_vector(offset, 3, "--offset"), parse_rotations(rotate or []), protocol,
                       density, friction, rrd)  # fmt: skip
    typer.echo(json.dumps(result, indent=1) if json_ else render_outcome(result))
    if rrd is not None and not json_:
        typer.echo(f"Rerun recording written to {rrd} (open with: rerun {rrd})")
    if view:
        _spawn_viewer(rrd)


def _register_evaluate() -> None:
    """``evaluate`` with one object size option per template size name."""
    own = [p for p in inspect.signature(_evaluate_command, eval_str=True).parameters.values()
           if p.kind is not inspect.Parameter.VAR_KEYWORD]  # fmt: skip

    def evaluate_command(**kwargs: Any) -> None:
        _evaluate_command(**kwargs)

    evaluate_command.__signature__ = inspect.Signature([own[0], *_object_size_parameters(), *own[1:]])  # type: ignore[attr-defined]
    evaluate_command.__doc__ = _evaluate_command.__doc__
    app.command("evaluate")(evaluate_command)


_register_evaluate()


@app.command("replan")
def replan_command(
    plan_file: Annotated[Path, typer.Argument(help="A plan file written by 'vmgrasp plan --out'.")],
    out: OutOpt = None,
    rrd: RrdOpt = None,
    json_: JsonOpt = False,
) -> None:
    """Plan again from a plan file alone: its template, grasp type, parameters and pre-grasp."""
    from vmgrasp.plan_file import Plan

    _check_parent(out, rrd)
    loaded = Plan.load(plan_file)
    entry = grasps.for_plan(loaded.grasp, loaded.template.kind, str(plan_file))
    config = None if loaded.pregrasp is None else type(entry.pregrasp).from_dict(loaded.pregrasp)
    if config is None and not json_:
        typer.echo("note: the file records no pre-grasp (written before it was recorded); using the defaults")
    _run_plan(loaded.template, entry.name, loaded.params, None, config, out, rrd, json_)


@app.command("grasps")
def grasps_command(
    name: Annotated[str | None, typer.Argument(help="A grasp type: list its pre-grasp fields.")] = None,
    markdown: Annotated[
        bool, typer.Option("--markdown", help="Print the registry's tables (as in docs/pregrasp.md).")
    ] = False,
) -> None:
    """List the grasp types, or one grasp type's pre-grasp fields with units and defaults."""
    if markdown:
        from vmgrasp.grasps.tables import registry_markdown

        typer.echo(registry_markdown())
        return
    if name is None:
        for entry in grasps.entries():
            typer.echo(f"{entry.name}: {entry.title}, template {entry.template.kind}")
        return
    entry = grasps.get(name)
    typer.echo(f"{entry.name}: {entry.title}; pre-grasp fields ({type(entry.pregrasp).__name__}):")
    for f in entry.pregrasp.describe():
        typer.echo(f"  {f['name']} [{f['unit']}] = {f['default']}\n      {f['doc']}")
    typer.echo("parameter defaults (--param NAME=VALUE): the paper's table, and the project's choices:")
    for key, value in entry.project_params.items():
        typer.echo(f"  {key} = {value:g}: {entry.project_sources.get(key, '')}")


ObjectArg = Annotated[
    str, typer.Argument(help="A shipped object's name (see 'vmgrasp objects list'), a mesh file or a folder of pieces.")
]


@objects_app.command("list")
def objects_list(json_: JsonOpt = False) -> None:
    """The shipped objects: name, category, pieces, extents [cm], mass [kg] or density [kg/m^3]."""
    from vmgrasp import objects

    rows = [objects.describe(objects.load(name)) for name in objects.names()]
    if json_:
        typer.echo(json.dumps(rows, indent=1))
        return
    for r in rows:
        ex = " x ".join(f"{v * 100:.1f}" for v in r["extents"])
        mass = f"{r['mass']:.3f} kg" if r["mass"] is not None else f"{r['density']:g} kg/m^3 (category)"
        typer.echo(f"{r['name']:<26} {r['category']:<8} {r['pieces']:>3} pieces  {ex:>20} cm  {mass}")
    typer.echo(f"{len(rows)} objects in {objects.objects_folder()} (licences: LICENSES.md there)")


@objects_app.command("fit")
def objects_fit(
    name: ObjectArg,
    template: Annotated[str | None, typer.Option("--template", help="Force the template kind.")] = None,
    json_: JsonOpt = False,
) -> None:
    """Fit a template to an object: the chosen kind, its sizes and pose, and the alternatives with their scores."""
    from vmgrasp import objects
    from vmgrasp.objects.fit import fit_template

    obj = objects.load(name)
    if template is not None and template not in TEMPLATE_KINDS:
        from vmgrasp.errors import UnknownNameError

        raise UnknownNameError("template kind", template, TEMPLATE_KINDS)
    fit = fit_template(obj.mesh(), kind=template)
    rows = [_candidate_dict(c) for c in fit.candidates]
    if json_:
        out = {"object": objects.describe(obj), "template": _candidate_dict(fit.best), "alternatives": rows}
        typer.echo(json.dumps(out, indent=1))
        return
    typer.echo(f"{obj.name}: {fit.best.kind} ({_sizes_text(fit.best.sizes)}), score {fit.best.score:.2f}")
    for c in fit.candidates:
        flag = "" if c.graspable else "  [outside what the hand can grasp]"
        typer.echo(f"  {c.kind:<8} score {c.score:.2f}  residual {c.residual * 1000:.1f} mm  "
                   f"{_sizes_text(c.sizes)}{flag}: {c.reason}")  # fmt: skip


@objects_app.command("grasp")
def objects_grasp(
    name: ObjectArg,
    template: Annotated[str | None, typer.Option("--template", help="Force the template kind.")] = None,
    protocol: ProtocolOpt = "lift",
    rrd: Annotated[Path | None, typer.Option("--rrd", help="Write a Rerun recording of the execution.")] = None,
    json_: JsonOpt = False,
) -> None:
    """Fit a template to an object, plan for it, execute the plan on the object's mesh and judge it.

    The object rests on a table as shipped. The exit code is 0 whatever the outcome.
    """
    from vmgrasp import objects
    from vmgrasp.sweeps.object_grasp import grasp_object_traced

    _check_protocol(protocol)
    _check_parent(rrd)
    if template is not None and template not in TEMPLATE_KINDS:
        from vmgrasp.errors import UnknownNameError

        raise UnknownNameError("template kind", template, TEMPLATE_KINDS)
    result, trace = grasp_object_traced(objects.load(name), kind=template, protocol=protocol, trace=rrd is not None)
    if rrd is not None and trace is not None:
        from vmgrasp.viz import record_execution

        record_execution(trace, rrd)
    if json_:
        typer.echo(json.dumps(result.to_dict(), indent=1))
        return
    t = result.template
    typer.echo(f"{result.name}: {t.kind} ({_sizes_text(t.sizes)}), fit score {t.score:.2f}")
    o = result.outcome
    typer.echo(f"{o.protocol}: {o.status.upper()}" + (f" ({o.reason})" if o.reason else ""))
    if rrd is not None and trace is not None:
        typer.echo(f"Rerun recording written to {rrd} (open with: rerun {rrd})")


def _candidate_dict(c) -> dict:
    return {"kind": c.kind, "sizes": c.sizes, "position": list(c.pose.position), "quaternion": list(c.pose.quaternion),
            "score": c.score, "residual": c.residual, "graspable": c.graspable, "reason": c.reason}  # fmt: skip


def _sizes_text(sizes: dict[str, float]) -> str:
    return ", ".join(f"{k} {v * 100:.1f} cm" for k, v in sizes.items())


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

    from vmgrasp.sweeps import sweep
    from vmgrasp.sweeps.runner import check_workers

    _check_out_folder(out)
    check_workers(workers)
    console = Console(stderr=True)
    columns = (TextColumn("sweep {task.description}"), BarColumn(), MofNCompleteColumn(),
               TextColumn("{task.fields[rate]}"), TimeElapsedColumn(), TimeRemainingColumn())  # fmt: skip
    progress = Progress(*columns, console=console, transient=False)
    state: dict = {}

    def update(done: int, total: int) -> None:
        """Progress, shown from the first finished batch on (a refused sweep shows none)."""
        import time

        now = time.perf_counter()
        if "task" not in state:
            progress.start()
            state.update(task=progress.add_task(which, total=None, rate=""), start=(now, done))
        t0, d0 = state["start"]
        rate = f"{(done - d0) / (now - t0):.2f} trials/s" if now > t0 and done > d0 else ""
        progress.update(state["task"], completed=done, total=total, rate=rate)

    try:
        result = sweep(which, out, grasp_names=tuple(grasp) if grasp else None, protocol=protocol,
                       workers=workers, quick=quick, seed=seed, on_progress=update)  # fmt: skip
    except KeyboardInterrupt:
        if "task" in state:
            progress.stop()
        console.print(f"interrupted: finished trials are in {out / 'results.csv'}; rerun the same command to resume")
        raise typer.Exit(code=130) from None
    finally:
        if "task" in state:
            progress.stop()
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


def main() -> None:
    """Entry point: every error the user can cause is one line ``error: ...`` and exit code 2."""
    try:
        code = app(standalone_mode=False)
        if isinstance(code, int) and code:
            sys.exit(code)
    except typer.Exit as exc:
        sys.exit(exc.exit_code)
    except (typer.Abort, KeyboardInterrupt):
        typer.echo("aborted", err=True)
        sys.exit(130)
    except typer.TyperException as exc:  # Typer's own parsing errors (its bundled click's)
        ctx = getattr(exc, "ctx", None)
        if type(exc).__name__ == "NoArgsIsHelpError" and ctx is not None:  # a bare group: show its help
            typer.echo(ctx.get_help())
            sys.exit(0)
        hint = f" (see '{ctx.command_path} --help')" if ctx is not None else ""
        typer.echo(f"error: {exc.format_message()}{hint}", err=True)
        sys.exit(2)
    except VmgraspError as exc:
        typer.echo(f"error: {exc}", err=True)
        sys.exit(2)
    except OSError as exc:  # a write that failed after the checks (disk full, a path removed meanwhile)
        where = f" {exc.filename}" if exc.filename else ""
        typer.echo(f"error: cannot write{where}: {exc.strerror or exc}", err=True)
        sys.exit(2)


if __name__ == "__main__":
    main()
