"""Payload: the heaviest matched object each grasp holds under the lift protocol.

Run: python benchmarks/payload.py [--nthread 2] [--out benchmarks/results/payload.md] [--no-write]
     [--held-out] [--param NAME=VALUE ...]

``--held-out`` runs the ladder on template sizes no reported sweep uses (HELD_OUT), for
choosing a planner change on; ``--param`` overrides parameters of every plan (as the CLI's
``--param``), to compare a candidate with the defaults.

For each matched template (medium wrap: cylinders 5 and 7 cm; power sphere: sphere 7 cm;
lateral pinch: flat box 2 x 6 x 10 cm) the script plans once with the defaults and
executes that same plan under ``lift`` on the object that matches the template exactly,
at every mass of a ladder (0.1 to 2 kg; the density is the mass over the template's
analytic volume) and at object frictions 0.5, 0.7 and 1.0. Per template and friction it
reports the largest mass held, whether a mass heavier than the first dropped one was
held again (a non-monotonic ladder), the first dropped mass with its status and reason,
and, at the largest held mass, the peak normal force of each finger on the object and
the peak load of its servos (as a fraction of their force limits) during the lift and
the hold, read from a traced rerun of that case.

The objects are built by ``object_from_template(..., friction=mu)``; the physical world
gives the object's geoms contact priority (``vmgrasp.execution.world.OBJECT_PRIORITY``),
so mu governs all of the object's contacts, with the hand (skin 1.0, pads 1.2) and with
its support alike.

It writes a markdown table (with the date, the command, the wall time and the servo
limits of the physical hand) to ``--out`` and prints the same table. About 2 minutes on
the 2-core development machine.
"""

from __future__ import annotations

import argparse
import datetime
import math
import shlex
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

import vmgrasp
from vmgrasp.execution import Case, evaluate_many, evaluate_traced
from vmgrasp.execution.evaluate import Schedule
from vmgrasp.execution.objects import object_from_template
from vmgrasp.execution.physical_hand import SERVOS
from vmgrasp.execution.protocols import get_protocol
from vmgrasp.outcome import Outcome
from vmgrasp.overrides import param_overrides

TEMPLATES = (
    ("medium wrap", "cylinder d = 5 cm", vmgrasp.Cylinder(diameter=0.05)),
    ("medium wrap", "cylinder d = 7 cm", vmgrasp.Cylinder(diameter=0.07)),
    ("power sphere", "sphere d = 7 cm", vmgrasp.Sphere(diameter=0.07)),
    ("lateral pinch", "box 2 x 6 x 10 cm", vmgrasp.FlatBox(thickness=0.02)),
)
HELD_OUT = (
    ("medium wrap", "cylinder d = 4 cm", vmgrasp.Cylinder(diameter=0.04)),
    ("medium wrap", "cylinder d = 6 cm", vmgrasp.Cylinder(diameter=0.06)),
    ("power sphere", "sphere d = 6 cm", vmgrasp.Sphere(diameter=0.06)),
    ("power sphere", "sphere d = 8 cm", vmgrasp.Sphere(diameter=0.08)),
    ("lateral pinch", "box 1.5 x 6 x 10 cm", vmgrasp.FlatBox(thickness=0.015)),
    ("lateral pinch", "box 2.5 x 6 x 10 cm", vmgrasp.FlatBox(thickness=0.025)),
)
"""Held-out templates: shaping sizes none of the reported sweeps uses (3 / 5 / 7 cm
cylinders, 5 / 7 / 9 cm spheres, 1 / 2 / 3 cm boxes)."""
MASSES = (0.1, 0.2, 0.3, 0.45, 0.6, 0.8, 1.0, 1.25, 1.5, 2.0)
"""[kg] the mass ladder."""
FRICTIONS = (0.5, 0.7, 1.0)
FINGERS = ("ff", "mf", "rf", "lf", "th")
PROTOCOL = "lift"
DEFAULT_OUT = Path(__file__).parent / "results" / "payload.md"

_STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS
_CONTROL = mujoco.mjtState.mjSTATE_CTRL | mujoco.mjtState.mjSTATE_MOCAP_POS | mujoco.mjtState.mjSTATE_MOCAP_QUAT


