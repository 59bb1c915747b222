"""Retiming a plan for execution: the same path q(s), run over another duration.

Uniform time scaling: the retimed plan passes through exactly the same postures, each at
``t * duration / T`` instead of ``t`` (``T`` the plan's own duration), so a real hand can
run a closure faster or slower than it was planned. The diagnostics that are times (the
closure time, the attracted points' arrival times) are scaled with it; the geometric ones
(final gaps, penetration, J1 - J2) are the path's and do not change. The physics of the
execution does change: a faster closure meets the object at higher speed, which is what
``benchmarks/retiming.py`` measures.
"""

from __future__ import annotations

import dataclasses
import math

from vmgrasp.errors import ParameterError
from vmgrasp.plan_file import Plan
from vmgrasp.plan_schema import MAX_DURATION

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
    own = float(plan.times[-1])
    factor = float(duration) / own
    d = plan.diagnostics
    arrival = {site: None if t is None else t * factor for site, t in d.arrival_time.items()}
    diagnostics = dataclasses.replace(d, closure_time=d.closure_time * factor, arrival_time=arrival)
    return dataclasses.replace(plan, times=plan.times * factor, diagnostics=diagnostics)
