"""Grasp placement on a table (vmgrasp.sweeps.placement), the table-edge support and the
object's friction in the physical world."""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest
import trimesh

import vmgrasp
from vmgrasp.errors import TemplateError
from vmgrasp.execution import RealObject, TableEdge, evaluate
from vmgrasp.execution.objects import object_from_template
from vmgrasp.execution.world import TABLE_HALF, build_world
from vmgrasp.poses import Pose
from vmgrasp.sweeps.pipeline import PipelineSettings, run_trial_traced
from vmgrasp.sweeps.placement import (
    TOP_SPHERE,
    PlacementRules,
    PlanSettings,
    oversize_sphere,
    place,
    placement_candidates,
    thick_box_sphere,
    top_sphere,
)


def _export(mesh: trimesh.Trimesh, path) -> str:
    mesh.export(path)
    return str(path)


def test_a_ball_on_a_table_is_grasped_from_above_and_lifted(tmp_path):
    ball = trimesh.creation.icosphere(subdivisions=3, radius=0.035)
    ball.apply_translation((0, 0, 0.035))
    result = vmgrasp.grasp_object(_export(ball, tmp_path / "ball.stl"))
    placement = result.placement
    assert result.template.kind == "sphere" and placement is not None
    assert placement.approach.startswith("above") and placement.support is None
    approach = placement.template.pose.rotation[:, 0]  # the palm faces the template's +x
    assert approach[2] < -math.cos(math.radians(50))  # downwards: the palm is above the ball
    assert placement.clear
    assert result.success, result.outcome.reason


def test_the_default_side_approach_would_start_inside_the_table(tmp_path):
    # what placement fixes: the side approach of the sweeps puts the little finger under a
    # 7 cm ball resting on a table
    ball = trimesh.creation.icosphere(subdivisions=3, radius=0.035)
    ball.apply_translation((0, 0, 0.035))
    obj = vmgrasp.objects.load(_export(ball, tmp_path / "ball.stl"))
    plan = vmgrasp.plan(vmgrasp.Sphere(diameter=0.07, pose=Pose((0, 0, 0.035))))
    outcome = evaluate(plan, obj.real_object())
    assert outcome.status == "invalid" and "support_table" in outcome.reason


def test_a_flat_object_is_taken_at_a_tables_edge_and_lifted(tmp_path):
    box = trimesh.creation.box(extents=(0.07, 0.12, 0.02))  # under twice as long as wide: pinched, not wrapped
    box.apply_translation((0, 0, 0.01))
    result = vmgrasp.grasp_object(_export(box, tmp_path / "tile.stl"))
    placement = result.placement
    assert result.template.kind == "box" and placement is not None
    assert placement.approach == "table edge" and placement.support is not None
    # the grasped end overhangs the edge by the rule's 4.5 cm
    template = placement.template
    y = template.pose.rotation[:, 1]
    near_end = np.asarray(template.pose.position) - y * template.length / 2
    edge = np.array([*placement.support.point, template.pose.position[2]])
    out = np.array([*placement.support.outward, 0.0])
    assert (edge - near_end) @ -out == pytest.approx(0.045, abs=1e-6)
    assert result.success, result.outcome.reason


def test_an_upright_bottle_is_approached_from_the_side_across_its_thin_direction(tmp_path):
    # an oval section 8 x 5 cm, 20 cm tall: the palm approaches along the 5 cm direction
    bottle = trimesh.creation.cylinder(radius=0.5, height=0.2, sections=64)
    bottle.apply_scale((0.05, 0.08, 1.0))
    bottle.apply_translation((0, 0, 0.1))
    result = vmgrasp.grasp_object(_export(bottle, tmp_path / "oval.stl"))
    placement = result.placement
    assert result.template.kind == "cylinder" and placement.approach.startswith("side")
    approach = placement.template.pose.rotation[:, 0]
    assert abs(approach[0]) > 0.99  # world x is the 5 cm direction
    # the fit's diameter is the section's robust mean; the plan is made for the depth the grip closes across
    assert result.template.sizes["diameter"] > 0.055
    assert placement.template.diameter == pytest.approx(0.05, abs=0.001)


def test_table_edge_support_lies_where_asked():
    edge = TableEdge((0.1, -0.05), (0.0, 2.0))
    assert edge.outward == (0.0, 1.0)
    template = vmgrasp.FlatBox(thickness=0.02, pose=Pose((0.1, 0.0, 0.5)))
    obj = RealObject(shape=object_from_template(template).shape, support=edge)
    plan = vmgrasp.plan(template)
    world = build_world(plan.palm_pose, obj, plan.wrist())
    model, data = world.model, mujoco.MjData(world.model)
    mujoco.mj_forward(model, data)
    table = model.geom("support_table").id
    centre, rot = data.geom_xpos[table], data.geom_xmat[table].reshape(3, 3)
    half = model.geom_size[table]
    # its +x face (the outward side) passes through the edge point; the top is the object's lowest point
    face = centre + rot[:, 0] * half[0]
    assert rot[:, 0] @ [0, 1, 0] == pytest.approx(1.0)
    assert face[1] == pytest.approx(-0.05) and half[0] == TABLE_HALF
    assert centre[2] + half[2] == pytest.approx(0.5 - 0.01)


@pytest.mark.parametrize("bad", [((math.nan, 0.0), (1.0, 0.0)), ((0.0, 0.0), (0.0, 0.0)), ((0.0,), (1.0, 0.0))])
def test_a_malformed_table_edge_is_refused(bad):
    with pytest.raises(TemplateError, match="table edge"):
        TableEdge(*bad)


def test_the_objects_friction_governs_its_contacts_with_the_hand(plan_of):
    # the hand's skin is 1.0 and its pads 1.2: without the object's contact priority MuJoCo
    # would take the larger coefficient and an object friction of 0.3 would not be felt.
    # Measured: the matched 5 cm cylinder at 1.25 kg is held at friction 1.0 and slips at 0.3
    # (with the wrap's deeper grip, stop 22, 1 kg is held at 0.3 too; with the faster closures
    # before it 1 kg, before them 0.6 kg separated the two).
    plan = plan_of("cylinder", 0.05)
    volume = math.pi * 0.025**2 * plan.template.height
    held = evaluate(plan, object_from_template(plan.template, density=1.25 / volume, friction=1.0))
    slips = evaluate(plan, object_from_template(plan.template, density=1.25 / volume, friction=0.3))
    assert held.success, held.reason
    assert not slips.success and slips.status == "failure"


def test_a_flat_object_is_pinched_at_its_thick_end_and_sized_there(tmp_path):
    # a 2 cm thick body, 8 cm long, with a 6 mm tongue 6 cm long at its -x end (a knife's
    # handle and blade): the pinch takes the body's end, planned for its 2 cm (with the box
    # as fitted, the first end tried is the tongue's)
    folder = tmp_path / "knife"
    folder.mkdir()
    body = trimesh.creation.box(extents=(0.08, 0.04, 0.02))
    body.apply_translation((0.04, 0.0, 0.01))
    body.export(folder / "collision_000.obj")
    tongue = trimesh.creation.box(extents=(0.06, 0.04, 0.006))
    tongue.apply_translation((-0.03, 0.0, 0.003))
    tongue.export(folder / "collision_001.obj")
    obj = vmgrasp.objects.load(folder)
    # 3.5 times as long as wide, it is wrapped by its cylinder first (long_box_ratio): here the pinch is tested
    pinch_first = PlacementRules(long_box_ratio=0.0)
    placement = vmgrasp.place(vmgrasp.fit_template(obj.mesh()), obj.real_object(), rules=pinch_first)
    template = placement.template
    assert placement.approach == "table edge" and template.kind == "box"
    near_end = np.asarray(template.pose.position) - template.pose.rotation[:, 1] * template.length / 2
    assert near_end[0] == pytest.approx(0.08, abs=0.003)  # the body's end, not the tongue's
    assert template.thickness == pytest.approx(0.02, abs=0.001)
    assert template.pose.position[2] == pytest.approx(0.01, abs=0.001)


