"""The everyday-object run (vmgrasp.sweeps.object_run): jittered placements, the majority
rule, resumption, the report and the command's errors."""

from __future__ import annotations

import csv
import subprocess
import sys

import numpy as np
import pytest
import trimesh

from vmgrasp.execution import RealObject
from vmgrasp.poses import Pose
from vmgrasp.sweeps.object_report import CAUSES, cause_of, held_by_object
from vmgrasp.sweeps.object_run import Jitter, jittered, run_objects, tuning_subset
from vmgrasp.templates import Sphere


def test_jitter_offsets_are_seeded_bounded_and_start_nominal():
    jitter = Jitter(count=6, shift=0.01, yaw=15.0)
    a = jitter.offsets("ycb_apple", 0)
    assert a == jitter.offsets("ycb_apple", 0) and a != jitter.offsets("ycb_apple", 1)
    assert a != jitter.offsets("ycb_orange", 0)
    assert a[0] == (0.0, 0.0, 0.0) and len(a) == 7
    arr = np.array(a[1:])
    assert np.all(np.abs(arr[:, :2]) <= 0.01) and np.all(np.abs(arr[:, 2]) <= 15.0)


def test_a_jitter_turns_the_object_about_the_vertical_through_the_template_centre():
    real = RealObject(shape=Sphere(diameter=0.05, pose=Pose((0.1, 0.0, 0.3))))
    moved = jittered(real, (0.0, 0.0, 0.0), 0.01, 0.02, 90.0)
    # (0.1, 0, 0.3) turned 90 deg about z through the origin is (0, 0.1, 0.3); then shifted
    assert moved.pose.position == pytest.approx((0.01, 0.12, 0.3), abs=1e-12)
    assert moved.support is None and moved.density == real.density


def test_the_tuning_subset_is_every_fourth_shipped_object():
    from vmgrasp import objects

    names = objects.names()
    assert tuning_subset() == names[::4] and len(tuning_subset()) == 20


def _row(success: str, status: str, reason: str, gained: str = "0", shakes: str = "") -> dict[str, str]:
    return {"success": success, "status": status, "reason": reason, "height_gained": gained, "shakes_passed": shakes}


@pytest.mark.parametrize(
    ("row", "cause"),
    [
        (_row("1", "success", ""), None),
        (_row("0", "failure", "no fitted template is within what the hand can grasp (the best, ...)"), CAUSES[0]),
        (_row("0", "invalid", "the open hand starts inside: rh_lfdistal_c in support_table by 2.0 mm"), CAUSES[1]),
        (_row("0", "invalid", "no plan: the planning simulation diverged"), CAUSES[2]),
        (_row("0", "failure", "the object rose 0.2 cm of the 10 cm lift", "0.002"), CAUSES[3]),
        (_row("0", "failure", "the object rose 6.0 cm of the 10 cm lift", "0.06"), CAUSES[4]),
        (_row("0", "unstable", "object speed 9 m/s"), CAUSES[6]),
    ],
)
def test_failures_are_counted_by_cause(row, cause):
    assert cause_of(row) == cause


def test_an_object_is_held_when_a_strict_majority_of_its_trials_succeed():
    rows = [{"object": "a", **_row(s, "success" if s == "1" else "failure", "", "0.1")} for s in "11100"]
    rows += [{"object": "b", **_row(s, "success" if s == "1" else "failure", "", "0.1")} for s in "1100"]
    per = held_by_object(rows)
    assert per["a"]["held"] and per["a"]["ok"] == 3
    assert not per["b"]["held"]  # 2 of 4 is no majority


def _user_objects(folder):
    folder.mkdir()
    ball = trimesh.creation.icosphere(subdivisions=3, radius=0.035)
    ball.apply_translation((0, 0, 0.035))
    ball.export(folder / "ball.stl")
    can = folder / "can"
    can.mkdir()
    piece = trimesh.creation.cylinder(radius=0.03, height=0.12, sections=48)
    piece.apply_translation((0, 0, 0.06))
    piece.export(can / "collision.obj")
    return folder


def test_an_object_run_resumes_and_reports(tmp_path):
    objs = _user_objects(tmp_path / "mine")
    out = tmp_path / "run"
    first = run_objects(out, objects_dir=objs, jitter=Jitter(count=2), workers=1)
    rows = list(csv.DictReader((out / "results.csv").open()))
    assert [r["trial_id"] for r in rows] == ["ball/0", "ball/1", "ball/2", "can/0", "can/1", "can/2"]
    assert {r["subset"] for r in rows} == {"user"}
    per = held_by_object(first.rows)
    assert per["ball"]["held"] and per["can"]["held"], [r["reason"] for r in first.rows]
    report = first.report.read_text()
    assert "all objects: **2 of 2 (100.0 %)**" in report and "| ball | " in report
    assert (out / "contact_sheet.png").stat().st_size > 1000
    # interrupted after the first object: its rows stay, the rest is run again
    text = (out / "results.csv").read_text().splitlines()
    (out / "results.csv").write_text("\n".join(text[:4]) + "\n" + text[4][:10])  # a torn last line
    again = run_objects(out, objects_dir=objs, jitter=Jitter(count=2), workers=1)
    assert [r["trial_id"] for r in again.rows] == [r["trial_id"] for r in rows]
    assert [r["status"] for r in again.rows] == [r["status"] for r in rows]


def test_an_object_named_twice_runs_once(tmp_path):
    objs = _user_objects(tmp_path / "mine")
    result = run_objects(tmp_path / "run", objects_dir=objs, only=["ball", "ball"], jitter=Jitter(count=0), workers=1)
    assert [r["trial_id"] for r in result.rows] == ["ball/0"]
    assert len(list(csv.DictReader((tmp_path / "run" / "results.csv").open()))) == 1


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--objects", "does/not/exist"], "error: no folder of objects at does/not/exist"),
        (["--jitters", "-1"], "error: --jitters must be 0 to 50"),
        (["--protocol", "wobble"], "error: unknown protocol"),
        (["--object", "no_such_thing"], "error: unknown object"),
    ],
)
def test_objects_run_refuses_bad_input_with_one_line(tmp_path, args, message):
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "vmgrasp", "objects", "run", "--out", str(out), *args],
                       capture_output=True, text=True, timeout=120, cwd=tmp_path)  # fmt: skip
    assert r.returncode == 2
    assert r.stderr.strip().startswith(message), r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr
    assert not out.exists() or not any(out.iterdir())
