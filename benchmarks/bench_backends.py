"""Throughput of the evaluation backends: rollout threads here against Ray tasks on a local instance.

The same 96 trials (the size sweep's first 96 medium-wrap trials, lift), their plans made
beforehand (so planning is not timed), evaluated by each backend in the sweep runner's
batches; trials per second and per worker, and whether the outcomes agree with the
one-thread run.

    python benchmarks/bench_backends.py

writes benchmarks/results/backends.md.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

from vmgrasp.sweeps.backends import make_backend
from vmgrasp.sweeps.runner import BATCH, TrialRunner
from vmgrasp.sweeps.trials import size_trials

TRIALS = 96
OUT = Path(__file__).parent / "results" / "backends.md"


def measure(name: str, workers: int, trials) -> tuple[float, list]:
    backend = make_backend(name, workers)
    try:
        runner = TrialRunner("lift", 0, workers, backend=backend)
        for t in trials:
            runner.plan_for(t)
        if name == "ray":  # the first task on a fresh instance pays for the workers' start
            runner.run(trials[:1])
        start = time.perf_counter()
        results = []
        size = BATCH * workers
        for i in range(0, len(trials), size):
            results += runner.run(trials[i : i + size])
        return time.perf_counter() - start, [o.to_dict() for _, o in results]
    finally:
        backend.close()


def main() -> None:
    trials = size_trials(("medium_wrap",))[:TRIALS]
    rows, reference = [], None
    for name, workers in (("threads", 1), ("threads", 2), ("ray", 1), ("ray", 2)):
        wall, outcomes = measure(name, workers, trials)
        reference = reference or outcomes
        rows.append((name, workers, wall, outcomes == reference))
        print(name, workers, f"{wall:.1f} s", flush=True)
    lines = ["# Evaluation backends: throughput", "",
             f"{len(trials)} medium-wrap size-sweep trials (lift), plans made beforehand, evaluated in the runner's "
             f"batches ({BATCH} trials per worker); {os.cpu_count()} cores (`python benchmarks/bench_backends.py`).",
             "", "| backend | workers | wall [s] | trials/s | trials/s per worker | outcomes as threads x 1 |",
             "|---|---:|---:|---:|---:|---|"]  # fmt: skip
    for name, workers, wall, same in rows:
        rate = len(trials) / wall
        agree = "yes" if same else "no"
        lines.append(f"| {name} | {workers} | {wall:.1f} | {rate:.2f} | {rate / workers:.2f} | {agree} |")
    OUT.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
