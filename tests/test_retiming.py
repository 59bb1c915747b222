"""Retiming a plan (vmgrasp.retiming): the same postures at scaled times."""

import dataclasses
import json
import re
import subprocess
import sys

import numpy as np
import pytest

import vmgrasp
from vmgrasp.errors import ParameterError
from vmgrasp.plan_file import Plan
from vmgrasp.retiming import paced, paced_times, thumb_synced


@pytest.fixture(scope="module")
def plan():
    return vmgrasp.plan(vmgrasp.FlatBox(thickness=0.02))


def test_retiming_keeps_the_path_and_scales_the_times(plan):
    fast = vmgrasp.retimed(plan, 2.0)
    factor = 2.0 / plan.times[-1]
    assert fast.times[-1] == pytest.approx(2.0)
    np.testing.assert_allclose(fast.times, plan.times * factor)
    np.testing.assert_array_equal(fast.q, plan.q)  # the same postures, sample by sample
    # at any scaled time the retimed plan is where the original was at the unscaled time
    for t in (0.3, 0.77, 1.5):
        for j in (3, 20):
            then = np.interp(t / factor, plan.times, plan.q[:, j])
            assert np.interp(t, fast.times, fast.q[:, j]) == pytest.approx(then)
    d, e = plan.diagnostics, fast.diagnostics
    assert e.closure_time == pytest.approx(2.0)
    for site, t in d.arrival_time.items():
        assert (e.arrival_time[site] is None) if t is None else e.arrival_time[site] == pytest.approx(t * factor)
    assert e.final_gap == d.final_gap and e.penetration == d.penetration
    assert vmgrasp.retimed(fast, float(plan.times[-1])).times == pytest.approx(plan.times)


def test_a_retimed_plan_is_a_plan_file_and_is_executed(plan, tmp_path):
    path = vmgrasp.retimed(plan, 3.0).save(tmp_path / "fast.json")
    loaded = Plan.load(path)
    assert loaded.times[-1] == pytest.approx(3.0)
    outcome = vmgrasp.evaluate(loaded)  # the matched 2 cm box, closed in 3 s instead of its planned ~14 s
    assert outcome.status == "success", outcome.reason


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf"), 1000.0, True, "2"])
def test_bad_durations_are_refused(plan, bad):
    with pytest.raises(ParameterError, match="duration must be"):
        vmgrasp.retimed(plan, bad)


def test_the_duration_option_retimes_and_refuses_in_one_line(plan, tmp_path):
    path = plan.save(tmp_path / "p.json")
    r = subprocess.run([sys.executable, "-m", "vmgrasp", "evaluate", str(path), "--duration", "0", "--json"],
                       capture_output=True, text=True, timeout=120)  # fmt: skip
    assert r.returncode == 2 and r.stderr.strip().splitlines() == ["error: duration must be 0.05 to 130 s, got 0"]
    out = tmp_path / "fast.json"
    r = subprocess.run([sys.executable, "-m", "vmgrasp", "plan", "box", "--thickness", "0.02", "--duration", "4",
                        "--out", str(out), "--json"], capture_output=True, text=True, timeout=300)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["closure_time_s"] == pytest.approx(4.0)
    assert Plan.load(out).times[-1] == pytest.approx(4.0)


def test_pacing_runs_the_slow_stretches_at_the_floor_by_hand():
    # one joint: 1 rad in the first second (1 rad/s), 0.1 rad in the next (0.1 rad/s), then still
    times = np.array([0.0, 1.0, 2.0, 3.0])
    q = np.array([[0.0], [1.0], [1.1], [1.1]])
    # at a floor of 0.5 rad/s: the first second stays, the second takes 0.1 / 0.5 = 0.2 s, the
    # still one MIN_PACE_RATIO (0.02) of its second, so that the times still increase
    np.testing.assert_allclose(paced_times(times, q, 0.5), [0.0, 1.0, 1.2, 1.22])
    np.testing.assert_allclose(paced_times(times, q, 0.05), [0.0, 1.0, 2.0, 2.02])  # 0.1 rad/s is above it
    np.testing.assert_array_equal(paced_times(times, q, 0.0), times)  # 0: the simulation's pace
    # the fastest joint sets a stretch's speed: a second joint at 0.4 rad/s in the second second
    two = np.column_stack([q[:, 0], [0.0, 0.0, 0.4, 0.4]])
    np.testing.assert_allclose(paced_times(times, two, 0.5), [0.0, 1.0, 1.8, 1.82])
    for bad in (-0.1, float("nan"), float("inf")):
        with pytest.raises(ParameterError, match="pace floor"):
            paced_times(times, q, bad)


