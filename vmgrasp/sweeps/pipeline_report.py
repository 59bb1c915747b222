"""report.md and its picture for a pipeline run (vmgrasp.sweeps.pipeline_run): the trials
that succeeded next to the paper's and the aim, per object, failures by the stage they
stopped at, the fit's errors against the ground truth and one line per trial.
"""

from __future__ import annotations

import collections
import datetime
import json
from collections.abc import Mapping, Sequence
from pathlib import Path

import mujoco
import numpy as np

from vmgrasp import __version__
from vmgrasp.atomic import atomic_path, write_text_atomic
from vmgrasp.sweeps.object_report import group_by_object, share
from vmgrasp.sweeps.pipeline import STAGES
from vmgrasp.sweeps.pipeline_run import AIM_SUCCESSES, PAPER_OBJECTS, PAPER_SUCCESSES, PAPER_TRIALS

PICTURE = "pipeline.png"
"""The report's picture: successes per object, and each trial's centre error."""


def failures_by_stage(rows: Sequence[Mapping[str, str]]) -> dict[str, int]:
    """Failed trials per stage they stopped at (every stage of STAGES, in order)."""
    counts = collections.Counter(r["stage"] for r in rows if r["success"] != "1")
    return {stage: counts[stage] for stage in STAGES}


def by_object(rows: Sequence[Mapping[str, str]]) -> dict[str, dict]:
    """Per object, in the rows' order: its rows, successes and most frequent template."""
    out = group_by_object(rows)
    for entry in out.values():
        kinds = collections.Counter(r["template"] for r in entry["rows"] if r["template"])
        entry["template"] = "/".join(k for k, _ in kinds.most_common()) or "(none)"
    return out


def _sizes(row: Mapping[str, str]) -> str:
    if not row["sizes"]:
        return ""
    return ", ".join(f"{k} {v * 100:.1f} cm" for k, v in json.loads(row["sizes"]).items())


def _fit_lines(rows: Sequence[Mapping[str, str]]) -> list[str]:
    fitted = [r for r in rows if r["centre_error"]]
    lines = ["## Fit errors", ""]
    if not fitted:
        return [*lines, "No trial got as far as a fit.", ""]
    centre = np.array([float(r["centre_error"]) for r in fitted]) * 1000
    axis = np.array([float(r["axis_error"]) for r in fitted if r["template"] != "sphere"])
    lines += [
        f"The fitted template against the real mesh's own fit of the same kind at its real pose (which the "
        f"pipeline never sees), over the {len(fitted)} trials with a fit.",
        "",
        f"- centre error: median {np.median(centre):.1f} mm, max {centre.max():.1f} mm",
    ]
    if axis.size:
        lines.append(f"- axis error (cylinders and boxes): median {np.median(axis):.1f} deg, max {axis.max():.1f} deg")
    lines += ["", "| template | size | trials | median fitted - true [mm] | median abs [mm] | max abs [mm] |",
              "|---|---|---:|---:|---:|---:|"]  # fmt: skip
    per: dict[tuple[str, str], list[float]] = collections.defaultdict(list)
    for r in fitted:
        for size, err in json.loads(r["size_errors"]).items():
            per[(r["template"], size)].append(err * 1000)
    for (kind, size), errs in sorted(per.items()):
        e = np.array(errs)
        lines.append(f"| {kind} | {size} | {e.size} | {np.median(e):+.1f} | {np.median(np.abs(e)):.1f} "
                     f"| {np.abs(e).max():.1f} |")  # fmt: skip
    return [*lines, ""]


STEPS = {
    False: "one noisy depth image, segmentation, template fit, placement, plan, reach and grasp "
    "(vmgrasp.sweeps.pipeline)",
    True: "perception skipped (--truth): the real mesh's own fit at its real pose, placed against the real "
    "object; then plan, reach and grasp",
}
"""What a trial does, by whether perception was skipped."""


