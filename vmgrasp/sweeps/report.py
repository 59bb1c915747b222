"""report.md of a sweep: the tolerance numbers next to the paper's, and what differs."""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping, Sequence
from pathlib import Path

from vmgrasp import grasps
from vmgrasp.atomic import write_text_atomic
from vmgrasp.sweeps.tolerance import Interval, params_failures, pose_intervals, shared_ranges, size_intervals

PAPER = {
    "size": "size errors of about 1 cm cost nothing; the 3 cm cylinder template grasped cylinders up to 8 cm",
    "pose": "ranges shared by the three objects spanned 1.5 to 4.5 cm in translation and 25 to 85 degrees in rotation",
    "params": "+-25 % stiffness and damping: no failure under damping, one under stiffness (alpha, largest sphere)",
}
TARGETS = {
    "size": (0.01, 0.015),
    "translation": (0.015, 0.02),
    "rotation": (25.0, 30.0),
}
"""(floor, aim) of the issue: middle templates +-1 cm (aim 1.5 cm); the range shared by the three objects
spans 1.5 cm / 25 deg on every pose axis (aim 2 cm / 30 deg); no failure under +-25 % params."""

DIFFERENCES = """\
## Where the simulation differs from the paper's real hand, and why

- **The hand.** Our hand is a primitive-geometry model written from the published
  dimensions: capsules and boxes instead of the real links' shapes, point-like rigid
  contacts instead of soft fingertip pads, position servos with the published gains and
  force limits instead of the real controllers. The J1/J2 coupling is modelled by a
  J0 tendon servo, a spring keeping J1 and J2 together and a one-sided spring keeping
  J1 <= J2; the real tendon mechanics differ in detail.
- **The objects.** Density 400 kg/m^3 and friction 1.0 for every object; the real
  3D-printed objects' masses and surfaces are not published.
- **The squeeze.** The planned skin ends {squeeze}
  inside the template, chosen in this simulation (docs/pregrasp.md says how); the
  authors' code repelled the links' centres (about a finger radius, 9 mm). With less,
  the hand only cages the object here.
- **Supports.** Cylinders on a table, spheres on four beads, boxes on a platform with
  4.5 cm overhang. Pose errors move the hand, not the object, so that objects stay on
  their supports; the paper displaced the object (or the hand) in the real world.
- **The judge.** Lift 10 cm in 1 s and hold 5 s; success needs a rise of at least 8 cm
  and less than 2 cm / 15 deg of motion relative to the palm during the hold. The paper
  judged "lifted for five seconds without slipping" by eye.
"""


def differences() -> str:
    """The section on how the simulation differs, its numbers read from the registry."""
    squeeze = " / ".join(
        f"{e.default_params().squeeze * 1000:g} mm ({e.name.replace('_', ' ')})" for e in grasps.entries()
    )
    return DIFFERENCES.format(squeeze=squeeze)


def _cm(v: float) -> str:
    return f"{v * 100:+.1f}"


def _interval(i: Interval | None, kind: str) -> str:
    if i is None:
        return "none (the unperturbed case fails)"
    text = f"{i.lo * 100:+.1f} to {i.hi * 100:+.1f} cm" if kind == "translation" else f"{i.lo:+.0f} to {i.hi:+.0f} deg"
    return text + _edges(i)


def _edges(i: Interval) -> str:
    """" (... at the grid's edge)" for an interval that the grid, not a failure, ended."""
    ends = [name for name, flag in (("lower", i.lo_open), ("upper", i.hi_open)) if flag]
    if not ends:
        return ""
    return f" ({' and '.join(ends)} end{'s' if len(ends) > 1 else ''} at the grid's edge: at least this)"


def _reaches(value: float, target: float) -> bool:
    """Whether ``value`` reaches ``target`` (up to rounding of the grid's steps)."""
    return value >= target - 1e-9


def _verdict(value: float, floor: float, aim: float, capped: bool = False) -> str:
    """ "met" / "missed" against the floor, with " (aim met)" when the aim is reached too. A
    value that the grid's edge capped is a lower bound: not reached there is not "missed"."""
    if not _reaches(value, floor):
        return "not shown: the grid ends first (a lower bound)" if capped else "missed"
    return "met (aim met)" if _reaches(value, aim) else "met"


