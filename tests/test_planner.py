import mujoco
import numpy as np
import pytest

import vmgrasp
from vmgrasp import grasps
from vmgrasp.errors import PlanningError, TemplateError, UnknownNameError
from vmgrasp.planning.coupled_model import build_coupled_model

SIZES = [
    ("cylinder", 0.03),
    ("cylinder", 0.05),
    ("cylinder", 0.07),
    ("sphere", 0.05),
    ("sphere", 0.07),
    ("sphere", 0.09),
    ("box", 0.01),
    ("box", 0.02),
    ("box", 0.03),
]

# Tolerance on the final skin gap of the distal attracted points: the planned skin
# rests `squeeze` inside the surface, held there by the ReLU springs against the pull
# of terminals `pull_depth` deeper; a point counts as at the surface when its skin lies
# between squeeze + 1 mm inside and 1.5 mm outside (the ReLU damper starts at
# gamma * z_rest, about 1.5 mm outside the rest).
INSIDE_TOL = 0.001
OUTSIDE_TOL = 0.0015


@pytest.mark.parametrize("kind, size", SIZES)
def test_plan_settles_on_the_surface(plan_of, kind, size):
    plan = plan_of(kind, size)
    d = plan.diagnostics
    squeeze = plan.params.squeeze
    assert d.settled, f"{kind} {size} did not settle within {plan.params.max_time} s"
    distal = {k: v for k, v in d.final_gap.items() if k.endswith("distal")}
    assert len(distal) == (2 if kind == "box" else 5)
    for site, gap in distal.items():
        assert -squeeze - INSIDE_TOL <= gap <= OUTSIDE_TOL, (site, gap)
    # no repelled point goes past its rest length by more than a few millimetres
    assert d.rest_violation < 0.006  # transient overshoot at first contact (measured up to 5.3 mm)
    # the planned squeeze is deliberate: no finger deeper than squeeze + 1 mm
    assert max(d.penetration.values()) <= squeeze + INSIDE_TOL
    assert d.penetration.get("palm", 0.0) == 0.0
    assert d.j1_over_j2 < 0.02


@pytest.mark.parametrize("kind, size", SIZES)
def test_plan_is_passive(plan_of, kind, size):
    d = plan_of(kind, size).diagnostics
    assert d.energy_growth <= 1e-9
    # measured final / initial: wraps and spheres 0.008-0.024; boxes 0.22-0.31 (the open
    # index starts near the posture every pinch ends in, so it starts with little energy)
    assert d.energy_final < (0.4 if kind == "box" else 0.05) * d.energy_initial


@pytest.mark.parametrize("size", [0.03, 0.05, 0.07])
def test_medium_wrap_pinches_before_enclosing(plan_of, size):
    arrival = plan_of("cylinder", size).diagnostics.arrival_time
    pinch = max(arrival["rh_att_thdistal"], arrival["rh_att_ffdistal"])
    enclosure = min(arrival["rh_att_rfdistal"], arrival["rh_att_lfdistal"])
    assert pinch < enclosure


def test_plan_shapes_and_fixed_wrist(plan_of):
    plan = plan_of("cylinder", 0.05)
    assert plan.q.shape == (len(plan.times), 24)
    assert plan.times[0] == 0.0 and np.all(np.diff(plan.times) > 0)
    # the wrist is held at the pre-grasp's angles: radial deviation at its limit, no flexion
    np.testing.assert_allclose(plan.q[:, :2], np.tile([0.17, 0.0], (len(plan.times), 1)))
    assert np.all(plan.q[-1, 3] > plan.q[0, 3] + 0.5)  # FFJ3 closed


def test_determinism(plan_of):
    again = vmgrasp.plan(vmgrasp.Cylinder(diameter=0.05))
    np.testing.assert_array_equal(again.q, plan_of("cylinder", 0.05).q)


def test_numpy_backend_gives_the_same_plan():
    """The first second of the sphere's closure, stepped with either callback."""
    from vmgrasp.planning.planner import simulate

    entry = grasps.get("power_sphere")
    coupled = build_coupled_model(vmgrasp.Sphere(diameter=0.07), entry, entry.default_params().replace(max_time=1.0))
    fast = simulate(coupled)
    slow = simulate(coupled, backend="numpy")
    np.testing.assert_allclose(fast.qpos, slow.qpos, atol=1e-9)


def test_a_plan_that_never_reaches_the_template_is_refused():
    """k0 = 0: no contractive spring pulls, the hand settles open with every gap 23-74 mm."""
    with pytest.raises(PlanningError, match=r"never reached the template: no finger came within 1 mm .* 23-74 mm away"):
        vmgrasp.plan(vmgrasp.Cylinder(diameter=0.05), overrides={"k0": 0.0})
    with pytest.raises(PlanningError, match="only th came within 1 mm"):
        vmgrasp.plan(vmgrasp.Sphere(diameter=0.07), overrides={"max_time": 2.0})


