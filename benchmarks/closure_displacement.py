"""How far the closing motion pushes the object, with and without its support.

Run: python benchmarks/closure_displacement.py [--no-write]
Plans the matched 5 cm cylinder (medium wrap), 7 cm sphere (power sphere) and 2 cm flat
box (lateral pinch) with the defaults and plays only the grasp phase of the evaluation
(vmgrasp.execution.closure_motion): the object settles for the protocol's settle time
with the hand open at q(0), then the servos track the plan's commands over the closure
(the evaluation's Schedule), the arm held still at its start pose; no squeeze hold, no
lift. Two conditions:

* supported: the world as built (the object on its support, gravity on);
* free: gravity off and the support and the floor without contacts (the compiled
  MjModel edited, vmgrasp.execution.closure.free_model; the world builder untouched),
  so that nothing but the hand holds the object.

Reported per grasp type and condition: the displacement of the object's centre from its
position at the start of the closure at t = 1 s, 2 s, at the end of the closure and its
maximum over the closure [cm], its rotation at the end [deg], and the time each finger
(ff, mf, rf, lf, th; and the palm) first touches the object, with the spread of the five
fingers' first-contact times. Prints a table and (without --no-write) writes
benchmarks/results/closure_displacement.md.
"""

from __future__ import annotations

import datetime
import sys
import time
from pathlib import Path

import mujoco

import vmgrasp
from vmgrasp.execution import ClosureMotion, closure_motion
from vmgrasp.execution.closure import PARTS
from vmgrasp.hand import FINGERS

TEMPLATES = (vmgrasp.Cylinder(diameter=0.05), vmgrasp.Sphere(diameter=0.07), vmgrasp.FlatBox(thickness=0.02))
MARKS = (1.0, 2.0)
"""[s] closure times at which the displacement is reported."""
RESULTS = Path(__file__).parent / "results" / "closure_displacement.md"
COLUMNS = """\
Columns: d(1 s), d(2 s), d(end), max d: displacement [cm] of the object's centre from its position at the start of the
closure, at closure time 1 s, 2 s, at the end of the closure and its maximum over the closure; rot. end: the object's
rotation at the end; v end: its speed at the end; first contact: closure time of each finger's (and the palm's) first
hand-object contact (distance <= 0), "-" for never; finger spread: last minus first of the five fingers' first
contacts; last contact: the last hand-object contact; sim wall: wall time of the closure simulation alone (a Python
loop of `mj_step`). Supported: the world as built; free: gravity off, the support and the floor without contacts.
Before the closure the object settles 0.5 s with the hand open (the protocol's settle); the servo targets and the arm
pose are the evaluation's `Schedule`; arm held still, no squeeze hold, no lift."""
READING = "## Reading"
"""Heading of the results file's hand-written part, which a rerun keeps (check it against the new table)."""


def spread(motion: ClosureMotion) -> float | None:
    """Last minus first contact time [s] among the five fingers that touched (None: none did)."""
    if not motion.untouched:
        return motion.spread
    touched = [t for f, t in motion.first_contact.items() if f in FINGERS]
    return max(touched) - min(touched) if touched else None


def main(write: bool) -> None:
    wall = time.perf_counter()
    rows = []
    for template in TEMPLATES:
        t0 = time.perf_counter()
        plan = vmgrasp.plan(template)
        t_plan = time.perf_counter() - t0
        for supported in (True, False):
            t0 = time.perf_counter()
            result = closure_motion(plan, supported=supported)
            rows.append((template, plan, supported, result, time.perf_counter() - t0))
        print(f"planned {template.kind} in {t_plan:.1f} s", file=sys.stderr)
    wall = time.perf_counter() - wall

    head = (
        "| grasp type (object) | condition | closure [s] | d(1 s) | d(2 s) | d(end) | max d | rot. end [deg] "
        "| v end [mm/s] | first contact ff / mf / rf / lf / th / palm [s] | finger spread [s] | last contact [s] "
        "| touching at end | sim wall [s] |"
    )
    lines = [head, "|" + "---|" * 14]
    for template, plan, supported, r, secs in rows:
        sizes = ", ".join(f"{k} {v * 100:g} cm" for k, v in template.sizes.items())
        fc = " / ".join(f"{r.first_contact[f]:.2f}" if f in r.first_contact else "-" for f in PARTS)
        sp, missing = spread(r), r.untouched
        sp_text = "-" if sp is None else f"{sp:.2f}" + (f" (no {', '.join(missing)})" if missing else "")
        d = r.displacement
        lines.append(
            f"| {plan.grasp} ({template.kind} {sizes}) | {'supported' if supported else 'free'} | {r.times[-1]:.1f} "
            f"| {r.displacement_at(MARKS[0]) * 100:.2f} | {r.displacement_at(MARKS[1]) * 100:.2f} "
            f"| {d[-1] * 100:.2f} | {d.max() * 100:.2f} | {r.rotation[-1]:.1f} | {r.speed[-1] * 1000:.1f} | {fc} "
            f"| {sp_text} | {'-' if r.last_contact is None else format(r.last_contact, '.2f')} "
            f"| {', '.join(r.touching_end) or 'none'} | {secs:.1f} |"
        )
    table = "\n".join(lines)
    print(table)
    print(f"wall time {wall:.1f} s (planning included)")
    if write:
        # a hand-written reading below the table (from "## Reading" on) is kept
        old = RESULTS.read_text() if RESULTS.exists() else ""
        reading = old[old.index(READING) :] if READING in old else ""
        RESULTS.parent.mkdir(parents=True, exist_ok=True)
        RESULTS.write_text(
            f"# Closure displacement of the matched objects\n\n"
            f"Measured {datetime.date.today().isoformat()}, `python benchmarks/closure_displacement.py`, "
            f"wall time {wall:.0f} s (3 plans and 6 closures, one core; MuJoCo {mujoco.__version__}).\n\n"
            f"{table}\n\n{COLUMNS}\n" + (f"\n{reading}" if reading else "")
        )
        print(f"wrote {RESULTS}", file=sys.stderr)


if __name__ == "__main__":
    main(write="--no-write" not in sys.argv[1:])
