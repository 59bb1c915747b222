import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import vmgrasp


def run(*args, cwd=None):
    """The CLI through its entry point (``python -m vmgrasp`` runs the same ``main``), so
    these tests run whether or not the ``vmgrasp`` script is on PATH."""
    return subprocess.run([sys.executable, "-m", "vmgrasp", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=300)  # fmt: skip


def test_plan_cylinder_defaults(tmp_path):
    out = tmp_path / "plan.json"
    r = run("plan", "cylinder", "--diameter", "0.05", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "grasp: medium_wrap on cylinder" in r.stdout
    assert "final gap" in r.stdout
    plan = vmgrasp.load_plan(out)
    assert plan.grasp == "medium_wrap"


def test_plan_sphere_json_with_pose_and_param(tmp_path):
    r = run(
        "plan",
        "sphere",
        "--diameter",
        "0.07",
        "--position",
        "0.1,0,0.2",
        "--orientation",
        "z:30",
        "--param",
        "c1=0.25",
        "--json",
    )
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    assert summary["grasp"] == "power_sphere"
    assert summary["template"]["position"] == [0.1, 0.0, 0.2]
    assert set(summary["final_gap_mm"]) >= {"thdistal", "ffdistal"}


@pytest.mark.parametrize(
    "args, message",
    [
        (["plan", "cylinder", "--diameter", "-0.05"], "error: cylinder diameter must be positive"),
        (["plan", "cylinder", "--diameter", "nan"], "error: cylinder diameter must be finite"),
        (["plan", "cylinder", "--diameter", "0.5"], "outside what the hand can grasp"),
        (["plan", "sphere", "--param", "bogus=1"], "error: unknown parameter 'bogus'"),
        (["plan", "sphere", "--param", "k0"], "error: --param expects NAME=VALUE"),
        (["plan", "cylinder", "--position", "1,2"], "error: --position needs 3"),
        (["plan", "cylinder", "--orientation", "q:30"], "error: unknown rotation axis 'q'"),
        (["plan", "box", "--thickness", "0.08"], "error: box thickness 0.08 m is outside"),
        (["plan", "sphere", "--rrd", "/nonexistent-dir/x.rrd"], "error: directory /nonexistent-dir does not exist"),
        (["plan", "cone"], "error: No such command 'cone'"),
        (["plan", "cylinder", "--diamter", "0.05"], "error: No such option: --diamter (Possible options: --diameter)"),
        (["plan", "cylinder", "--diameter", "abc"], "error: Invalid value for '--diameter'"),
        (["plan", "cylinder", "--position", "1e300,0,0"], "error: cylinder position (1e+300, 0.0, 0.0) m is more than"),
        (["plan", "cylinder", "--param", "k0=0"], "error: the hand never reached the template"),
        (["plan", "box", "--pregrasp", "face_gap=0.5"], "error: pre-grasp face_gap=0.5 is out of range"),
        (["plan", "box", "--pregrasp", "gap=1"], "error: unknown LateralPinchPregrasp field 'gap'"),
        (["plan", "box", "--grasp", "medium_wrap"], "error: grasp type medium_wrap plans for a cylinder, not a box"),
        (
            ["plan", "sphere", "--param", "k_obj=1e5", "--param", "timestep=0.01", "--param", "c_max=0"],
            "error: the planning simulation went unstable",
        ),
    ],
)
def test_bad_input_exits_2_without_writing(tmp_path, args, message):
    out = tmp_path / "plan.json"
    extra = ["--out", str(out)] if args[1] != "cone" else []
    r = run(*args, *extra)
    assert r.returncode == 2
    assert message in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr
    assert not out.exists() and not list(tmp_path.iterdir())
    assert list(tmp_path.iterdir()) == []


def test_plan_writes_rerun_recording(tmp_path):
    rrd = tmp_path / "plan.rrd"
    r = run("plan", "cylinder", "--diameter", "0.04", "--rrd", str(rrd))
    assert r.returncode == 0, r.stderr
    assert rrd.stat().st_size > 0 and f"Rerun recording written to {rrd}" in r.stdout


def test_plan_box(tmp_path):
    r = run("plan", "box", "--thickness", "0.02", "--width", "0.06", "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["grasp"] == "lateral_pinch"


def test_export_mjcf_loads_in_mujoco(tmp_path):
    import mujoco

    path = tmp_path / "model.xml"
    r = run("export-mjcf", "cylinder", "--diameter", "0.04", "-o", str(path))
    assert r.returncode == 0, r.stderr
    model = mujoco.MjModel.from_xml_path(str(path))
    assert model.nkey == 1 and model.nu == 14


def test_plan_and_evaluate(tmp_path):
    out = tmp_path / "plan.json"
    r = run("plan", "sphere", "--diameter", "0.07", "--out", str(out), "--evaluate")
    assert r.returncode == 0, r.stderr
    assert "lift: SUCCESS" in r.stdout
    r = run("evaluate", str(out), "--diameter", "0.06", "--offset", "0,0.01,0", "--rotate", "z:10", "--json")
    assert r.returncode == 0, r.stderr
    result = json.loads(r.stdout)
    assert result["object"]["diameter"] == 0.06 and result["protocol"] == "lift"
    # the command passes the object's size and pose on exactly: the library gives the same outcome
    plan = vmgrasp.load_plan(out)
    obj = vmgrasp.object_from_template(plan.template, sizes={"diameter": 0.06}, offset=(0, 0.01, 0),
                                       rotations=(("z", 10.0),))  # fmt: skip
    direct = vmgrasp.evaluate(plan, obj)
    assert (result["status"], result["reason"]) == (direct.status, direct.reason)
    assert result["height_gained"] == pytest.approx(direct.height_gained, abs=1e-12)


def test_the_judge_looks_at_an_object_too_large_for_the_hand(tmp_path):
    # a 14 cm sphere is beyond the sphere template's 12 cm, but as an object the judge says no, it does not refuse
    out = tmp_path / "plan.json"
    assert run("plan", "sphere", "--diameter", "0.07", "--out", str(out)).returncode == 0
    r = run("evaluate", str(out), "--diameter", "0.14", "--json")
    assert r.returncode == 0, r.stderr
    outcome = json.loads(r.stdout)
    assert outcome["success"] is False and outcome["status"] in ("invalid", "failure")


def test_failed_grasp_exits_0(tmp_path):
    out = tmp_path / "plan.json"
    assert run("plan", "cylinder", "--out", str(out)).returncode == 0
    r = run("evaluate", str(out), "--offset", "0.06,0,0")
    assert r.returncode == 0 and "lift: FAILURE" in r.stdout


@pytest.mark.parametrize(
    "args, message",
    [
        (["--diameter", "-0.02"], "error: cylinder diameter must be positive"),
        (["--thickness", "0.01"], "error: unknown cylinder size 'thickness'"),
        (["--protocol", "wobble"], "error: unknown protocol 'wobble'"),
        (["--rotate", "z"], "error: --rotate expects AXIS:DEG"),
        (["--offset", "1,2"], "error: --offset needs 3"),
        (["--diameter", "3"], "error: cylinder diameter 3.0 m is larger than an object's limit of 1 m"),
    ],
)
def test_evaluate_bad_input(tmp_path, args, message):
    out = tmp_path / "plan.json"
    assert run("plan", "cylinder", "--out", str(out)).returncode == 0
    r = run("evaluate", str(out), *args)
    assert r.returncode == 2 and message in r.stderr


def test_evaluate_malformed_plan(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "vmgrasp.plan/1"}')
    r = run("evaluate", str(bad))
    assert r.returncode == 2 and "missing field" in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_sweep_quick_cli(tmp_path):
    out = tmp_path / "sweep"
    r = run("sweep", "size", "--quick", "--grasp", "power_sphere", "--out", str(out), "--workers", "2")
    assert r.returncode == 0, r.stderr
    assert (out / "results.csv").exists() and (out / "size_tolerance.png").exists() and (out / "report.md").exists()
    assert "tolerance" in r.stdout


@pytest.mark.parametrize(
    "args, message",
    [
        (["sweep", "sizes", "--out", "x"], "error: unknown sweep 'sizes'"),
        (["sweep", "size", "--out", "x", "--grasp", "fist"], "error: unknown grasp type 'fist'"),
        (["sweep", "size", "--out", "x", "--protocol", "wobble"], "error: unknown protocol 'wobble'"),
    ],
)
def test_sweep_bad_input(tmp_path, args, message):
    r = run(*args, cwd=tmp_path)
    assert r.returncode == 2 and message in r.stderr
    assert not (tmp_path / "x" / "results.csv").exists()


def test_readme_python_example_runs_as_written(tmp_path):
    """The README's Python block, run from the checkout (as a user who cloned it would)."""
    root = Path(__file__).resolve().parents[1]
    text = (root / "README.md").read_text()
    code = text.split("```python\n")[1].split("```")[0]
    script = tmp_path / "example.py"
    script.write_text(f"import os\nos.chdir({str(tmp_path)!r})\n" + code)
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, cwd=root, timeout=600,
                       env={"PYTHONPATH": str(root), "PATH": "/usr/bin:/bin"})  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert r.stdout.split()[0] == "success"  # a 4.5 cm cylinder 5 mm off is held by the 5 cm plan
    assert (tmp_path / "plan.json").is_file()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--out", "{tmp}"], "is a folder; give a file name"),
        (["--out", ""], "is a folder; give a file name"),
        (["--rrd", "{tmp}"], "is a folder; give a file name"),
        (["--out", "/proc/version/plan.json"], "/proc/version is not a directory"),
        (["--rrd", "/proc/plan.rrd"], "error: cannot write to /proc"),
    ],
)
def test_unusable_output_paths_are_refused_before_planning(tmp_path, args, message):
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    r = run("plan", "sphere", *args)
    assert r.returncode == 2 and message in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr
    assert "grasp:" not in r.stdout  # refused before any planning
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"\x89PNG\r\n\x1a\n\x00\x00binary", "not UTF-8 text"),
        (b"[" * 100000 + b"]" * 100000, "nested too deeply"),
    ],
)
def test_unreadable_plan_files_are_refused(tmp_path, content, message):
    path = tmp_path / "plan.json"
    path.write_bytes(content)
    r = run("evaluate", str(path))
    assert r.returncode == 2 and message in r.stderr and r.stderr.count("\n") == 1, r.stderr


