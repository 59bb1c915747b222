"""The short human summary of a plan (and its JSON form)."""

from __future__ import annotations

from typing import Any

from vmgrasp.outcome import Outcome
from vmgrasp.plan_file import Plan


def plan_summary(plan: Plan) -> dict[str, Any]:
    """Grasp type, closure and compute times, final gaps and penetrations, as a dict."""
    d = plan.diagnostics
    return {
        "grasp": plan.grasp,
        "planner": plan.planner,
        **({"variant": plan.variant} if plan.planner == "contact" else {}),
        "template": plan.template.to_dict(),
        "settled": d.settled,
        "closure_time_s": round(d.closure_time, 3),
        "simulated_time_s": round(d.steps * plan.params.timestep, 3),
        "compute_time_s": round(d.compute_time, 3),
        "samples": len(plan.times),
        "final_gap_mm": {k.removeprefix("rh_att_"): round(v * 1000, 2) for k, v in d.final_gap.items()},
        "penetration_mm": {k: round(v * 1000, 2) for k, v in d.penetration.items()},
        "rest_violation_mm": round(d.rest_violation * 1000, 2),
        "j1_over_j2_rad": round(d.j1_over_j2, 4),
    }


def _pace_note(summary: dict[str, Any]) -> str:
    """How the closure's duration relates to the planning simulation's time."""
    simulated = summary["simulated_time_s"]
    if simulated <= 0 or abs(simulated - summary["closure_time_s"]) < 1e-3:
        return " simulated"
    return f" ({simulated:.2f} s simulated)"


def render_summary(summary: dict[str, Any]) -> str:
    """Plain-text rendering of :func:`plan_summary`."""
    t = summary["template"]
    sizes = ", ".join(f"{k} {v * 100:.1f} cm" for k, v in t.items() if k not in ("kind", "position", "quaternion"))
    lines = [
        f"grasp: {summary['grasp']} on {t['kind']} ({sizes})"
        + ("" if summary.get("planner", "vmc") == "vmc" else f", planner {summary['planner']}"),
        f"closure: {summary['closure_time_s']:.2f} s"
        + _pace_note(summary)
        + ("" if summary["settled"] else " (time limit reached before settling)")
        + f", computed in {summary['compute_time_s']:.2f} s, {summary['samples']} samples",
        "final gap to the surface per attracted point [mm] (negative: planned squeeze):",
    ]
    gaps = summary["final_gap_mm"]
    lines.append("  " + "  ".join(f"{k} {v:+.1f}" for k, v in gaps.items()))
    lines.append(
        "planned penetration per finger [mm]: "
        + "  ".join(f"{k} {v:.1f}" for k, v in summary["penetration_mm"].items())
    )
    return "\n".join(lines)


def outcome_summary(outcome: Outcome, obj_description: dict[str, Any]) -> dict[str, Any]:
    """An evaluation's outcome as a JSON-ready dict, with the object it was run on."""
    return {"object": obj_description, **outcome.to_dict()}


def render_outcome(summary: dict[str, Any]) -> str:
    """Plain-text rendering of :func:`outcome_summary`."""
    obj = summary["object"]
    sizes = ", ".join(f"{k} {v * 100:.1f} cm" for k, v in obj.items() if isinstance(v, float))
    head = f"{summary['protocol']}: {summary['status'].upper()}"
    if summary["reason"]:
        head += f" ({summary['reason']})"
    lines = [f"object: {obj['kind']} ({sizes})", head]
    if summary["protocol"] == "lift":
        lines.append(
            f"height gained {summary['height_gained'] * 100:.1f} cm, drift during the hold "
            f"{summary['drift'] * 100:.2f} cm, rotation {summary['rotation']:.1f} deg"
        )
    else:
        lines.append(
            f"pushes passed {summary['shakes_passed']}/6, largest drift {summary['drift'] * 100:.2f} cm, "
            f"rotation {summary['rotation']:.1f} deg"
        )
    contacts = "  ".join(
        f"{k} {n} ({summary['normal_force'].get(k, 0.0):.2f} N)" for k, n in summary["contacts"].items()
    )
    lines.append(f"contacts at the end of the closure: {contacts or 'none'}")
    lines.append(f"deepest penetration {summary['deepest_penetration'] * 1000:.2f} mm")
    if summary["plan_j1_over_j2"] > 0.01:
        lines.append(
            f"warning: the plan has J1 > J2 by {summary['plan_j1_over_j2']:.3f} rad; the real hand's J0 "
            "coupling cannot track it as planned"
        )
    return "\n".join(lines)
