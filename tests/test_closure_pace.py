"""The closure's pace: the duration of the matched closures' plans, and the element that sets it.

These are properties of the plans (plan and simulated seconds), not wall-clock timings.
"""

import numpy as np
import pytest

import vmgrasp
from vmgrasp import grasps

MATCHED = {"medium_wrap": 0.05, "power_sphere": 0.07, "lateral_pinch": 0.02}


def travel_done_at(plan: vmgrasp.Plan, fraction: float) -> float:
    """Time [s] by which ``fraction`` of the joints' total travel (sum of |dq|) is done."""
    travel = np.abs(np.diff(plan.q, axis=0)).sum(axis=1)
    done = np.concatenate([[0.0], np.cumsum(travel)]) / travel.sum()
    return float(plan.times[np.searchsorted(done, fraction)])


@pytest.mark.parametrize("grasp", sorted(MATCHED))
def test_matched_closures_run_within_five_seconds(grasp):
    # the plan the hand runs: with the defaults before the pace search the closures took
    # 14-24 s, 90 % of the travel done after 8-12 s (benchmarks/results/closure_pace.md); the
    # sphere's simulation still takes 10.3 s (9.4 s before stop 27's 0.2 rad spread), its slow
    # end paced at 1 rad/s (2.9 s)
    entry = grasps.get(grasp)
    plan = vmgrasp.plan(entry.template_for(MATCHED[grasp]))
    assert plan.diagnostics.settled
    assert plan.times[-1] < 5.0
    assert plan.diagnostics.steps * plan.params.timestep < 11.0  # the planning simulation
    assert travel_done_at(plan, 0.9) < 4.0


@pytest.mark.parametrize("kind, size, factor", [("cylinder", 0.05, 1.3), ("box", 0.02, 1.6)])
def test_joint_damping_sets_the_slow_end_of_the_closure(kind, size, factor):
    # the virtual hand's joint damping against the weak pulls on the distal joints is what
    # made closures creep: five times the adopted damping (2e-4 N*m*s/rad; the earlier default
    # was 1e-4) delays the time to 90 % of the travel. Measured (benchmarks/closure_pace.py,
    # stop 22): the 5 cm wrap 2.32 -> 3.24 s (its stiffer pull k0 0.2 leaves the damping
    # less to do than the 2.3x it made before), the 2 cm pinch 2.17 -> 4.27 s
    template = vmgrasp.Cylinder(diameter=size) if kind == "cylinder" else vmgrasp.FlatBox(thickness=size)
    params = grasps.get("medium_wrap" if kind == "cylinder" else "lateral_pinch").default_params()
    fast = vmgrasp.plan(template, params=params)
    slow = vmgrasp.plan(template, params=params.replace(c_joint=5 * params.c_joint))
    assert travel_done_at(slow, 0.9) > factor * travel_done_at(fast, 0.9)
