"""``vmgrasp objects``: the everyday-object set, template fitting, one object grasped."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from vmgrasp.cli.options import (
    BackendOpt,
    CategoryOpt,
    JsonOpt,
    MassOpt,
    PlannerOpt,
    ProtocolOpt,
    RayAddressOpt,
    check_parent,
    check_planner,
    check_protocol,
)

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
    planner: PlannerOpt = "vmc",
    mass: MassOpt = None,
    category: CategoryOpt = None,
    json_: JsonOpt = False,
) -> None:
    """Fit a template to an object, plan for it, execute the plan on the object's mesh and judge it.

    The object rests on a table as shipped. The exit code is 0 whatever the outcome.
    """
    from vmgrasp import objects
    from vmgrasp.sweeps.object_grasp import grasp_object_traced
    from vmgrasp.sweeps.placement import PlanSettings

    check_protocol(protocol)
    check_planner(planner)
    check_parent(rrd)
    obj = objects.with_properties(objects.load(name), mass=mass, category=category)
    result, trace = grasp_object_traced(obj, kind=template, protocol=protocol, trace=rrd is not None,
                                        settings=PlanSettings(planner=planner))  # fmt: skip
    if rrd is not None and trace is not None:
        from vmgrasp.viz import record_execution

        record_execution(trace, rrd)
    if json_:
        typer.echo(json.dumps(result.to_dict(), indent=1))
        return
    t = result.template
    typer.echo(f"{result.name}: {t.kind} ({_sizes_text(t.sizes)}), fit score {t.score:.2f}")
    if result.placement is not None:
        p = result.placement
        support = "at a table's edge" if p.support is not None else "on a table"
        typer.echo(f"placement: {p.approach}, {support}, the open hand {p.margin * 1000:+.1f} mm beyond its clearances")
    o = result.outcome
    typer.echo(f"{o.protocol}: {o.status.upper()}" + (f" ({o.reason})" if o.reason else ""))
    if rrd is not None and trace is not None:
        typer.echo(f"Rerun recording written to {rrd} (open with: rerun {rrd})")


def _candidate_dict(c) -> dict:
    return {"kind": c.kind, "sizes": c.sizes, "position": list(c.pose.position), "quaternion": list(c.pose.quaternion),
            "score": c.score, "residual": c.residual, "graspable": c.graspable, "reason": c.reason}  # fmt: skip


def _sizes_text(sizes: dict[str, float]) -> str:
    return ", ".join(f"{k} {v * 100:.1f} cm" for k, v in sizes.items())


@objects_app.command("run")
def objects_run(
    out: Annotated[Path, typer.Option("--out", "-o", help="Output folder (results.csv, report.md, pictures).")],
    workers: Annotated[int, typer.Option(help="Rollout threads; with --backend ray, Ray CPUs or tasks.")] = 2,
    objects_dir: Annotated[
        Path | None, typer.Option("--objects", help="A folder of your objects (sub-folders of pieces, or mesh files).")
    ] = None,
    only: Annotated[list[str] | None, typer.Option("--object", help="Run only this object (repeatable).")] = None,
    protocol: ProtocolOpt = "lift",
    jitters: Annotated[int, typer.Option(help="Jittered placements per object, besides the nominal one.")] = 4,
    seed: Annotated[int, typer.Option(help="Seed of the jittered placements.")] = 0,
    planner: PlannerOpt = "vmc",
    backend: BackendOpt = "threads",
    ray_address: RayAddressOpt = None,
) -> None:
    """Every object of the set: fit, place, plan, execute at its nominal and jittered
    placements; held when the majority succeed.

    Trials are appended as they finish; rerunning the same command resumes. Writes
    results.csv, report.md and contact_sheet.png.
    """
    import time

    from vmgrasp.cli.options import check_out_folder
    from vmgrasp.cli.progress import ResumableProgress
    from vmgrasp.errors import ParameterError
    from vmgrasp.sweeps.backends import TRIAL_BACKENDS, check_backend
    from vmgrasp.sweeps.object_run import Jitter, run_objects

    check_out_folder(out)
    check_backend(backend, workers, ray_address, TRIAL_BACKENDS)
    check_protocol(protocol)
    if not 0 <= jitters <= 50:
        raise ParameterError(f"--jitters must be 0 to 50, got {jitters}")
    from vmgrasp.sweeps.placement import PlanSettings

    check_planner(planner)
    start = time.perf_counter()
    with ResumableProgress("objects", out / "results.csv", "objects") as progress:
        result = run_objects(out, objects_dir=objects_dir, only=only, protocol=protocol, workers=workers, seed=seed,
                             jitter=Jitter(count=jitters), on_progress=progress.update,
                             settings=PlanSettings(planner=planner), backend=backend,
                             ray_address=ray_address)  # fmt: skip
    from vmgrasp.sweeps.object_report import held_by_object

    per = held_by_object(result.rows)
    held = sum(e["held"] for e in per.values())
    typer.echo(f"held {held} of {len(per)} objects ({100 * held / max(1, len(per)):.1f} %) under {protocol}, "
               f"in {time.perf_counter() - start:.0f} s; report: {result.report}")  # fmt: skip
