"""The grasp registry and the pre-grasp configurations: complete, consistent, validated,
recorded in the plan file and reproducible from it."""

import dataclasses
import json

import numpy as np
import pytest

import vmgrasp
from vmgrasp import grasps
from vmgrasp.errors import ParameterError, UnknownNameError
from vmgrasp.grasps.entry import GraspType
from vmgrasp.params import parameter_names
from vmgrasp.resources import mechanism_skeleton_path
from vmgrasp.templates import TEMPLATE_KINDS


@pytest.mark.parametrize("entry", grasps.entries(), ids=lambda e: e.name)
def test_every_entry_is_complete(entry):
    assert TEMPLATE_KINDS[entry.template.kind] is entry.template
    assert mechanism_skeleton_path(entry.name).is_file()
    assert entry.load_mechanism() is entry.load_mechanism()  # imported once
    assert set(entry.paper_params) <= set(parameter_names())
    assert set(entry.project_params) <= set(parameter_names())
    assert set(entry.project_sources) == set(entry.project_params)  # every choice says how it was made
    params = entry.default_params()
    for name, value in {**entry.paper_params, **entry.project_params}.items():
        assert getattr(params, name) == value
    lo, hi = entry.template.limits[entry.sweep.shaping_size]
    assert all(lo <= s <= hi for s in entry.sweep.template_sizes + entry.sweep.object_sizes)
    assert len({a.name for a in entry.sweep.pose_axes}) == len(entry.sweep.pose_axes)
    assert all(a.kind in ("translation", "rotation") and a.template_axis in "xyz" for a in entry.sweep.pose_axes)
    for field in entry.pregrasp.describe():
        assert field["unit"] and field["doc"]


def test_the_paper_table_is_the_registry_s():
    """method.md's table, row by row (k_obj, c_max, k0, alpha, beta, c0, c1, d)."""
    rows = {g: [grasps.get(g).paper_params[k] for k in ("k_obj", "c_max", "k0", "alpha", "beta", "c0", "c1", "d")]
            for g in grasps.names()}  # fmt: skip
    assert rows == {
        "medium_wrap": [5, 5, 0.05, 1.5, 0.5, 0.05, 0.1, 0.01],
        "power_sphere": [5, 5, 0.05, 1.0, 0.1, 0.15, 0.2, 0.01],
        "lateral_pinch": [5, 5, 0.1, 1.0, 1.0, 0.05, 0.1, 0.005],
    }


def test_unknown_names_list_the_known_ones():
    with pytest.raises(UnknownNameError, match="unknown grasp type 'fist'; known: medium_wrap, power_sphere, lateral"):
        grasps.get("fist")
    with pytest.raises(UnknownNameError, match="unknown LateralPinchPregrasp field 'gap'; known: face_gap, edge_y"):
        grasps.get("lateral_pinch").pregrasp.replace(gap=0.01)
    with pytest.raises(UnknownNameError, match="unknown hand joint in pre-grasp index_posture 'rh_FFJ9'"):
        grasps.get("lateral_pinch").pregrasp.with_assignments({"index_posture.rh_FFJ9": "1.0"})


def test_a_grasp_type_registered_twice_is_refused():
    entry = grasps.get("medium_wrap")
    with pytest.raises(ValueError, match="registered twice"):
        grasps.register(entry)
    with pytest.raises(ValueError, match="is not a template kind"):
        grasps.register(dataclasses.replace(entry, name="other", template=GraspType))


@pytest.mark.parametrize(
    ("assignments", "message"),
    [
        ({"face_gap": "abc"}, "pre-grasp face_gap: 'abc' is not a number"),
        ({"face_gap": "nan"}, "pre-grasp face_gap must be finite"),
        ({"face_gap": "0.5"}, r"pre-grasp face_gap=0.5 is out of range \[0.0, 0.03\] m"),
        ({"pinch_point": "0.1"}, "pre-grasp pinch_point must be 2 numbers"),
        ({"index_posture": "1.0"}, "pre-grasp index_posture is a table of joints: use index_posture.JOINT=VALUE"),
        ({"face_gap.rh_FFJ3": "1.0"}, "pre-grasp face_gap is a number, not a table"),
        ({"index_posture.rh_FFJ3": "9"}, r"pre-grasp index_posture.rh_FFJ3=9.0 is out of range"),
    ],
)
def test_bad_pregrasp_values_are_refused_in_one_line(assignments, message):
    with pytest.raises(ParameterError, match=message) as info:
        grasps.get("lateral_pinch").pregrasp.with_assignments(assignments)
    assert "\n" not in str(info.value)


