"""The sweep charts (PNG, matplotlib): size tolerance and pose tolerance."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from vmgrasp import grasps  # noqa: E402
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
    object size (markers) and the exact match (black dot)."""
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
            ax.scatter([s * 100 for s in sizes], [row] * len(sizes), c=rates, cmap="RdYlGn", vmin=0, vmax=1,
                       s=18, edgecolors="grey", linewidths=0.5, zorder=3)  # fmt: skip
            ax.scatter([key[1] * 100], [row], color="black", s=30, zorder=4)
        ax.set_yticks(range(len(keys)), [f"template {k[1] * 100:g} cm" for k in keys])
        ax.set_title(entry.title, fontsize=10)
        ax.set_xlabel(f"object {entry.sweep.size_label} [cm]")
        ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def pose_chart(
    intervals: Mapping[tuple[str, float, str], Interval | None],
    shared: Mapping[tuple[str, str], Interval | None],
    path: Path,
) -> Path:
    """Per grasp type and axis, the succeeding perturbation interval of each object (bars)
    and the range shared by the objects (shaded)."""
    names = _ordered({g for g, _, _ in intervals})
    ncol = max(len(grasps.get(g).sweep.pose_axes) for g in names)
    fig, axes = plt.subplots(len(names), ncol, figsize=(3.3 * ncol, 2.2 * len(names)), squeeze=False)
    for r, grasp in enumerate(names):
        entry = grasps.get(grasp)
        for c, pose_axis in enumerate(entry.sweep.pose_axes):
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
            for row, key in enumerate(keys):
                interval = intervals[key]
                if interval is not None:
                    ax.plot([interval.lo * scale, interval.hi * scale], [row, row], color="tab:blue", lw=6)
            ax.axvline(0, color="black", lw=0.8)
            ax.set_yticks(range(len(keys)), [f"{k[1] * 100:g} cm" for k in keys])
            ax.set_title(f"{entry.title}: {axis}", fontsize=9)
            ax.set_xlabel(f"perturbation [{unit}]")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
