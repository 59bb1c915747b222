"""The MuJoCo Warp evaluation backend (vmgrasp.execution.warp_runner) against the CPU judge.

The tests that simulate need the optional extra (``pip install ".[gpu]"``) and are skipped
without it; they run on a GPU when Warp sees one, else on Warp's CPU device (slow: about a
minute for the two lifts). The error tests need no warp.
"""

import sys

import numpy as np
import pytest

from vmgrasp.errors import UnknownNameError, VmgraspError
from vmgrasp.execution import Case, evaluate_many, get_protocol, object_from_template
from vmgrasp.execution.evaluate import Schedule, _Runner, initial_state
from vmgrasp.execution.world import build_world

HEIGHT_TOL = 0.005
"""[m] the two backends' heights gained may differ by this much (float32 against float64)."""
SETTLE_TOL = 1e-4
"""[m] their object positions over the first settling steps (the hand still open)."""


@pytest.fixture(scope="module")
def mjw():
    return pytest.importorskip("mujoco_warp")


def test_unknown_backend_is_refused():
    with pytest.raises(UnknownNameError, match="unknown evaluation backend 'jax'; known: cpu, warp"):
        evaluate_many([], backend="jax")


def test_missing_warp_says_how_to_install_it(monkeypatch):
    from vmgrasp.execution.warp_runner import WarpRunner, WarpUnavailableError

    monkeypatch.setitem(sys.modules, "mujoco_warp", None)  # as if not installed
    with pytest.raises(WarpUnavailableError, match=r'pip install "\.\[gpu\]"') as info:
        WarpRunner()
    assert isinstance(info.value, VmgraspError)


def test_warp_runner_steps_like_the_cpu_runner(mjw, plan_of):
    """The first 200 steps (settling, the hand open) of the matched cylinder and of one a
    centimetre off, batched as two warp worlds with different models: the same sensors
    and final states as C MuJoCo, to float32 precision."""
    from vmgrasp.execution.warp_runner import WarpRunner

    plan = plan_of("cylinder", 0.05)
    objects = [object_from_template(plan.template), object_from_template(plan.template, offset=(0.0, 0.01, 0.0))]
    worlds = [build_world(plan.palm_pose, o, plan.wrist()) for o in objects]
    models = [w.model for w in worlds]
    states = np.array([initial_state(plan, w) for w in worlds])
    schedule = Schedule(plan, worlds, get_protocol("lift"))
    nsens = models[0].nsensordata
    cpu_states, cpu_sens = _Runner(1).run(models, states, schedule, 0, 200, False, nsens)
    runner = WarpRunner(chunk_steps=64)  # several chunks
    warp_states, warp_sens = runner.run(models, states, schedule, 0, 200, False, nsens)
    assert len(runner._batches) == 1 and len(runner._batches[0].indices) == 2  # one batch of two worlds
    assert warp_sens.shape == cpu_sens.shape == (2, 200, nsens)
    obj_pos = worlds[0].sensor_slices()["obj_pos"]
    assert np.abs(warp_sens[:, :, obj_pos] - cpu_sens[:, :, obj_pos]).max() < SETTLE_TOL
    assert abs(warp_sens[1, -1, obj_pos][1] - warp_sens[0, -1, obj_pos][1] - 0.01) < SETTLE_TOL  # its own model
    assert warp_states[:, 0] == pytest.approx(cpu_states[:, 0], abs=1e-5)  # time (float32 sums of dt)
    nq, nv = models[0].nq, models[0].nv
    assert np.abs(warp_states[:, 1 : 1 + nq] - cpu_states[:, 1 : 1 + nq]).max() < SETTLE_TOL  # qpos [m, rad]
    assert np.abs(warp_states[:, 1 + nq : 1 + nq + nv] - cpu_states[:, 1 + nq : 1 + nq + nv]).max() < 0.01  # qvel


def test_warp_judges_matched_and_offset_cylinders_like_the_cpu(mjw, plan_of):
    plan = plan_of("cylinder", 0.05)
    cases = [Case(plan, object_from_template(plan.template)),
             Case(plan, object_from_template(plan.template, offset=(0.0, 0.01, 0.0)))]  # fmt: skip
    cpu = evaluate_many(cases)
    warp = evaluate_many(cases, backend="warp")
    assert [o.status for o in warp] == [o.status for o in cpu] == ["success", "success"], [o.reason for o in warp]
    for c, w in zip(cpu, warp, strict=True):
        assert w.height_gained == pytest.approx(c.height_gained, abs=HEIGHT_TOL)
        assert w.drift == pytest.approx(c.drift, abs=HEIGHT_TOL)
        assert set(w.contacts) == set(c.contacts)
