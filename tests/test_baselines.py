"""The straight-closing ablation (planner "interp") and the planners' comparison."""

import json
import subprocess
import sys

import numpy as np
import pytest

import vmgrasp
from vmgrasp.errors import PlanFileError, UnknownNameError
from vmgrasp.plan_file import Plan
from vmgrasp.sweeps.compare import combinations, wins, write_comparison
from vmgrasp.sweeps.table import SweepError


@pytest.fixture(scope="module")
def pair():
    template = vmgrasp.Sphere(diameter=0.07)
    return vmgrasp.plan(template), vmgrasp.plan(template, planner="interp")


def test_interp_reaches_the_vmc_final_posture_in_a_straight_line(pair):
    vmc, interp = pair
    assert interp.planner == "interp" and vmc.planner == "vmc"
    np.testing.assert_array_equal(interp.times, vmc.times)
    np.testing.assert_allclose(interp.q[0], vmc.q[0], atol=1e-12)
    np.testing.assert_allclose(interp.q[-1], vmc.q[-1], atol=1e-12)
    s = interp.times / interp.times[-1]
    expected = vmc.q[0] + s[:, None] * (vmc.q[-1] - vmc.q[0])
    np.testing.assert_allclose(interp.q, expected, atol=1e-12)
    # the same final posture: the same final gaps; the straight path arrives later than the closure
    for site, gap in vmc.diagnostics.final_gap.items():
        assert interp.diagnostics.final_gap[site] == pytest.approx(gap, abs=1e-9)
    vmc_first = min(t for t in vmc.diagnostics.arrival_time.values() if t is not None)
    interp_first = min(t for t in interp.diagnostics.arrival_time.values() if t is not None)
    assert interp_first > vmc_first


def test_an_interp_plan_file_round_trips_and_is_executed_like_any_plan(pair, tmp_path):
    _, interp = pair
    path = interp.save(tmp_path / "interp.json")
    data = json.loads(path.read_text())
    assert data["planner"] == "interp"
    loaded = Plan.load(path)
    assert loaded.planner == "interp"
    np.testing.assert_allclose(loaded.q, interp.q, atol=1e-9)
    outcome = vmgrasp.evaluate(loaded)
    assert outcome.status in ("success", "failure")
    assert vmgrasp.replan(loaded).planner == "interp"
    del data["planner"]  # files written before the field: the closure
    (tmp_path / "old.json").write_text(json.dumps(data))
    assert Plan.load(tmp_path / "old.json").planner == "vmc"
    data["planner"] = "oracle"
    (tmp_path / "bad.json").write_text(json.dumps(data))
    with pytest.raises(PlanFileError, match="planner must be one of vmc, interp, contact"):
        Plan.load(tmp_path / "bad.json")
    with pytest.raises(UnknownNameError, match="unknown planner 'oracle'"):
        vmgrasp.plan(vmgrasp.Sphere(diameter=0.07), planner="oracle")


def _pose_rows(grasp, size, axis, successes):
    """Rows of a pose sweep: value -> success."""
    return [{"sweep": "pose", "grasp": grasp, "template_size": size, "axis": axis, "value": v, "success": int(ok)}
            for v, ok in successes.items()]  # fmt: skip


