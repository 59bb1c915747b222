"""report.md and its pictures for an object run: the held share next to the paper's,
per category, source and template, the tuning subset apart from the rest, failures by
cause, one line per object, and a contact sheet (each object, its template, its outcome).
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
from vmgrasp.objects import EverydayObject

PAPER_ALL = 0.825
"""The paper's share of 80 everyday objects lifted (lift protocol)."""
PAPER_YCB = 0.77
"""The paper's share of its 35 YCB objects lifted."""

CAUSES = (
    "too large or small for the hand",
    "open hand starts inside the object or table",
    "no plan",
    "left on the table",
    "slipped or turned in the hand",
    "dropped during the shakes",
    "unstable simulation",
)
"""Failure causes, from a trial's status and reason."""


def cause_of(row: Mapping[str, str]) -> str | None:
    """The cause of a failed trial (None for a success)."""
    if row["success"] == "1":
        return None
    reason, status = row["reason"], row["status"]
    if "what the hand can grasp" in reason:
        return CAUSES[0]
    if "starts inside" in reason:
        return CAUSES[1]
    if status == "invalid":
        return CAUSES[2]
    if status == "unstable":
        return CAUSES[6]
    if row["shakes_passed"] not in ("", None) and "push" in reason:
        return CAUSES[5]
    gained = float(row["height_gained"] or 0.0)
    return CAUSES[3] if gained < 0.01 else CAUSES[4]


def group_by_object(rows: Sequence[Mapping[str, str]]) -> dict[str, dict]:
    """Per object, in the rows' order: its rows (``rows``) and successes (``ok``)."""
    out: dict[str, dict] = {}
    for row in rows:
        entry = out.setdefault(row["object"], {"rows": [], "ok": 0})
        entry["rows"].append(row)
        entry["ok"] += row["success"] == "1"
    return out


def held_by_object(rows: Sequence[Mapping[str, str]]) -> dict[str, dict]:
    """Per object: its trials, successes, held (a strict majority succeeded) and the main cause."""
    out = group_by_object(rows)
    for entry in out.values():
        n = len(entry["rows"])
        entry["n"] = n
        entry["held"] = entry["ok"] * 2 > n
        causes = collections.Counter(c for c in map(cause_of, entry["rows"]) if c)
        entry["cause"] = causes.most_common(1)[0][0] if causes else ""
        failing = next((r for r in entry["rows"] if r["success"] != "1"), None)
        entry["reason"] = failing["reason"] if failing else ""
    return out


def share(held: int, total: int) -> str:
    """``held of total (percent)``, or "none" for no total."""
    return f"{held} of {total} ({100 * held / total:.1f} %)" if total else "none"


def _group_table(title: str, key: str, per: dict[str, dict]) -> list[str]:
    groups: dict[str, list[bool]] = collections.defaultdict(list)
    for entry in per.values():
        groups[entry["rows"][0][key] or "(none)"].append(entry["held"])
    lines = [f"| {title} | held | objects | share |", "|---|---:|---:|---:|"]
    for name in sorted(groups):
        h = groups[name]
        lines.append(f"| {name} | {sum(h)} | {len(h)} | {100 * sum(h) / len(h):.0f} % |")
    return lines


def _sizes(row: Mapping[str, str]) -> str:
    if not row["sizes"]:
        return ""
    return ", ".join(f"{k} {v * 100:.1f} cm" for k, v in json.loads(row["sizes"]).items())


