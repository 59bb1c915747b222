"""Property-based tests of the input contract: whatever the command line or a plan file
holds, the answer is a result (exit 0) or one line ``error: ...`` with exit 2; never a
traceback, and nothing left on disk by a refused command.

The regular suite runs a small deterministic sample (VMGRASP_FUZZ_EXAMPLES, default 40 per
property); ``python benchmarks/fuzz.py`` runs thousands. The CLI runs in-process with the
expensive steps replaced by fast stand-ins that keep the real input checks (the planner's
model is still built and checked; only its stepping and the physical evaluation are
skipped), so that each example takes milliseconds.
"""

import contextlib
import io
import json
import os
import sys
import tempfile
from pathlib import Path

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import vmgrasp  # noqa: E402
from vmgrasp.errors import VmgraspError  # noqa: E402
from vmgrasp.plan_file import Plan  # noqa: E402

EXAMPLES = int(os.environ.get("VMGRASP_FUZZ_EXAMPLES", "40"))
FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    derandomize=EXAMPLES <= 100,
    database=None,  # no example database written into the checkout
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)

VALUES = [
    "", "0", "-1", "0.05", "0.02", "0.07", "0.004", "nan", "inf", "-inf", "1e300", "-1e-300", "abc", "x:30",
    "z:30,x:-10", "q:5", "1,2,3", "1,2", "0,0,0", "0.1,0,0.2", "1,0,0,0", "0,0,0,0", "k0=0.06", "c1=0.12",
    "bogus=1", "=", "k0", "max_time=1e9", "face_gap=0.009", "index_posture.rh_FFJ3=1.4", "thumb_grid.rh_THJ1=0,0.25",
    "axis_height=0.09", "centre_x=0.5", "lift", "shake6", "wobble", "medium_wrap", "power_sphere", "lateral_pinch",
    "fist", "{tmp}/out.json", "{tmp}/sub/out.json", "{tmp}", "{tmp}/out.rrd", "/proc/x.json", "/nonexistent/x",
    "{plan}", "{bad}", "{toml}", "size", "pose", "all", "100000", "2", "-3", "é", "\x00",
]  # fmt: skip
OPTIONS = {
    "plan": ["--diameter", "--height", "--thickness", "--width", "--length", "--grasp", "--position", "--orientation",
             "--param", "--pregrasp", "--pregrasp-file", "--out", "-o", "--rrd", "--json", "--evaluate", "--protocol",
             "--bogus"],
    "export-mjcf": ["--diameter", "--thickness", "--out", "-o", "--output", "--param", "--pregrasp", "--position"],
    "evaluate": ["--diameter", "--height", "--thickness", "--width", "--length", "--offset", "--rotate", "--protocol",
                 "--density", "--friction", "--json"],
    "replan": ["--out", "--json"],
    "sweep": ["--out", "--grasp", "--protocol", "--workers", "--quick", "--seed"],
    "grasps": ["--markdown"],
}  # fmt: skip
FLAGS = {"--json", "--evaluate", "--quick", "--markdown"}
HEADS = {
    "plan": [["plan", k] for k in ("cylinder", "sphere", "box", "cone")] + [["plan"]],
    "export-mjcf": [["export-mjcf", k] for k in ("cylinder", "sphere", "box")],
    "evaluate": [["evaluate", "{plan}"], ["evaluate", "{bad}"], ["evaluate", "{tmp}"], ["evaluate", "/nonexistent"]],
    "replan": [["replan", "{plan}"], ["replan", "{bad}"]],
    "sweep": [["sweep", w] for w in ("size", "pose", "params", "all", "bogus")],
    "grasps": [["grasps"], ["grasps", "power_sphere"], ["grasps", "fist"]],
}


@st.composite
def command_lines(draw):
    command = draw(st.sampled_from(sorted(HEADS)))
    args = list(draw(st.sampled_from(HEADS[command])))
    for _ in range(draw(st.integers(0, 5))):
        option = draw(st.sampled_from(OPTIONS[command]))
        args.append(option)
        if option not in FLAGS and draw(st.integers(0, 9)) > 0:
            args.append(draw(st.sampled_from(VALUES)))
    return args


