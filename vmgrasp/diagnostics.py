"""Diagnostics: what a plan reports about itself (plain data; computed by vmgrasp.planning.measure)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class Diagnostics:
    """What a plan reports about itself (lengths in [m], times in [s], energies in [J]).

    Attributes:
        settled: the settling criterion was met before the time limit.
        closure_time: duration of the plan: the simulated time until settled (or the
            limit), less where ``Params.pace_floor`` paced its slow stretches, plus
            ``Params.final_hold``; the simulated time is ``steps * Params.timestep``.
        compute_time: wall-clock time of the whole planning call.
        step_time: wall-clock time of the stepping alone.
        steps: simulation steps.
        final_gap: skin gap of each attracted point to the template surface at the end
            (negative: the planned skin lies inside the template, the deliberate squeeze).
        penetration: per finger, the deepest planned skin depth inside the surface at the
            end, over its repelled points (0 when outside).
        rest_violation: over the whole plan, how far [m] any repelled point came closer
            to the core than its rest length.
        arrival_time: per attracted point, first time its skin came within ARRIVAL_GAP
            of the surface (None: never).
        energy_initial: total energy at the start (kinetic + all spring potentials).
        energy_final: total energy at the end.
        energy_growth: largest rise of the total energy between two samples.
        j1_over_j2: largest J1 - J2 over the plan and the coupled fingers (the real hand
            keeps J1 <= J2; positive values cannot be tracked exactly).
        backend: the control callback that produced the plan.
    """

    settled: bool
    closure_time: float
    compute_time: float
    step_time: float
    steps: int
    final_gap: dict[str, float]
    penetration: dict[str, float]
    rest_violation: float
    arrival_time: dict[str, float | None]
    energy_initial: float
    energy_final: float
    energy_growth: float
    j1_over_j2: float
    backend: str = field(default="native")

    def with_compute_time(self, seconds: float) -> Diagnostics:
        """A copy with the compute time set."""
        return dataclasses.replace(self, compute_time=seconds)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return dataclasses.asdict(self)

    @staticmethod
    def from_dict(data: dict[str, Any]) -> Diagnostics:
        """Inverse of :meth:`to_dict` (raises TypeError/KeyError on bad input)."""
        names = {f.name for f in dataclasses.fields(Diagnostics)}
        return Diagnostics(**{k: v for k, v in data.items() if k in names})
