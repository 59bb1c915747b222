"""The contact-point baseline's two-of-three rule: a case succeeds when the majority of the
generated grasps succeed, as in the paper's comparison with D(R,O) Grasp.

Every other planner makes one plan per template (one variant, 0), and its outcome is the
case's outcome.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

from vmgrasp.execution.protocols import ShakeTest, get_protocol
from vmgrasp.outcome import Outcome
from vmgrasp.planning.contact_synthesis import VARIANTS


def variants_for(planner: str) -> tuple[int, ...]:
    """The variants a case is tried with: 0, 1, 2 for "contact", else only 0."""
    return tuple(range(VARIANTS)) if planner == "contact" else (0,)


def deciding(outcomes: Sequence[Outcome]) -> int:
    """Index of the outcome :func:`vote` takes its measurements from."""
    if len(outcomes) > 1 and sum(o.success for o in outcomes) > len(outcomes) / 2:
        return next(k for k, o in enumerate(outcomes) if o.success)
    return next((k for k, o in enumerate(outcomes) if not o.success), 0)


def vote(outcomes: Sequence[Outcome]) -> Outcome:
    """The case's outcome from its variants' outcomes (in variant order).

    One outcome is returned as it is. Of several, the case succeeds when more than half
    succeed, with the first successful variant's measurements; otherwise it takes the first
    failed variant's status and measurements, and its reason says how many succeeded.
    """
    k = deciding(outcomes)
    chosen = outcomes[k]
    if len(outcomes) == 1 or chosen.success:
        return chosen
    wins = sum(o.success for o in outcomes)
    reason = f"{wins} of {len(outcomes)} generated grasps succeeded (grasp {k}: {chosen.reason})"
    return dataclasses.replace(chosen, reason=reason)


def unplanned(protocol: str, reason: str) -> Outcome:
    """The outcome of a variant the planner made no plan for ("invalid", ``no plan: reason``)."""
    shakes = 0 if isinstance(get_protocol(protocol).test, ShakeTest) else None
    return Outcome(protocol=protocol, status="invalid", reason=f"no plan: {reason}", shakes_passed=shakes)