def test_assignments_change_only_what_they_name():
    base = grasps.get("lateral_pinch").pregrasp
    changed = base.with_assignments({"face_gap": "0.009", "index_posture.rh_FFJ3": "1.4",
                                     "thumb_grid.rh_THJ1": "0,0.25", "pinch_point": "-0.04,0.08"})  # fmt: skip
    assert changed.face_gap == 0.009 and changed.pinch_point == (-0.04, 0.08)
    assert changed.index_posture == {"rh_FFJ3": 1.4, "rh_FFJ2": 1.0, "rh_FFJ1": 1.0}
    assert changed.thumb_grid["rh_THJ1"] == (0.0, 0.25)
    assert changed.thumb_grid["rh_THJ4"] == base.thumb_grid["rh_THJ4"]
    assert base.face_gap == 0.008  # the registered default is untouched
    assert type(base).from_dict(json.loads(json.dumps(changed.to_dict()))) == changed


def test_toml_file_overrides(tmp_path):
    path = tmp_path / "pinch.toml"
    path.write_text("face_gap = 0.009\n[index_posture]\nrh_FFJ3 = 1.45\n")
    config = grasps.get("lateral_pinch").pregrasp.with_toml(path)
    assert config.face_gap == 0.009 and config.index_posture["rh_FFJ3"] == 1.45
    path.write_text("face_gap = [")
    with pytest.raises(ParameterError, match="is not a TOML file"):
        grasps.get("lateral_pinch").pregrasp.with_toml(path)


def test_a_pregrasp_change_moves_the_hand(plan_of):
    """The axis 1 cm higher along the fingers puts the palm 1 cm lower along the template's y."""
    default = plan_of("cylinder", 0.05)
    moved = vmgrasp.plan(vmgrasp.Cylinder(diameter=0.05), pregrasp={"axis_height": 0.095})
    shift = np.subtract(moved.palm_pose.position, default.palm_pose.position)
    np.testing.assert_allclose(shift, [0.0, 0.01, 0.0], atol=1e-12)  # fingers run along the template's -y
    assert moved.pregrasp["axis_height"] == 0.095


def test_plan_file_records_the_pregrasp_and_replans_identically(tmp_path):
    template = vmgrasp.FlatBox(thickness=0.015)
    made = vmgrasp.plan(template, pregrasp={"face_gap": 0.009}, overrides={"c1": 0.12})
    path = made.save(tmp_path / "plan.json")
    data = json.loads(path.read_text())
    assert data["pregrasp"]["face_gap"] == 0.009
    assert data["pregrasp"]["thumb_grid"]["rh_THJ2"] == [-0.5, -0.25, 0.0, 0.25, 0.5]
    again = vmgrasp.replan(vmgrasp.load_plan(path))
    np.testing.assert_array_equal(again.times, made.times)
    np.testing.assert_allclose(again.q, made.q, atol=1e-8)  # the file rounds to 1e-9 rad
    assert again.pregrasp == made.pregrasp and again.params == made.params


def test_files_without_a_pregrasp_still_load_and_replan_with_the_defaults(plan_of, tmp_path):
    path = plan_of("sphere", 0.07).save(tmp_path / "plan.json")
    data = json.loads(path.read_text())
    del data["pregrasp"]
    path.write_text(json.dumps(data))
    old = vmgrasp.load_plan(path)
    assert old.pregrasp is None
    again = vmgrasp.replan(old)
    np.testing.assert_allclose(again.q, plan_of("sphere", 0.07).q, atol=1e-8)
    assert again.pregrasp == grasps.get("power_sphere").pregrasp.to_dict()


def test_replanning_an_unknown_grasp_type_is_refused(plan_of, tmp_path):
    path = plan_of("sphere", 0.07).save(tmp_path / "plan.json")
    data = json.loads(path.read_text())
    data["grasp"] = "fist"
    path.write_text(json.dumps(data))
    with pytest.raises(vmgrasp.PlanFileError, match="unknown grasp type 'fist'; known: medium_wrap"):
        vmgrasp.replan(vmgrasp.load_plan(path))


def test_a_pregrasp_of_another_grasp_type_is_refused():
    with pytest.raises(ParameterError, match="medium_wrap needs a MediumWrapPregrasp, not a LateralPinchPregrasp"):
        vmgrasp.plan(vmgrasp.Cylinder(), pregrasp=grasps.get("lateral_pinch").pregrasp)


def test_the_docs_tables_are_the_registry_s():
    """docs/pregrasp.md embeds the registry's tables; regenerate with `vmgrasp grasps --markdown`."""
    from pathlib import Path

    from vmgrasp.grasps.tables import registry_markdown

    text = (Path(__file__).resolve().parents[1] / "docs" / "pregrasp.md").read_text()
    embedded = text.split("<!-- registry:begin -->\n")[1].split("<!-- registry:end -->")[0]
    assert embedded.strip() == registry_markdown().strip()