@pytest.fixture(scope="module")
def fast_cli(tmp_path_factory):
    """The CLI with the planner's stepping, the physical evaluation and the sweep's trials
    replaced by fast stand-ins that keep the real input checks."""
    from vmgrasp import execution, planning
    from vmgrasp.outcome import Outcome
    from vmgrasp.planning.coupled_model import build_coupled_model
    from vmgrasp.planning.planner import resolve_grasp, resolve_params
    from vmgrasp.sweeps import run as sweep_run

    real_plan_run = planning.plan_run
    runs = {}

    def plan_run(template, *, grasp=None, params=None, overrides=None, pregrasp=None, backend="native", planner="vmc",
                 variant=0):
        entry = resolve_grasp(template, grasp)
        build_coupled_model(template, entry, resolve_params(entry, params, overrides), entry.pregrasp_from(pregrasp))
        if entry.name not in runs:
            runs[entry.name] = real_plan_run(entry.template())
        return runs[entry.name]

    def evaluate(plan, obj=None, *, protocol="lift"):
        return Outcome(protocol=execution.get_protocol(protocol).name, status="success")

    saved = (planning.plan_run, execution.evaluate, sweep_run.run_sweep)
    planning.plan_run, execution.evaluate = plan_run, evaluate
    sweep_run.run_sweep = lambda *args, **kwargs: None
    folder = tmp_path_factory.mktemp("fuzz_inputs")
    plan = real_plan_run(vmgrasp.FlatBox()).plan
    files = {"plan": plan.save(folder / "plan.json"), "bad": folder / "bad.json", "toml": folder / "pre.toml"}
    files["bad"].write_text('{"format": "vmgrasp.plan/1", "times": [0, 1]}')
    files["toml"].write_text("face_gap = 0.009\n")
    yield files
    planning.plan_run, execution.evaluate, sweep_run.run_sweep = saved


def _run_cli(args):
    from vmgrasp.cli.app import main

    out, err = io.StringIO(), io.StringIO()
    argv = sys.argv
    sys.argv = ["vmgrasp", *args]
    code = 0
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            main()
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    finally:
        sys.argv = argv
    return code, out.getvalue(), err.getvalue()


@FUZZ
@given(command_lines())
def test_command_line_answers_with_a_result_or_one_error_line(fast_cli, args):
    with tempfile.TemporaryDirectory() as tmp:
        subs = {"{tmp}": tmp, "{plan}": str(fast_cli["plan"]), "{bad}": str(fast_cli["bad"]),
                "{toml}": str(fast_cli["toml"])}  # fmt: skip
        real = []
        for a in args:
            for key, value in subs.items():
                a = a.replace(key, value)
            real.append(a)
        cwd = os.getcwd()
        os.chdir(tmp)
        try:
            code, out, err = _run_cli(real)
        finally:
            os.chdir(cwd)
        assert "Traceback" not in err + out, (real, err)
        assert code in (0, 2), (real, code, err)
        if code == 2:
            assert err.startswith("error: ") and err.count("\n") == 1, (real, err)
            assert not os.listdir(tmp), (real, os.listdir(tmp))  # a refused command leaves nothing


def _json_values():
    return st.recursive(
        st.none() | st.booleans() | st.integers(-(10**12), 10**12) | st.floats(allow_nan=True) | st.text(max_size=8),
        lambda children: st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=6), children, max_size=4),
        max_leaves=12,
    )


@pytest.fixture(scope="module")
def plan_data(tmp_path_factory):
    path = vmgrasp.plan(vmgrasp.Sphere(diameter=0.07)).save(tmp_path_factory.mktemp("fuzz_plan") / "plan.json")
    return json.loads(path.read_text())


def _corrupt(data, draw):
    """Replace, delete or truncate one field at a random depth."""
    node, key = data, None
    for _ in range(draw(st.integers(1, 3))):
        if isinstance(node, dict) and node:
            key = draw(st.sampled_from(sorted(node)))
        elif isinstance(node, list) and node:
            key = draw(st.integers(0, len(node) - 1))
        else:
            break
        if isinstance(node[key], dict | list) and draw(st.booleans()):
            node = node[key]
            key = None
        else:
            break
    if key is None:
        return
    action = draw(st.sampled_from(["replace", "delete", "truncate"]))
    if action == "delete":
        del node[key]
    elif action == "truncate" and isinstance(node[key], list):
        node[key] = node[key][: draw(st.integers(0, 3))]
    else:
        node[key] = draw(_json_values())


@FUZZ
@given(st.data())
def test_corrupted_plan_files_load_or_are_refused_in_one_line(plan_data, data):
    corrupted = json.loads(json.dumps(plan_data))
    for _ in range(data.draw(st.integers(1, 3))):
        _corrupt(corrupted, data.draw)
    try:
        plan = Plan.from_dict(corrupted, source="plan.json")
    except VmgraspError as exc:
        assert "\n" not in str(exc) and str(exc).startswith("plan.json: ")
        return
    assert plan.q.shape == (len(plan.times), 24)  # what loads is a usable plan


@FUZZ
@given(st.binary(max_size=2000), st.integers(0, 200000))
def test_damaged_plan_file_bytes_are_refused_in_one_line(plan_data, noise, cut):
    text = json.dumps(plan_data).encode()
    blob = text[: cut % (len(text) + 1)] + noise
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "plan.json"
        path.write_bytes(blob)
        try:
            Plan.load(path)
        except VmgraspError as exc:
            assert "\n" not in str(exc)
