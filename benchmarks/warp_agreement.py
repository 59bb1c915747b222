"""Does the MuJoCo Warp backend judge like the CPU judge? Outcomes of both on the same cases.

The VMC plans of the nine matched templates, executed under lift on the matched object and
at the pose offsets of benchmarks/retiming.py along every sweep axis (+-1 and +-2 cm,
+-10 and +-20 deg), by the CPU judge (C MuJoCo rollouts, float64) and by the warp backend
(MuJoCo Warp worlds, float32; all cases of a template in one batch of worlds).

    python benchmarks/warp_agreement.py [--device cpu|cuda] [--inner] [--kinds medium_wrap ...]

needs ``pip install ".[gpu]"``; writes benchmarks/results/warp_agreement.md. ``--inner`` keeps
only the +-1 cm / +-10 deg offsets.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

from retiming import OFFSETS_CM, OFFSETS_DEG, deltas

import vmgrasp
from vmgrasp import grasps
from vmgrasp.execution import Case, evaluate_many, object_from_template
from vmgrasp.execution.warp_runner import DEVICE_VARIABLE, default_device
from vmgrasp.sweeps.runner import moved_plan

OUT = Path(__file__).parent / "results" / "warp_agreement.md"


def _cm(x: float | None) -> str:
    return "-" if x is None else f"{x * 100:.2f}"


def _inner(label: str) -> bool:
    """Whether a case of retiming.deltas is the matched one or a +-1 cm / +-10 deg offset."""
    return label == "matched" or abs(float(label.split()[-2])) in (1.0, 10.0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--device", help="Warp device (default: cuda when Warp sees one, else cpu)")
    ap.add_argument("--inner", action="store_true", help="only the +-1 cm / +-10 deg offsets")
    ap.add_argument("--kinds", nargs="*", help="grasp types (default: all three)")
    args = ap.parse_args()
    if args.device:
        os.environ[DEVICE_VARIABLE] = args.device
    device = default_device()
    import mujoco_warp
    import warp

    rows = []
    times = {"cpu": 0.0, "warp": 0.0}
    per_template = []
    for entry in grasps.entries():
        if args.kinds and entry.name not in args.kinds:
            continue
        for size in entry.sweep.template_sizes:
            template = entry.template_for(size)
            plan = vmgrasp.plan(template)
            obj = object_from_template(template)
            labelled = [(label, d) for label, d in deltas(entry) if not args.inner or _inner(label)]
            cases = [Case(plan if d is None else moved_plan(plan, d), obj) for _, d in labelled]
            start = time.perf_counter()
            cpu = evaluate_many(cases)
            t_cpu = time.perf_counter() - start
            start = time.perf_counter()
            gpu = evaluate_many(cases, backend="warp")
            t_warp = time.perf_counter() - start
            times["cpu"] += t_cpu
            times["warp"] += t_warp
            name = f"{entry.name} {size * 100:g} cm"
            per_template.append((name, len(cases), t_cpu, t_warp))
            for (label, _), c, w in zip(labelled, cpu, gpu, strict=True):
                rows.append((name, label, c, w))
            agree = sum(c.status == w.status for c, w in zip(cpu, gpu, strict=True))
            print(f"{name:<22} {agree}/{len(cases)} agree; cpu {t_cpu:.1f} s, warp {t_warp:.1f} s", flush=True)
    agree = sum(c.status == w.status for _, _, c, w in rows)
    simulated = [(c, w) for _, _, c, w in rows if c.status != "invalid"]
    both = [(c, w) for c, w in simulated if c.height_gained is not None and w.height_gained is not None]
    dh = [abs(c.height_gained - w.height_gained) for c, w in both]
    command = "python benchmarks/warp_agreement.py " + " ".join(sys.argv[1:])
    lines = [
        "# Agreement of the MuJoCo Warp backend with the CPU judge",
        "",
        f"The VMC plans of the {len(per_template)} matched templates, executed under lift on the matched object and "
        f"at {', '.join(f'{v:+g}' for v in OFFSETS_CM)} cm / {', '.join(f'{v:+g}' for v in OFFSETS_DEG)} deg along "
        f"each sweep axis{' (only the +-1 cm / +-10 deg ones)' if args.inner else ''}, by the CPU judge (C MuJoCo "
        'rollouts, float64, one thread) and by the warp backend (`evaluate_many(..., backend="warp")`: MuJoCo Warp '
        "worlds in float32, the simulated cases of a template in one batch of worlds).",
        "",
        f"* device: Warp `{device}` ({platform.processor() or platform.machine()}); mujoco-warp "
        f"{mujoco_warp.__version__}, warp-lang {warp.__version__}",
        f"* cases: {len(rows)} ({len(simulated)} simulated, {len(rows) - len(simulated)} refused before simulation "
        "as the open hand starts inside the object or its support: the same check on both backends)",
        f"* status agreement: **{agree}/{len(rows)}** ({sum(c.status == w.status for c, w in simulated)}/"
        f"{len(simulated)} of the simulated cases)",
        f"* height gained, |cpu - warp| over the simulated cases: median {sorted(dh)[len(dh) // 2] * 100:.2f} cm, "
        f"max {max(dh) * 100:.2f} cm"
        if dh
        else "* no simulated cases",
        f"* wall time: cpu {times['cpu']:.0f} s, warp {times['warp']:.0f} s (kernels already compiled: a cold Warp "
        "kernel cache adds 30-60 s of compilation)",
        f"* command: `{command.strip()}`",
        "",
        "| template | case | cpu | warp | height gained cpu [cm] | warp [cm] | drift cpu [cm] | warp [cm] |",
        "|---|---|---|---|---:|---:|---:|---:|",
    ]
    for name, label, c, w in rows:
        mark = "" if c.status == w.status else " **differs**"
        lines.append(f"| {name} | {label} | {c.status} | {w.status}{mark} | {_cm(c.height_gained)} | "
                     f"{_cm(w.height_gained)} | {_cm(c.drift)} | {_cm(w.drift)} |")  # fmt: skip
    differing = [(n, lab, c, w) for n, lab, c, w in rows if c.status != w.status]
    if differing:
        lines += ["", "Cases judged differently (reasons):", ""]
        lines += [f"* {n}, {lab}: cpu {c.status} ({c.reason or '-'}); warp {w.status} ({w.reason or '-'})"
                  for n, lab, c, w in differing]  # fmt: skip
    lines += ["", "| template | cases | cpu [s] | warp [s] |", "|---|---:|---:|---:|"]
    lines += [f"| {n} | {k} | {a:.1f} | {b:.1f} |" for n, k, a, b in per_template]
    OUT.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