def test_the_comparison_counts_wins_on_a_hand_made_table(tmp_path):
    grid = (-0.02, -0.01, 0.0, 0.01, 0.02)
    tilts = (-20.0, -10.0, 0.0, 10.0, 20.0)

    def pattern(values, flags):
        return dict(zip(values, flags, strict=True))

    a = (_pose_rows("medium_wrap", 0.05, "x", pattern(grid, [1, 1, 1, 1, 1]))  # -2..2 cm
         + _pose_rows("medium_wrap", 0.05, "y", pattern(grid, [0, 1, 1, 0, 1]))  # -1..0 cm
         + _pose_rows("medium_wrap", 0.05, "tilt_x", pattern(tilts, [0, 0, 0, 0, 0])))  # none  # fmt: skip
    b = (_pose_rows("medium_wrap", 0.05, "x", pattern(grid, [0, 1, 1, 1, 0]))  # -1..1 cm
         + _pose_rows("medium_wrap", 0.05, "y", pattern(grid, [0, 1, 1, 0, 0]))  # -1..0 cm
         + _pose_rows("medium_wrap", 0.05, "tilt_x", pattern(tilts, [0, 0, 1, 1, 0])))  # 0..10 deg  # fmt: skip
    combos = combinations({"vmc": a, "interp": b})
    by_axis = {c.axis: c for c in combos}
    assert by_axis["x"].width("vmc") == pytest.approx(0.04) and by_axis["x"].width("interp") == pytest.approx(0.02)
    assert by_axis["y"].winner() == "tie"  # -1..0 cm both: the +2 cm success is not contiguous
    assert by_axis["tilt_x"].intervals["vmc"] is None and by_axis["tilt_x"].winner() == "interp"
    assert wins(combos, "pose") == {"vmc": 1, "tie": 1, "interp": 1}
    csv_path, md_path, png = write_comparison(tmp_path, combos, ["vmc", "interp"], header="test")
    text = md_path.read_text()
    assert "vmc wider in 1; interp wider in 1; ties 1" in text
    lines = csv_path.read_text().splitlines()
    assert lines[0] == "planner,sweep,grasp,template_size,axis,lo,hi,width,capped" and len(lines) == 1 + 6
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_a_sweep_folder_holds_one_planner(tmp_path):
    from vmgrasp.sweeps import sweep

    sweep("pose", tmp_path, quick=True, grasp_names=("lateral_pinch",), planner="interp")
    assert (tmp_path / "planner.txt").read_text().strip() == "interp"
    with pytest.raises(SweepError, match="planned with interp"):
        sweep("pose", tmp_path, quick=True, grasp_names=("lateral_pinch",))


def test_the_planner_option_refuses_unknown_names(tmp_path):
    never = str(tmp_path / "never")
    for args in (["plan", "sphere", "--diameter", "0.07", "--planner", "oracle"],
                 ["sweep", "pose", "--out", never, "--planner", "oracle"],
                 ["objects", "grasp", "ycb_apple", "--planner", "oracle"],
                 ["objects", "run", "--out", never, "--planner", "oracle"],
                 ["pipeline", "ycb_apple", "--planner", "oracle"],
                 ["pipeline", "run", "--out", never, "--planner", "oracle"],
                 ["compare", "pose", "--out", never, "--planner", "oracle"]):  # fmt: skip
        r = subprocess.run([sys.executable, "-m", "vmgrasp", *args], capture_output=True, text=True, timeout=120)
        assert r.returncode == 2, r.stderr
        assert r.stderr.strip().splitlines() == ["error: unknown planner 'oracle'; known: vmc, interp, contact"], args
    assert not (tmp_path / "never").exists()


def test_the_object_comparison_runs_each_planner_and_counts_held_objects(tmp_path):
    import csv

    from vmgrasp.sweeps.compare import compare_objects

    csv_path, md_path = compare_objects(tmp_path, ("vmc", "interp"), only=["ycb_tennis_ball"])
    rows = list(csv.DictReader(csv_path.open()))
    assert [(r["planner"], r["object"], r["trials"]) for r in rows] == [("vmc", "ycb_tennis_ball", "5"),
                                                                       ("interp", "ycb_tennis_ball", "5")]  # fmt: skip
    for r in rows:
        results = list(csv.DictReader((tmp_path / r["planner"] / "results.csv").open()))
        ok = sum(x["success"] == "1" for x in results)
        assert r["trials_succeeded"] == str(ok) and r["held"] == str(int(ok * 2 > 5))
    assert (tmp_path / "interp" / "planner.txt").read_text().strip() == "interp"
    text = md_path.read_text()
    assert f"held by both: {int(all(r['held'] == '1' for r in rows))};" in text
