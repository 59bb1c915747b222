import dataclasses

import numpy as np
import pytest

import vmgrasp
from vmgrasp.execution import Case, MeshShape, RealObject, evaluate, evaluate_many, object_from_template, perturbation
from vmgrasp.execution.evaluate import start_overlap
from vmgrasp.execution.world import build_world
from vmgrasp.sweeps.runner import moved_plan

MATCHED = [("cylinder", 0.03), ("cylinder", 0.05), ("cylinder", 0.07), ("sphere", 0.05), ("sphere", 0.07),
           ("sphere", 0.09), ("box", 0.01), ("box", 0.02), ("box", 0.03)]  # fmt: skip


@pytest.mark.parametrize("kind, size", MATCHED)
def test_matched_object_is_lifted(plan_of, kind, size):
    outcome = evaluate(plan_of(kind, size))
    assert outcome.status == "success", outcome.reason
    assert outcome.height_gained > 0.08
    assert outcome.drift < 0.02 and outcome.rotation < 15
    assert sum(outcome.contacts.values()) >= 2


def test_plan_that_never_closes_fails(plan_of):
    plan = plan_of("cylinder", 0.05)
    frozen = dataclasses.replace(plan, q=np.repeat(plan.q[:1], len(plan.times), axis=0))
    outcome = evaluate(frozen)
    assert outcome.status == "failure"
    assert "rose" in outcome.reason and outcome.height_gained < 0.01


def test_far_too_large_sphere_fails(plan_of):
    plan = plan_of("sphere", 0.05)
    outcome = evaluate(plan, object_from_template(plan.template, sizes={"diameter": 0.11}))
    assert not outcome.success
    assert outcome.status == "invalid" and "starts inside" in outcome.reason


def test_object_displaced_out_of_the_hand_fails(plan_of):
    plan = plan_of("cylinder", 0.05)
    # 6 cm further along the approach direction (the template's +x): beyond the fingertips' reach
    outcome = evaluate(plan, object_from_template(plan.template, offset=(0.06, 0.0, 0.0)))
    assert outcome.status == "failure"
    assert sum(outcome.contacts.values()) == 0


def test_batched_equals_one_at_a_time(plan_of):
    plan = plan_of("cylinder", 0.05)
    objects = [
        object_from_template(plan.template),
        object_from_template(plan.template, sizes={"diameter": 0.04}),
        object_from_template(plan.template, offset=(0.0, 0.01, 0.0), rotations=[("z", 20.0)]),
    ]
    batch = evaluate_many([Case(plan, o) for o in objects], nthread=2)
    single = [evaluate(plan, o) for o in objects]
    assert [b.to_dict() for b in batch] == [s.to_dict() for s in single]


def test_shake6_reports_six_pushes(plan_of):
    outcome = evaluate(plan_of("sphere", 0.07), protocol="shake6")
    assert outcome.protocol == "shake6"
    assert outcome.shakes_passed == 6 and outcome.success


def test_j1_above_j2_is_reported(plan_of):
    plan = plan_of("cylinder", 0.05)
    q = plan.q.copy()
    i1, i2 = plan.joint_names.index("rh_FFJ1"), plan.joint_names.index("rh_FFJ2")
    q[:, i1] = q[:, i2] + 0.3
    outcome = evaluate(dataclasses.replace(plan, q=q))
    assert outcome.plan_j1_over_j2 == pytest.approx(0.3)
    assert evaluate(plan).plan_j1_over_j2 <= 0.01


def test_mesh_object_is_grasped_like_its_primitive(plan_of, tmp_path):
    trimesh = pytest.importorskip("trimesh")
    plan = plan_of("cylinder", 0.05)
    path = tmp_path / "cylinder.stl"
    trimesh.creation.cylinder(radius=0.025, height=0.15, sections=48).export(path)
    mesh = RealObject(shape=MeshShape(pieces=(str(path),), pose=plan.template.pose))
    outcome = evaluate(plan, mesh)
    assert outcome.success, outcome.reason


