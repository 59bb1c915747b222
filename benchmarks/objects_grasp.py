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

t0 = time.perf_counter()
counts = collections.Counter(); reasons = collections.Counter(); held = []
for name in objects.names():
    r = vmgrasp.grasp_object(name)
    counts[r.outcome.status] += 1
    key = r.outcome.reason.split(":")[0] if r.outcome.reason else ""
    if "starts inside" in r.outcome.reason:
        key = "open hand starts inside " + ("the table" if "support_table" in r.outcome.reason else "the object")
    reasons[(r.outcome.status, key)] += 1
    if r.success: held.append(name)
    print(name, r.template.kind, r.outcome.status, r.outcome.reason[:90], flush=True)
print("held", len(held), "of", len(objects.names()), dict(counts), f"{time.perf_counter()-t0:.0f} s")
for k, v in reasons.most_common(): print(v, k)
print("held:", " ".join(held))
