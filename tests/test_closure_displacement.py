"""The closure does not push a supported object away, nor a free one out of the hand: the
power sphere's thumb is retimed to arrive with the other fingers (Params.thumb_sync);
with the planning simulation's own timing it arrives early and pushes a free ball out
(benchmarks/closure_displacement.py measures the table).

The grasp phase is replayed as the evaluation runs it (vmgrasp.execution.closure_motion:
the protocol's settle with the hand open, then the plan's commands on the servos; the arm
held still; no lift), in the world as built or with gravity off and the support and floor
without contacts.
"""

from __future__ import annotations

import vmgrasp
from vmgrasp.execution import closure_motion
from vmgrasp.hand import FINGERS


def test_supported_cylinder_stays_in_place_and_the_fingers_arrive_together(plan_of):
    # measured (squeeze 30 mm, rest floor 0.35, stop 22): 2.08 cm at most, 1.91 cm at the end
    # (the deeper grip pushes it further than the 25 mm did: 1.65 cm), first contacts th 0.49,
    # ff 0.57, mf 0.65, rf 0.71, lf 0.80 s (spread 0.31 s); free of its support it moves 2.5 cm
    motion = closure_motion(plan_of("cylinder", 0.05))
    assert motion.displacement.max() < 0.025
    assert set(FINGERS) <= set(motion.first_contact)
    assert motion.spread < 1.0


def test_the_sphere_s_thumb_arrives_with_the_fingers(plan_of):
    # measured (stop 28, thumb_sync 1): first contacts th 1.41, ff 1.82, mf 1.82, rf 2.68 s, the
    # sphere 0.44 cm from its start at most. The planning simulation's own timing (thumb_sync 0,
    # stop 23-27): the thumb at 0.39 s, the other fingers not before 1.77 s
    supported = closure_motion(plan_of("sphere", 0.07), supported=True, duration=3.0)
    first = supported.first_contact
    fingers = [first[f] for f in ("ff", "mf", "rf") if f in first]
    assert len(fingers) == 3 and min(fingers) - first["th"] < 0.6
    assert supported.displacement.max() < 0.006
    early = closure_motion(vmgrasp.plan(vmgrasp.Sphere(diameter=0.07), overrides={"thumb_sync": 0.0}), duration=3.0)
    assert early.first_contact["th"] < 0.6 and min(early.first_contact[f] for f in ("ff", "mf", "rf")) > 1.5


def test_the_free_spheres_stay_in_the_hand(plan_of):
    # measured (stop 28, benchmarks/closure_displacement.py): with gravity off and no support,
    # the thumb retimed to arrive with the other fingers (thumb_sync 1), the 5 / 7 / 9 cm balls
    # end 1.3 / 0.8 / 0.5 cm from their start, touched by the thumb and three fingers or more.
    # With the simulation's timing (thumb_sync 0) the early thumb pushes them 1.0 / 4.5 / 34 cm:
    # the 9 cm leaves the hand, touched by nothing (as did every free sphere with the outer
    # fingers spread 0.15 rad or less, stop 27)
    for diameter in (0.05, 0.07, 0.09):
        free = closure_motion(plan_of("sphere", diameter), supported=False)
        assert free.displacement[-1] < 0.02
        assert "th" in free.touching_end and len(free.touching_end) >= 4
    early = closure_motion(vmgrasp.plan(vmgrasp.Sphere(diameter=0.09), overrides={"thumb_sync": 0.0}), supported=False)
    assert early.displacement[-1] > 0.2 and not early.touching_end
