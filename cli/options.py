"""What the commands share: option types (with units), the one-line failure, checks of
output paths made before any work, and the Rerun viewer."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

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
PlannerOpt = Annotated[
    str,
    typer.Option("--planner", help="vmc (the virtual-mechanism closure), interp (its ablation: the same final "
                 "posture by straight joint interpolation over the same time) or contact (the contact-point "
                 "baseline: a static grasp synthesised on the template, executed outer -> grasp -> "
                 "inner)."),  # fmt: skip
]
OutOpt = Annotated[Path | None, typer.Option("--out", "-o", help="Write the plan (JSON) to this file.")]
RrdOpt = Annotated[Path | None, typer.Option("--rrd", help="Write a Rerun recording of the plan to this file.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")]
EvaluateOpt = Annotated[bool, typer.Option("--evaluate", help="Also execute the plan on the matched object.")]
ViewOpt = Annotated[
    bool, typer.Option("--view", help="Open the Rerun viewer on the recording (written to --rrd, or a temporary file).")
]
ProtocolOpt = Annotated[str, typer.Option("--protocol", help="Evaluation protocol: lift or shake6.")]
MassOpt = Annotated[
    float | None,
    typer.Option("--mass", help="The object's mass [kg] (default: the manifest's, else its category's density)."),
]
CategoryOpt = Annotated[
    str | None,
    typer.Option("--category", help="The object's category, whose density is used when its mass is unknown."),
]


def fail(message: str) -> None:
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code=2)


def check_parent(*paths: Path | None) -> None:
    """Refuse output files that cannot be written, before any work: a folder, an empty
    name, a missing or unwritable folder."""
    for path in paths:
        if path is None:
            continue
        if str(path) in ("", ".") or path.is_dir():
            fail(f"{str(path) or repr('')} is a folder; give a file name")
        if not path.parent.exists():
            fail(f"directory {path.parent} does not exist")
        if not path.parent.is_dir():
            fail(f"{path.parent} is not a directory")
        probe_writable(path.parent)


def check_out_folder(folder: Path) -> None:
    """Refuse an output folder that is a file or cannot be created or written."""
    if folder.exists() and not folder.is_dir():
        fail(f"{folder} exists and is not a folder")
    existing = folder
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        fail(f"{existing} is not a directory")
    probe_writable(existing)


def probe_writable(folder: Path) -> None:
    """Create and remove a temporary file in ``folder`` (permissions, read-only file systems)."""
    import os
    import tempfile

    try:
        fd, probe = tempfile.mkstemp(prefix=".vmgrasp-probe-", dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        fail(f"cannot write to {folder}: {exc.strerror}")


VIEWER_GRACE = 2.0
"""[s] a viewer still running after this long counts as started."""


def scratch_recording(name: str) -> Path:
    """Where ``--view`` writes a recording when no ``--rrd`` is given: a fresh temporary folder."""
    import tempfile

    return Path(tempfile.mkdtemp(prefix="vmgrasp-")) / f"{name}.rrd"


def spawn_viewer(path: Path) -> None:
    """Start the Rerun viewer (rerun-sdk's bundled one) on a recording, detached."""
    import subprocess

    try:
        viewer = subprocess.Popen([sys.executable, "-m", "rerun", str(path)], stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL, start_new_session=True)  # fmt: skip
    except OSError as exc:
        fail(f"cannot start the Rerun viewer: {exc.strerror or exc}; open {path} with: rerun {path}")
    try:
        code = viewer.wait(timeout=VIEWER_GRACE)
    except subprocess.TimeoutExpired:
        typer.echo(f"Rerun viewer started on {path}")
        return
    typer.echo(f"the Rerun viewer exited at once (code {code}; no display?): open {path} with: rerun {path}", err=True)


BackendOpt = Annotated[
    str,
    typer.Option("--backend", help="Where trials are evaluated: threads (rollout threads here), ray (Ray tasks; "
                 "a local instance, or a cluster with --ray-address) or, for sweeps, warp (MuJoCo Warp worlds, "
                 "on a GPU: pip install '.[gpu]'; --workers scales the batch)."),  # fmt: skip
]
RayAddressOpt = Annotated[
    str | None,
    typer.Option("--ray-address", help="For --backend ray: auto or HOST:PORT of a running Ray cluster (default: "
                 "start a local instance with --workers CPUs)."),  # fmt: skip
]


DurationOpt = Annotated[
    float | None,
    typer.Option("--duration", help="Run the closure over this many seconds instead of its own (uniform time "
                 "scaling of q(t): the same postures, each at t * DURATION / T)."),  # fmt: skip
]


VariantOpt = Annotated[
    int,
    typer.Option("--variant", help="The contact planner's generated grasp: 0 (from the pre-grasp itself), 1, 2, ... "
                 "(seeded starts; the comparison tries 0, 1 and 2)."),  # fmt: skip
]


def check_planner(planner: str, variant: int = 0) -> None:
    """Refuse an unknown planner name, or a variant for a planner without variants, or a
    negative one (one line, exit 2)."""
    from vmgrasp.plan_file import MAX_VARIANT, PLANNERS

    if planner not in PLANNERS:
        from vmgrasp.errors import UnknownNameError

        raise UnknownNameError("planner", planner, PLANNERS)
    if variant < 0 or variant > MAX_VARIANT:
        from vmgrasp.errors import ParameterError

        raise ParameterError(f"--variant must be 0 to {MAX_VARIANT}, got {variant}")
    if variant and planner != "contact":
        from vmgrasp.errors import ParameterError

        raise ParameterError(f"--variant is the contact planner's; the {planner} planner makes one plan")


def check_protocol(protocol: str) -> None:
    from vmgrasp.execution import get_protocol

    get_protocol(protocol)
