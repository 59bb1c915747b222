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
from vmgrasp.cli.objects_commands import objects_app
from vmgrasp.cli.options import (
    DurationOpt,
    EvaluateOpt,
    GraspOpt,
    JsonOpt,
    Orientation,
    OutOpt,
    ParamOpt,
    PlannerOpt,
    Position,
    PregraspFileOpt,
    PregraspOpt,
    ProtocolOpt,
    RrdOpt,
    VariantOpt,
    ViewOpt,
    check_parent,
    check_planner,
    check_protocol,
    scratch_recording,
    spawn_viewer,
)
from vmgrasp.cli.pipeline_commands import pipeline_app
from vmgrasp.cli.sweep_command import compare_command, sweep_command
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
app.add_typer(plan_app, name="plan")
app.add_typer(export_app, name="export-mjcf")
app.add_typer(objects_app, name="objects")
app.add_typer(pipeline_app, name="pipeline")
app.command("sweep")(sweep_command)
app.command("compare")(compare_command)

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
    planner: PlannerOpt = "vmc",
    variant: VariantOpt = 0,
    duration: DurationOpt = None,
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
    check_parent(out, rrd)
    check_planner(planner, variant)
    if duration is not None:
        from vmgrasp.retiming import check_duration

        check_duration(duration)
    template, grasp_name, overrides, config = _planning_inputs(
        kind, sizes, grasp, position, orientation, param, pregrasp, pregrasp_file
    )
    if evaluate:
        check_protocol(protocol)
    _run_plan(template, grasp_name, None, overrides, config, out, rrd, json_, evaluate, protocol, view, planner,
              variant, duration)  # fmt: skip


def _run_plan(template, grasp_name, params, overrides, config, out, rrd, as_json, evaluate=False,
              protocol="lift", view=False, planner="vmc", variant=0, duration=None) -> None:  # fmt: skip
    from vmgrasp.cli.summary import plan_summary, render_outcome, render_summary
    from vmgrasp.planning import plan_run

    run = plan_run(template, grasp=grasp_name, params=params, overrides=overrides, pregrasp=config, planner=planner,
                   variant=variant)  # fmt: skip
    result = run.plan
    if duration is not None:
        from vmgrasp.retiming import retimed

        result = retimed(result, duration)  # what is written and executed; the recording shows the planning
    if view and rrd is None:
        rrd = scratch_recording(f"plan-{template.kind}")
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
        spawn_viewer(rrd)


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

    check_parent(out)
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
    duration: DurationOpt = None,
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

    check_protocol(protocol)
    check_parent(rrd)
    loaded = Plan.load(plan_file)
    grasps.for_plan(loaded.grasp, loaded.template.kind, str(plan_file))
    if duration is not None:
        from vmgrasp.retiming import retimed

        loaded = retimed(loaded, duration)
    given = {k: v for k, v in sizes.items() if v is not None}
    if view and rrd is None:
        rrd = scratch_recording("execution")
    result = _evaluate(loaded, given, parse_vector(offset, 3, "--offset"), parse_rotations(rotate or []), protocol,
                       density, friction, rrd)  # fmt: skip
    typer.echo(json.dumps(result, indent=1) if json_ else render_outcome(result))
    if rrd is not None and not json_:
        typer.echo(f"Rerun recording written to {rrd} (open with: rerun {rrd})")
    if view:
        spawn_viewer(rrd)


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
    """Plan again from a plan file alone: its template, grasp type, parameters, pre-grasp and planner."""
    from vmgrasp.plan_file import Plan
    from vmgrasp.planning.planner import recorded_inputs

    check_parent(out, rrd)
    loaded = Plan.load(plan_file)
    entry, config = recorded_inputs(loaded, str(plan_file))
    if config is None and not json_:
        typer.echo("note: the file records no pre-grasp (written before it was recorded); using the defaults")
    _run_plan(loaded.template, entry.name, loaded.params, None, config, out, rrd, json_, planner=loaded.planner,
              variant=loaded.variant)  # fmt: skip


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