def volume(template: vmgrasp.Template) -> float:
    """Analytic volume [m^3] of a template."""
    if isinstance(template, vmgrasp.Cylinder):
        return math.pi * template.radius**2 * template.height
    if isinstance(template, vmgrasp.Sphere):
        return 4.0 / 3.0 * math.pi * template.radius**3
    if isinstance(template, vmgrasp.FlatBox):
        return template.thickness * template.width * template.length
    raise TypeError(f"no volume for {type(template).__name__}")


@dataclass
class Row:
    """One (template, friction) ladder."""

    grasp: str
    label: str
    friction: float
    outcomes: dict[float, Outcome]
    peak_force: dict[str, float] = field(default_factory=dict)
    peak_load: dict[str, float] = field(default_factory=dict)
    traced_status: str = ""

    @property
    def held(self) -> list[float]:
        return [m for m, o in self.outcomes.items() if o.success]

    @property
    def largest(self) -> float | None:
        return max(self.held, default=None)

    @property
    def first_drop(self) -> float | None:
        return next((m for m, o in sorted(self.outcomes.items()) if not o.success), None)

    @property
    def non_monotonic(self) -> list[float]:
        """Masses held above the first dropped one."""
        drop = self.first_drop
        return [] if drop is None else [m for m in self.held if m > drop]


def _finger_of_servo(joint: str) -> str | None:
    """'ff' ... 'th' for a finger servo's joint name, None for the wrist."""
    prefix = joint.removeprefix("rh_")[:2].lower()
    return prefix if prefix in FINGERS else None


def peaks(plan: vmgrasp.Plan, obj) -> tuple[dict[str, float], dict[str, float], str]:
    """Per finger, the peak total normal force [N] on the object and the peak servo load
    (|actuator force| / force limit, largest over the finger's servos) during the lift and
    the hold, from a traced rerun (50 Hz states); and the traced run's status."""
    trace = evaluate_traced(plan, obj, protocol=PROTOCOL)
    world = trace.world
    model = world.model
    data = mujoco.MjData(model)
    schedule = Schedule(plan, [world], get_protocol(PROTOCOL))
    hand, objs = set(world.hand_geoms), set(world.object_geoms)
    limit = np.abs(model.actuator_forcerange[:, 1])
    servo_finger = [_finger_of_servo(j) for j in world.actuator_joints]
    force: dict[str, float] = {}
    load: dict[str, float] = {}
    wrench = np.zeros(6)
    for state in trace.states:
        step = round(state[0] / model.opt.timestep)  # the state after `step` steps
        if step <= schedule.grasp_steps:
            continue
        mujoco.mj_setState(model, data, state, _STATE)
        mujoco.mj_setState(model, data, schedule.controls(step - 1, 1, lift=True)[0, 0], _CONTROL)
        mujoco.mj_forward(model, data)
        now: dict[str, float] = {}
        for i in range(data.ncon):
            c = data.contact[i]
            if c.geom1 in hand and c.geom2 in objs:
                g = c.geom1
            elif c.geom2 in hand and c.geom1 in objs:
                g = c.geom2
            else:
                continue
            finger = world.finger_of_body[int(model.geom_bodyid[g])]
            mujoco.mj_contactForce(model, data, i, wrench)
            now[finger] = now.get(finger, 0.0) + float(wrench[0])
        for finger, value in now.items():
            force[finger] = max(force.get(finger, 0.0), value)
        ratio = np.abs(data.actuator_force) / limit
        for a, finger in enumerate(servo_finger):
            if finger is not None:
                load[finger] = max(load.get(finger, 0.0), float(ratio[a]))
    return force, load, trace.outcome.status


def _fmt_mass(m: float | None) -> str:
    return "-" if m is None else f"{m:g}"


def _fmt_fingers(values: dict[str, float], fmt: str) -> str:
    order = [*FINGERS, "palm"]
    return " ".join(f"{f} {values[f]:{fmt}}" for f in order if f in values) or "-"


