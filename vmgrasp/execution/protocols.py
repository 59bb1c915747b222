"""The grasp protocols as data: the phases of an execution and the limits that judge it.

Every protocol starts the same way (the object settles with the hand open at q(0); the
servos track the plan's commands; the final posture is held closed), then runs its test:

* ``lift`` (the paper's): the arm lifts the palm ``height`` in ``duration`` (smooth step)
  and holds ``hold``. Success: the object rose at least ``rise_min`` and, during the
  hold, moved less than ``drift`` and turned less than ``rotation`` relative to the palm.
* ``shake6`` (DexGraspBench-like): six fresh runs from the grasped state with the
  supports removed, each pushing the object with ``acceleration`` times its own weight
  (through a gravity vector only the object feels: the hand has gravcomp) along +x, -x,
  +y, -y, +z, -z of the world for ``duration``. A push is passed if the object moved less
  than ``drift`` and turned less than ``rotation`` relative to the palm; success means all six.

Object speeds above ``speed`` are no grasp: the simulation is unstable (lift, and the
grasp phase of shake6; a pushed-out object in free flight during a shake is a failure).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from vmgrasp.errors import UnknownNameError


@dataclass(frozen=True)
class Limits:
    """The success rule's thresholds.

    Attributes:
        rise_min: [m] the object must rise at least this much (lift).
        drift: [m] largest allowed object displacement relative to the palm.
        rotation: [deg] largest allowed object rotation relative to the palm.
        speed: [m/s] object speeds above this mark the run unstable.
    """

    rise_min: float = 0.08
    drift: float = 0.02
    rotation: float = 15.0
    speed: float = 6.0


@dataclass(frozen=True)
class LiftTest:
    """Lift the palm and hold.

    Attributes:
        height: [m] lift of the palm.
        duration: [s] of the lift (smooth step 3s^2 - 2s^3).
        hold: [s] of the hold after the lift.
    """

    height: float = 0.10
    duration: float = 1.0
    hold: float = 5.0


@dataclass(frozen=True)
class ShakeTest:
    """Push the grasped object, one direction per fresh run, supports removed.

    Attributes:
        directions: unit push directions in the world.
        acceleration: [g] of each push (1: the object's own weight).
        duration: [s] of each push.
    """

    directions: tuple[tuple[float, float, float], ...] = (
        (1.0, 0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.0, -1.0),
    )  # fmt: skip
    acceleration: float = 1.0
    duration: float = 2.0


@dataclass(frozen=True)
class Protocol:
    """A protocol: the common grasp phases, its test and its limits.

    Attributes:
        name: "lift", "shake6".
        summary: one line for help texts.
        test: what happens after the grasp.
        settle_time: [s] the object settles with the hand open.
        closed_time: [s] the final posture is held before the test.
        limits: the success rule's thresholds.
    """

    name: str
    summary: str
    test: LiftTest | ShakeTest
    settle_time: float = 0.5
    closed_time: float = 0.5
    limits: Limits = field(default_factory=Limits)


LIFT = Protocol("lift", "lift 10 cm in 1 s and hold 5 s (the paper's)", LiftTest())
SHAKE6 = Protocol("shake6", "six 1 g pushes, supports removed (DexGraspBench-like)", ShakeTest())

PROTOCOLS: dict[str, Protocol] = {p.name: p for p in (LIFT, SHAKE6)}
"""The protocols by name."""


def get_protocol(name: str) -> Protocol:
    """The protocol of that name.

    Raises:
        UnknownNameError: for an unknown name (the message lists the protocols).
    """
    if name not in PROTOCOLS:
        raise UnknownNameError("protocol", name, PROTOCOLS)
    return PROTOCOLS[name]
