"""Retiming a plan (vmgrasp.retiming): the same postures at scaled times."""

import json
import subprocess
import sys

import numpy as np
import pytest

import vmgrasp
from vmgrasp.errors import ParameterError
from vmgrasp.plan_file import Plan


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