def test_a_mesh_of_several_pieces_collides_piece_by_piece(plan_of, tmp_path):
    """A cylinder in two stacked pieces (as a folder of convex pieces comes) is held like one."""
    trimesh = pytest.importorskip("trimesh")
    plan = plan_of("cylinder", 0.05)
    paths = []
    for k, z in enumerate((-0.0375, 0.0375)):
        piece = trimesh.creation.cylinder(radius=0.025, height=0.075, sections=48)
        piece.apply_translation((0, 0, z))
        paths.append(tmp_path / f"collision_{k:03d}.obj")
        piece.export(paths[-1])
    obj = RealObject(shape=MeshShape(pieces=tuple(map(str, paths)), pose=plan.template.pose))
    world = build_world(plan.palm_pose, obj, plan.wrist())
    assert len(world.object_geoms) == 2
    outcome = evaluate(plan, obj)
    assert outcome.success, outcome.reason


def test_unknown_protocol():
    with pytest.raises(vmgrasp.UnknownNameError, match="unknown protocol 'wobble'; known: lift, shake6"):
        evaluate_many([], protocol="wobble")


@pytest.mark.parametrize("tilt", [10.0, -10.0])
def test_tilted_cylinder_template_keeps_the_forearm_and_thumb_clear(plan_of, tilt):
    """A 10 deg tilt in the palm's plane once put the forearm 18 mm into the table (wrist
    straight) or the open thumb into a 7 cm cylinder; the deviated wrist and the swung-out
    thumb now leave the open hand clear."""

    plan = plan_of("cylinder", 0.07)
    moved = moved_plan(plan, perturbation(rotations=(("x", tilt),)))
    world = build_world(moved.palm_pose, object_from_template(plan.template), moved.wrist())
    assert start_overlap(moved, world) is None
    # the same start with the wrist straight puts the forearm into the table
    if tilt > 0:
        straight = build_world(moved.palm_pose, object_from_template(plan.template))
        overlap = start_overlap(dataclasses.replace(moved, q=np.where(np.arange(24) < 2, 0.0, moved.q)), straight)
        assert overlap is not None and overlap[0] == "rh_forearm_c in support_table"


@pytest.mark.parametrize("thickness", [0.01, 0.02, 0.03])
def test_box_a_centimetre_nearer_the_thumb_starts_clear(plan_of, thickness):
    """With the open thumb 8 mm above the face, a 2 cm box 1 cm nearer the thumb than its
    template started 0.2 mm inside the thumb; the thumb now clears the face by 10.5 mm."""

    plan = plan_of("box", thickness)
    for normal_offset, clear in ((0.01, True), (-0.01, False)):  # index side: 8 mm gap
        moved = moved_plan(plan, perturbation(offset=(0.0, 0.0, normal_offset)))
        overlap = start_overlap(moved, build_world(moved.palm_pose, object_from_template(plan.template)))
        assert (overlap is None) == clear, overlap


def test_boxes_a_centimetre_nearer_the_thumb_are_lifted(plan_of):
    """The boxes' normal-axis tolerance reaches +1 cm on all three matched boxes."""

    cases = []
    for thickness in (0.01, 0.02, 0.03):
        plan = plan_of("box", thickness)
        moved = moved_plan(plan, perturbation(offset=(0.0, 0.0, 0.01)))
        cases.append(Case(moved, object_from_template(plan.template)))
    outcomes = evaluate_many(cases, protocol="lift", nthread=2)
    assert [o.status for o in outcomes] == ["success"] * 3, [o.reason for o in outcomes]


def test_reported_normal_forces_are_those_of_the_simulated_state(plan_of):
    """The outcome's per-finger normal forces against an independent computation: a live
    MjData stepped with mj_step through the same commands, its contact forces read with
    mj_contactForce at the end of the closure. With the servo commands left out (as once
    happened) the index, middle and ring fingers read 0 N while they press 1-3 N."""
    import mujoco

    from vmgrasp.execution import get_protocol
    from vmgrasp.execution.evaluate import Schedule, initial_state

    plan = plan_of("cylinder", 0.05)
    outcome = evaluate(plan)
    world = build_world(plan.palm_pose, object_from_template(plan.template), plan.wrist())
    model = world.model
    data = mujoco.MjData(model)
    mujoco.mj_setState(model, data, initial_state(plan, world), mujoco.mjtState.mjSTATE_FULLPHYSICS)
    schedule = Schedule(plan, [world], get_protocol("lift"))
    controls = schedule.controls(0, schedule.grasp_steps, lift=False)[0]
    for row in controls:
        data.ctrl[:] = row[: model.nu]
        data.mocap_pos[0] = row[model.nu : model.nu + 3]
        data.mocap_quat[0] = row[model.nu + 3 :]
        mujoco.mj_step(model, data)
    mujoco.mj_forward(model, data)
    live: dict[str, float] = {}
    wrench = np.zeros(6)
    for i in range(data.ncon):
        c = data.contact[i]
        bodies = {int(model.geom_bodyid[c.geom1]), int(model.geom_bodyid[c.geom2])}
        if world.object_body not in bodies:
            continue
        hand = [b for b in bodies if b in world.finger_of_body]
        if hand:
            mujoco.mj_contactForce(model, data, i, wrench)
            finger = world.finger_of_body[hand[0]]
            live[finger] = live.get(finger, 0.0) + wrench[0]
    assert set(live) == set(outcome.normal_force)
    for finger, force in live.items():
        assert outcome.normal_force[finger] == pytest.approx(force, rel=0.05, abs=0.05), finger
    assert min(outcome.normal_force[f] for f in ("ff", "mf", "th")) > 0.5  # they press