def _hammer(folder) -> tuple[str, np.ndarray]:
    """A 3 cm handle 20 cm long along x, resting on the table, with a 4 x 8 x 3 cm head at
    its +x end: (the folder of pieces, its centre of mass [m] at uniform density)."""
    folder.mkdir()
    handle = trimesh.creation.cylinder(radius=0.015, height=0.2, sections=32)
    handle.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, (0, 1, 0)))
    handle.apply_translation((0.0, 0.0, 0.015))
    handle.export(folder / "collision_000.obj")
    head = trimesh.creation.box(extents=(0.04, 0.08, 0.03))
    head.apply_translation((0.12, 0.0, 0.015))
    head.export(folder / "collision_001.obj")
    volumes = np.array([handle.volume, head.volume])
    com = (volumes @ np.array([handle.center_mass, head.center_mass])) / volumes.sum()
    return str(folder), com


def test_a_lying_handle_is_taken_at_a_tables_edge_with_its_mass_on_the_table(tmp_path):
    # on the table, the fingers cannot curl under a 3 cm handle; at the edge they can
    folder, com = _hammer(tmp_path / "hammer")
    # hand-computed: the 32-sided handle 140.5 cm^3 at x = 0, the head 96 cm^3 at 12 cm: 96 * 12 / 236.5 cm
    assert com[0] == pytest.approx(0.0487, abs=2e-4)
    result = vmgrasp.grasp_object(folder)
    placement = result.placement
    assert result.template.kind == "cylinder" and placement.approach.startswith("table edge, above")
    edge = placement.support
    assert edge.outward == pytest.approx((-1.0, 0.0), abs=0.02)  # the handle's free end overhangs
    # the centre of mass 1 cm behind the edge, the grasp 4.5 cm beyond it
    assert (com[0] - edge.point[0]) * -edge.outward[0] == pytest.approx(0.01, abs=1e-3)
    assert (edge.point[0] - placement.template.pose.position[0]) == pytest.approx(0.045, abs=1e-3)
    assert result.success, result.outcome.reason
    on_table = vmgrasp.grasp_object(folder, rules=PlacementRules(lying_edge=False))
    assert on_table.placement.support is None and not on_table.success


def test_an_object_rests_on_its_hulls_downward_faces():
    from vmgrasp.sweeps.placement import footprint

    box = trimesh.creation.box(extents=(0.2, 0.03, 0.03))
    box.apply_translation((0.0, 0.0, 0.015))
    corners = footprint(np.asarray(box.vertices), 5.0)
    assert sorted(map(tuple, np.round(corners, 4))) == [(-0.1, -0.015, 0.0), (-0.1, 0.015, 0.0),
                                                         (0.1, -0.015, 0.0), (0.1, 0.015, 0.0)]  # fmt: skip
    ball = trimesh.creation.icosphere(subdivisions=2, radius=0.03)
    low = footprint(np.asarray(ball.vertices), 1.0)  # no face down to within 1 deg: the points near the lowest
    assert low[:, 2].min() == pytest.approx(-0.03) and np.all(low[:, 2] <= -0.03 + 0.002)


@pytest.mark.parametrize(
    ("footprint", "com", "stays"),
    [
        ((-0.10, 0.02), -0.01, True),  # across the edge: the edge itself holds it, the centre of mass 1 cm behind
        ((-0.10, 0.02), -0.005, False),  # only 5 mm behind the edge
        ((0.02, 0.07), -0.01, False),  # resting only on what overhangs
        ((-0.06, -0.03), -0.01, False),  # resting behind the centre of mass: it tips over the footprint's end
        ((-0.06, -0.005), -0.015, True),
    ],
)
def test_a_lying_object_at_the_edge_must_keep_its_mass_over_what_it_rests_on(footprint, com, stays):
    from vmgrasp.sweeps.placement import _rests_on_table

    points = np.linspace(*footprint, 11)
    assert _rests_on_table(points, com, 0.01) is stays


def test_a_plain_lying_pen_resting_on_a_facet_edge_is_taken_at_the_tables_edge(tmp_path):
    # a 32-sided 2 cm rod 16 cm long resting on the edge between two facets: no hull face
    # faces straight down, so its footprint is its bottom line, and the edge rule applies
    rod = trimesh.creation.cylinder(radius=0.01, height=0.16, sections=32)
    rod.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, (0, 1, 0)))
    rod.apply_translation((0.0, 0.0, -rod.bounds[0, 2]))
    from vmgrasp.sweeps.placement import footprint

    low = footprint(np.asarray(rod.vertices), 5.0)
    assert np.ptp(low[:, 0]) == pytest.approx(0.16, abs=1e-6) and np.all(low[:, 2] < 0.002)
    obj = vmgrasp.objects.load(_export(rod, tmp_path / "pen.stl"))
    placement = vmgrasp.place(vmgrasp.fit_template(obj.mesh()), obj.real_object())
    assert placement.approach.startswith("table edge, above") and placement.support is not None
    # the centre of mass (the rod's middle) 1 cm behind the edge
    edge, out = np.asarray(placement.support.point), np.asarray(placement.support.outward)
    assert (np.zeros(2) - edge) @ out == pytest.approx(-0.01, abs=1e-3)


@pytest.mark.parametrize(("behind", "stays"), [(0.02, True), (-0.02, False)])
def test_an_object_left_at_a_tables_edge_stays_only_with_its_mass_on_the_table(behind, stays):
    from vmgrasp.execution.rest import rest_motion

    # a 12 x 6 x 2 cm box along x, its centre of mass ``behind`` [m] behind an edge at x = 0
    box = vmgrasp.FlatBox(thickness=0.02, width=0.06, length=0.12,
                          pose=Pose((-behind, 0.0, 0.01), (math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5))))  # fmt: skip
    obj = RealObject(shape=box, support=TableEdge((0.0, 0.0), (1.0, 0.0)))
    motion = rest_motion(obj, 1.0)
    if stays:
        assert motion.displacement < 1e-3 and motion.rotation < 1.0
    else:  # it tips over the edge and falls to the floor
        assert motion.displacement > 0.1


def _arch(folder) -> str:
    """A 2 cm bar 18 cm long along x, 2.5 cm above the table on two 2 x 2 x 2.5 cm feet at
    its ends (pieces of one object): its hull rests on the feet and spans the gap between
    them, the object itself rests only on the feet."""
    folder.mkdir()
    bar = trimesh.creation.cylinder(radius=0.01, height=0.18, sections=32)
    bar.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, (0, 1, 0)))
    bar.apply_translation((0.0, 0.0, 0.035))
    bar.export(folder / "collision_000.obj")
    for k, x in enumerate((-0.08, 0.08)):
        foot = trimesh.creation.box(extents=(0.02, 0.02, 0.025))
        foot.apply_translation((x, 0.0, 0.0125))
        foot.export(folder / f"collision_00{k + 1}.obj")
    return str(folder)