def failure_kind(outcome: Outcome) -> str:
    """What a failed lift looks like, from the object's rise over the palm's: it fell (to the
    floor), stayed on its support (the hand slid off), or was carried but slid down in the
    hand below the rise threshold, or slipped during the hold."""
    if outcome.status != "failure":
        return outcome.status
    protocol = get_protocol(PROTOCOL)
    lift = protocol.test.height
    rise = outcome.height_gained
    if rise < -0.02:
        return "fell"
    if rise < 0.01:
        return "left on the support"
    if rise < protocol.limits.rise_min:
        return f"carried, slid {(lift - rise) * 100:.1f} cm down in the hand"
    return "slipped during the hold"


def table(rows: list[Row]) -> str:
    head = (
        "| grasp | template | friction | largest held [kg] | heavier also held | "
        "first dropped [kg]: what happened (reason) | peak normal force at largest held [N] | "
        "peak servo load [x limit] |\n"
        "|---|---|---|---|---|---|---|---|\n"
    )
    lines = []
    for r in rows:
        drop = r.first_drop
        dropped = "-" if drop is None else f"{drop:g}: {failure_kind(r.outcomes[drop])} ({r.outcomes[drop].reason})"
        heavier = ", ".join(f"{m:g}" for m in r.non_monotonic) or "no"
        lines.append(
            f"| {r.grasp} | {r.label} | {r.friction:g} | {_fmt_mass(r.largest)} | {heavier} | {dropped} | "
            f"{_fmt_fingers(r.peak_force, '.1f')} | {_fmt_fingers(r.peak_load, '.2f')} |"
        )
    return head + "\n".join(lines) + "\n"


def ladder_table(rows: list[Row]) -> str:
    """Outcome of every rung: S success, F failure, U unstable, I invalid."""
    code = {"success": "S", "failure": "F", "unstable": "U", "invalid": "I"}
    head = "| template | friction | " + " | ".join(f"{m:g}" for m in MASSES) + " |\n"
    head += "|---|---|" + "---|" * len(MASSES) + "\n"
    lines = [
        f"| {r.label} | {r.friction:g} | "
        + " | ".join(code[r.outcomes[m].status] if m in r.outcomes else "" for m in MASSES)
        + " |"
        for r in rows
    ]
    return head + "\n".join(lines) + "\n"


