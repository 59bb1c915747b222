"""Planners compared on the same sweep grid: per combination (grasp type and object, and a
pose axis or the size range), each planner's succeeding interval, and which is wider.

The paper compares its closures with D(R,O) Grasp on 27 pose combinations (three grasp
types, three objects each, three axes each) and counts 25 of 27 for its closure. Here every
planner of the project runs the same grid (vmgrasp.sweeps), and a combination goes to the
planner whose interval is wider; equal widths tie, and a planner with no interval (the
exact match already fails) has width 0. An interval that reaches the grid's edge is a lower
bound, marked in the report.

Files (``write_comparison``): comparison.csv, one row per planner and combination
(``planner``, ``sweep``, ``grasp``, ``template_size``, ``axis``, ``lo``, ``hi``, ``width``,
``capped``); comparison.md; comparison.png, the intervals side by side per combination.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from vmgrasp.atomic import atomic_path, write_text_atomic
from vmgrasp.sweeps.tolerance import Interval, pose_intervals, size_intervals

PAPER_POSE_WINS = (25, 27)
"""The paper: its closure tolerated the wider pose range than D(R,O) Grasp in 25 of 27 combinations."""

CSV_COLUMNS = ("planner", "sweep", "grasp", "template_size", "axis", "lo", "hi", "width", "capped")


@dataclass(frozen=True)
class Combination:
    """One cell of the comparison: a grasp type's object on one pose axis, or its size range.

    Attributes:
        sweep: "pose" or "size".
        grasp: grasp type.
        template_size: [m] the template's (object's) size.
        axis: the pose axis ("" for size).
        intervals: per planner, its succeeding interval (None: none).
    """

    sweep: str
    grasp: str
    template_size: float
    axis: str
    intervals: Mapping[str, Interval | None]

    def width(self, planner: str) -> float:
        """The planner's interval width (0 when it has none)."""
        interval = self.intervals.get(planner)
        return interval.width if interval is not None else 0.0

    def winner(self, tol: float = 1e-9) -> str:
        """The planner with the widest interval, or "tie"."""
        widths = {p: self.width(p) for p in self.intervals}
        best = max(widths.values())
        top = [p for p, w in widths.items() if w >= best - tol]
        return top[0] if len(top) == 1 else "tie"


def combinations(rows_by_planner: Mapping[str, Sequence[Mapping[str, object]]]) -> list[Combination]:
    """The pose and size combinations every planner's rows cover, in a stable order."""
    pose = {p: pose_intervals(rows) for p, rows in rows_by_planner.items()}
    size = {p: size_intervals(rows) for p, rows in rows_by_planner.items()}
    out = []
    for sweep, tables in (("pose", pose), ("size", size)):
        keys = set.intersection(*(set(t) for t in tables.values())) if tables else set()
        for key in sorted(keys):
            grasp, template_size = key[0], key[1]
            axis = key[2] if sweep == "pose" else ""
            out.append(Combination(sweep, grasp, template_size, axis, {p: t[key] for p, t in tables.items()}))
    return out


def wins(combos: Sequence[Combination], sweep: str) -> dict[str, int]:
    """Per planner (and "tie"), the combinations of ``sweep`` it wins."""
    out: dict[str, int] = {}
    for c in combos:
        if c.sweep == sweep:
            w = c.winner()
            out[w] = out.get(w, 0) + 1
    return out


def pairwise(combos: Sequence[Combination], sweep: str, first: str, second: str,
             tol: float = 1e-9) -> tuple[int, int, int]:  # fmt: skip
    """(``first`` wider, ``second`` wider, ties) over the combinations of ``sweep``: the
    paper's count, one planner against one other."""
    a = b = t = 0
    for c in combos:
        if c.sweep != sweep:
            continue
        d = c.width(first) - c.width(second)
        a, b, t = (a + 1, b, t) if d > tol else (a, b + 1, t) if d < -tol else (a, b, t + 1)
    return a, b, t


def _fmt(interval: Interval | None, sweep: str, axis_unit: str) -> str:
    if interval is None:
        return "none"
    scale = 100.0 if axis_unit == "cm" else 1.0
    text = f"{interval.lo * scale:+g} to {interval.hi * scale:+g} {axis_unit}"
    if sweep == "size":
        text = f"{interval.lo * 100:g}-{interval.hi * 100:g} cm"
    return text + (" (grid edge)" if interval.capped else "")


def _unit(c: Combination) -> str:
    if c.sweep == "size":
        return "cm"
    from vmgrasp import grasps

    return "deg" if grasps.get(c.grasp).sweep.axis(c.axis).kind == "rotation" else "cm"