def test_a_lying_object_is_taken_at_the_tables_edge_only_where_it_rests_there_unaided(tmp_path):
    import dataclasses

    from vmgrasp.execution.rest import rest_motion

    obj = vmgrasp.objects.load(_arch(tmp_path / "arch"))
    fit, real = vmgrasp.fit_template(obj.mesh()), obj.real_object()
    assert fit.best.kind == "cylinder"
    # judged by its hull's footprint alone, the edge 1 cm beyond the centre of mass looks
    # fine (the hull's bottom face crosses it); left there, the bar tips off the table
    by_hull = vmgrasp.place(fit, real, rules=PlacementRules(rest_kinds=()))
    assert by_hull.support is not None and abs(by_hull.support.point[0]) == pytest.approx(0.01, abs=1e-3)  # either end
    assert rest_motion(dataclasses.replace(real, support=by_hull.support)).displacement > 0.1
    # the rule simulates the rest: no edge holds the arch, so it is taken on the table
    placement = vmgrasp.place(fit, real)
    assert placement.support is None and placement.approach.startswith("above") and placement.clear


def test_a_large_ball_is_approached_tilted_first_and_lifted(tmp_path):
    ball = trimesh.creation.icosphere(subdivisions=3, radius=0.045)
    ball.apply_translation((0, 0, 0.045))
    obj = vmgrasp.objects.load(_export(ball, tmp_path / "ball9.stl"))
    fit = vmgrasp.fit_template(obj.mesh())
    assert fit.best.kind == "sphere" and fit.best.template().diameter >= PlacementRules().large_sphere
    straight = vmgrasp.place(fit, obj.real_object(), rules=PlacementRules(large_sphere=1.0))
    assert straight.approach == "above, tilt 0 deg"
    result = vmgrasp.grasp_object(obj)
    assert result.placement.approach == "above, tilt 30 deg" and result.placement.clear
    # the palm 30 deg from facing straight down
    approach = result.placement.template.pose.rotation[:, 0]
    assert math.degrees(math.acos(-approach[2])) == pytest.approx(30.0, abs=0.5)
    # 9 cm: at least ball_centre_below, the registry's centre height (its open thumb may be turned out
    # for the perception error: PlacementRules.jitter_thumb)
    assert set(result.placement.pregrasp) <= {"open_posture"}
    assert result.success, result.outcome.reason


def test_a_small_ball_on_a_table_lies_further_out_along_the_fingers_and_is_lifted(tmp_path):
    ball = trimesh.creation.icosphere(subdivisions=3, radius=0.0225)
    ball.apply_translation((0, 0, 0.0225))
    obj = vmgrasp.objects.load(_export(ball, tmp_path / "ball45.stl"))
    rules = PlacementRules()
    assert 0.045 < rules.ball_centre_below and rules.ball_centre_height == 0.11
    result = vmgrasp.grasp_object(obj)
    assert result.placement.pregrasp == {"centre_height": 0.11}
    assert result.placement.to_dict()["pregrasp"] == {"centre_height": 0.11}
    assert result.plan.pregrasp["centre_height"] == 0.11  # over the registry's 8 cm, its other fields kept
    assert result.plan.pregrasp["centre_x"] == 0.02
    assert result.success, result.outcome.reason
    assert result.outcome.height_gained >= 0.08
    # 8 cm along the fingers (the registry's): the ball lies under the palm and the
    # fingers curl onto the table beyond it
    before = vmgrasp.grasp_object(obj, rules=PlacementRules(ball_centre_height=0.0))
    assert before.placement.pregrasp == {} and "pregrasp" not in before.placement.to_dict()
    assert before.plan.pregrasp["centre_height"] == 0.08
    assert not before.success and abs(before.outcome.height_gained) < 0.005


def _lying_cylinder(path, diameter: float, length: float) -> str:
    """A round cylinder (48 sides) lying on the table, its axis along y, its centre at
    (0, 0, diameter / 2): a roller, which the closing fingers can push away."""
    rod = trimesh.creation.cylinder(radius=diameter / 2, height=length, sections=48)
    rod.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, (1, 0, 0)))
    rod.apply_translation((0.0, 0.0, diameter / 2))
    return _export(rod, path)


def test_a_short_lying_can_is_wrapped_with_the_thumb_on_it_not_past_its_end(tmp_path):
    # a 4 cm can 8 cm long is too short to overhang a table's edge: taken on the table
    path = _lying_cylinder(tmp_path / "can.stl", 0.04, 0.08)
    result = vmgrasp.grasp_object(path)
    placement = result.placement
    assert placement.support is None and placement.approach == "above, tilt 0 deg, shifted 4.0 cm"
    # the grasp moved half the can's length (the cap) away from the thumb's end (the
    # template's +z): the can lies towards the thumb from the grasp's centre
    template = placement.template
    offset = (np.array([0.0, 0.0, 0.02]) - np.asarray(template.pose.position)) @ template.pose.rotation[:, 2]
    assert offset == pytest.approx(0.04, abs=1e-6)
    assert result.success, result.outcome.reason
    # centred, the thumb closes past the can's end, and the fingers push it off the table
    centred = vmgrasp.grasp_object(path, rules=PlacementRules(lying_shift=0.0))
    assert centred.placement.approach == "above, tilt 0 deg"
    assert not centred.success and centred.outcome.height_gained < -0.2


def test_at_a_tables_edge_the_thumb_closes_on_the_part_resting_on_the_table(tmp_path):
    path = _lying_cylinder(tmp_path / "roller.stl", 0.05, 0.16)
    result = vmgrasp.grasp_object(path)
    placement = result.placement
    assert placement.approach.startswith("table edge") and placement.support is not None
    thumb = placement.template.pose.rotation[:2, 2]  # the thumb's end of the grasp, horizontal
    assert thumb @ np.asarray(placement.support.outward) == pytest.approx(-1.0, abs=1e-6)
    assert result.success, result.outcome.reason
    # the thumb towards the overhanging end closes past it: the fingers curling under the
    # end roll the cylinder off the edge, to the floor 30 cm below
    outwards = vmgrasp.grasp_object(path, rules=PlacementRules(lying_thumb_inward=False))
    assert outwards.placement.template.pose.rotation[:2, 2] @ np.asarray(outwards.placement.support.outward) > 0.99
    assert not outwards.success and outwards.outcome.height_gained < -0.2


def test_a_short_handle_takes_a_smaller_mass_margin_when_the_larger_leaves_no_grasp_on_it(tmp_path):
    # a 2 cm rod 12 cm long: with its centre of mass 3 cm behind the edge, the grasp 4.5 cm
    # beyond the edge would lie 7.5 cm from the middle, off the 6 cm half of the held part
    path = _lying_cylinder(tmp_path / "marker.stl", 0.02, 0.12)
    obj = vmgrasp.objects.load(path)
    fit = vmgrasp.fit_template(obj.mesh())
    wide = vmgrasp.place(fit, obj.real_object(), rules=PlacementRules(com_margin=0.03))
    assert wide.support is None and not wide.approach.startswith("table edge")
    rules = PlacementRules(com_margin=0.03, com_margin_fallbacks=(0.01,))
    placement = vmgrasp.place(fit, obj.real_object(), rules=rules)
    assert placement.approach.startswith("table edge, above")
    edge, out = np.asarray(placement.support.point), np.asarray(placement.support.outward)
    assert (np.zeros(2) - edge) @ out == pytest.approx(-0.01, abs=1e-3)  # the middle 1 cm behind the edge
    grasp = np.asarray(placement.template.pose.position[:2])
    assert (grasp - edge) @ out == pytest.approx(0.045, abs=1e-3)  # the grasp 4.5 cm beyond it
    assert vmgrasp.grasp_object(path, rules=rules).success


