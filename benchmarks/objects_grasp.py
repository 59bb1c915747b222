"""Every shipped object through `vmgrasp.grasp_object` (fit, plan with the default
pre-grasps, execute on the mesh resting on a table, lift), one line each, then the
counts by status and reason. The first measurement of the everyday-object work, before
tabletop pre-grasps exist (a batch command with jittered placements and a report is the
next step of that work).

Run: python benchmarks/objects_grasp.py
"""

from __future__ import annotations

import collections
import time

import vmgrasp
from vmgrasp import objects


def _cause(outcome) -> str:
    """The reason without its numbers, for counting."""
    if "starts inside" in outcome.reason:
        return "the open hand starts inside " + ("the table" if "support_table" in outcome.reason else "the object")
    return outcome.reason.split(":")[0].split(" (")[0]


def main() -> None:
    start = time.perf_counter()
    causes: collections.Counter = collections.Counter()
    held = []
    for name in objects.names():
        result = vmgrasp.grasp_object(name)
        causes[(result.outcome.status, _cause(result.outcome))] += 1
        if result.success:
            held.append(name)
        print(f"{name:<26} {result.template.kind:<8} {result.outcome.status:<8} {result.outcome.reason[:90]}")
    print(f"held {len(held)} of {len(objects.names())} in {time.perf_counter() - start:.0f} s: {' '.join(held)}")
    for (status, cause), n in causes.most_common():
        print(f"{n:>3} {status}: {cause}")


if __name__ == "__main__":
    main()