def test_a_simulation_that_warns_is_unstable_and_writes_no_log(plan_of, tmp_path, monkeypatch):
    """An absurdly dense ball (1e18 kg/m^3) makes MuJoCo warn (huge QACC); the warning is the
    reason, only that case is charged with it, and no MUJOCO_LOG.TXT appears."""
    monkeypatch.chdir(tmp_path)
    plan = plan_of("sphere", 0.07)
    heavy = object_from_template(plan.template, density=1e18)
    bad, good = evaluate_many([Case(plan, heavy), Case(plan, object_from_template(plan.template))])
    assert bad.status == "unstable" and bad.reason.startswith("MuJoCo warned during the simulation: Nan, Inf or huge")
    assert good.success, good.reason
    assert not list(tmp_path.iterdir())


def test_the_rest_floor_caps_the_squeeze():
    from vmgrasp.planning.mechanisms.common import rest_length

    surface, skin = 0.035, 0.0095  # a 7 cm cylinder, a distal skin radius
    # 44.5 mm - 30 mm = 14.5 mm, under the floor 0.35 x 44.5 = 15.575 mm: the floor decides
    assert rest_length(surface, skin, vmgrasp.Params(squeeze=0.03, rest_floor=0.35)) == pytest.approx(0.015575)
    # at 0.3 the floor is 13.35 mm: the squeeze decides
    assert rest_length(surface, skin, vmgrasp.Params(squeeze=0.03, rest_floor=0.3)) == pytest.approx(0.0145)


def test_the_wrap_s_deeper_grip_carries_a_heavier_cylinder():
    # measured (benchmarks/tuning/medium_wrap_grip.toml, payload ladder at friction 0.7): the
    # held-out 6 cm wrap holds 1.5 kg with today's grip and drops 1.25 kg with the earlier one
    # (squeeze 25 mm capped by the rest floor 0.5, settle 0.05 rad/s)
    template = vmgrasp.Cylinder(diameter=0.06)
    density = 1.25 / (np.pi * template.radius**2 * template.height)
    obj = object_from_template(template, density=density, friction=0.7)
    today = evaluate(vmgrasp.plan(template), obj)
    earlier = evaluate(vmgrasp.plan(template, overrides=dict(squeeze=0.025, rest_floor=0.5, settle_speed=0.05)), obj)
    assert today.success, today.reason
    assert not earlier.success and "rose" in earlier.reason


def test_the_sphere_s_closer_fingers_carry_a_heavier_ball():
    # measured (benchmarks/payload.py --held-out, the ladder at friction 0.7; the spread chosen in
    # benchmarks/tuning/power_sphere_spread.toml): the held-out 8 cm sphere holds 0.6 kg with the
    # fingers spread 0.2 rad and drops 0.45 kg with the earlier 0.35 rad; at the end of the
    # closure the ring finger, the one under the ball's equator, presses 7.8 N against 4.8 N
    template = vmgrasp.Sphere(diameter=0.08)
    density = 0.6 / (4.0 / 3.0 * np.pi * template.radius**3)
    obj = object_from_template(template, density=density, friction=0.7)
    today = evaluate(vmgrasp.plan(template), obj)
    earlier = evaluate(vmgrasp.plan(template, overrides=dict(spread=0.35)), obj)
    assert today.success, today.reason
    assert not earlier.success and "rose -30" in earlier.reason  # it fell to the floor