def test_a_handle_s_mass_margin_falls_back_in_order(tmp_path):
    # margins 3 cm, then 1.5, then 1 (the camera's option measured at stop 42): a 2 cm rod 14 cm
    # long has its grasp, 4.5 cm beyond the edge, 6 cm from the middle at 1.5 cm (inside its
    # 7 cm half; at 3 cm 7.5, outside); an 11.5 cm one, 6 cm at 1.5 cm (outside its 5.75 cm
    # half), takes 1 cm (5.5)
    rules = PlacementRules(com_margin=0.03, com_margin_fallbacks=(0.015, 0.01))
    for length, behind in ((0.14, 0.015), (0.115, 0.01)):
        obj = vmgrasp.objects.load(_lying_cylinder(tmp_path / f"rod{length}.stl", 0.02, length))
        placement = vmgrasp.place(vmgrasp.fit_template(obj.mesh()), obj.real_object(), rules=rules)
        assert placement.approach.startswith("table edge, above")
        edge, out = np.asarray(placement.support.point), np.asarray(placement.support.outward)
        assert (np.zeros(2) - edge) @ out == pytest.approx(-behind, abs=1e-3)
        assert (np.asarray(placement.template.pose.position[:2]) - edge) @ out == pytest.approx(0.045, abs=1e-3)


def _upright_cylinder(path, diameter: float, height: float) -> str:
    can = trimesh.creation.cylinder(radius=diameter / 2, height=height, sections=48)
    can.apply_translation((0.0, 0.0, height / 2))
    return _export(can, path)


def test_a_can_too_wide_to_wrap_is_taken_from_above_as_a_sphere_on_its_top(tmp_path):
    obj = vmgrasp.objects.load(_upright_cylinder(tmp_path / "can.stl", 0.10, 0.14))
    fit = vmgrasp.fit_template(obj.mesh())
    cylinder = fit.candidate("cylinder")
    assert not cylinder.graspable and cylinder.sizes["diameter"] == pytest.approx(0.10, abs=0.002)
    rules = PlacementRules()
    candidates = placement_candidates(fit, Pose(), rules)
    sphere = candidates[[c.derived_from for c in candidates].index("cylinder")]
    assert sphere.kind == "sphere" and sphere.graspable
    assert sphere.sizes["diameter"] == cylinder.sizes["diameter"]
    # the centre on the axis, drop x radius below the top (14 cm): 14 - 0.7 x 5 = 10.5 cm
    assert rules.top_sphere_drop == 0.7
    np.testing.assert_allclose(sphere.pose.position, (0.0, 0.0, 0.105), atol=0.002)
    assert sphere.reason.startswith("sphere on the top of an upright cylinder too wide to wrap (diameter 10.0 cm")
    # off, or the can lying on its side, or a can the wrap closes on: no such sphere
    assert all(not c.derived_from for c in placement_candidates(fit, Pose(), PlacementRules(top_sphere=False)))
    lying = Pose(quaternion=tuple(trimesh.transformations.quaternion_about_axis(np.pi / 2, (1, 0, 0))))
    assert top_sphere(cylinder, lying, rules) is None
    narrow = vmgrasp.fit_template(vmgrasp.objects.load(_upright_cylinder(tmp_path / "narrow.stl", 0.06, 0.14)).mesh())
    assert top_sphere(narrow.candidate("cylinder"), Pose(), rules) is None
    assert placement_candidates(narrow, Pose(), rules)[0] == narrow.best


def test_a_can_near_the_wrap_s_largest_is_tried_by_its_top_first_straight_down(tmp_path):
    """PlacementRules.top_sphere_from (7 cm) and top_sphere_tilts: an upright 8 cm can the
    wrap can take gets the sphere on its top ahead of its wrap, approached from straight
    above first; a 6.5 cm can is wrapped as before; with the rule off the 8 cm can is wrapped (its
    fitted sphere after the wrap, as before),
    and a 10 cm can's top is approached straight down first too, not tilted 30 deg first as an
    8 cm ball or larger is."""
    rules = PlacementRules()
    assert rules.top_sphere_from == 0.07 and rules.top_sphere_tilts[:3] == (0.0, 15.0, -15.0)
    fits = {d: vmgrasp.fit_template(vmgrasp.objects.load(_upright_cylinder(tmp_path / f"can{d}.stl", d, 0.12)).mesh())
            for d in (0.065, 0.08, 0.10)}  # fmt: skip
    can8 = placement_candidates(fits[0.08], Pose(), rules)
    assert [(c.kind, c.derived_from) for c in can8[:2]] == [("sphere", "cylinder"), ("cylinder", "")]
    assert can8[0].sizes["diameter"] == can8[1].sizes["diameter"] == pytest.approx(0.08, abs=0.002)
    # the centre on the axis, drop x radius below the top (12 cm): 12 - 0.7 x 4 = 9.2 cm
    np.testing.assert_allclose(can8[0].pose.position, (0.0, 0.0, 0.092), atol=0.002)
    assert can8[0].reason.startswith("sphere on the top of an upright cylinder at least 7 cm wide (diameter 8.0 cm")
    assert placement_candidates(fits[0.065], Pose(), rules)[0].kind == "cylinder"
    off = dataclasses.replace(rules, top_sphere_from=0.0, top_sphere_tilts=())
    # off: the wrap first, then only the fitted sphere (no derived top sphere)
    assert [(c.kind, c.derived_from) for c in placement_candidates(fits[0.08], Pose(), off)] == [
        ("cylinder", ""),
        ("sphere", ""),
    ]
    real = {d: vmgrasp.objects.load(tmp_path / f"can{d}.stl").real_object() for d in (0.08, 0.10)}
    assert place(fits[0.08], real[0.08], rules=rules).approach == "top of a wide cylinder, above, tilt 0 deg"
    assert place(fits[0.08], real[0.08], rules=off).approach == "side"
    # the 10 cm can's top clears first at -30 deg either way: with the rule, after 4 tilts
    # (0, 15, -15, 30) x 8 headings; off, after the 8 headings of 30 deg, a large ball's first
    on, was = place(fits[0.10], real[0.10], rules=rules), place(fits[0.10], real[0.10], rules=off)
    assert on.approach == was.approach == "top of a wide cylinder, above, tilt -30 deg"
    assert (on.tried, was.tried) == (4 * 8 + 1, 8 + 1)


