"""The evaluation backends (vmgrasp.sweeps.backends): threads and a local Ray instance give
the same table (sweeps, object runs, pipeline batches), and an interrupted Ray sweep or
object run resumes."""

import csv
import subprocess
import sys

import pytest

from vmgrasp.errors import ParameterError, UnknownNameError
from vmgrasp.sweeps import runner as runner_module
from vmgrasp.sweeps import sweep
from vmgrasp.sweeps.backends import TRIAL_BACKENDS, check_backend
from vmgrasp.sweeps.object_run import Jitter, run_objects
from vmgrasp.sweeps.pipeline_run import run_pipeline
from vmgrasp.sweeps.table import PHYSICS_FILE, SweepError, check_physics

pytest.importorskip("ray")

VERSION_COLUMNS = {"vmgrasp_version", "mujoco_version"}


def _rows(path):
    return [{k: v for k, v in r.items() if k not in VERSION_COLUMNS} for r in csv.DictReader(open(path))]


@pytest.fixture(scope="module")
def threads_table(tmp_path_factory):
    out = tmp_path_factory.mktemp("threads")
    return _rows(sweep("all", out, quick=True, grasp_names=("lateral_pinch",), workers=2).results)


def test_ray_gives_the_threads_table(threads_table, tmp_path):
    result = sweep("all", tmp_path, quick=True, grasp_names=("lateral_pinch",), workers=2, backend="ray")
    rows = _rows(result.results)
    assert len(rows) == len(threads_table) > 5
    assert rows == threads_table  # every outcome and measurement, trial by trial


def test_an_interrupted_ray_sweep_resumes(threads_table, tmp_path, monkeypatch):
    monkeypatch.setattr(runner_module, "BATCH", 1)  # batches of one trial per worker: several batches

    def stop(done, total):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sweep("all", tmp_path, quick=True, grasp_names=("lateral_pinch",), workers=2, backend="ray", on_progress=stop)
    kept = _rows(tmp_path / "results.csv")
    assert 0 < len(kept) < len(threads_table)  # the first batch was appended before the interruption
    result = sweep("all", tmp_path, quick=True, grasp_names=("lateral_pinch",), workers=2, backend="ray")
    rows = _rows(result.results)
    assert rows == threads_table
    assert all(r in rows for r in kept)


def test_bad_backends_are_refused_before_anything_is_written(tmp_path):
    with pytest.raises(UnknownNameError, match="unknown backend 'dask'; known: threads, ray, warp"):
        check_backend("dask", 2)
    with pytest.raises(ParameterError, match="--ray-address is for the ray backend"):
        check_backend("threads", 2, "auto")
    with pytest.raises(ParameterError, match="workers must be 1 to 4096 for the ray backend"):
        check_backend("ray", 0)
    never = tmp_path / "never"
    r = subprocess.run([sys.executable, "-m", "vmgrasp", "sweep", "pose", "--out", str(never), "--backend", "dask"],
                       capture_output=True, text=True, timeout=120)  # fmt: skip
    assert r.returncode == 2
    assert r.stderr.strip().splitlines() == ["error: unknown backend 'dask'; known: threads, ray, warp"]
    assert not never.exists()


def test_an_unreachable_cluster_is_one_error_and_leaves_no_folder(tmp_path, monkeypatch):
    monkeypatch.delenv("RAY_ADDRESS", raising=False)
    never = tmp_path / "never"
    with pytest.raises(ParameterError, match="could not start or reach the Ray cluster at auto"):
        sweep("pose", never, quick=True, grasp_names=("lateral_pinch",), backend="ray", ray_address="auto")
    assert not never.exists()


OBJECTS = ["ycb_apple", "ycb_gelatin_box", "ycb_tomato_soup_can"]


@pytest.fixture(scope="module")
def threads_objects(tmp_path_factory):
    out = tmp_path_factory.mktemp("objects_threads")
    return _rows(run_objects(out, only=OBJECTS, jitter=Jitter(count=1), workers=2).folder / "results.csv")


def test_an_object_run_on_ray_gives_the_threads_table(threads_objects, tmp_path):
    result = run_objects(tmp_path, only=OBJECTS, jitter=Jitter(count=1), workers=2, backend="ray")
    rows = _rows(tmp_path / "results.csv")
    assert [r["trial_id"] for r in rows] == [f"{n}/{t}" for n in OBJECTS for t in (0, 1)]  # sorted at the end
    assert rows == threads_objects
    assert "| ycb_apple | " in result.report.read_text()


