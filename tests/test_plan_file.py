import json

import numpy as np
import pytest

import vmgrasp
from vmgrasp.errors import PlanFileError
from vmgrasp.plan_file import FORMAT, Plan


def test_roundtrip(plan_of, tmp_path):
    plan = plan_of("cylinder", 0.05)
    path = plan.save(tmp_path / "p.json")
    data = json.loads(path.read_text())
    assert data["format"] == FORMAT == "vmgrasp.plan/1"
    assert data["template"]["kind"] == "cylinder" and data["template"]["diameter"] == 0.05
    assert len(data["positions"]) == len(data["times"])
    loaded = vmgrasp.load_plan(path)
    np.testing.assert_allclose(loaded.q, plan.q, atol=1e-9)
    assert loaded.template == plan.template
    assert loaded.params == plan.params
    assert loaded.diagnostics.final_gap == pytest.approx(plan.diagnostics.final_gap)
    # the held wrist angles travel with the file: they place the forearm when evaluated
    assert loaded.wrist() == pytest.approx({"rh_WRJ2": 0.17, "rh_WRJ1": 0.0}, abs=1e-9)
    assert data["controller"]["positions"][0][data["controller"]["joint_names"].index("rh_WRJ2")] == pytest.approx(0.17)


def test_controller_columns_hold_j0(plan_of, tmp_path):
    plan = plan_of("sphere", 0.07)
    data = json.loads(plan.save(tmp_path / "p.json").read_text())
    names = data["controller"]["joint_names"]
    cmd = np.array(data["controller"]["positions"])
    assert "rh_FFJ0" in names and "rh_FFJ1" not in names and len(names) == 20
    i = plan.joint_names.index
    np.testing.assert_allclose(
        cmd[:, names.index("rh_FFJ0")], plan.q[:, i("rh_FFJ1")] + plan.q[:, i("rh_FFJ2")], atol=1e-8
    )


def _corrupt(plan, tmp_path, edit):
    data = json.loads(plan.save(tmp_path / "ok.json").read_text())
    edit(data)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    return path


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda d: d.update(format="vmgrasp.plan/0"), "format must be 'vmgrasp.plan/1'"),
        (lambda d: d.pop("times"), "missing field 'times'"),
        (lambda d: d.update(grasp=5), "at grasp: 5 is not of type 'string'"),
        (lambda d: d.update(pregrasp=[1, 2]), r"at pregrasp: \[1, 2\] is not of type 'object'"),
        (lambda d: d.update(times=list(range(200_000))), "at times: 200000 entries, at most 130001 allowed"),
        (lambda d: d["times"].__setitem__(-1, 1e9), "at times/.*: 1000000000.0 is greater than the maximum of 130"),
        (lambda d: d["palm_pose"].update(position=[1e300, 0, 0]), "at palm_pose/position/0: 1e.300 is greater than"),
        (lambda d: d["diagnostics"].update(closure_time="long"), "at diagnostics/closure_time: 'long' is not of type"),
        (lambda d: d["positions"].pop(), r"positions must have shape"),
        (lambda d: d["positions"][3].__setitem__(5, "x"), "must be numbers"),
        (lambda d: d["times"].__setitem__(2, 0.0), "increase strictly"),
        (lambda d: d["template"].update(diameter=-1), "must be positive"),
        (lambda d: d["params"].update(k0="soft"), "at params/k0: 'soft' is not of type 'number'"),
        (lambda d: d.update(joint_names=d["joint_names"][::-1]), "24 joints in order"),
    ],
)
def test_malformed_files_are_rejected(plan_of, tmp_path, edit, message):
    path = _corrupt(plan_of("cylinder", 0.05), tmp_path, edit)
    with pytest.raises(PlanFileError, match=message):
        Plan.load(path)


def test_not_json(tmp_path):
    path = tmp_path / "x.json"
    path.write_text("{not json")
    with pytest.raises(PlanFileError, match="invalid JSON"):
        Plan.load(path)


def test_written_files_get_the_user_s_umask(plan_of, tmp_path):
    import os

    mask = os.umask(0o027)
    try:
        path = plan_of("cylinder", 0.05).save(tmp_path / "plan.json")
    finally:
        os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o640
    assert not list(tmp_path.glob(".*.tmp"))
