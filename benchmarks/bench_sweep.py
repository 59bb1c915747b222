"""Sweep throughput: rollout threads against worker processes.

Run: python benchmarks/bench_sweep.py
Runs the same 16 size-sweep trials (5 cm cylinder template, 4-6 cm objects, jittered
repeats) with 1 rollout thread, 2 rollout threads (one process), and 2 worker
processes of 1 thread each (the slower worker's time), and prints trials per second.
The plan is made once beforehand in each process and not timed.
"""

from __future__ import annotations

import multiprocessing as mp
import time

from vmgrasp.sweeps.runner import TrialRunner
from vmgrasp.sweeps.trials import Trial

TRIALS = [Trial("size", "medium_wrap", 0.05, o, repeat=r) for o in (0.04, 0.045, 0.05, 0.055, 0.06, 0.05, 0.045, 0.055)
          for r in range(2)]  # fmt: skip


def _run(args: tuple[list[Trial], int]) -> float:
    trials, workers = args
    runner = TrialRunner("lift", 0, workers)
    runner.plan_for(trials[0])
    start = time.perf_counter()
    runner.run(trials)
    return time.perf_counter() - start


def main() -> None:
    for workers in (1, 2):
        wall = _run((TRIALS, workers))
        print(f"1 process, {workers} rollout thread(s): {len(TRIALS) / wall:.2f} trials/s")
    halves = [(TRIALS[0::2], 1), (TRIALS[1::2], 1)]
    ctx = mp.get_context("spawn")
    with ctx.Pool(2) as pool:
        pool.map(_run, [(TRIALS[:1], 1)] * 2)  # warm both workers (imports, numba cache, plan)
        wall = max(pool.map(_run, halves))  # each worker times its own evaluations, in parallel
    print(f"2 processes, 1 thread each: {len(TRIALS) / wall:.2f} trials/s")


if __name__ == "__main__":
    main()
