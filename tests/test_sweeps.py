import csv

import pytest

from vmgrasp.sweeps import SweepError, sweep
from vmgrasp.sweeps import runner as sweep_runner
from vmgrasp.sweeps import table as sweep_table


@pytest.fixture(scope="module")
def quick_all(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep_all")
    return out, sweep("all", out, quick=True, workers=2)


def _rows(path):
    with path.open(newline="") as fh:
        return list(csv.DictReader(fh))


def test_quick_sweep_writes_table_plots_and_report(quick_all):
    out, result = quick_all
    rows = _rows(result.results)
    assert {r["sweep"] for r in rows} == {"size", "pose", "params"}
    assert len({r["trial_id"] for r in rows}) == len(rows)
    assert all(r["mujoco_version"] and r["vmgrasp_version"] and r["status"] for r in rows)
    for chart in (result.size_chart, result.pose_chart):
        data = chart.read_bytes()
        assert data.startswith(b"\x89PNG") and len(data) > 10_000
    report = result.report.read_text()
    assert "## Size errors" in report and "## Pose errors" in report and "## Parameter changes" in report
    assert "Where the simulation differs" in report


def test_pose_sweep_stops_at_the_first_failure(quick_all):
    _, result = quick_all
    pose = [r for r in _rows(result.results) if r["sweep"] == "pose"]
    assert pose and {float(r["value"]) for r in pose} >= {0.0}
    zero_failed = {(r["grasp"], r["axis"]) for r in pose if float(r["value"]) == 0.0 and r["success"] != "1"}
    for r in pose:
        if (r["grasp"], r["axis"]) in zero_failed:
            assert float(r["value"]) == 0.0  # nothing beyond a failed zero


class _Interrupting(sweep_runner.TrialRunner):
    calls = 0

    def run(self, trials):
        type(self).calls += 1
        if type(self).calls == 2:
            raise KeyboardInterrupt
        return super().run(trials)


def test_resumed_sweep_equals_uninterrupted(tmp_path, monkeypatch):
    monkeypatch.setattr(sweep_runner, "BATCH", 1)
    whole = sweep("size", tmp_path / "whole", grasp_names=("medium_wrap",), quick=True, workers=1)
    monkeypatch.setattr("vmgrasp.sweeps.run.TrialRunner", _Interrupting)
    with pytest.raises(KeyboardInterrupt):
        sweep("size", tmp_path / "cut", grasp_names=("medium_wrap",), quick=True, workers=1)
    partial = _rows(tmp_path / "cut" / "results.csv")
    assert len(partial) == 1  # the first batch landed before the interruption
    with (tmp_path / "cut" / "results.csv").open("a") as fh:
        fh.write("size/medium_wrap/torn,size,medium_")  # a line torn by a crash
    resumed = sweep("size", tmp_path / "cut", grasp_names=("medium_wrap",), quick=True, workers=1)
    assert resumed.results.read_text() == whole.results.read_text()


def test_other_protocol_is_refused(tmp_path):
    out = tmp_path / "s"
    out.mkdir()
    (out / "results.csv").write_text(",".join(sweep_table.COLUMNS) + "\n" + ",".join(
        "lift" if c == "protocol" else "0" if c == "seed" else "x" for c in sweep_table.COLUMNS) + "\n")  # fmt: skip
    with pytest.raises(SweepError, match="protocol lift"):
        sweep("size", out, grasp_names=("medium_wrap",), quick=True, protocol="shake6")
