"""The sweep charts (PNG, matplotlib): size tolerance and pose tolerance."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from vmgrasp import grasps  # noqa: E402
from vmgrasp.atomic import atomic_path  # noqa: E402
from vmgrasp.sweeps.tolerance import Interval  # noqa: E402


def _ordered(names: set[str]) -> list[str]:
    """Grasp types in registry order."""
    return [g for g in grasps.names() if g in names]


def size_chart(
    points: Mapping[tuple[str, float], Mapping[float, float]],
    intervals: Mapping[tuple[str, float], Interval | None],
    path: Path,
) -> Path:
    """Per template, the interval of object sizes grasped (bar), the success rate of each
    object size (markers coloured by the fraction of repeats held) and the exact match
    (black dot); a legend and a colour bar say so."""
    names = _ordered({g for g, _ in points})
    fig, axes = plt.subplots(len(names), 1, figsize=(7, 2.2 * len(names)), squeeze=False)
    for ax, grasp in zip(axes[:, 0], names, strict=True):
        entry = grasps.get(grasp)
        keys = [k for k in points if k[0] == grasp]
        for row, key in enumerate(keys):
            interval = intervals.get(key)
            if interval is not None:
                ax.plot([interval.lo * 100, interval.hi * 100], [row, row], color="tab:blue", lw=6, alpha=0.6)
            sizes = list(points[key])
            rates = [points[key][s] for s in sizes]
            dots = ax.scatter([s * 100 for s in sizes], [row] * len(sizes), c=rates, cmap="RdYlGn", vmin=0, vmax=1,
                              s=18, edgecolors="grey", linewidths=0.5, zorder=3)  # fmt: skip
            ax.scatter([key[1] * 100], [row], color="black", s=30, zorder=4)
        ax.set_yticks(range(len(keys)), [f"template {k[1] * 100:g} cm" for k in keys])
        ax.set_title(entry.title, fontsize=10)
        ax.set_xlabel(f"object {entry.sweep.size_label} [cm]")
        ax.grid(axis="x", alpha=0.3)
        fig.colorbar(dots, ax=ax, label="repeats held", fraction=0.04, pad=0.02)
    handles = [
        Line2D([], [], color="tab:blue", lw=6, alpha=0.6, label="sizes grasped (contiguous, > half the repeats)"),
        Line2D([], [], marker="o", color="black", lw=0, label="the template's own size"),
    ]
    return _save(fig, path, handles, ncol=2)


def _save(fig, path: Path, handles: list, ncol: int) -> Path:
    """Add the legend above the panels and save the figure as PNG, atomically."""
    rows = -(-len(handles) // ncol)
    top = 1.0 - (0.25 + 0.18 * rows) / fig.get_figheight()
    fig.legend(handles=handles, loc="upper center", ncol=ncol, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0.0, 0.0, 1.0, top))
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120, format="png")
    plt.close(fig)
    return path


def pose_chart(
    intervals: Mapping[tuple[str, float, str], Interval | None],
    shared: Mapping[tuple[str, str], Interval | None],
    path: Path,
) -> Path:
    """Per grasp type and axis, the succeeding perturbation interval of each object (bars),
    the range shared by the objects (grey band), zero (black line); the x axis spans the
    intervals with a margin, and a legend says what is what."""
    names = _ordered({g for g, _, _ in intervals})
    present = {g: [a for a in grasps.get(g).sweep.pose_axes if any(k[0] == g and k[2] == a.name for k in intervals)]
               for g in names}  # fmt: skip
    ncol = max(len(axes) for axes in present.values())
    fig, axes = plt.subplots(len(names), ncol, figsize=(max(3.3 * ncol, 5.0), 2.2 * len(names)), squeeze=False)
    for r, grasp in enumerate(names):
        entry = grasps.get(grasp)
        for c in range(len(present[grasp]), ncol):
            axes[r, c].set_visible(False)
        for c, pose_axis in enumerate(present[grasp]):
            axis, kind = pose_axis.name, pose_axis.kind
            ax = axes[r, c]
            scale, unit = (100.0, "cm") if kind == "translation" else (1.0, "deg")
            keys = sorted(k for k in intervals if k[0] == grasp and k[2] == axis)
            if not keys:
                ax.set_visible(False)
                continue
            common = shared.get((grasp, axis))
            if common is not None:
                ax.axvspan(common.lo * scale, common.hi * scale, color="grey", alpha=0.25)
            ends = [0.0]
            for row, key in enumerate(keys):
                interval = intervals[key]
                if interval is not None:
                    ax.plot([interval.lo * scale, interval.hi * scale], [row, row], color="tab:blue", lw=6)
                    ends += [interval.lo * scale, interval.hi * scale]
            ax.axvline(0, color="black", lw=0.8)
            margin = max(0.25 * (max(ends) - min(ends)), 1.0 if kind == "translation" else 10.0)
            ax.set_xlim(min(ends) - margin, max(ends) + margin)
            ax.set_ylim(-0.7, len(keys) - 0.3)
            ax.set_yticks(range(len(keys)), [f"{k[1] * 100:g} cm" for k in keys])
            ax.set_title(f"{entry.title}: {axis}", fontsize=9)
            ax.set_xlabel(f"perturbation [{unit}]")
    handles = [
        Line2D([], [], color="tab:blue", lw=6, label="succeeding interval around zero, per object"),
        Patch(color="grey", alpha=0.25, label="range shared by the objects"),
        Line2D([], [], color="black", lw=0.8, label="no perturbation"),
    ]
    return _save(fig, path, handles, ncol=3 if ncol > 1 else 1)