def comparison_lines(rows: Sequence[Mapping[str, str]], others: Sequence[Mapping[str, str]]) -> list[str]:
    """The report's section setting this run beside a run of the other perception, trial
    by trial (the same trial ids: the same object, pose and noise seed)."""
    mine = rows[0]["perception"] if rows else "camera"
    by_id = {r["trial_id"]: r for r in others}
    pairs = [(r, by_id[r["trial_id"]]) for r in rows if r["trial_id"] in by_id]
    if not pairs:
        return ["## Against the other perception", "", "No trial in common with the compared run.", ""]
    cam, tru = (0, 1) if mine == "camera" else (1, 0)

    def count(c: bool, t: bool) -> int:
        return sum((p[cam]["success"] == "1") == c and (p[tru]["success"] == "1") == t for p in pairs)

    ok_cam = sum(p[cam]["success"] == "1" for p in pairs)
    ok_tru = sum(p[tru]["success"] == "1" for p in pairs)
    lines = [
        "## The cost of perception",
        "",
        f"The same {len(pairs)} trials (object, pose, seed) with the camera's fit and with the ground truth's "
        "(the real mesh's own fit at its real pose, placed against the real object; `--truth`).",
        "",
        f"- with the camera: **{share(ok_cam, len(pairs))}**; with the ground truth: **{share(ok_tru, len(pairs))}**",
        f"- both succeed: {count(True, True)}; only the ground truth: {count(False, True)}; only the camera: "
        f"{count(True, False)}; neither: {count(False, False)}",
        "",
        "| object | camera | ground truth | camera's template | truth's template |",
        "|---|---:|---:|---|---|",
    ]
    per: dict[str, list] = {}
    for p in pairs:
        per.setdefault(p[0]["object"], []).append(p)
    for name, ps in per.items():
        kinds_cam = "/".join(dict.fromkeys(p[cam]["template"] or "-" for p in ps))
        kinds_tru = "/".join(dict.fromkeys(p[tru]["template"] or "-" for p in ps))
        n_cam = sum(p[cam]["success"] == "1" for p in ps)
        n_tru = sum(p[tru]["success"] == "1" for p in ps)
        lines.append(f"| {name} | {n_cam}/{len(ps)} | {n_tru}/{len(ps)} | {kinds_cam} | {kinds_tru} |")
    return [*lines, ""]