def write_comparison(
    folder: Path, combos: Sequence[Combination], planners: Sequence[str], *, header: str
) -> tuple[Path, ...]:
    """Write comparison.csv, comparison.md and comparison.png into ``folder``."""
    buf = io.StringIO()
    writer = csv.writer(buf)
    writer.writerow(CSV_COLUMNS)
    for c in combos:
        for p in planners:
            i = c.intervals.get(p)
            writer.writerow([p, c.sweep, c.grasp, f"{c.template_size:g}", c.axis,
                             "" if i is None else f"{i.lo:g}", "" if i is None else f"{i.hi:g}",
                             f"{c.width(p):g}", "" if i is None else int(i.capped)])  # fmt: skip
    csv_path = write_text_atomic(folder / "comparison.csv", buf.getvalue())
    lines = ["# Planners compared on the same grid", "", header, ""]
    for sweep in ("pose", "size"):
        mine = [c for c in combos if c.sweep == sweep]
        if not mine:
            continue
        w = wins(combos, sweep)
        counts = "; ".join(f"{p} wider in {w.get(p, 0)}" for p in planners) + f"; ties {w.get('tie', 0)}"
        lines += [f"## {sweep.capitalize()}: {len(mine)} combinations", "", f"- widest of all: {counts}"]
        for other in planners[1:]:
            a, b, t = pairwise(combos, sweep, planners[0], other)
            lines.append(f"- {planners[0]} against {other}: {planners[0]} wider in {a}, {other} wider in {b}, "
                         f"ties {t}")  # fmt: skip
        if sweep == "pose":
            lines.append(f"- the paper (its closure against D(R,O) Grasp, a learned contact-point planner): wider in "
                         f"{PAPER_POSE_WINS[0]} of {PAPER_POSE_WINS[1]}")  # fmt: skip
        lines += ["", "| grasp | object | axis | " + " | ".join(planners) + " | wider |",
                  "|---|---|---|" + "---|" * len(planners) + "---|"]  # fmt: skip
        for c in mine:
            cells = " | ".join(_fmt(c.intervals.get(p), c.sweep, _unit(c)) for p in planners)
            lines.append(f"| {c.grasp} | {c.template_size * 100:g} cm | {c.axis or 'size'} | {cells} | {c.winner()} |")
        lines.append("")
    lines += ["![intervals side by side](comparison.png)", ""]
    md_path = write_text_atomic(folder / "comparison.md", "\n".join(lines))
    return csv_path, md_path, _chart(folder / "comparison.png", combos, planners)


