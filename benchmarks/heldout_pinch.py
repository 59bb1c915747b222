"""Held-out lateral-pinch cases: the set the pinch pre-grasp is chosen on.

Run: python benchmarks/heldout_pinch.py [-v]
Eight box templates that the reported sweeps never use (1.25-3.5 cm thick, not 1/2/3 cm),
each tried on boxes 0.5 and 1 cm thinner and thicker (two placement jitters each) and at
normal offsets of +-0.5 and +-1 cm, in-plane offsets of +-2 cm and rotations of +-30 deg
about the normal: 144 lift trials with the current defaults. Prints the score, and with
-v every failed case.
"""

from __future__ import annotations

import sys
import time

from vmgrasp.sweeps.runner import TrialRunner
from vmgrasp.sweeps.trials import Trial

TEMPLATES = (0.0125, 0.015, 0.0175, 0.0225, 0.025, 0.0275, 0.0325, 0.035)
"""Held-out template thicknesses [m]."""


def trials() -> list[Trial]:
    """The held-out trials, in a fixed order."""
    out = []
    for size in TEMPLATES:
        for error in (-0.01, -0.005, 0.0, 0.005, 0.01):
            thickness = round(min(max(size + error, 0.004), 0.04), 4)
            out += [Trial("size", "lateral_pinch", size, thickness, repeat=r) for r in range(2)]
        for axis, values in (("z", (-0.01, -0.005, 0.005, 0.01)), ("x", (-0.02, 0.02)), ("yaw_z", (-30, 30))):
            out += [Trial("pose", "lateral_pinch", size, size, axis=axis, value=v) for v in values]
    return out


def main(verbose: bool) -> None:
    start = time.perf_counter()
    results = TrialRunner("lift", 0, 2).run(trials())
    held = sum(outcome.success for _, outcome in results)
    if verbose:
        for trial, outcome in results:
            if not outcome.success:
                case = (
                    f"object {trial.object_size * 100:g} cm"
                    if trial.sweep == "size"
                    else f"{trial.axis} {trial.value:g}"
                )
                print(f"template {trial.template_size * 100:g} cm, {case}: {outcome.status}: {outcome.reason}")
    print(f"{held}/{len(results)} held-out pinch cases held in {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main("-v" in sys.argv[1:])