def write_report(
    folder: Path,
    rows: Sequence[Mapping[str, str]],
    *,
    seed: int,
    trials: int,
    wall_time: float,
    compare: Sequence[Mapping[str, str]] | None = None,
) -> tuple[Path, tuple[Path, ...]]:
    """Write report.md and PICTURE into ``folder``; returns their paths.

    Args:
        folder: the run's folder.
        rows: results.csv's rows, in the run's order.
        seed: the run's seed.
        trials: trials per object.
        wall_time: [s] of this invocation.
        compare: the rows of a run of the other perception, for the side-by-side section.
    """
    per = by_object(rows)
    truth = bool(rows) and rows[0].get("perception") == "truth"
    paper = {p.name: p for p in PAPER_OBJECTS}
    ok = sum(r["success"] == "1" for r in rows)
    protocol = rows[0]["protocol"] if rows else "lift"
    times = [float(r["seconds"]) for r in rows if r.get("seconds")]
    compute, median = float(sum(times)), float(np.median(times)) if times else 0.0
    lines = [
        "# Pipeline: depth camera to grasp",
        "",
        f"vmgrasp {__version__}, MuJoCo {mujoco.__version__}; seed {seed} (trial t seeded {seed} x 1000 + t); "
        f"{protocol} protocol; written {datetime.date.today().isoformat()}; this invocation {wall_time:.0f} s "
        f"(a resumed run counts only its own part); the trials' own times sum to {compute:.0f} s "
        f"(median {median:.1f} s a trial, one core each).",
        "",
        f"Each trial: the object at a seeded random pose on a table, {STEPS[truth]}; {trials} trials per object.",
        "",
        "## Succeeded",
        "",
        f"- trials: **{share(ok, len(rows))}**; the paper: {share(PAPER_SUCCESSES, PAPER_TRIALS)}; "
        f"the aim: {share(AIM_SUCCESSES, PAPER_TRIALS)}.",
    ]
    on_paper = [r for r in rows if r["object"] in paper]
    if on_paper and len(on_paper) != len(rows):
        lines.append(f"- on the paper's objects: {share(sum(r['success'] == '1' for r in on_paper), len(on_paper))}")
    lines += ["", "## Per object", "", "| object | the paper's object | template | succeeded | the paper |",
              "|---|---|---|---:|---:|"]  # fmt: skip
    for name, e in per.items():
        p = paper.get(name)
        theirs = f"{p.successes}/{p.trials}" if p is not None else ""
        lines.append(f"| {name} | {p.paper if p else ''} | {e['template']} | {e['ok']}/{len(e['rows'])} | {theirs} |")
    stages = failures_by_stage(rows)
    lines += ["", "## Failures by stage", "", "Where a failed trial stopped (execution: the judge ran and the object "
              "was not held).", "", "| stage | failures |", "|---|---:|"]  # fmt: skip
    lines += [f"| {stage} | {n} |" for stage, n in stages.items()]
    lines += [f"| all | {sum(stages.values())} |", ""]
    lines += _fit_lines(rows)
    if compare is not None:
        lines += comparison_lines(rows, compare)
    lines += ["## Per trial", "", "| object | trial | yaw [deg] | template | sizes | approach | stage | status "
              "| reason |", "|---|---:|---:|---|---|---|---|---|---|"]  # fmt: skip
    for r in rows:
        reason = r["reason"].replace("|", "/")
        lines.append(f"| {r['object']} | {r['trial']} | {float(r['yaw']):.0f} | {r['template']} | {_sizes(r)} "
                     f"| {r['approach']} | {r['stage']} | {r['status']} | {reason} |")  # fmt: skip
    lines += ["", f"![successes per object and fit errors]({PICTURE})", ""]
    report = folder / "report.md"
    write_text_atomic(report, "\n".join(lines))
    return report, (picture(per, paper, folder / PICTURE),)


def picture(per: Mapping[str, dict], paper: Mapping, path: Path) -> Path:
    """Two panels: successes per object (bars; the paper's count as a black tick), and each
    trial's centre error [mm] (green: succeeded, red: not; trials without a fit left out)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(per)
    fig, (bars, errs) = plt.subplots(1, 2, figsize=(max(8.0, 0.9 * len(names) + 4.0), 4.2))
    x = np.arange(len(names))
    bars.bar(x, [per[n]["ok"] for n in names], color="#2a9d3a", label="succeeded")
    bars.bar(x, [len(per[n]["rows"]) - per[n]["ok"] for n in names], bottom=[per[n]["ok"] for n in names],
             color="#e0e0e0", label="failed")  # fmt: skip
    marked = [(i, paper[n].successes) for i, n in enumerate(names) if n in paper]
    if marked:
        bars.scatter(*zip(*marked, strict=True), marker="_", s=300, c="k", label="the paper", zorder=3)
    bars.set_xticks(x, names, rotation=60, ha="right", fontsize=7)
    bars.set_ylim(0, max(len(e["rows"]) for e in per.values()) + 1)
    bars.set_ylabel("trials")
    bars.set_title("successes per object")
    bars.legend(fontsize=7, ncol=3, loc="upper center")
    for i, n in enumerate(names):
        for r in per[n]["rows"]:
            if r["centre_error"]:
                colour = "#2a9d3a" if r["success"] == "1" else "#c0392b"
                errs.scatter(i, float(r["centre_error"]) * 1000, c=colour, s=14)
    errs.set_xticks(x, names, rotation=60, ha="right", fontsize=7)
    errs.set_xlim(-0.5, len(names) - 0.5)
    errs.set_ylabel("centre error [mm]")
    errs.set_title("fit centre error per trial (green: succeeded)")
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
    return path
