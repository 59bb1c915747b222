import pytest

from vmgrasp.sweeps.tolerance import (
    Interval,
    contiguous_interval,
    params_failures,
    pose_intervals,
    shared_ranges,
    size_intervals,
    size_points,
)


def test_contiguous_interval_around_the_centre():
    points = {0.02: True, 0.025: False, 0.03: True, 0.035: True, 0.04: True, 0.045: False, 0.05: True}
    assert contiguous_interval(points, 0.035) == Interval(0.03, 0.04)
    assert contiguous_interval(points, 0.025) is None
    assert contiguous_interval(points, 0.06) is None
    assert contiguous_interval({0.0: True}, 0.0) == Interval(0.0, 0.0, lo_open=True, hi_open=True)
    # the grid's edge ends a run that still succeeds: a lower bound on that side
    edge = contiguous_interval({-0.01: False, 0.0: True, 0.005: True}, 0.0)
    assert edge == Interval(0.0, 0.005, lo_open=False, hi_open=True) and edge.capped


def test_a_capped_interval_is_reported_as_a_lower_bound_not_a_miss(tmp_path):
    """The quick grid tries one step each way: an axis whose every trial succeeds has not
    missed its target, the grid simply stopped."""
    from vmgrasp.sweeps.report import write_report

    rows = [{"sweep": "pose", "grasp": "medium_wrap", "template_size": 0.05, "axis": "x", "value": v,
             "success": "1", "status": "success"} for v in (-0.005, 0.0, 0.005)]  # fmt: skip
    text = write_report(rows, tmp_path / "r.md", protocol="lift", versions="test").read_text()
    row = next(line for line in text.splitlines() if line.startswith("| medium_wrap | x |"))
    assert "not shown: the grid ends first (a lower bound)" in row and "missed" not in row
    assert "lower and upper ends at the grid's edge: at least this" in row
    rows[0] = {**rows[0], "success": "0", "status": "failure"}
    text = write_report(rows, tmp_path / "r.md", protocol="lift", versions="test").read_text()
    row = next(line for line in text.splitlines() if line.startswith("| medium_wrap | x |"))
    assert "| missed |" not in row and "grid ends first" in row  # the upper end is still the grid's


def _size_row(t, o, success, repeat=0):
    return {"sweep": "size", "grasp": "medium_wrap", "template_size": t, "object_size": o, "success": success,
            "repeat": repeat}  # fmt: skip


def test_size_interval_uses_the_majority_of_repeats():
    rows = []
    # template 5 cm; 4 cm: 2/3 succeed (kept), 3.5 cm: 1/3 (dropped), 6 cm: 3/3, 6.5 cm: 0/3
    for o, wins in ((0.035, 1), (0.04, 2), (0.045, 3), (0.05, 3), (0.055, 3), (0.06, 3), (0.065, 0)):
        rows += [_size_row(0.05, o, int(r < wins), r) for r in range(3)]
    rates = size_points(rows)[("medium_wrap", 0.05)]
    assert rates[0.04] == pytest.approx(2 / 3) and rates[0.035] == pytest.approx(1 / 3)
    assert size_intervals(rows) == {("medium_wrap", 0.05): Interval(0.04, 0.06)}


def test_size_interval_is_none_when_the_match_fails():
    rows = [_size_row(0.05, 0.05, 0, r) for r in range(3)] + [_size_row(0.05, 0.055, 1)]
    assert size_intervals(rows) == {("medium_wrap", 0.05): None}


def _pose_row(size, axis, value, success):
    return {"sweep": "pose", "grasp": "power_sphere", "template_size": size, "axis": axis, "value": value,
            "success": success}  # fmt: skip


def test_pose_intervals_and_shared_range():
    rows = []
    # 5 cm: succeeds -1.0 .. +1.5 cm (first failures at -1.5 and +2.0)
    for v, ok in ((0.0, 1), (0.005, 1), (0.01, 1), (0.015, 1), (0.02, 0), (-0.005, 1), (-0.01, 1), (-0.015, 0)):
        rows.append(_pose_row(0.05, "x", v, ok))
    # 7 cm: -2.0 .. +1.0
    for v, ok in ((0.0, 1), (0.005, 1), (0.01, 1), (0.015, 0), (-0.005, 1), (-0.01, 1), (-0.015, 1), (-0.02, 1),
                  (-0.025, 0)):  # fmt: skip
        rows.append(_pose_row(0.07, "x", v, ok))
    intervals = pose_intervals(rows)
    assert intervals[("power_sphere", 0.05, "x")] == Interval(-0.01, 0.015)
    assert intervals[("power_sphere", 0.07, "x")] == Interval(-0.02, 0.01)
    assert shared_ranges(intervals) == {("power_sphere", "x"): Interval(-0.01, 0.01)}
    rows.append(_pose_row(0.09, "x", 0.0, 0))
    assert shared_ranges(pose_intervals(rows)) == {("power_sphere", "x"): None}


def test_params_failures_lists_the_parameter():
    rows = [
        {"sweep": "params", "grasp": "power_sphere", "template_size": 0.09, "param": "alpha", "factor": 1.25,
         "status": "failure", "reason": "dropped", "success": "0"},
        {"sweep": "params", "grasp": "power_sphere", "template_size": 0.09, "param": "c0", "factor": 0.75,
         "status": "success", "reason": "", "success": "1"},
    ]  # fmt: skip
    assert params_failures(rows) == [
        {"grasp": "power_sphere", "template_size": 0.09, "param": "alpha", "factor": 1.25, "status": "failure",
         "reason": "dropped"}
    ]  # fmt: skip


def test_report_judges_the_shared_span_and_shows_each_side(tmp_path):
    from vmgrasp.sweeps.report import write_report

    rows = []
    # x: every object succeeds -0.5 .. +1.0 cm (span 1.5 cm: the floor, not the aim; not 1.5 cm each side)
    # y: every object succeeds -0.5 .. +0.5 cm (span 1.0 cm: missed)
    for size in (0.05, 0.07, 0.09):
        for v, ok in ((0.0, 1), (0.005, 1), (0.01, 1), (0.015, 0), (-0.005, 1), (-0.01, 0)):
            rows.append({**_pose_row(size, "x", v, ok), "status": "success" if ok else "failure"})
        for v, ok in ((0.0, 1), (0.005, 1), (0.01, 0), (-0.005, 1), (-0.01, 0)):
            rows.append({**_pose_row(size, "y", v, ok), "status": "success" if ok else "failure"})
    text = write_report(rows, tmp_path / "report.md", protocol="lift", versions="test").read_text()
    x_line = next(line for line in text.splitlines() if line.startswith("| power_sphere | x |"))
    y_line = next(line for line in text.splitlines() if line.startswith("| power_sphere | y |"))
    assert x_line.endswith("| -0.5 to +1.0 cm | 1.5 cm | met | no |")
    assert y_line.endswith("| -0.5 to +0.5 cm | 1.0 cm | missed | no |")
