"""Retiming a plan for execution: the same path q(s), run over another duration.

Two retimings, both of which keep every posture of the path and its final posture:

- :func:`paced` (the planner's ``Params.pace_floor``): a stretch of the plan where every
  joint moves slower than a floor speed is run at that speed, the rest as planned. The
  planning simulation ends with a slow creep (on the 7 cm power sphere, the little finger
  curls into the squeeze at about 0.1 rad/s for 5 s, then the settle window); pacing runs
  that creep faster without cutting it short, which a faster settle rule would. The
  planner then appends a hold of the final posture (``Params.final_hold``), the time the
  position servos need to reach a posture commanded sooner.
- :func:`retimed` (``--duration``): uniform time scaling; each posture is reached at
  ``t * duration / T`` instead of ``t`` (``T`` the plan's own duration), so a real hand can
  run a closure faster or slower than it was planned.

The diagnostics that are times (the closure time, the attracted points' arrival times) move
with their samples; the geometric ones (final gaps, penetration, J1 - J2) are the path's and
do not change. The physics of the execution does change: a faster closure meets the object
at higher speed, which is what ``benchmarks/retiming.py`` measures.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from vmgrasp.errors import ParameterError
from vmgrasp.plan_file import Plan
from vmgrasp.plan_schema import MAX_DURATION

MIN_PACE_RATIO = 0.02
"""A paced stretch runs at most 1 / MIN_PACE_RATIO times faster than planned, so that the
samples' times still increase strictly where the plan stands still."""

MIN_DURATION = 0.05
"""[s] shortest duration a plan may be retimed to (a few servo time constants)."""


def check_duration(duration: float) -> float:
    """``duration`` [s] if a plan may be retimed to it.

    Raises:
        ParameterError: not a finite number of seconds from MIN_DURATION to the plan
            file's limit (MAX_DURATION).
    """
    if isinstance(duration, bool) or not isinstance(duration, int | float) or not math.isfinite(duration):
        raise ParameterError(f"duration must be a finite number of seconds, got {duration!r}")
    if not MIN_DURATION <= duration <= MAX_DURATION:
        raise ParameterError(f"duration must be {MIN_DURATION:g} to {MAX_DURATION:g} s, got {duration:g}")
    return float(duration)


def retimed(plan: Plan, duration: float) -> Plan:
    """The plan run over ``duration`` [s] instead of its own (module docstring).

    Raises:
        ParameterError: as :func:`check_duration`.
    """
    duration = check_duration(duration)
    return _with_times(plan, plan.times * (duration / float(plan.times[-1])))


def paced_times(times: np.ndarray, q: np.ndarray, floor: float) -> np.ndarray:
    """The sample times [s] of the path ``q`` (T, n) [rad] paced at ``floor`` [rad/s].

    Between two samples the fastest joint moves at ``v = max |dq| / dt``; a stretch with
    ``v < floor`` takes ``dt * max(v / floor, MIN_PACE_RATIO)`` instead of ``dt``, so it
    runs at the floor speed; faster stretches keep their time. ``floor = 0``: unchanged.
    Pacing a paced path again shortens its still stretches again (by MIN_PACE_RATIO each
    time); the planner paces once.

    Raises:
        ParameterError: a negative or non-finite floor.
    """
    if not math.isfinite(floor) or floor < 0:
        raise ParameterError(f"the pace floor must be a finite speed >= 0 rad/s, got {floor!r}")
    times = np.asarray(times, dtype=float)
    if floor == 0 or len(times) < 2:
        return times.copy()
    dt = np.diff(times)
    step = np.max(np.abs(np.diff(np.asarray(q, dtype=float), axis=0)), axis=1)
    speed = np.divide(step, dt, out=np.full_like(step, np.inf), where=dt > 0)  # a repeated time stays repeated
    ratio = np.clip(speed / floor, MIN_PACE_RATIO, 1.0)
    return np.concatenate([[times[0]], times[0] + np.cumsum(dt * ratio)])


def paced(plan: Plan, floor: float) -> Plan:
    """The plan with its slow stretches run at ``floor`` [rad/s] (:func:`paced_times`).

    The times in the diagnostics (closure time, arrival times) move with their samples.

    Raises:
        ParameterError: a negative or non-finite floor.
    """
    return _with_times(plan, paced_times(plan.times, plan.q, floor))


def _with_times(plan: Plan, times: np.ndarray) -> Plan:
    """The plan with new sample times (one per sample, increasing), its diagnostics' times
    (closure time, arrival times) moved with their samples."""
    d = plan.diagnostics
    arrival = {
        site: None if t is None else float(np.interp(t, plan.times, times)) for site, t in d.arrival_time.items()
    }
    diagnostics = dataclasses.replace(d, closure_time=float(times[-1]), arrival_time=arrival)
    return dataclasses.replace(plan, times=times, diagnostics=diagnostics)