def test_pose_only_moves_the_hand(plan_of):
    pose = vmgrasp.Pose((0.3, -0.1, 0.2), (0.9238795, 0.0, 0.0, 0.3826834))
    moved = vmgrasp.plan(vmgrasp.Cylinder(diameter=0.05, pose=pose))
    np.testing.assert_allclose(moved.q, plan_of("cylinder", 0.05).q, atol=1e-4)
    assert moved.palm_pose.position != plan_of("cylinder", 0.05).palm_pose.position


def test_callback_removed_after_plan(plan_of):
    plan_of("sphere", 0.07)
    assert mujoco.get_mjcb_control() is None


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda: vmgrasp.Cylinder(diameter=-0.05), "must be positive"),
        (lambda: vmgrasp.Cylinder(diameter=0.0), "must be positive"),
        (lambda: vmgrasp.Cylinder(diameter=float("nan")), "must be finite"),
        (lambda: vmgrasp.Sphere(diameter=0.3), "outside what the hand can grasp"),
        (lambda: vmgrasp.make_template("cone", diameter=0.05), "unknown template kind 'cone'"),
    ],
)
def test_bad_templates(make, message):
    with pytest.raises((TemplateError, UnknownNameError), match=message):
        make()


def test_unknown_parameter_lists_known_ones():
    with pytest.raises(UnknownNameError, match="unknown parameter 'stiffness'; known: k_obj"):
        vmgrasp.plan(vmgrasp.Cylinder(), overrides={"stiffness": 1.0})


def test_wrong_grasp_for_template():
    with pytest.raises(PlanningError, match="plans for a cylinder"):
        vmgrasp.plan(vmgrasp.Sphere(), grasp="medium_wrap")


def test_lateral_pinch_presses_the_box_between_index_and_thumb(plan_of):
    plan = plan_of("box", 0.02)
    gaps = plan.diagnostics.final_gap
    # the index (on the -z face) and the thumb (on the +z face) both end on the box
    assert gaps["rh_att_ffdistal"] < 0 and gaps["rh_att_thdistal"] < 0
    # ... on opposite sides: signed offset along the box normal, from the final posture
    coupled = build_coupled_model(plan.template, grasps.get(plan.grasp), plan.params)
    data = mujoco.MjData(coupled.model)
    ok = coupled.hand_qpos >= 0
    data.qpos[coupled.hand_qpos[ok]] = plan.q[-1, ok]
    mujoco.mj_kinematics(coupled.model, data)
    normal = plan.template.pose.rotation[:, 2]
    centre = np.asarray(plan.template.pose.position)
    index_side = (data.site("rh_att_ffdistal").xpos - centre) @ normal
    thumb_side = (data.site("rh_att_thdistal").xpos - centre) @ normal
    assert index_side < 0 < thumb_side
    assert set(gaps) == {"rh_att_ffproximal", "rh_att_ffmiddle", "rh_att_ffdistal", "rh_att_thdistal"}


def test_thick_box_outside_the_hands_reach():
    with pytest.raises(TemplateError, match="outside what the hand can grasp"):
        vmgrasp.FlatBox(thickness=0.045)


def test_calm_runs_count_consecutive_calm_samples():
    from vmgrasp.planning.planner import _calm_runs

    moving = np.array([0, 0, 1, 0, 0, 0, 1, 0], dtype=bool)
    np.testing.assert_array_equal(_calm_runs(moving, 3), [4, 5, 0, 1, 2, 3, 0, 1])
    np.testing.assert_array_equal(_calm_runs(np.zeros(3, dtype=bool), 0), [1, 2, 3])


def test_settling_criterion_is_met_at_the_end(plan_of):
    plan = plan_of("cylinder", 0.05)
    p = plan.params
    window = int(np.ceil(p.settle_window * p.sample_rate))
    speeds = np.abs(np.diff(plan.q[-window - 1 :], axis=0)) * p.sample_rate
    assert speeds.max() < 2 * p.settle_speed  # finite differences of the calm tail


def test_unstable_plan_is_an_error_and_restores_mujoco_state():
    with pytest.raises(PlanningError, match="went unstable after t="):
        vmgrasp.plan(vmgrasp.Sphere(), overrides={"k_obj": 1e5, "timestep": 0.01, "c_max": 0.0})
    assert mujoco.get_mjcb_control() is None
    assert mujoco.get_mju_user_warning() is None


def test_open_thumb_that_cannot_clear_a_box_is_refused():
    from vmgrasp.planning.mechanisms import lateral_pinch

    box = vmgrasp.FlatBox(thickness=0.04)
    config = grasps.get("lateral_pinch").pregrasp
    assert lateral_pinch.thumb_open_posture(box, config)  # 10.5 mm: the grid clears up to 11.7 mm
    with pytest.raises(PlanningError, match=r"clears a 4.0 cm thick box by 12 mm \(at most 11.7 mm\)"):
        lateral_pinch.thumb_open_posture(box, config.replace(thumb_clearance=0.012))
    with pytest.raises(PlanningError, match=r"clears a 4.0 cm thick box by 12 mm"):
        vmgrasp.plan(box, pregrasp={"thumb_clearance": 0.012})
