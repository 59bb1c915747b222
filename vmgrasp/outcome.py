"""The result of executing a plan on the physical world."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

STATUSES = ("success", "failure", "invalid", "unstable")


@dataclass(frozen=True, kw_only=True)
class Outcome:
    """One evaluation (lengths in [m], forces in [N], angles in [deg]).

    Attributes:
        protocol: "lift" or "shake6".
        status: "success", "failure", "invalid" (the hand starts inside the object or
            its support: not simulated) or "unstable" (non-finite state or object speeds
            no real grasp produces). Only "success" counts as a success.
        reason: one line on why it is not a success ("" when it is).
        height_gained: lift: object rise from the end of settling to the end of the hold.
        drift: lift: largest displacement of the object relative to the palm during the
            hold; shake6: largest over the six pushes.
        rotation: the same for the object's rotation relative to the palm.
        shakes_passed: shake6: how many of the six pushes kept the object (None for lift).
        contacts: per finger, hand-object contacts at the end of the closure.
        normal_force: per finger, total normal force at the end of the closure.
        deepest_penetration: deepest hand-object penetration at the end of the closure.
        plan_j1_over_j2: the plan's largest J1 - J2 [rad]; > 0 means the real hand's J0
            coupling cannot track it as planned.
    """

    protocol: str
    status: str
    reason: str = ""
    height_gained: float = 0.0
    drift: float = 0.0
    rotation: float = 0.0
    shakes_passed: int | None = None
    contacts: dict[str, int] = field(default_factory=dict)
    normal_force: dict[str, float] = field(default_factory=dict)
    deepest_penetration: float = 0.0
    plan_j1_over_j2: float = 0.0

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"unknown outcome status {self.status!r}; known: {', '.join(STATUSES)}")

    @property
    def success(self) -> bool:
        """Whether the grasp succeeded under the protocol."""
        return self.status == "success"

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (with ``success``)."""
        return {**dataclasses.asdict(self), "success": self.success}
