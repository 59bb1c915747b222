"""The closure does not push a supported object away; without its support the early
thumb of the power sphere does (benchmarks/closure_displacement.py measures the table).

The grasp phase is replayed as the evaluation runs it (vmgrasp.execution.closure_motion:
the protocol's settle with the hand open, then the plan's commands on the servos; the arm
held still; no lift), in the world as built or with gravity off and the support and floor
without contacts.
"""

from __future__ import annotations

import numpy as np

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


def test_the_support_holds_the_sphere_against_the_early_thumb(plan_of):
    # measured over the first 3 s of the closure (stop 23, the plan paced at 1 rad/s): the thumb
    # touches at 0.39 s, the other fingers not before 1.75 s (unpaced: 2.5 s); supported 0.15 cm
    # at 2 s and 0.29 cm at most, free 3.3 cm (the thumb pushes the sphere out of the hand)
    plan = plan_of("sphere", 0.07)
    supported = closure_motion(plan, supported=True, duration=3.0)
    free = closure_motion(plan, supported=False, duration=3.0)
    first = supported.first_contact
    assert first["th"] < 1.0 and all(first.get(f, np.inf) > 1.5 for f in ("ff", "mf", "rf", "lf"))
    assert supported.displacement.max() < 0.005
    assert free.displacement_at(2.0) > supported.displacement_at(2.0) + 0.02


def test_the_free_spheres_stay_in_the_hand(plan_of):
    # measured (stop 27, benchmarks/closure_displacement.py): with gravity off and no support the
    # thumb touches first (0.39 / 0.55 s) and pushes the ball, and the other fingers still cage
    # it: the 7 cm ends 4.5 cm from its start, touched by the middle, ring and little fingers and
    # the thumb; the 5 cm 1.0 cm away. With the outer fingers spread 0.15 rad or less (instead of
    # 0.2) both are pushed out of the hand (38-53 cm away)
    for diameter, farthest in ((0.05, 0.02), (0.07, 0.05)):
        free = closure_motion(plan_of("sphere", diameter), supported=False)
        assert free.displacement[-1] < farthest
        assert "th" in free.touching_end and len(free.touching_end) >= 4