def write_report(
    folder: Path,
    rows: Sequence[Mapping[str, str]],
    objs: Sequence[EverydayObject],
    *,
    protocol: str,
    seed: int,
    jitter,
    wall_time: float,
) -> tuple[Path, tuple[Path, ...]]:
    """Write report.md and contact_sheet.png into ``folder``; returns their paths."""
    per = held_by_object(rows)
    held = sum(e["held"] for e in per.values())
    ycb = [e for e in per.values() if e["rows"][0]["source"] == "ycb"]
    lines = [
        f"# Everyday objects: {protocol}",
        "",
        f"vmgrasp {__version__}, MuJoCo {mujoco.__version__}; seed {seed}; written "
        f"{datetime.date.today().isoformat()}; this invocation {wall_time:.0f} s (a resumed run counts only its "
        "own part).",
        "",
        f"Each object: fitted, placed (vmgrasp.sweeps.placement), planned once, executed at its nominal placement "
        f"and at {jitter.count} jittered ones (shifted up to {jitter.shift * 100:g} cm along each horizontal axis "
        f"and turned up to {jitter.yaw:g} deg, relative to where the plan was made); held when a strict majority "
        f"of its {jitter.count + 1} trials succeed.",
        "",
        "## Held",
        "",
        f"- all objects: **{share(held, len(per))}**; the paper: 82.5 % of 80 (lift).",
    ]
    if ycb:
        lines.append(f"- YCB objects: {share(sum(e['held'] for e in ycb), len(ycb))}; the paper: 77 % of its 35.")
    subsets = collections.defaultdict(list)
    for e in per.values():
        subsets[e["rows"][0]["subset"]].append(e["held"])
    for name, label in (("tuning", "tuning subset (every fourth object; choices were made on it)"),
                        ("reported", "the other objects (never tuned on)"), ("user", "user objects")):  # fmt: skip
        if subsets.get(name):
            lines.append(f"- {label}: {share(sum(subsets[name]), len(subsets[name]))}")
    trials_ok = sum(r["success"] == "1" for r in rows)
    lines += [f"- trials: {share(trials_ok, len(rows))}", ""]
    lines += ["## By category", "", *_group_table("category", "category", per), ""]
    lines += ["## By source", "", *_group_table("source", "source", per), "",
              "(ycb: YCB objects, the paper's 77 % is on its 35 of them; cdb: ContactDB household objects; "
              "licences and provenance in models/objects/LICENSES.md.)", ""]  # fmt: skip
    lines += ["## By template", "", *_group_table("template", "template", per), ""]
    causes = collections.Counter(e["cause"] for e in per.values() if not e["held"])
    lines += ["## Objects not held, by cause", "", "| cause | objects |", "|---|---:|"]
    lines += [f"| {c} | {causes[c]} |" for c in CAUSES if causes[c]]
    lines += ["", "## Per object", "",
              "| object | category | subset | template | sizes | approach | trials held | held | first failure |",
              "|---|---|---|---|---|---|---:|---|---|"]  # fmt: skip
    for name, e in per.items():
        r0 = e["rows"][0]
        lines.append(
            f"| {name} | {r0['category']} | {r0['subset']} | {r0['template']} | {_sizes(r0)} | {r0['approach']} "
            f"| {e['ok']}/{e['n']} | {'yes' if e['held'] else 'no'} | {e['reason'].replace('|', '/')} |"
        )
    lines += ["", "![contact sheet](contact_sheet.png)", ""]
    report = folder / "report.md"
    write_text_atomic(report, "\n".join(lines))
    sheet = contact_sheet(per, {o.name: o for o in objs}, folder / "contact_sheet.png")
    return report, (sheet,)


def _outline(ax, row: Mapping[str, str]) -> None:
    """The placed template's side view (x-z) at its nominal pose: a circle for a sphere,
    the bounding rectangle of its projection otherwise."""
    from matplotlib.patches import Circle, Rectangle

    from vmgrasp.poses import Pose
    from vmgrasp.templates import make_template

    pose = json.loads(row["pose"])
    template = make_template(row["template"], Pose(tuple(pose[:3]), tuple(pose[3:])), **json.loads(row["sizes"]))
    centre = np.asarray(template.pose.position)
    kind, size = template.geom()
    style = dict(fill=False, ec="#1f5fbf", lw=1)
    if kind == "sphere":
        ax.add_patch(Circle((centre[0], centre[2]), size[0], **style))
        return
    half = np.array([size[0], size[0], size[1]]) if kind == "cylinder" else np.array(size)
    reach = np.abs(template.pose.rotation) @ half
    ax.add_patch(Rectangle((centre[0] - reach[0], centre[2] - reach[2]), 2 * reach[0], 2 * reach[2], **style))


def contact_sheet(per: dict[str, dict], objs: Mapping[str, EverydayObject], path: Path) -> Path:
    """One small side view per object: its mesh (grey), the fitted template's outline
    (blue) and a frame in the outcome's colour (green held, red not), with k/n trials."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(per)
    cols = 10
    rows_n = max(1, -(-len(names) // cols))
    fig, axes = plt.subplots(rows_n, cols, figsize=(cols * 1.6, rows_n * 1.8), squeeze=False)
    for ax in axes.flat:
        ax.axis("off")
    for ax, name in zip(axes.flat, names, strict=False):
        e = per[name]
        obj = objs.get(name)
        colour = "#2a9d3a" if e["held"] else "#c0392b"
        if obj is not None:
            import trimesh

            v, _ = trimesh.sample.sample_surface(obj.mesh(), 1500, seed=0)
            ax.scatter(v[:, 0], v[:, 2], s=0.4, c="0.45", linewidths=0)
            r0 = e["rows"][0]
            if r0["sizes"]:
                _outline(ax, r0)
            ax.set_aspect("equal")
            ax.autoscale_view()
        ax.axis("on")
        ax.set_xticks([])
        ax.set_yticks([])
        for spine in ax.spines.values():
            spine.set_edgecolor(colour)
            spine.set_linewidth(2.5)
        ax.set_title(f"{name}\n{e['rows'][0]['template']} {e['ok']}/{e['n']}", fontsize=6, color=colour)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
    return path
