"""``vmgrasp objects``: the everyday-object set, template fitting, one object grasped."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from vmgrasp.cli.options import JsonOpt, ProtocolOpt, check_parent, check_protocol

objects_app = typer.Typer(help="Everyday objects: the shipped set and your own meshes.", no_args_is_help=True,
                          rich_markup_mode=None)  # fmt: skip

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

    check_protocol(protocol)
    check_parent(rrd)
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