def test_a_paced_plan_keeps_its_postures_and_moves_its_times(plan):
    fast = paced(plan, 0.3)
    np.testing.assert_array_equal(fast.q, plan.q)  # the same postures, the same final one
    assert np.all(np.diff(fast.times) > 0) and fast.times[-1] < plan.times[-1]
    speed = np.max(np.abs(np.diff(plan.q, axis=0)), axis=1) / np.diff(plan.times)
    stretched = np.diff(fast.times) / np.diff(plan.times)
    assert (speed >= 0.3).any() and (speed < 0.3).any()
    np.testing.assert_allclose(stretched[speed >= 0.3], 1.0)  # the fast stretches as planned
    assert fast.diagnostics.closure_time == pytest.approx(fast.times[-1])
    for site, t in plan.diagnostics.arrival_time.items():
        if t is not None:  # an arrival is where its sample went
            k = int(np.argmin(np.abs(plan.times - t)))
            assert fast.diagnostics.arrival_time[site] == pytest.approx(fast.times[k])


def test_the_planner_paces_its_plan_and_reports_the_simulated_time():
    template = vmgrasp.Sphere(diameter=0.07)
    # the thumb's timing as simulated (its sync warps its time over the plan's duration)
    own = vmgrasp.plan(template, overrides={"pace_floor": 0.0, "final_hold": 0.0, "thumb_sync": 0.0})
    fast = vmgrasp.plan(template, overrides={"pace_floor": 0.75, "final_hold": 0.0, "thumb_sync": 0.0})
    # the same simulation, the same postures; only the plan's times differ
    np.testing.assert_array_equal(fast.q, own.q)
    assert fast.diagnostics.steps == own.diagnostics.steps
    assert own.diagnostics.closure_time == pytest.approx(own.diagnostics.steps * own.params.timestep)
    np.testing.assert_allclose(fast.times, paced_times(own.times, own.q, 0.75))
    # the 7 cm sphere's slow end (the little finger curling at ~0.1 rad/s for ~5 s) compressed:
    # 9.4 s simulated, 3.5 s paced (measured at stop 23)
    assert own.diagnostics.closure_time > 8.0 and fast.diagnostics.closure_time < 5.0
    with pytest.raises(ParameterError, match="pace_floor"):
        vmgrasp.plan(template, overrides={"pace_floor": -1.0})
    # the power sphere's defaults: paced at 1 rad/s, then the final posture held 2 s (and the
    # thumb synced with the fingers: only its columns differ)
    default = vmgrasp.plan(template)
    fingers = [i for i, n in enumerate(own.joint_names) if not n.startswith("rh_TH")]
    np.testing.assert_array_equal(default.q[: len(own.q), fingers], own.q[:, fingers])
    expected = paced_times(own.times, own.q, 1.0)[-1] + 2.0
    assert default.times[-1] == pytest.approx(expected) and 4.0 < expected < 5.0


def test_the_final_hold_appends_the_final_posture():
    template = vmgrasp.Sphere(diameter=0.07)
    own = vmgrasp.plan(template, overrides={"pace_floor": 1.0, "final_hold": 0.0, "thumb_sync": 0.0})
    held = vmgrasp.plan(template, overrides={"pace_floor": 1.0, "final_hold": 0.255, "thumb_sync": 0.0})
    # 0.255 s at 100 Hz: 26 more samples, 10 ms apart, the last one cut to end at +0.255 s
    n = len(own.times)
    assert len(held.times) == n + 26
    np.testing.assert_allclose(held.times[:n], own.times)
    np.testing.assert_allclose(np.diff(held.times[n - 1 :])[:-1], 0.01)
    assert held.times[-1] == pytest.approx(own.times[-1] + 0.255)
    np.testing.assert_array_equal(held.q[n:], np.repeat(own.q[-1:], 26, axis=0))
    assert held.diagnostics.closure_time == pytest.approx(held.times[-1])
    assert held.diagnostics.final_gap == pytest.approx(own.diagnostics.final_gap)


def test_the_plan_command_reports_the_plan_s_and_the_simulation_s_time():
    r = subprocess.run([sys.executable, "-m", "vmgrasp", "plan", "sphere", "--diameter", "0.07", "--json"],
                       capture_output=True, text=True, timeout=300)  # fmt: skip
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    # the 7 cm sphere: 10.34 s simulated, paced to 2.88 s, then 2 s of final hold (stop 27, the
    # fingers spread 0.2 rad; stop 23, spread 0.35 rad: 9.44 s, paced to 2.81 s)
    assert summary["simulated_time_s"] == pytest.approx(10.34, abs=0.05)
    assert summary["closure_time_s"] == pytest.approx(4.88, abs=0.05)
    text = subprocess.run([sys.executable, "-m", "vmgrasp", "plan", "sphere", "--diameter", "0.07"],
                          capture_output=True, text=True, timeout=300).stdout  # fmt: skip
    assert re.search(r"closure: 4\.\d\d s \(10\.\d\d s simulated\)", text), text