def test_a_plan_whose_grasp_does_not_match_its_template_is_refused(tmp_path):
    out = tmp_path / "plan.json"
    assert run("plan", "box", "--out", str(out)).returncode == 0
    data = json.loads(out.read_text())
    data["grasp"] = "medium_wrap"
    out.write_text(json.dumps(data))
    for command in ("evaluate", "replan"):
        r = run(command, str(out))
        assert r.returncode == 2, r.stderr
        assert "grasp type medium_wrap plans for a cylinder, but the template is a box" in r.stderr


def test_concurrent_recordings_to_one_file_stay_whole(tmp_path):
    """Three plans recording to the same file at once: each writes its own temporary file
    beside the target and renames it into place, so the survivor is one whole recording."""
    chunk = pytest.importorskip("rerun.chunk")
    target = tmp_path / "same.rrd"
    cmd = [sys.executable, "-m", "vmgrasp", "plan", "box", "--rrd", str(target)]
    procs = [subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True) for _ in range(3)]
    for p in procs:
        _, err = p.communicate(timeout=300)
        assert p.returncode == 0, err
    assert [f.name for f in tmp_path.iterdir()] == ["same.rrd"]  # no temporary file left
    entities = {c.entity_path for c in chunk.RrdReader(str(target)).store().stream()}
    assert {"/world/template/shape", "/world/terminals", "/world/elements/contractive"} <= entities