def test_a_ball_or_a_can_just_over_the_power_sphere_s_largest_is_planned_at_it(tmp_path):
    """PlacementRules.oversize_sphere (15 mm): a fitted sphere, or an upright can's top sphere,
    12-13.5 cm across is planned at the power sphere's largest, 12 cm, about its own centre;
    a larger one, or any with the rule off, is not graspable."""
    rules = PlacementRules()
    assert rules.oversize_sphere == 0.015 and vmgrasp.templates.Sphere.limits["diameter"][1] == 0.12
    fits = {}
    for d in (0.126, 0.137):
        ball = trimesh.creation.icosphere(subdivisions=3, radius=d / 2)
        ball.apply_translation((0, 0, d / 2))
        fits[d] = vmgrasp.fit_template(vmgrasp.objects.load(_export(ball, tmp_path / f"ball{d}.stl")).mesh())
    fitted = fits[0.126].candidate("sphere")
    assert not fitted.graspable and fitted.sizes["diameter"] == pytest.approx(0.126, abs=0.002)
    planned = placement_candidates(fits[0.126], Pose(), rules)[0]
    assert planned.kind == "sphere" and planned.graspable and planned.sizes == {"diameter": 0.12}
    assert planned.pose == fitted.pose and planned.template().diameter == 0.12
    assert planned.reason.endswith(f"from {fitted.sizes['diameter'] * 100:.1f} cm (oversize_sphere)")
    assert oversize_sphere(fitted, PlacementRules(oversize_sphere=0.0)) is None
    assert placement_candidates(fits[0.126], Pose(), PlacementRules(oversize_sphere=0.0)) == []
    assert placement_candidates(fits[0.137], Pose(), rules) == []  # 1.7 cm over: beyond 1.5
    # in the fit's ranking, ahead of a graspable cylinder ranked after it; last, if asked
    from vmgrasp.objects.fit import make_candidate

    # (6 cm: narrower than top_sphere_from, so no top sphere of its own goes ahead of it)
    wrap = make_candidate("cylinder", {"diameter": 0.06, "height": 0.1}, np.zeros(3), np.eye(3), 0.5, 0.001, 1.0, "a")
    mixed = dataclasses.replace(fits[0.126], candidates=(fitted, wrap))
    assert [c.kind for c in placement_candidates(mixed, Pose(), rules)] == ["sphere", "cylinder"]
    last = PlacementRules(oversize_sphere_ranked=False)
    assert [c.kind for c in placement_candidates(mixed, Pose(), last)] == ["cylinder", "sphere"]
    # a 12.5 x 10 cm upright can: the sphere on its top planned at 12 cm, its centre from the can's own
    # radius: 10 - 0.7 x 6.25 = 5.6 cm above the table
    can = vmgrasp.fit_template(vmgrasp.objects.load(_upright_cylinder(tmp_path / "jar.stl", 0.125, 0.10)).mesh())
    top = top_sphere(can.candidate("cylinder"), Pose(), rules)
    assert top is not None and top.sizes == {"diameter": 0.12} and top.graspable
    diameter = can.candidate("cylinder").sizes["diameter"]
    np.testing.assert_allclose(top.pose.position, (0.0, 0.0, 0.10 - 0.7 * diameter / 2), atol=0.002)
    assert top_sphere(can.candidate("cylinder"), Pose(), PlacementRules(oversize_sphere=0.0)) is None


def test_an_oversize_sphere_lies_further_out_along_the_fingers_than_the_registry_s(tmp_path):
    """PlacementRules.oversize_centre_height (8.75 cm): a sphere planned at 12 cm from a larger
    fitted one, a ball's or a wide jar's top, is planned with its centre that far along the open
    fingers (the registry's 8 cm, off); an 11 cm ball within the hand's sizes keeps the registry's."""
    rules = PlacementRules()
    assert rules.oversize_centre_height == 0.0875
    fits = {}
    for d in (0.11, 0.126):
        ball = trimesh.creation.icosphere(subdivisions=3, radius=d / 2)
        ball.apply_translation((0, 0, d / 2))
        obj = vmgrasp.objects.load(_export(ball, tmp_path / f"ball{d}.stl"))
        fits[d] = (vmgrasp.fit_template(obj.mesh()), obj.real_object(Pose()))
    large = place(*fits[0.126])
    assert large.template.diameter == 0.12 and large.pregrasp["centre_height"] == 0.0875
    assert large.plan(PlanSettings()).pregrasp["centre_height"] == 0.0875
    assert "centre_height" not in place(*fits[0.126], rules=PlacementRules(oversize_centre_height=0.0)).pregrasp
    within = place(*fits[0.11])
    assert within.template.diameter == pytest.approx(0.11, abs=0.002) and "centre_height" not in within.pregrasp
    assert within.plan(PlanSettings()).pregrasp["centre_height"] == 0.08
    jar = vmgrasp.objects.load(_upright_cylinder(tmp_path / "jar.stl", 0.125, 0.10))
    top = place(vmgrasp.fit_template(jar.mesh()), jar.real_object(Pose()))
    assert top.approach.startswith(TOP_SPHERE) and top.pregrasp["centre_height"] == 0.0875


def test_the_shipped_mini_soccer_ball_is_planned_at_12_cm_and_lifted():
    result = vmgrasp.grasp_object("ycb_mini_soccer_ball")  # its fitted sphere 12.6 cm
    assert result.template.kind == "sphere" and result.template.sizes == {"diameter": 0.12}
    assert "oversize_sphere" in result.template.reason
    assert result.success, result.outcome.reason
    assert result.outcome.height_gained >= 0.08


def test_the_shipped_master_chef_can_is_lifted_from_above_by_its_top():
    result = vmgrasp.grasp_object("ycb_master_chef_can")  # 9.9 cm across: wider than the wrap's 8.5 cm
    assert result.template.kind == "sphere" and result.template.derived_from == "cylinder"
    assert result.placement.approach.startswith(TOP_SPHERE + "above") and result.placement.clear
    approach = result.placement.template.pose.rotation[:, 0]
    assert approach[2] < -math.cos(math.radians(50))  # the palm above the can
    # a sphere on a top keeps the registry's centre height; its open thumb turned out for the
    # perception error (PlacementRules.jitter_thumb: 0.3 rad, THJ5 -0.4 -> -0.7)
    assert result.placement.pregrasp == {"open_posture": {"rh_THJ4": 1.15, "rh_THJ5": -0.7}}
    assert result.success, result.outcome.reason
    assert result.outcome.height_gained >= 0.08


def test_a_square_block_s_top_is_tried_at_more_headings_than_a_ball(tmp_path):
    block = trimesh.creation.box((0.095, 0.095, 0.15))
    block.apply_translation((0.0, 0.0, 0.075))
    obj = vmgrasp.objects.load(_export(block, tmp_path / "block.stl"))
    fit = vmgrasp.fit_template(obj.mesh())
    assert fit.candidate("cylinder").sizes["diameter"] > 0.1  # wider than the side: the corners stick out
    placed = vmgrasp.place(fit, obj.real_object())
    assert placed.candidate.derived_from == "cylinder" and placed.clear
    # the four headings along its faces: the open thumb meets a corner at each
    four = vmgrasp.place(fit, obj.real_object(), rules=PlacementRules(top_sphere_headings=4))
    assert four.candidate.derived_from == "cylinder" and not four.clear and "rh_th" in four.closest
    heading = placed.template.pose.rotation[:2, 2]  # the heading, horizontally: 45 deg off a face
    assert abs(abs(heading[0]) - abs(heading[1])) < 1e-6


def test_every_planner_and_the_pipeline_plan_a_small_ball_with_the_placements_pregrasp(tmp_path):
    ball = trimesh.creation.icosphere(subdivisions=3, radius=0.0225)
    ball.apply_translation((0, 0, 0.0225))
    path = _export(ball, tmp_path / "ball45.stl")
    for planner in ("interp", "contact"):
        result = vmgrasp.grasp_object(path, settings=PlanSettings(planner=planner))
        assert result.placement.pregrasp == {"centre_height": 0.11}
        assert result.plan.pregrasp["centre_height"] == 0.11, planner
    for truth in (True, False):  # the ground truth's fit, and the camera's
        trial, trace = run_trial_traced(path, seed=0, settings=PipelineSettings(ground_truth=truth))
        assert trial.placement is not None and trial.placement.template.kind == "sphere"
        assert trial.placement.pregrasp == {"centre_height": 0.11}, truth
        assert trace.plan.pregrasp["centre_height"] == 0.11


