"""The pipeline batch (vmgrasp.sweeps.pipeline_run): its rows, resumption, the seed check,
worker processes, the report and the command's refusals."""

from __future__ import annotations

import collections
import csv
import shutil

import pytest
from typer.testing import CliRunner

from vmgrasp import objects
from vmgrasp.cli.app import app
from vmgrasp.errors import VmgraspError
from vmgrasp.sweeps import pipeline_run
from vmgrasp.sweeps.pipeline import STAGES
from vmgrasp.sweeps.pipeline_report import failures_by_stage
from vmgrasp.sweeps.pipeline_run import COLUMNS, PAPER_OBJECTS, PAPER_SET, run_pipeline, trial_seed

QUICK = ["ycb_apple", "ycb_gelatin_box"]
SEED = 1


def _rows(folder):
    with (folder / "results.csv").open(newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def first_run(tmp_path_factory):
    """Two quick objects, one trial each, in this process; and what it reported."""
    out = tmp_path_factory.mktemp("pipeline") / "run"
    calls = []
    result = run_pipeline(out, objects=QUICK, trials=1, seed=SEED, on_progress=lambda *a: calls.append(a))
    return out, result, calls


def test_the_paper_set_is_twelve_shipped_objects_four_per_grasp_with_the_papers_54_of_60():
    assert len(PAPER_SET) == 12 and set(PAPER_SET) <= set(objects.names())
    assert collections.Counter(p.grasp for p in PAPER_OBJECTS) == {"medium_wrap": 4, "power_sphere": 4,
                                                                   "lateral_pinch": 4}  # fmt: skip
    assert sum(p.successes for p in PAPER_OBJECTS) == 54 and sum(p.trials for p in PAPER_OBJECTS) == 60
    assert {p.name: p.successes for p in PAPER_OBJECTS}["ycb_pear"] == 3


def test_trial_seeds_come_from_the_run_seed_and_the_trial_index():
    assert [trial_seed(0, t) for t in range(3)] == [0, 1, 2]
    assert trial_seed(2, 4) == 2004


def test_a_run_writes_one_row_per_trial_and_a_report(first_run):
    out, result, calls = first_run
    rows = _rows(out)
    assert [r["trial_id"] for r in rows] == ["ycb_apple/0", "ycb_gelatin_box/0"]
    assert tuple(rows[0]) == COLUMNS
    assert {r["seed"] for r in rows} == {"1"} and {r["trial_seed"] for r in rows} == {"1000"}
    assert [r["template"] for r in rows] == ["sphere", "cylinder"]  # the gelatin box stands on edge: wrapped
    for r in rows:
        assert r["stage"] in STAGES and r["status"] in ("success", "failure", "invalid", "unstable")
        assert r["success"] == ("1" if r["status"] == "success" else "0")
        assert r["centre_error"] and float(r["centre_error"]) < 0.02  # a fit within 2 cm of the truth
        assert float(r["seconds"]) > 0 and int(r["cloud_points"]) > 100
    assert [c[:2] for c in calls] == [(1, 2), (2, 2)] and calls[-1][2].startswith("ycb_gelatin_box/0 ")
    ok = sum(r["success"] == "1" for r in rows)
    assert result.successes == ok and [r["trial_id"] for r in result.rows] == [r["trial_id"] for r in rows]
    report = result.report.read_text()
    assert f"trials: **{ok} of 2 ({100 * ok / 2:.1f} %)**" in report
    assert "the paper: 54 of 60 (90.0 %)" in report and "the aim: 57 of 60 (95.0 %)" in report
    assert "| ycb_apple | apple | sphere | " in report and "| 5/5 |" in report
    fails = failures_by_stage(result.rows)
    assert list(fails) == list(STAGES) and sum(fails.values()) == 2 - ok
    assert all(f"| {stage} | {n} |" in report for stage, n in fails.items())
    assert "centre error: median" in report and "| cylinder | diameter | 1 |" in report
    assert (out / "pipeline.png").stat().st_size > 1000


def test_a_rerun_resumes_without_redoing_finished_trials(first_run, tmp_path, monkeypatch):
    out = tmp_path / "run"
    shutil.copytree(first_run[0], out)
    before = (out / "results.csv").read_text()
    ran = []
    real = pipeline_run.run_trial

    def spy(name, *, seed, settings=None):
        ran.append((name, seed))
        return real(name, seed=seed, settings=settings)

    monkeypatch.setattr(pipeline_run, "run_trial", spy)
    calls = []
    again = run_pipeline(out, objects=QUICK, trials=1, seed=SEED, on_progress=lambda *a: calls.append(a))
    assert ran == [] and (out / "results.csv").read_text() == before
    assert calls == [(2, 2, "2 done before")] and len(again.rows) == 2
    # interrupted before the second trial finished (its line torn): only that one runs again
    lines = before.splitlines()
    (out / "results.csv").write_text("\n".join(lines[:2]) + "\n" + lines[2][:25])
    calls.clear()
    run_pipeline(out, objects=QUICK, trials=1, seed=SEED, on_progress=lambda *a: calls.append(a))
    assert ran == [("ycb_gelatin_box", 1000)]
    assert [c[:2] for c in calls] == [(1, 2), (2, 2)]
    assert [r["trial_id"] for r in _rows(out)] == ["ycb_apple/0", "ycb_gelatin_box/0"]
    assert _rows(out)[0] == list(csv.DictReader(before.splitlines()))[0]


def test_a_run_of_another_seed_is_refused_before_any_trial(first_run, tmp_path, monkeypatch):
    out = tmp_path / "run"
    shutil.copytree(first_run[0], out)
    before = (out / "results.csv").read_text()
    monkeypatch.setattr(pipeline_run, "run_trial", lambda *a, **k: pytest.fail("a trial ran"))
    with pytest.raises(VmgraspError, match=r"holds a sweep with protocol lift and seed 1; use another --out"):
        run_pipeline(out, objects=QUICK, trials=1, seed=2)
    assert (out / "results.csv").read_text() == before


def test_worker_processes_give_the_same_rows_as_one_process(first_run, tmp_path):
    out = tmp_path / "parallel"
    result = run_pipeline(out, objects=QUICK, trials=1, seed=SEED, workers=2)
    same = [k for k in COLUMNS if k != "seconds"]
    assert [[r[k] for k in same] for r in result.rows] == [[r[k] for k in same] for r in first_run[1].rows]
    assert [r["trial_id"] for r in _rows(out)] == ["ycb_apple/0", "ycb_gelatin_box/0"]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--trials", "0"], "error: --trials must be 1 to 999, got 0"),
        (["--object", "no_such_thing"], "error: unknown object"),
        (["--workers", "0"], "error: workers must be 1 to"),
        (["--all", "--object", "ycb_apple"], "error: give --all or --object, not both"),
    ],
)
def test_pipeline_run_refuses_bad_input_with_one_line(tmp_path, args, message):
    out = tmp_path / "out"
    r = CliRunner().invoke(app, ["pipeline", "run", "--out", str(out), *args])
    assert r.exit_code == 2, r.output
    assert r.stderr.strip().startswith(message), r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and r.stdout == ""
    assert not out.exists()