def write_report(rows: Sequence[Mapping[str, object]], path: Path, *, protocol: str, versions: str) -> Path:
    """Write report.md from the results table's rows."""
    lines = ["# vmgrasp robustness sweep", "", f"Protocol: `{protocol}`. {versions}.", ""]
    counts = Counter((str(r["sweep"]), str(r["status"])) for r in rows)
    if counts:
        lines += ["| sweep | trials | success | failure | invalid | unstable |", "|---|---|---|---|---|---|"]
        for sweep in ("size", "pose", "params"):
            n = sum(v for (s, _), v in counts.items() if s == sweep)
            if n:
                c = [counts.get((sweep, st), 0) for st in ("success", "failure", "invalid", "unstable")]
                lines.append(f"| {sweep} | {n} | " + " | ".join(map(str, c)) + " |")
        lines.append("")

    sizes = size_intervals(rows)
    if sizes:
        floor, aim = TARGETS["size"]
        lines += [
            "## Size errors",
            "",
            f"Paper: {PAPER['size']}. Target here: every middle template tolerates at least "
            f"+-{floor * 100:g} cm (aim +-{aim * 100:g} cm).",
            "",
            "| grasp | template | object sizes grasped | error tolerated below / above | middle-template target |",
            "|---|---|---|---|---|",
        ]
        by_grasp: dict[str, list[float]] = {}
        for grasp, t in sizes:
            by_grasp.setdefault(grasp, []).append(t)
        for (grasp, t), interval in sizes.items():
            middle = sorted(by_grasp[grasp])[len(by_grasp[grasp]) // 2] == t
            if interval is None:
                lines.append(f"| {grasp} | {t * 100:g} cm | none (the matched object fails) | - | "
                             f"{'missed' if middle else ''} |")  # fmt: skip
                continue
            below, above = t - interval.lo, interval.hi - t
            capped = interval.lo_open if below <= above else interval.hi_open
            verdict = _verdict(min(below, above), floor, aim, capped) if middle else ""
            lines.append(
                f"| {grasp} | {t * 100:g} cm | {interval.lo * 100:g} to {interval.hi * 100:g} cm{_edges(interval)} | "
                f"{below * 100:.1f} / {above * 100:.1f} cm | {verdict} |"
            )
        lines.append("")
        lines.append("Edges of the tried object range cap the intervals: a tolerance at the edge of the grid is a "
                     "lower bound.")  # fmt: skip
        lines.append("")

    poses = pose_intervals(rows)
    if poses:
        shared = shared_ranges(poses)
        lines += [
            "## Pose errors",
            "",
            f"Paper: {PAPER['pose']}. Target here: every axis's range shared by the three objects spans at "
            "least 1.5 cm / 25 deg (aim 2 cm / 30 deg), the paper's measure. The last column applies the "
            "stricter reading, the floor on each side of zero.",
            "",
            "| grasp | axis | per object (template size: interval) | shared by the objects | span | target "
            "(span) | floor on each side |",
            "|---|---|---|---|---|---|---|",
        ]
        for (grasp, axis), common in shared.items():
            kind = grasps.get(grasp).sweep.axis(axis).kind
            per = "; ".join(
                f"{size * 100:g} cm: {_interval(i, kind)}"
                for (g, size, a), i in poses.items()
                if g == grasp and a == axis
            )
            floor, aim = TARGETS[kind]
            span = 0.0 if common is None else common.hi - common.lo
            verdict = "missed" if common is None else _verdict(span, floor, aim, common.capped)
            sides = "yes" if common is not None and _reaches(min(-common.lo, common.hi), floor) else "no"
            if sides == "no" and common is not None and common.capped:
                sides = "not shown (grid edge)"
            span_text = f"{span * 100:.1f} cm" if kind == "translation" else f"{span:.0f} deg"
            lines.append(
                f"| {grasp} | {axis} | {per} | {_interval(common, kind)} | {span_text} | {verdict} | {sides} |"
            )
        lines.append("")

    failures = params_failures(rows)
    if any(r["sweep"] == "params" for r in rows):
        n = sum(1 for r in rows if r["sweep"] == "params")
        lines += ["## Parameter changes", "", f"Paper: {PAPER['params']}. Target here: no failure.", ""]
        lines.append(f"{len(failures)} of {n} trials failed.")
        if failures:
            lines += ["", "| grasp | template | parameter | factor | status | reason |", "|---|---|---|---|---|---|"]
            for f in failures:
                size = float(f["template_size"]) * 100
                lines.append(
                    f"| {f['grasp']} | {size:g} cm | {f['param']} | {float(f['factor']):g} | "
                    f"{f['status']} | {f['reason']} |"
                )
        lines.append("")
    lines.append(differences())
    return write_text_atomic(path, "\n".join(lines) + "\n")