def test_a_box_standing_on_edge_is_wrapped_from_the_side_and_lifted(tmp_path):
    box = trimesh.creation.box((0.07, 0.035, 0.12))  # standing on its 7 x 3.5 cm end
    box.apply_translation((0.0, 0.0, 0.06))
    obj = vmgrasp.objects.load(_export(box, tmp_path / "box.stl"))
    fit = vmgrasp.fit_template(obj.mesh())
    assert fit.best.kind == "box" and fit.candidate("cylinder").graspable
    rules = PlacementRules()
    assert rules.standing_box_wrap
    assert [c.kind for c in placement_candidates(fit, Pose(), rules)][:2] == ["cylinder", "box"]
    result = vmgrasp.grasp_object(obj)
    placement = result.placement
    assert result.template.kind == "cylinder" and placement.approach == "side" and placement.clear
    approach = placement.template.pose.rotation[:, 0]  # the palm on a wide face: across the 3.5 cm
    assert abs(approach[1]) > 0.99
    assert placement.template.diameter == pytest.approx(0.035, abs=0.001)
    assert result.success, result.outcome.reason
    # the rule off: the box's top edge is pinched from above, and the box stays on the table
    off = vmgrasp.grasp_object(obj, rules=PlacementRules(standing_box_wrap=False))
    assert off.template.kind == "box" and off.placement.approach == "top edge"
    assert not off.success and off.outcome.height_gained < 0.01
    # lying flat it is no standing box: the pinch at a table's edge stays first
    lying = trimesh.creation.box((0.10, 0.08, 0.02))
    lying.apply_translation((0.0, 0.0, 0.01))
    flat = vmgrasp.fit_template(vmgrasp.objects.load(_export(lying, tmp_path / "flat.stl")).mesh())
    assert placement_candidates(flat, Pose(), rules)[0].kind == "box"


def test_a_preferred_clearance_passes_over_narrow_approaches_and_falls_back_to_the_first_that_clears():
    obj = vmgrasp.objects.load("ycb_sugar_box")
    fit, real = vmgrasp.fit_template(obj.mesh()), obj.real_object()
    # the nominal pose alone (the stop-37 open thumb, which turns this box's thumb out, off), its
    # wrap centred (stop 40's far share moves the first heading's wrap until it no longer clears)
    nominal = {"jitter_shift": 0.0, "jitter_yaw": 0.0, "jitter_thumb": 0.0, "section_far_share": 0.0}
    first = vmgrasp.place(fit, real, rules=PlacementRules(**nominal))
    assert first.clear and first.margin < 0.002 and first.tried == 1  # the first heading clears, narrowly
    wide = vmgrasp.place(fit, real, rules=PlacementRules(preferred_clearance=0.005, **nominal))
    assert wide.margin >= 0.005 and wide.tried > 1
    # none clears by 5 cm: the first that clears at all, as without the preference
    none = vmgrasp.place(fit, real, rules=PlacementRules(preferred_clearance=0.05, **nominal))
    assert (none.approach, none.margin, none.template) == (first.approach, first.margin, first.template)
    assert none.tried > wide.tried


def test_a_long_flat_bar_is_wrapped_as_a_handle_at_a_tables_edge_and_lifted(tmp_path):
    bar = trimesh.creation.box((0.20, 0.04, 0.01))  # 5 times as long as wide, lying flat
    bar.apply_translation((0.0, 0.0, 0.005))
    obj = vmgrasp.objects.load(_export(bar, tmp_path / "bar.stl"))
    fit = vmgrasp.fit_template(obj.mesh())
    assert fit.best.kind == "box" and fit.candidate("cylinder").graspable
    rules = PlacementRules()
    assert rules.long_box_ratio == 2.0
    assert [c.kind for c in placement_candidates(fit, Pose(), rules)][:2] == ["cylinder", "box"]
    result = vmgrasp.grasp_object(obj)
    placement = result.placement
    assert result.template.kind == "cylinder" and placement.approach.startswith("table edge, above")
    assert placement.support is not None and placement.clear
    assert result.success, result.outcome.reason
    # the rule off: the end is pinched at the table's edge, and the bar turns out of the pinch
    off = vmgrasp.grasp_object(obj, rules=PlacementRules(long_box_ratio=0.0))
    assert off.template.kind == "box" and off.placement.approach == "table edge"
    assert not off.success and off.outcome.height_gained < 0.09
    # a flat box under twice as long as wide keeps the pinch first
    plate = trimesh.creation.box((0.10, 0.08, 0.02))
    plate.apply_translation((0.0, 0.0, 0.01))
    short = vmgrasp.fit_template(vmgrasp.objects.load(_export(plate, tmp_path / "plate.stl")).mesh())
    assert short.best.kind == "box" and placement_candidates(short, Pose(), rules)[0].kind == "box"


def test_a_pencil_thin_rod_is_wrapped_at_the_wraps_least_diameter_and_lifted(tmp_path, monkeypatch):
    # 1 cm across, 16 cm long, lying on the table: thinner than the wrap's 1.5 cm template,
    # which the fit plans for (fit.THIN_ROD); the closure squeezes past it onto the rod
    from vmgrasp.objects import fit

    rod = trimesh.creation.cylinder(radius=0.005, height=0.16, sections=32)
    rod.apply_transform(trimesh.transformations.rotation_matrix(math.pi / 2, (0.0, 1.0, 0.0)))
    rod.apply_translation((0.0, 0.0, 0.005))
    path = _export(rod, tmp_path / "pencil.stl")
    result = vmgrasp.grasp_object(path)
    assert result.template.kind == "cylinder" and result.template.sizes["diameter"] == 0.015
    assert result.success, result.outcome.reason
    monkeypatch.setattr(fit, "THIN_ROD", False)
    refused = vmgrasp.grasp_object(path)  # no graspable template: the hand is not asked to try
    assert not refused.success and refused.plan is None


def test_the_jitter_clearance_passes_an_approach_the_moved_object_would_start_inside():
    """The ContactDB game controller's first approach from above clears its open hand at the
    nominal pose but not with the object 1 cm and 15 deg off (the trials' jitter): with
    PlacementRules.jitter_shift / jitter_yaw and jitter_search (the registry's thumb) the
    placement takes the next approach, tilted 20 deg, which clears every corner of that
    error; with the error off it keeps the first.
    Where no approach clears the corners (the sugar box, 9 cm across the palm), the first that
    clears at the nominal pose is kept."""
    from dataclasses import replace

    from vmgrasp import objects
    from vmgrasp.sweeps.placement import _worst_jitter_margin, place

    def placed(name, **rules):
        obj = objects.load(name)
        real = obj.real_object(Pose(), friction=1.0)
        rules = {"jitter_shift": 0.0, "jitter_yaw": 0.0, "jitter_search": True, "jitter_thumb": 0.0, **rules}
        return real, place(objects.fit_template(obj.mesh()), real, rules=PlacementRules(**rules))

    real, today = placed("cdb_game_controller")
    assert today.approach == "above, tilt 0 deg, shifted 2.5 cm" and today.margin >= 0.0
    robust_rules = PlacementRules(jitter_shift=0.01, jitter_yaw=15.0)
    assert _worst_jitter_margin(today.template, replace(real, support=today.support), robust_rules, PlanSettings(),
                                {}) < 0.0
    _, robust = placed("cdb_game_controller", jitter_shift=0.01, jitter_yaw=15.0)
    assert robust.approach == "above, tilt 20 deg, shifted 2.5 cm" and robust.tried > today.tried
    assert robust.pregrasp == {}
    assert _worst_jitter_margin(robust.template, replace(real, support=robust.support), robust_rules, PlanSettings(),
                                {}) >= 0.0
    _, sugar = placed("ycb_sugar_box")
    _, sugar_robust = placed("ycb_sugar_box", jitter_shift=0.01, jitter_yaw=15.0)
    assert sugar_robust.approach == sugar.approach and sugar_robust.template == sugar.template