def _chart(path: Path, combos: Sequence[Combination], planners: Sequence[str]) -> Path:
    """The intervals side by side, one row per combination: lengths [cm] (pose offsets, and
    object size minus template size) in one panel, rotations [deg] in the other."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups = [(u, [c for c in combos if _unit(c) == u]) for u in ("cm", "deg")]
    groups = [(u, g) for u, g in groups if g]
    heights = [max(1, len(g)) for _, g in groups]
    fig, axes = plt.subplots(len(groups), 1, figsize=(8, 1.2 + 0.3 * sum(heights)), squeeze=False,
                             gridspec_kw={"height_ratios": heights})  # fmt: skip
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (unit, group) in zip(axes[:, 0], groups, strict=True):
        scale = 100.0 if unit == "cm" else 1.0
        for k, c in enumerate(group):
            for j, p in enumerate(planners):
                i = c.intervals.get(p)
                if i is None:
                    continue
                lo, hi = i.lo * scale, i.hi * scale
                if c.sweep == "size":
                    lo, hi = lo - c.template_size * 100, hi - c.template_size * 100
                y = k + (j - (len(planners) - 1) / 2) * 0.3
                ax.plot([lo, hi], [y, y], color=colors[j % len(colors)], lw=4, solid_capstyle="butt",
                        label=p if k == 0 else None)  # fmt: skip
        ax.set_yticks(range(len(group)), [f"{c.grasp} {c.template_size * 100:g} cm {c.axis or 'size'}" for c in group],
                      fontsize=6)  # fmt: skip
        ax.axvline(0.0, color="grey", lw=0.5)
        ax.invert_yaxis()
        ax.set_xlabel("pose offset [cm]; size: object minus template [cm]" if unit == "cm" else "rotation [deg]")
        ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
    return path

def compare(
    which: str,
    out: str | Path,
    *,
    planners: Sequence[str] = ("vmc", "interp", "contact"),
    protocol: str = "lift",
    workers: int = 2,
    quick: bool = False,
    seed: int = 0,
    on_progress=None,
    backend: str = "threads",
    ray_address: str | None = None,
) -> tuple[Path, ...]:
    """Run (or resume) sweep ``which`` for every planner into ``out/<planner>/`` and write the
    comparison into ``out``.

    Raises:
        UnknownNameError: an unknown sweep, planner or protocol.
        SweepError, ParameterError: as vmgrasp.sweeps.sweep.
    """
    import mujoco

    from vmgrasp import __version__
    from vmgrasp.errors import UnknownNameError
    from vmgrasp.plan_file import PLANNERS
    from vmgrasp.sweeps.run import sweep

    if which not in ("pose", "size", "all", "objects"):
        raise UnknownNameError("comparison", which, ("pose", "size", "all", "objects"))
    for p in planners:
        if p not in PLANNERS:
            raise UnknownNameError("planner", str(p), PLANNERS)
    folder = Path(out)
    if which == "objects":
        return compare_objects(folder, planners, protocol=protocol, workers=workers, seed=seed, backend=backend,
                               ray_address=ray_address)  # fmt: skip
    rows = {}
    for p in planners:
        kinds = ("size", "pose") if which == "all" else (which,)
        for kind in kinds:
            result = sweep(kind, folder / p, protocol=protocol, workers=workers, quick=quick, seed=seed,
                           planner=p, on_progress=on_progress, backend=backend,
                           ray_address=ray_address)  # fmt: skip
        with result.results.open(newline="") as fh:
            rows[p] = list(csv.DictReader(fh))
    folders = ", ".join(f"`{p}/`" for p in planners)
    grid = ", quick grid" if quick else ""
    header = f"vmgrasp {__version__}, MuJoCo {mujoco.__version__}; {protocol} protocol, seed {seed}{grid}; "
    header += f"the sweeps: {folders}."
    return write_comparison(folder, combinations(rows), list(planners), header=header)


def compare_objects(
    folder: Path,
    planners: Sequence[str],
    *,
    protocol: str = "lift",
    workers: int = 2,
    seed: int = 0,
    only: Sequence[str] | None = None,
    backend: str = "threads",
    ray_address: str | None = None,
) -> tuple[Path, ...]:
    """The everyday-object run (vmgrasp.sweeps.object_run) for each planner into
    ``folder/<planner>/`` (resumable), and per object which planner holds it:
    comparison_objects.csv (planner, object, template, trials succeeded, trials, held) and
    comparison_objects.md. ``only``: these objects instead of the shipped set; ``backend``,
    ``ray_address``: as for vmgrasp.sweeps.object_run.run_objects."""
    import mujoco

    from vmgrasp import __version__
    from vmgrasp.sweeps.object_report import held_by_object
    from vmgrasp.sweeps.object_run import run_objects
    from vmgrasp.sweeps.placement import PlanSettings

    per: dict[str, dict[str, dict]] = {}
    for p in planners:
        settings = PlanSettings(planner=p)
        result = run_objects(folder / p, protocol=protocol, workers=workers, seed=seed, settings=settings, only=only,
                             backend=backend, ray_address=ray_address)  # fmt: skip
        per[p] = held_by_object(result.rows)
    names = [n for n in per[planners[0]] if all(n in per[p] for p in planners)]
    buf = io.StringIO()
    writer = csv.writer(buf)
    writer.writerow(("planner", "object", "template", "trials_succeeded", "trials", "held"))
    for p in planners:
        for n in names:
            e = per[p][n]
            writer.writerow((p, n, e["rows"][0]["template"], e["ok"], e["n"], int(e["held"])))
    csv_path = write_text_atomic(folder / "comparison_objects.csv", buf.getvalue())
    lines = ["# Planners compared on the everyday objects", "",
             f"vmgrasp {__version__}, MuJoCo {mujoco.__version__}; {protocol} protocol, seed {seed}; each planner's "
             "object run in " + ", ".join(f"`{p}/`" for p in planners) + " (nominal and jittered placements, held "
             "when the majority of an object's trials succeed).", ""]  # fmt: skip
    for p in planners:
        held = sum(per[p][n]["held"] for n in names)
        trials = sum(per[p][n]["ok"] for n in names)
        total = sum(per[p][n]["n"] for n in names)
        lines.append(f"- {p}: **{held} of {len(names)} objects held**, {trials} of {total} trials")
    a = planners[0]
    for b in planners[1:]:
        both = sum(per[a][n]["held"] and per[b][n]["held"] for n in names)
        only_a = sum(per[a][n]["held"] and not per[b][n]["held"] for n in names)
        only_b = sum(per[b][n]["held"] and not per[a][n]["held"] for n in names)
        pair = f"{a} and {b}: " if len(planners) > 2 else ""
        lines.append(f"- {pair}held by both: {both}; only {a}: {only_a}; only {b}: {only_b}; "
                     f"by neither: {len(names) - both - only_a - only_b}")  # fmt: skip
    lines += ["", "| object | template | " + " | ".join(planners) + " |", "|---|---|" + "---:|" * len(planners)]
    for n in names:
        cells = " | ".join(f"{per[p][n]['ok']}/{per[p][n]['n']}{' held' if per[p][n]['held'] else ''}"
                           for p in planners)  # fmt: skip
        lines.append(f"| {n} | {per[planners[0]][n]['rows'][0]['template']} | {cells} |")
    md_path = write_text_atomic(folder / "comparison_objects.md", "\n".join(lines) + "\n")
    return csv_path, md_path