def test_view_records_to_a_temporary_file_and_starts_the_viewer(tmp_path):
    """--view without --rrd writes the recording to a fresh temporary folder (never the
    user's) and starts the viewer; on a machine without a display the viewer exits at
    once, which is said, and the plan still succeeds."""
    r = run("plan", "box", "--view", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    line = next(x for x in r.stdout.splitlines() if x.startswith("Rerun recording written to "))
    path = Path(line.removeprefix("Rerun recording written to ").split(" (open with")[0])
    assert path.is_file() and path.suffix == ".rrd" and path.parent != tmp_path
    assert "Rerun viewer started on" in r.stdout or "the Rerun viewer exited at once" in r.stderr
    assert not list(tmp_path.iterdir())
    shutil.rmtree(path.parent)


def test_a_plan_without_outputs_says_how_to_keep_it(tmp_path):
    r = run("plan", "box", cwd=tmp_path)
    assert r.returncode == 0 and "nothing written: add --out plan.json" in r.stdout
    assert not list(tmp_path.iterdir())


def test_help_shows_units_and_defaults():
    r = run("plan", "cylinder", "--help")
    text = " ".join(r.stdout.split())  # the help wraps at the terminal's width
    assert r.returncode == 0
    assert "Cylinder diameter [m], 0.015 to 0.085. [default: 0.05]" in text
    assert "Template centre x,y,z [m] in the world." in text
