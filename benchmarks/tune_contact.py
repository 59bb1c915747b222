"""The contact-point baseline's synthesis settings, compared on templates kept apart from the reported ones.

The reported comparison uses the sweeps' templates (cylinders 3 / 5 / 7 cm, spheres 5 / 7 / 9 cm, boxes
1 / 2 / 3 cm). The tuning templates lie between them: cylinders 4 and 6 cm, spheres 6 and 8 cm, boxes 1.5 and
2.5 cm. Each is tried matched and offset once each way along each of its grasp type's pose axes
(1 cm, 10 deg), under lift; a case counts when at least two of the three generated grasps succeed (the
comparison's rule). Each candidate is a ContactSettings.

    python benchmarks/tune_contact.py [--workers 2] [--only NAME ...]

writes benchmarks/results/tuning/contact/scores.md (cases held per candidate, and per template).
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from vmgrasp import grasps
from vmgrasp.errors import VmgraspError
from vmgrasp.execution import Case, evaluate_many, object_from_template, perturbation
from vmgrasp.planning.contact import contact_plan
from vmgrasp.planning.contact_synthesis import VARIANTS, ContactSettings
from vmgrasp.sweeps.runner import moved_plan

OUT = Path(__file__).parent / "results" / "tuning" / "contact"
TEMPLATES = (("medium_wrap", 0.04), ("medium_wrap", 0.06), ("power_sphere", 0.06), ("power_sphere", 0.08),
             ("lateral_pinch", 0.015), ("lateral_pinch", 0.025))  # fmt: skip
SHIFT, TURN = 0.01, 10.0

MOVED = {"start_shift": 0.008, "start_turn": 0.1}
"""Rounds 1 and 2 drew the seeded starts' palm offsets too (within 8 mm / 0.1 rad)."""

CANDIDATES = {
    # round 1, the open hand 3 mm clear of the template at the start: how deep to plan the contacts
    "on the surface": ContactSettings(contact_depth=0.0, start_clearance=0.003, **MOVED),
    "5 mm inside": ContactSettings(contact_depth=0.005, start_clearance=0.003, **MOVED),
    "10 mm inside": ContactSettings(contact_depth=0.01, start_clearance=0.003, **MOVED),
    "20 mm inside": ContactSettings(contact_depth=0.02, start_clearance=0.003, **MOVED),
    "10 mm inside, palm within 1 cm": ContactSettings(contact_depth=0.01, start_clearance=0.003, palm_shift=0.01,
                                                        **MOVED),
    "10 mm inside, palm pulled 4x harder": ContactSettings(contact_depth=0.01, start_clearance=0.003,
                                                           palm_weight=0.02, **MOVED),
    "10 mm inside, palm pulled 20x harder": ContactSettings(contact_depth=0.01, start_clearance=0.003,
                                                            palm_weight=0.1, **MOVED),
    "10 mm inside, starts keep the palm": ContactSettings(contact_depth=0.01, start_clearance=0.003,
                                                          start_shift=0.0, start_turn=0.0),
    # round 2, 10 mm inside: how far the open hand starts from the template (round 1 failed every x- case)
    "10 mm inside, open hand 8 mm clear": ContactSettings(contact_depth=0.01, start_clearance=0.008, **MOVED),
    "10 mm inside, open hand 10 mm clear": ContactSettings(contact_depth=0.01, start_clearance=0.01,
                                                           start_shift=0.008, start_turn=0.1),
    "10 mm inside, open hand 12 mm clear": ContactSettings(contact_depth=0.01, start_clearance=0.012, **MOVED),
    "10 mm inside, open hand 15 mm clear": ContactSettings(contact_depth=0.01, start_clearance=0.015, **MOVED),
    "10 mm inside, open hand as clear as the pre-grasp's": ContactSettings(contact_depth=0.01, start_clearance=None,
                                                                           **MOVED),
    # round 3, ties broken by the grasps lifted (of 126)
    "10 mm inside, open hand 10 mm clear, starts keep the palm (adopted)": ContactSettings(
        contact_depth=0.01, start_clearance=0.01, start_shift=0.0, start_turn=0.0),
}  # fmt: skip


def cases_of(grasp: str) -> list[tuple[str, object]]:
    """(label, perturbation) of the matched case and one offset each way per pose axis."""
    out = [("matched", None)]
    for axis in grasps.get(grasp).sweep.pose_axes:
        for sign in (-1, 1):
            if axis.kind == "translation":
                delta = perturbation(offset=[sign * SHIFT if a == axis.template_axis else 0.0 for a in "xyz"])
            else:
                delta = perturbation(rotations=[(axis.template_axis, sign * TURN)])
            out.append((f"{axis.name} {'+' if sign > 0 else '-'}", delta))
    return out


def _one(args: tuple[str, str, float]) -> tuple[str, str, float, list[int]]:
    cand, grasp, size = args
    entry = grasps.get(grasp)
    template = entry.template_for(size)
    labels = cases_of(grasp)
    wins = [0] * len(labels)
    for variant in range(VARIANTS):
        try:
            plan = contact_plan(template, entry, entry.default_params(), None, variant=variant,
                                settings=CANDIDATES[cand])[0]  # fmt: skip
        except VmgraspError:
            continue
        obj = object_from_template(template)
        cases = [Case(plan if d is None else moved_plan(plan, d), obj) for _, d in labels]
        for k, outcome in enumerate(evaluate_many(cases, protocol="lift")):
            wins[k] += outcome.success
    return cand, grasp, size, wins


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--only", nargs="*", help="candidate names to run (default: all)")
    args = ap.parse_args()
    names = args.only or list(CANDIDATES)
    jobs = [(c, g, s) for c in names for g, s in TEMPLATES]
    start = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        results = list(pool.map(_one, jobs))
    wall = time.perf_counter() - start
    lines = ["# Contact-point baseline: synthesis settings on the tuning templates", "",
             f"`python benchmarks/tune_contact.py` ({wall:.0f} s, {args.workers} workers). A case is held when at "
             f"least 2 of the {VARIANTS} generated grasps lift it; cases: matched, and {SHIFT * 100:g} cm / "
             f"{TURN:g} deg each way along each pose axis.", "",
             "| candidate | held | grasps lifted | " + " | ".join(f"{g} {s * 100:g} cm" for g, s in TEMPLATES) + " |",
             "|---|---:|---:|" + "---:|" * len(TEMPLATES)]  # fmt: skip
    for cand in names:
        rows = {(g, s): w for c, g, s, w in results if c == cand}
        held = {k: sum(v >= 2 for v in w) for k, w in rows.items()}
        total = sum(len(w) for w in rows.values())
        cells = " | ".join(f"{held[k]}/{len(rows[k])}" for k in TEMPLATES)
        lifted = sum(sum(w) for w in rows.values())
        lines.append(f"| {cand} | {sum(held.values())}/{total} | {lifted}/{VARIANTS * total} | {cells} |")
    lines += ["", "Per case (grasps of 3 that lifted):", ""]
    for cand in names:
        for c, g, s, w in results:
            if c == cand:
                labels = [lab for lab, _ in cases_of(g)]
                cells = ", ".join(f"{lab} {v}" for lab, v in zip(labels, w, strict=True))
                lines.append(f"- {cand}, {g} {s * 100:g} cm: {cells}")
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "scores.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines[: 8 + len(names)]))


if __name__ == "__main__":
    main()
