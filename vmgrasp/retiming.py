"""Retiming a plan for execution: the same path q(s), run over another duration.

Three retimings, all of which keep every posture of the path and its final posture:

- :func:`paced` (the planner's ``Params.pace_floor``): a stretch of the plan where every
  joint moves slower than a floor speed is run at that speed, the rest as planned. The
  planning simulation ends with a slow creep (on the 7 cm power sphere, the little finger
  curls into the squeeze at about 0.1 rad/s for 5 s, then the settle window); pacing runs
  that creep faster without cutting it short, which a faster settle rule would. The
  planner then appends a hold of the final posture (``Params.final_hold``), the time the
  position servos need to reach a posture commanded sooner.
- :func:`thumb_synced` (the planner's ``Params.thumb_sync``): the thumb's joints alone are
  retimed so that it reaches the template when the first of the other fingers does. In
  the power sphere's planning simulation the thumb, which starts nearest the ball, arrives
  about 1.2-1.9 s before them (0.3-0.8 s against 1.5-2.7 s); executed, it then pushes a
  ball that nothing else holds yet (on a table, a small ball is flicked away). The paper's
  principle is that the fingers reach the surface nearly together.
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


THUMB = "rh_TH"
"""Prefix of the thumb's joint names."""
THUMB_SITE = "rh_att_th"
"""Prefix of the thumb's attracted points (Diagnostics.arrival_time keys)."""


def thumb_synced(plan: Plan, share: float) -> Plan:
    """The plan with the thumb's commands retimed to arrive with the other fingers.

    ``t_th`` is the thumb's first arrival (its earliest attracted point's, from the
    diagnostics), ``t_f`` the other fingers' first. The thumb then runs the path it ran
    over [0, t_th] over [0, t_a], with ``t_a = t_th + share * (t_f - t_th)``, and the rest
    of its path, to its final posture, over [t_a, T] (``T`` the plan's end): a piecewise
    linear warp of its time, so every thumb posture is still commanded, in order, and the
    other joints and the duration are unchanged. The thumb's arrival times move with it.
    Unchanged when ``share`` is 0, when the thumb does not lead, or when it or no other
    finger arrived.

    Args:
        plan: the plan.
        share: [0, 1] how much of the thumb's lead to take back (1: it arrives at ``t_f``).

    Raises:
        ParameterError: ``share`` outside [0, 1].
    """
    if not math.isfinite(share) or not 0.0 <= share <= 1.0:
        raise ParameterError(f"thumb_sync must be a share from 0 to 1, got {share!r}")
    arrival = plan.diagnostics.arrival_time
    thumb = [t for site, t in arrival.items() if site.startswith(THUMB_SITE) and t is not None]
    others = [t for site, t in arrival.items() if not site.startswith(THUMB_SITE) and t is not None]
    end = float(plan.times[-1])
    if share == 0 or not thumb or not others or min(thumb) >= min(others) or min(others) >= end:
        return plan
    t_th, t_f = min(thumb), min(others)
    t_a = t_th + share * (t_f - t_th)
    # the thumb's source time at each plan time: (0, 0), (t_a, t_th), (end, end)
    source = np.interp(plan.times, [0.0, t_a, end], [0.0, t_th, end])
    q = plan.q.copy()
    for column, name in enumerate(plan.joint_names):
        if name.startswith(THUMB):
            q[:, column] = np.interp(source, plan.times, plan.q[:, column])
    moved = {
        site: float(np.interp(t, [0.0, t_th, end], [0.0, t_a, end])) if site.startswith(THUMB_SITE) and t is not None
        else t
        for site, t in arrival.items()
    }
    diagnostics = dataclasses.replace(plan.diagnostics, arrival_time=moved)
    return dataclasses.replace(plan, q=q, diagnostics=diagnostics)


def _with_times(plan: Plan, times: np.ndarray) -> Plan:
    """The plan with new sample times (one per sample, increasing), its diagnostics' times
    (closure time, arrival times) moved with their samples."""
    d = plan.diagnostics
    arrival = {
        site: None if t is None else float(np.interp(t, plan.times, times)) for site, t in d.arrival_time.items()
    }
    diagnostics = dataclasses.replace(d, closure_time=float(times[-1]), arrival_time=arrival)
    return dataclasses.replace(plan, times=times, diagnostics=diagnostics)
