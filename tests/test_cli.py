import json
import subprocess
import sys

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
        (["plan", "cone"], "No such command 'cone'"),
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
    if message.startswith("error:"):
        assert len(r.stderr.strip().splitlines()) == 1
    assert not out.exists()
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
    assert result["status"] in ("success", "failure", "invalid", "unstable")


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
    from pathlib import Path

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