def test_an_interrupted_ray_object_run_resumes(threads_objects, tmp_path):
    def stop(done, total, name):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):  # stopped when the first object's rows are in
        run_objects(tmp_path, only=OBJECTS, jitter=Jitter(count=1), workers=2, backend="ray", on_progress=stop)
    kept = _rows(tmp_path / "results.csv")
    assert len(kept) == 2 and all(r in threads_objects for r in kept)
    calls = []
    run_objects(tmp_path, only=OBJECTS, jitter=Jitter(count=1), workers=2, backend="ray",
                on_progress=lambda *a: calls.append(a))  # fmt: skip
    assert calls[0] == (1, 3, "1 done before")  # the finished object is not run again
    assert [c[0] for c in calls] == [1, 2, 3]
    assert _rows(tmp_path / "results.csv") == threads_objects


def test_a_pipeline_batch_on_ray_gives_the_rows_of_one_process(tmp_path):
    here = run_pipeline(tmp_path / "here", objects=OBJECTS[:2], trials=1, seed=1, workers=1)
    ray = run_pipeline(tmp_path / "ray", objects=OBJECTS[:2], trials=1, seed=1, workers=2, backend="ray")
    same = [k for k in here.rows[0] if k not in {"seconds", *VERSION_COLUMNS}]
    assert [[r[k] for k in same] for r in ray.rows] == [[r[k] for k in same] for r in here.rows]
    assert [r["trial_id"] for r in ray.rows] == ["ycb_apple/0", "ycb_gelatin_box/0"]


def test_the_warp_backend_is_for_sweeps_and_needs_its_extra(tmp_path, monkeypatch):
    with pytest.raises(ParameterError, match="--ray-address is for the ray backend"):
        check_backend("warp", 2, "auto")
    with pytest.raises(ParameterError, match="workers must be 1 to 4096 for the warp backend"):
        check_backend("warp", 0)
    with pytest.raises(ParameterError, match="the warp backend evaluates sweeps .*this command takes threads or ray"):
        check_backend("warp", 2, kinds=TRIAL_BACKENDS)
    for command in (["objects", "run"], ["pipeline", "run"], ["compare", "objects"]):
        never = tmp_path / "never"
        r = subprocess.run([sys.executable, "-m", "vmgrasp", *command, "--out", str(never), "--backend", "warp"],
                           capture_output=True, text=True, timeout=120)  # fmt: skip
        assert r.returncode == 2, command
        assert r.stderr.strip().splitlines() == [
            "error: the warp backend evaluates sweeps (vmgrasp sweep, vmgrasp compare pose|size|all); "
            "this command takes threads or ray"
        ], command
        assert not never.exists()
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "mujoco_warp" else real(name, *a))
    with pytest.raises(ParameterError, match=r"the warp backend needs mujoco-warp: pip install '\.\[gpu\]'"):
        check_backend("warp", 2)

    from vmgrasp.execution import warp_runner
    from vmgrasp.sweeps.backends import WarpBackend

    def bad_device():
        raise ValueError("Invalid device identifier 'cuda:7'")

    monkeypatch.setattr(warp_runner, "default_device", bad_device)  # a bad VMGRASP_WARP_DEVICE, say
    with pytest.raises(ParameterError, match="the warp backend cannot start: Invalid device identifier 'cuda:7'"):
        WarpBackend(2)


def test_a_folder_keeps_one_simulators_verdicts(tmp_path):
    """MuJoCo Warp's float32 verdicts never join C MuJoCo's in one results table."""
    c_folder, warp_folder = tmp_path / "c", tmp_path / "warp"
    c_folder.mkdir()
    warp_folder.mkdir()
    check_physics(c_folder, "mujoco", has_rows=False)
    assert not (c_folder / PHYSICS_FILE).exists()  # C MuJoCo's folders stay as they were
    with pytest.raises(SweepError, match="holds trials judged by mujoco; use another --out for mujoco-warp"):
        check_physics(c_folder, "mujoco-warp", has_rows=True)
    check_physics(warp_folder, "mujoco-warp", has_rows=False)
    assert (warp_folder / PHYSICS_FILE).read_text() == "mujoco-warp\n"
    check_physics(warp_folder, "mujoco-warp", has_rows=True)  # its own resume
    with pytest.raises(SweepError, match="holds trials judged by mujoco-warp; use another --out for mujoco"):
        check_physics(warp_folder, "mujoco", has_rows=True)


def test_object_and_pipeline_commands_refuse_a_bad_backend_before_writing(tmp_path):
    for command in (["objects", "run"], ["pipeline", "run"], ["compare", "objects"]):
        never = tmp_path / "never"
        r = subprocess.run([sys.executable, "-m", "vmgrasp", *command, "--out", str(never), "--backend", "dask"],
                           capture_output=True, text=True, timeout=120)  # fmt: skip
        assert r.returncode == 2, command
        assert r.stderr.strip().splitlines() == ["error: unknown backend 'dask'; known: threads, ray, warp"], command
        assert not never.exists()
