import csv

import pytest

from vmgrasp.outcome import Outcome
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


class _Threshold(sweep_runner.TrialRunner):
    """Outcomes by rule instead of simulation: a pose trial succeeds while its magnitude is
    below LIMIT (half of it on the negative side), so where the series must stop is known."""

    LIMIT = {"translation": 0.0125, "rotation": 22.0}

    def run(self, trials):
        out = []
        for t in trials:
            limit = self.LIMIT[t.axis_kind] * (1.0 if t.value >= 0 else 0.5)
            ok = abs(t.value) < limit
            out.append((t, Outcome(protocol="lift", status="success" if ok else "failure",
                                   reason="" if ok else "synthetic")))  # fmt: skip
        return out


def test_pose_sweep_stops_at_the_first_failure(tmp_path, monkeypatch):
    """Each direction runs in order until its first failure and nothing beyond; the
    interval is the run of successes around zero."""
    monkeypatch.setattr("vmgrasp.sweeps.run.TrialRunner", _Threshold)
    result = sweep("pose", tmp_path, grasp_names=("medium_wrap",), workers=1)
    pose = _rows(result.results)
    tried: dict[tuple, set[float]] = {}
    for r in pose:
        tried.setdefault((float(r["template_size"]), r["axis"]), set()).add(round(float(r["value"]), 6))
    assert len(tried) == 9  # three cylinders x three axes
    for (_size, axis), values in tried.items():
        if axis == "tilt_x":
            assert values == {0.0, 5.0, 10.0, 15.0, 20.0, 25.0, -5.0, -10.0, -15.0}  # 25 and -15 fail
        else:
            assert values == {0.0, 0.005, 0.01, 0.015, -0.005, -0.01}  # 1.5 cm and -1 cm fail
    report = result.report.read_text()
    assert "| medium_wrap | x | 3 cm: -0.5 to +1.0 cm; 5 cm: -0.5 to +1.0 cm; 7 cm: -0.5 to +1.0 cm |" in report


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


def _torn_appends(monkeypatch, seed):
    """ResultsTable.append that, at seeded random calls, writes part of its rows and dies
    (KeyboardInterrupt), as a kill inside a write would leave the file."""
    import random

    rng = random.Random(seed)
    original = sweep_table.ResultsTable.append

    def append(self, new_rows):
        if rng.random() < 0.5:
            import io

            buffer = io.StringIO()
            writer = csv.DictWriter(buffer, fieldnames=sweep_table.COLUMNS)
            if not self.path.exists() or self.path.stat().st_size == 0:
                writer.writeheader()
            writer.writerows(new_rows)
            text = buffer.getvalue()
            with self.path.open("a", newline="") as fh:
                fh.write(text[: rng.randrange(1, len(text))])  # cut anywhere, inside the header too
            raise KeyboardInterrupt
        original(self, new_rows)

    monkeypatch.setattr(sweep_table.ResultsTable, "append", append)


def test_resumable_after_any_number_of_torn_writes(tmp_path, monkeypatch):
    """Interrupted inside a write, again and again: every resumed run cuts the torn tail,
    and the finished table equals an uninterrupted one, with no row lost or duplicated."""
    monkeypatch.setattr(sweep_runner, "BATCH", 1)
    grasp_names = ("medium_wrap", "lateral_pinch")
    whole = sweep("size", tmp_path / "whole", grasp_names=grasp_names, quick=True, workers=1)
    _torn_appends(monkeypatch, seed=3)
    interruptions = 0
    while True:
        try:
            cut = sweep("size", tmp_path / "cut", grasp_names=grasp_names, quick=True, workers=1)
            break
        except KeyboardInterrupt:
            interruptions += 1
            assert interruptions < 50
    assert interruptions >= 3
    assert cut.results.read_text() == whole.results.read_text()


def test_a_second_writer_is_refused_with_the_holder_named(tmp_path):
    import subprocess
    import sys

    out = tmp_path / "s"
    out.mkdir()
    holder = subprocess.Popen(
        [sys.executable, "-c", "import time; from pathlib import Path; from vmgrasp.sweeps.table import SweepLock\n"
         f"with SweepLock(Path({str(out)!r})):\n    print('held', flush=True); time.sleep(60)"],
        stdout=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(SweepError, match=rf"is being written by another sweep \(pid {holder.pid} on .*since"):
            sweep("size", out, grasp_names=("medium_wrap",), quick=True)
        r = subprocess.run([sys.executable, "-m", "vmgrasp", "sweep", "size", "--quick", "--out", str(out)],
                           capture_output=True, text=True, timeout=120)  # fmt: skip
        assert r.returncode == 2 and r.stderr.count("\n") == 1 and "another sweep" in r.stderr
    finally:
        holder.kill()
        holder.wait()
    assert not (out / "results.csv").exists()  # the refused runs wrote nothing


def test_killed_sweeps_resume_to_the_same_table(tmp_path):
    """SIGKILL at seeded random moments (planning, rollouts or a write), three times: the
    lock dies with the process, each rerun resumes, and the table equals an uninterrupted one."""
    import random
    import signal
    import subprocess
    import sys
    import time

    args = ["sweep", "size", "--quick", "--grasp", "medium_wrap", "--grasp", "lateral_pinch", "--workers", "1"]
    whole = subprocess.run([sys.executable, "-m", "vmgrasp", *args, "--out", str(tmp_path / "whole")],
                           capture_output=True, text=True, timeout=600)  # fmt: skip
    assert whole.returncode == 0, whole.stderr
    rng = random.Random(7)
    cut = tmp_path / "cut"
    for _ in range(3):
        proc = subprocess.Popen([sys.executable, "-m", "vmgrasp", *args, "--out", str(cut)],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
        time.sleep(rng.uniform(1.0, 5.0))
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    final = subprocess.run([sys.executable, "-m", "vmgrasp", *args, "--out", str(cut)],
                           capture_output=True, text=True, timeout=600)  # fmt: skip
    assert final.returncode == 0, final.stderr
    assert (cut / "results.csv").read_text() == (tmp_path / "whole" / "results.csv").read_text()
