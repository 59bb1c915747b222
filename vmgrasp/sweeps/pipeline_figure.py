"""One picture of a pipeline trial: what the camera saw, what was segmented and fitted,
and what became of it (a still beside the Rerun recording)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from vmgrasp.atomic import atomic_path
from vmgrasp.sweeps.pipeline import PipelineTrace, PipelineTrial

OUTCOME_COLORS = {"success": "#2a9d3f", "failure": "#c0392b", "invalid": "#7f8c8d", "unstable": "#8e44ad"}


def _template_outline(template, axes_pair: tuple[int, int]) -> np.ndarray:
    """The template's outline projected on two world axes [m] (a closed polyline)."""
    pose = template.pose
    s = template.sizes
    if template.kind == "sphere":
        t = np.linspace(0, 2 * np.pi, 60)
        r = s["diameter"] / 2
        c = np.asarray(pose.position)
        return np.column_stack([c[axes_pair[0]] + r * np.cos(t), c[axes_pair[1]] + r * np.sin(t)])
    if template.kind == "cylinder":
        r, h = s["diameter"] / 2, s["height"] / 2
        t = np.linspace(0, 2 * np.pi, 24)
        ring = np.column_stack([r * np.cos(t), r * np.sin(t)])
        local = np.vstack([np.column_stack([ring, np.full(len(t), z)]) for z in (-h, h)])
    else:
        hx, hy, hz = s["width"] / 2, s["length"] / 2, s["thickness"] / 2
        local = np.array([[x, y, z] for x in (-hx, hx) for y in (-hy, hy) for z in (-hz, hz)])
    pts = pose.apply(local)[:, list(axes_pair)]
    from scipy.spatial import ConvexHull

    hull = ConvexHull(pts)
    loop = pts[hull.vertices]
    return np.vstack([loop, loop[:1]])


def trial_figure(trial: PipelineTrial, trace: PipelineTrace, path: str | Path) -> Path:
    """Write a PNG of one trial (atomically): the depth image; the object's points from
    the side and from above with the fitted template's outline; the outcome."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), gridspec_kw={"width_ratios": [1.6, 1, 1]})
    depth = np.where(trace.depth > 0, trace.depth, np.nan)
    valid = depth[np.isfinite(depth)]
    top = float(np.percentile(valid, 85)) if valid.size else 1.0  # the table, not the far floor
    im = axes[0].imshow(depth, cmap="viridis", vmax=top)
    axes[0].set_title(f"depth image {trace.camera.width} x {trace.camera.height} (m)")
    axes[0].axis("off")
    fig.colorbar(im, ax=axes[0], fraction=0.03)
    color = OUTCOME_COLORS.get(trial.outcome.status, "black")
    for ax, pair, title in ((axes[1], (0, 2), "seen points, side (x, z)"), (axes[2], (0, 1), "from above (x, y)")):
        if trace.segmentation is not None:
            p = trace.segmentation.object_points
            ax.scatter(p[:, pair[0]], p[:, pair[1]], s=0.4, c="#3a7", label="segmented object")
        if trial.placement is not None:
            loop = _template_outline(trial.placement.template, pair)
            ax.plot(loop[:, 0], loop[:, 1], color="#36c", lw=1.5, label=f"fitted {trial.placement.template.kind}")
        ax.set_aspect("equal")
        ax.set_title(title)
        ax.tick_params(labelsize=7)
    axes[1].legend(fontsize=7, loc="upper right")
    text = f"{trial.name}, seed {trial.seed}, yaw {trial.yaw:.0f} deg: {trial.outcome.status.upper()} at {trial.stage}"
    if trial.outcome.reason:
        text += f"\n{trial.outcome.reason[:110]}"
    fig.suptitle(text, color=color, fontsize=10)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
    return Path(path)