def _ramps(plan, arrival):
    """``plan`` with every joint at q = t (a ramp, so a joint's value is its source time) and
    the given arrival times."""
    q = np.repeat(plan.times[:, None], plan.q.shape[1], axis=1)
    diagnostics = dataclasses.replace(plan.diagnostics, arrival_time=arrival)
    return dataclasses.replace(plan, q=q, diagnostics=diagnostics)


def test_the_thumb_sync_warps_the_thumb_s_time_alone_by_hand(plan):
    end = float(plan.times[-1])  # the 2 cm pinch: about 2.9 s; times below in tenths of it
    u = end / 10
    ramps = _ramps(plan, {"rh_att_thdistal": 1 * u, "rh_att_thmiddle": 1.4 * u, "rh_att_ffdistal": 3 * u,
                          "rh_att_mfdistal": 3.5 * u, "rh_att_rfdistal": None})  # fmt: skip
    thumb = [i for i, n in enumerate(plan.joint_names) if n.startswith("rh_TH")]
    others = [i for i, n in enumerate(plan.joint_names) if not n.startswith("rh_TH")]
    assert len(thumb) == 5
    for share, arrives in ((1.0, 3 * u), (0.5, 2 * u)):
        synced = thumb_synced(ramps, share)
        # at each sample the thumb is where it was at its source time: 0 -> 0, 'arrives' -> its
        # arrival u, the end -> the end, linear between (a ramp's value is its time)
        source = np.interp(plan.times, [0.0, arrives, end], [0.0, u, end])
        assert source[len(source) // 5] < plan.times[len(source) // 5]  # slowed at first
        for j in thumb:
            np.testing.assert_allclose(synced.q[:, j], source, rtol=0, atol=1e-12)
        np.testing.assert_array_equal(synced.q[:, others], ramps.q[:, others])
        np.testing.assert_array_equal(synced.q[-1], ramps.q[-1])  # the same final posture
        np.testing.assert_array_equal(synced.times, ramps.times)  # the same duration
        a = synced.diagnostics.arrival_time
        assert a["rh_att_thdistal"] == pytest.approx(arrives)
        assert a["rh_att_thmiddle"] == pytest.approx(np.interp(1.4 * u, [0, u, end], [0, arrives, end]))
        assert (a["rh_att_ffdistal"], a["rh_att_mfdistal"], a["rh_att_rfdistal"]) == (3 * u, 3.5 * u, None)


def test_the_thumb_sync_leaves_a_plan_whose_thumb_does_not_lead(plan):
    for arrival in ({"rh_att_thdistal": 3.0, "rh_att_ffdistal": 1.0}, {"rh_att_thdistal": None, "rh_att_ffdistal": 1.0},
                    {"rh_att_thdistal": 1.0, "rh_att_ffdistal": None}):  # fmt: skip
        ramps = _ramps(plan, arrival)
        assert thumb_synced(ramps, 1.0) is ramps
    with pytest.raises(ParameterError, match="thumb_sync must be a share from 0 to 1"):
        thumb_synced(plan, 1.5)
    with pytest.raises(ParameterError, match=r"thumb_sync=1.5 is out of range \[0.0, 1.0\]"):
        vmgrasp.plan(vmgrasp.Sphere(diameter=0.07), overrides={"thumb_sync": 1.5})


def _thumb_lead(plan) -> float:
    """[s] how long before the first of the other fingers the thumb reaches the template."""
    a = plan.diagnostics.arrival_time
    th = min(t for s, t in a.items() if s.startswith("rh_att_th") and t is not None)
    return min(t for s, t in a.items() if not s.startswith("rh_att_th") and t is not None) - th


@pytest.mark.parametrize(
    ("template", "lead"),
    [(vmgrasp.Sphere(diameter=0.07), 1.0), (vmgrasp.Cylinder(diameter=0.05), 0.15)],
    ids=["power sphere", "medium wrap"],
)
def test_the_registry_syncs_the_thumb_with_the_fingers(template, lead):
    """The simulated thumb reaches the 7 cm power sphere about 1.4 s before the fingers, the
    5 cm medium wrap 0.17 s before; the registry's thumb_sync 1 (the sphere's since stop 28,
    the wrap's since stop 36) commands it to arrive with the first of them, and nothing else
    changes."""
    early = vmgrasp.plan(template, overrides={"thumb_sync": 0.0})
    synced = vmgrasp.plan(template)
    assert synced.params.thumb_sync == 1.0
    assert _thumb_lead(early) > lead
    assert _thumb_lead(synced) == pytest.approx(0.0, abs=1e-9)
    np.testing.assert_array_equal(synced.times, early.times)
    np.testing.assert_array_equal(synced.q[-1], early.q[-1])
    fingers = [i for i, n in enumerate(early.joint_names) if not n.startswith("rh_TH")]
    np.testing.assert_array_equal(synced.q[:, fingers], early.q[:, fingers])