def test_the_jitter_thumb_turns_the_open_thumb_out_where_the_moved_object_would_start_inside():
    """PlacementRules.jitter_thumb: the ContactDB game controller's first approach (from above,
    the registry's wrap thumb at THJ5 -0.7 rad) clears its open hand at the nominal pose but
    not with the object 1 cm and 15 deg off; with the rule the approach is kept and its open
    thumb turned 0.3 rad further out (THJ5 -1.0, the thumb's other joints as the registry's):
    at the worst corner of that error the open hand is 12 mm inside the object with the
    registry's thumb and 1 mm clear of it with the wider one (within the rule's 3 mm object
    clearance, so the margin is -2 mm). A jittered trial that starts with the thumb 7.5 mm
    inside the object without it starts clear and is lifted with it. The chips can, wrapped,
    whose open hand clears every corner, keeps the registry's thumb; and with the error
    off the rule does nothing."""
    from dataclasses import replace

    from vmgrasp import objects
    from vmgrasp.execution import Case, evaluate_many
    from vmgrasp.execution.objects import jittered
    from vmgrasp.sweeps.object_run import Jitter
    from vmgrasp.sweeps.placement import _worst_jitter_margin, place

    error = {"jitter_shift": 0.01, "jitter_yaw": 15.0, "jitter_search": False}
    before = PlacementRules(**error, jitter_thumb=0.0)
    rule = PlacementRules(**error, jitter_thumb=0.3)

    def placed(name, rules):
        obj = objects.load(name)
        real = obj.real_object(Pose(), friction=1.0)
        return real, place(objects.fit_template(obj.mesh()), real, rules=rules)

    real, plain = placed("cdb_game_controller", before)
    _, wide = placed("cdb_game_controller", rule)
    assert plain.approach == wide.approach == "above, tilt 0 deg, shifted 2.5 cm"
    assert plain.template == wide.template and plain.pregrasp == {}
    assert wide.pregrasp == {"open_posture": {"rh_THJ5": -1.0, "rh_THJ4": 1.15, "rh_THJ2": -0.5, "rh_THJ1": -0.26}}
    support = replace(real, support=wide.support)
    plain_worst = _worst_jitter_margin(plain.template, support, rule, PlanSettings(), {})
    wide_worst = _worst_jitter_margin(wide.template, support, rule, PlanSettings(), wide.pregrasp)
    assert plain_worst < -0.01 < -rule.object_clearance < wide_worst < 0.0
    offset = Jitter().offsets("cdb_game_controller", 0)[2]
    moved = jittered(real, wide.template.pose.position, *offset)
    outcomes = evaluate_many([Case(plain.plan(PlanSettings()), moved), Case(wide.plan(PlanSettings()), moved)])
    assert outcomes[0].status == "invalid" and "starts inside: rh_thmiddle" in outcomes[0].reason
    assert outcomes[1].success, outcomes[1].reason
    # the chips can wrapped (since stop 45 its top's sphere goes first: top_sphere_from off here)
    chips = placed("ycb_chips_can", replace(rule, top_sphere_from=0.0))[1]
    assert chips.approach == "side" and chips.pregrasp == {}
    _, off = placed("cdb_game_controller", PlacementRules(jitter_shift=0.0, jitter_yaw=0.0, jitter_thumb=0.3))
    assert off.pregrasp == {} and off.template == plain.template


def test_a_thick_flat_object_is_taken_from_above_by_the_sphere_and_lifted(tmp_path):
    # the YCB large clamp lies flat, 3.7 cm thick: pinched at a table's edge it is left on the
    # table; taken from above by the fit's 7.2 cm sphere (PlacementRules.thick_box_sphere) it is lifted
    rules = PlacementRules()
    assert (rules.thick_box_sphere, rules.thick_box_sphere_below) == (0.025, 0.08)
    clamp = vmgrasp.objects.load("ycb_large_clamp")
    fit = vmgrasp.fit_template(clamp.mesh())
    assert fit.best.kind == "box" and fit.best.sizes["thickness"] > 0.035
    assert [c.kind for c in placement_candidates(fit, Pose(), rules)][:2] == ["sphere", "box"]
    result = vmgrasp.grasp_object(clamp)
    assert result.template.kind == "sphere" and result.placement.approach.startswith("above")
    assert result.success, result.outcome.reason
    off = vmgrasp.grasp_object(clamp, rules=PlacementRules(thick_box_sphere=0.0))
    assert off.template.kind == "box" and off.placement.approach == "table edge"
    assert not off.success and off.outcome.height_gained < 0.05

    def first(size: tuple[float, float, float], **changes) -> str:
        box = trimesh.creation.box(size)
        box.apply_translation((0.0, 0.0, size[2] / 2))
        fitted = vmgrasp.fit_template(vmgrasp.objects.load(_export(box, tmp_path / f"{size}.stl")).mesh())
        assert fitted.best.kind == "box"
        return placement_candidates(fitted, Pose(), dataclasses.replace(rules, **changes))[0].kind

    assert first((0.07, 0.055, 0.03)) == "sphere"  # its sphere is 6.3 cm
    assert first((0.07, 0.055, 0.03), thick_box_sphere=0.035) == "box"
    assert first((0.10, 0.07, 0.02)) == "box"  # thinner than 2.5 cm: pinched
    assert first((0.09, 0.07, 0.04)) == "box"  # its 8.2 cm sphere would be planned as a large ball
    assert first((0.09, 0.07, 0.04), thick_box_sphere_below=0.09) == "sphere"


def test_the_thick_box_rule_s_sphere_is_enlarged_to_its_floor_only_where_it_moves_it():
    # the padlock's least-squares sphere (4.8 cm) is smaller than its 5.5 x 7.1 cm footprint;
    # thick_box_sphere_least (off by default: not adopted at stop 39) enlarges it about its centre
    padlock = vmgrasp.objects.load("ycb_padlock")
    fit = vmgrasp.fit_template(padlock.mesh())
    pose = padlock.real_object(Pose()).pose
    today = placement_candidates(fit, pose, PlacementRules())
    assert PlacementRules().thick_box_sphere_least == 0.0
    assert today[0].kind == "sphere" and today[0].sizes["diameter"] == pytest.approx(0.0482, abs=5e-4)
    grown = placement_candidates(fit, pose, PlacementRules(thick_box_sphere_least=0.055))
    assert grown[0].sizes == {"diameter": 0.055} and grown[0].graspable
    assert np.allclose(grown[0].pose.position, today[0].pose.position)
    assert grown[0].reason.endswith("enlarged to 5.5 cm for a thick flat box (thick_box_sphere_least)")
    assert [(c.kind, c.sizes) for c in grown[1:]] == [(c.kind, c.sizes) for c in today[1:]]
    # a floor below the fit's sphere, or the thick-box rule off, leaves it as fitted
    assert placement_candidates(fit, pose, PlacementRules(thick_box_sphere_least=0.04))[0].sizes == today[0].sizes
    off = placement_candidates(fit, pose, PlacementRules(thick_box_sphere=0.0, thick_box_sphere_least=0.055))
    assert off[0].kind == "box" and [c.sizes for c in off if c.kind == "sphere"] == [today[0].sizes]
    # a ball the fit ranks a sphere first is not the rule's: never enlarged
    golf = vmgrasp.objects.load("ycb_golf_ball")
    ball = vmgrasp.fit_template(golf.mesh())
    first = placement_candidates(ball, golf.real_object(Pose()).pose, PlacementRules(thick_box_sphere_least=0.065))[0]
    assert first.kind == "sphere" and first.sizes["diameter"] < 0.045