def servo_limits() -> str:
    by_limit: dict[tuple[float, float], list[str]] = {}
    for name, servo in SERVOS.items():
        by_limit.setdefault((servo.kp, servo.force), []).append(name.removeprefix("rh_"))
    lines = ["| servos | kp [N m/rad] | force limit [N m] |", "|---|---|---|"]
    for (kp, force), names in sorted(by_limit.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        lines.append(f"| {', '.join(names)} | {kp:g} | +-{force:g} |")
    return "\n".join(lines) + "\n"


def run(nthread: int, templates=TEMPLATES, overrides=None) -> tuple[list[Row], dict[str, float]]:
    rows: list[Row] = []
    timings: dict[str, float] = {}
    for grasp, label, template in templates:
        start = time.perf_counter()
        plan = vmgrasp.plan(template, overrides=overrides)
        vol = volume(plan.template)
        objects = {
            (mu, m): object_from_template(plan.template, density=m / vol, friction=mu)
            for mu in FRICTIONS
            for m in MASSES
        }
        keys = list(objects)
        outcomes = evaluate_many([Case(plan, objects[k]) for k in keys], protocol=PROTOCOL, nthread=nthread)
        by_key = dict(zip(keys, outcomes, strict=True))
        for mu in FRICTIONS:
            row = Row(grasp, label, mu, {m: by_key[(mu, m)] for m in MASSES})
            if row.largest is not None:
                row.peak_force, row.peak_load, row.traced_status = peaks(plan, objects[(mu, row.largest)])
            rows.append(row)
        timings[label] = time.perf_counter() - start
        print(f"{label}: {timings[label]:.0f} s", file=sys.stderr, flush=True)
    return rows, timings


def report(rows: list[Row], timings: dict[str, float], wall: float, command: str) -> str:
    date = datetime.date.today().isoformat()
    mismatched = [r for r in rows if r.traced_status and r.traced_status != "success"]
    parts = [
        "# Payload under the lift protocol\n",
        f"- date: {date}\n- command: `{command}`\n- wall time: {wall:.0f} s "
        f"({', '.join(f'{k} {v:.0f} s' for k, v in timings.items())}); MuJoCo {mujoco.__version__}, "
        f"vmgrasp {vmgrasp.__version__}\n",
        "Each template is planned once with the defaults; the same plan is executed under `lift` (10 cm in 1 s, "
        "hold 5 s; success: rose >= 8 cm, moved < 2 cm and turned < 15 deg relative to the palm during the hold) "
        "on the exactly matching object at each mass of the ladder "
        f"({', '.join(f'{m:g}' for m in MASSES)} kg; density = mass / analytic template volume). "
        "'heavier also held' lists masses above the first dropped one that were held again. Peak normal force: "
        "total per finger on the object, and peak servo load: largest |actuator force| / force limit over each "
        "finger's servos, both over the lift and the hold at the largest held mass (50 Hz states of a traced "
        "rerun).\n",
        "Friction: the objects are `object_from_template(..., friction=mu)`; the physical world gives the object's "
        "geoms contact priority (`vmgrasp.execution.world.OBJECT_PRIORITY`), so mu governs all the object's "
        "contacts, with the hand (whose skin is 1.0 and pads 1.2) and with the support alike.\n",
        "First dropped: 'fell' (the object ended below its start), 'left on the support' (the hand rose without "
        "it), 'carried, slid X cm down in the hand' (still held at the end, but it rose less than the 8 cm the "
        "rule asks: a slip during the lift, not a drop), 'slipped during the hold'; 'unstable' and 'invalid' are "
        "the judge's statuses.\n",
        table(rows),
        "\nEvery rung (S success, F failure, U unstable, I invalid):\n\n" + ladder_table(rows),
    ]
    if mismatched:
        parts.append(
            "\nTraced reruns that did not reproduce the batched success: "
            + ", ".join(f"{r.label} mu {r.friction:g} ({r.traced_status})" for r in mismatched)
            + "\n"
        )
    parts.append(
        "\n## Servo limits of the physical hand\n\n"
        "The judge's hand (`vmgrasp/execution/physical_hand.py: SERVOS`) drives each commanded joint with a "
        "position servo whose torque MuJoCo clamps to its force range (`forcelimited`, `forcerange = +-limit`), "
        "so no grip here exceeds these limits; the figures are those of "
        "`shared/reference/shadow_hand_kinematics.md` (the published MuJoCo model of the E3M5 hand), not measured "
        "on a hardware hand. The J0 servos act on the J1 + J2 tendon of FF, MF, RF, LF.\n\n" + servo_limits()
    )
    loads = [(v, f, r) for r in rows for f, v in r.peak_load.items()]
    if loads:
        value, finger, where = max(loads, key=lambda x: x[0])
        parts.append(
            f"\nThe largest finger-servo load over the lift and hold at any largest held mass is {value:.2f} of its "
            f"limit ({finger}, {where.label}, mu {where.friction:g}); "
            f"{'some servo reached its limit' if value >= 0.99 else 'no finger servo reached its limit'}: "
            "the payload is set by the grip the plan's final posture commands and by friction, not by the "
            "servos' torque limits.\n"
        )
    return "\n".join(parts)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--nthread", type=int, default=2, help="rollout threads")
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="markdown report")
    parser.add_argument("--no-write", action="store_true", help="print only")
    parser.add_argument("--held-out", action="store_true", help="the held-out template sizes (HELD_OUT)")
    parser.add_argument("--param", action="append", default=[], metavar="NAME=VALUE", help="override a parameter")
    args = parser.parse_args()
    overrides = param_overrides(args.param)
    command = shlex.join(["python", "benchmarks/payload.py", *sys.argv[1:]])
    start = time.perf_counter()
    rows, timings = run(args.nthread, HELD_OUT if args.held_out else TEMPLATES, overrides)
    wall = time.perf_counter() - start
    text = report(rows, timings, wall, command)
    print(text)
    if not args.no_write:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text)
        print(f"wrote {args.out}", file=sys.stderr)


if __name__ == "__main__":
    main()