def test_pipeline_run_refuses_an_unwritable_out_folder(tmp_path):
    (tmp_path / "a_file").write_text("")
    out = tmp_path / "a_file" / "run"
    r = CliRunner().invoke(app, ["pipeline", "run", "--out", str(out), "--object", "ycb_apple", "--trials", "1"])
    assert r.exit_code == 2, r.output
    assert r.stderr.strip() == f"error: {tmp_path / 'a_file'} is not a directory"
    assert (tmp_path / "a_file").read_text() == ""


def test_a_truth_run_is_kept_apart_and_compared_trial_by_trial(first_run, tmp_path):
    import dataclasses

    from vmgrasp.sweeps.pipeline import PipelineSettings

    camera_out = tmp_path / "camera"
    shutil.copytree(first_run[0], camera_out)
    truth = dataclasses.replace(PipelineSettings(), ground_truth=True)
    with pytest.raises(VmgraspError, match="perception camera"):
        run_pipeline(camera_out, objects=QUICK, trials=1, seed=SEED, settings=truth)
    result = run_pipeline(tmp_path / "truth", objects=QUICK, trials=1, seed=SEED, settings=truth, compare=camera_out)
    rows = _rows(tmp_path / "truth")
    assert {r["perception"] for r in rows} == {"truth"} and {r["cloud_points"] for r in rows} == {"0"}
    camera_rows = _rows(camera_out)
    assert [r["yaw"] for r in rows] == [r["yaw"] for r in camera_rows]  # the same scenes
    text = result.report.read_text()
    assert "## The cost of perception" in text
    ok_cam = sum(r["success"] == "1" for r in camera_rows)
    ok_tru = sum(r["success"] == "1" for r in rows)
    assert f"with the camera: **{ok_cam} of 2" in text and f"with the ground truth: **{ok_tru} of 2" in text