def test_the_thick_box_rule_s_sphere_takes_its_own_centre_height_and_a_ball_keeps_the_small_ball_s():
    # thick_box_centre_height (off by default: searched and not adopted at stop 44) places the sphere
    # the thick-box rule moves ahead of the padlock's flat box along the fingers on its own; the golf
    # ball, whose fit ranks its sphere first, is not the rule's and keeps ball_centre_height
    assert PlacementRules().thick_box_centre_height == 0.0
    padlock, golf = vmgrasp.objects.load("ycb_padlock"), vmgrasp.objects.load("ycb_golf_ball")
    fit, real = vmgrasp.fit_template(padlock.mesh()), padlock.real_object(Pose())
    moved = thick_box_sphere(fit, real.pose, PlacementRules())
    assert moved is placement_candidates(fit, real.pose, PlacementRules())[0]
    assert moved.kind == "sphere" and fit.candidates[0].kind == "box"
    assert thick_box_sphere(fit, real.pose, PlacementRules(thick_box_sphere=0.0)) is None
    ball = vmgrasp.fit_template(golf.mesh())
    assert thick_box_sphere(ball, golf.real_object(Pose()).pose, PlacementRules()) is None
    own = PlacementRules(thick_box_centre_height=0.10)
    assert place(fit, real).pregrasp["centre_height"] == 0.11
    assert place(fit, real, rules=own).pregrasp["centre_height"] == 0.10
    assert place(ball, golf.real_object(Pose()), rules=own).pregrasp["centre_height"] == 0.11


def _placed_prism(folder, width: float, depth: float, height: float, **rules):
    """The placement of an upright elliptic prism ``width`` x ``depth`` x ``height`` [m] standing
    on the table (a user's mesh in ``folder``), under today's rules with ``rules`` changed."""
    from vmgrasp.sweeps.placement import place

    prism = trimesh.creation.cylinder(radius=0.5, height=height, sections=64)
    prism.apply_scale((width, depth, 1.0))
    prism.apply_translation((0.0, 0.0, height / 2))
    obj = vmgrasp.objects.load(_export(prism, folder / f"prism_{width}_{depth}_{height}.stl"))
    return place(vmgrasp.fit_template(obj.mesh()), obj.real_object(Pose()), rules=PlacementRules(**rules))


def test_a_flattened_upright_section_s_width_adds_its_share_to_the_wrap_s_diameter(tmp_path):
    # an upright elliptic prism 8 x 5 cm is wrapped across its 5 cm depth; section_width_share
    # (off by default: not adopted at stop 39) adds that share of the 3 cm excess width
    def placed(width: float, depth: float, **rules) -> tuple[str, float]:
        p = _placed_prism(tmp_path, width, depth, 0.15, **rules)
        return p.approach, p.template.diameter

    assert PlacementRules().section_width_share == 0.0
    approach, today = placed(0.08, 0.05)
    assert approach == "side" and today == pytest.approx(0.05, abs=1e-3)
    assert placed(0.08, 0.05, section_width_share=0.5)[1] == pytest.approx(0.05 + 0.5 * 0.03, abs=1.5e-3)
    assert placed(0.08, 0.05, section_width_share=1.0)[1] == pytest.approx(0.08, abs=1.5e-3)
    # capped at the wrap's largest diameter (wrapped: stop 45's top sphere, first for a fit this
    # wide, off); a round section's width is its depth: unchanged
    capped = placed(0.11, 0.06, section_width_share=1.0, top_sphere_from=0.0)
    assert capped == ("side", vmgrasp.Cylinder.limits["diameter"][1])
    assert placed(0.06, 0.06, section_width_share=0.5)[1] == pytest.approx(placed(0.06, 0.06)[1], abs=1e-4)


def test_a_flattened_upright_section_s_wrap_moves_towards_its_fingers_by_its_share(tmp_path):
    # a 7.5 x 5 cm prism wrapped across its 5 cm depth reaches 1.25 cm beyond the template's
    # circle on the fingers' side; section_far_share (searched at stop 39, 0.5 adopted at stop
    # 40) moves the wrap that share of it towards the fingers
    from vmgrasp.sweeps.placement import _open_hand

    def placed(width: float, depth: float, share: float):
        return _placed_prism(tmp_path, width, depth, 0.13, section_far_share=share)

    assert PlacementRules().section_far_share == 0.5
    today, moved = placed(0.075, 0.05, 0.0), placed(0.075, 0.05, 0.5)
    assert today.approach == moved.approach == "side"
    assert moved.template.diameter == pytest.approx(today.template.diameter, abs=1e-9) == pytest.approx(0.05, abs=1e-3)
    step = np.asarray(moved.template.pose.position) - np.asarray(today.template.pose.position)
    assert np.linalg.norm(step) == pytest.approx(0.5 * (0.075 - 0.05) / 2, abs=1e-3)
    fingers = _open_hand(moved.template, PlanSettings(), moved.pregrasp)[0].rotation[:, 2]
    assert step @ fingers == pytest.approx(np.linalg.norm(step), abs=1e-4)  # along the open fingers
    # a round section reaches no further than its circle: it stays (within the fit's 1-2 mm)
    round_today, round_moved = placed(0.06, 0.06, 0.0), placed(0.06, 0.06, 0.5)
    shift = np.asarray(round_moved.template.pose.position) - np.asarray(round_today.template.pose.position)
    assert np.linalg.norm(shift) < 0.002


def test_a_standing_box_is_lifted_with_its_wrap_moved_towards_the_fingers(tmp_path):
    """A box 8.5 x 4.5 x 16 cm standing on its end (a user's mesh, one of the section search's
    shapes), wrapped from the side: with stop 40's far share (0.5) it is lifted; wrapped
    centred on its held part it falls from the hand (benchmarks/tune_section_width.py: 5 of 5
    trials against 2)."""
    box = trimesh.creation.box((0.085, 0.045, 0.16))
    box.apply_translation((0.0, 0.0, 0.08))
    path = _export(box, tmp_path / "standing_box.stl")
    moved = vmgrasp.grasp_object(path)
    assert moved.template.kind == "cylinder" and moved.placement.approach == "side"
    assert moved.success, moved.outcome.reason
    centred = vmgrasp.grasp_object(path, rules=PlacementRules(section_far_share=0.0))
    assert centred.placement.approach == "side" and centred.template.sizes == moved.template.sizes
    assert not centred.success and "rose -" in centred.outcome.reason
