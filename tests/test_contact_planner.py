"""The contact-point baseline (planner "contact"): synthesis on each template kind, its
execution path, its plan files, and the two-of-three rule of the comparison."""

import json
import math
import subprocess
import sys

import mujoco
import numpy as np
import pytest

import vmgrasp
from vmgrasp import grasps
from vmgrasp.errors import ParameterError, PlanFileError
from vmgrasp.hand import JOINT_NAMES
from vmgrasp.outcome import Outcome
from vmgrasp.plan_file import Plan
from vmgrasp.planning.contact import ContactExecution, outer_inner
from vmgrasp.planning.contact_synthesis import ContactSettings, synthesise
from vmgrasp.planning.coupled_model import build_coupled_model
from vmgrasp.poses import Pose, quat_from_axis_angle
from vmgrasp.sweeps.compare import Combination, pairwise
from vmgrasp.sweeps.tolerance import Interval
from vmgrasp.sweeps.variants import variants_for, vote

TURNED = Pose((0.1, -0.05, 0.3), tuple(quat_from_axis_angle((0.3, 1.0, 0.2), 0.7)))
"""A template pose away from the origin, so that a frame error shows."""

SURFACE_TOLERANCE = 0.001
"""[m] every finger's fingertip pad lies this close to the template surface (the phalanx
points are laid on it where the posture allows: the pinch's index cannot lay its proximal
phalanx on a thin box's face while its pad is there, and it stays ~9 mm off)."""
PENETRATION_TOLERANCE = 0.001
"""[m] no skin point (the planner's model of the hand's surface, as the VMC plan's) and no
collision geom of a link without skin points lies deeper than this inside the template."""
SKINNED_GEOM_TOLERANCE = 0.005
"""[m] a skinned link's collision geom may reach this far inside: the phalanges' collision
capsules are a few millimetres thicker than the skins at their sides."""


def _analytic_sdf(template, points):
    """The distance to the surface computed here from the template's own numbers."""
    local = (np.asarray(points) - np.asarray(template.pose.position)) @ template.pose.rotation
    if template.kind == "sphere":
        return np.linalg.norm(local, axis=1) - template.radius
    if template.kind == "cylinder":  # finite, with flat caps
        radial = np.linalg.norm(local[:, :2], axis=1) - template.radius
        axial = np.abs(local[:, 2]) - template.height / 2
        d = np.stack([radial, axial], axis=1)
        return np.linalg.norm(np.maximum(d, 0), axis=1) + np.minimum(d.max(axis=1), 0)
    half = np.array([template.width, template.length, template.thickness]) / 2
    d = np.abs(local) - half
    return np.linalg.norm(np.maximum(d, 0), axis=1) + np.minimum(d.max(axis=1), 0)


TEMPLATES = {
    "cylinder": vmgrasp.Cylinder(diameter=0.05, pose=TURNED),
    "sphere": vmgrasp.Sphere(diameter=0.07, pose=TURNED),
    "box": vmgrasp.FlatBox(thickness=0.02, pose=TURNED),
}


@pytest.fixture(scope="module", params=sorted(TEMPLATES))
def surface_grasp(request):
    template = TEMPLATES[request.param]
    entry = grasps.for_template(template.kind)
    coupled = build_coupled_model(template, entry, entry.default_params())
    grasp = synthesise(coupled, 0, ContactSettings(contact_depth=0.0))
    return template, entry, grasp


def test_the_contact_points_lie_on_the_template_surface(surface_grasp):
    template, entry, grasp = surface_grasp
    at_palm = build_coupled_model(template, entry, entry.default_params(), palm_offset=grasp.palm_offset)
    model, data = at_palm.model, mujoco.MjData(at_palm.model)
    data.qpos[:] = at_palm.qpos0
    for j in range(len(JOINT_NAMES)):
        if at_palm.hand_qpos[j] >= 0:
            data.qpos[at_palm.hand_qpos[j]] = grasp.q[j]
    mujoco.mj_kinematics(model, data)
    skins = {a.site: a.skin for a in at_palm.parts.attractions}
    sites = [s for s in grasp.contact_sites if s in skins]
    gaps = _analytic_sdf(template, np.array([data.site(s).xpos for s in sites])) - np.array([skins[s] for s in sites])
    np.testing.assert_allclose(gaps, grasp.contact_gaps[: len(sites)], atol=1e-6)  # what it reports is true
    pads = [k for k, s in enumerate(sites) if s.endswith("distal")]
    assert {sites[k][7:9] for k in pads} == {a.finger for a in at_palm.parts.attractions}
    assert np.max(np.abs(gaps[pads])) < SURFACE_TOLERANCE, dict(zip(sites, gaps, strict=True))
    on_surface = np.abs(gaps) < SURFACE_TOLERANCE
    assert on_surface.sum() >= (len(sites) + 1) // 2, dict(zip(sites, gaps, strict=True))
    # the reported contact points are on the surface itself
    assert np.max(np.abs(_analytic_sdf(template, grasp.contact_points[: len(sites)]))) < 1e-6
    # no penetration, in the grasp: the skins (measured here), and the collision geoms
    parts = at_palm.parts
    for points in (parts.attractions, parts.repulsions):
        xs = np.array([data.site(p.site).xpos for p in points])
        assert np.min(_analytic_sdf(template, xs) - np.array([p.skin for p in points])) > -PENETRATION_TOLERANCE
    assert grasp.penetration < PENETRATION_TOLERANCE
    fromto = np.zeros(6)
    tgeom = model.geom("template_geom").id
    root = model.body_rootid[model.body("rh_forearm").id]
    skinned = {int(model.site_bodyid[model.site(p.site).id]) for p in (*parts.attractions, *parts.repulsions)}
    for g in range(model.ngeom):
        if model.body_rootid[model.geom_bodyid[g]] == root and g != tgeom:
            depth = mujoco.mj_geomDistance(model, data, g, tgeom, 0.05, fromto)
            allowed = SKINNED_GEOM_TOLERANCE if int(model.geom_bodyid[g]) in skinned else PENETRATION_TOLERANCE
            assert depth > -allowed, (model.geom(g).name, depth)
    # and the open hand at the grasp's palm starts clear (the coupled model checked it: START_CLEARANCE)
    assert grasp.start_gap >= ContactSettings().start_clearance - 5e-4


def test_the_grasp_balances_its_contact_normals(surface_grasp):
    _, _, grasp = surface_grasp
    assert grasp.wrench_residual < 0.2  # of a unit mean normal force; the normals alone would sum to ~1 each


def test_the_seeded_starts_give_distinct_grasps():
    template = vmgrasp.Sphere(diameter=0.07)
    entry = grasps.for_template("sphere")
    coupled = build_coupled_model(template, entry, entry.default_params())
    qs = [synthesise(coupled, v).q for v in range(3)]
    for a in range(3):
        for b in range(a + 1, 3):
            assert np.max(np.abs(qs[a] - qs[b])) > 0.05
    with pytest.raises(ParameterError, match="variant must be an integer >= 0"):
        synthesise(coupled, -1)


@pytest.fixture(scope="module")
def cylinder_plan():
    return vmgrasp.plan(vmgrasp.Cylinder(diameter=0.05), planner="contact", variant=1)


def test_the_plan_goes_outer_grasp_inner_as_the_execution_says(cylinder_plan):
    plan = cylinder_plan
    ex = ContactExecution()
    assert plan.times[-1] == pytest.approx(ex.reach_time + ex.grasp_time + ex.squeeze_time)
    at = {t: plan.q[int(np.argmin(np.abs(plan.times - t)))] for t in (0.0, 1.0, 2.0, 3.0)}
    q_open, q_outer, q_grasp, q_inner = at[0.0], at[1.0], at[2.0], at[3.0]
    entry = grasps.for_template("cylinder")
    coupled = build_coupled_model(plan.template, entry, plan.params)
    outer, inner = outer_inner(coupled, q_open, q_grasp, ex)
    np.testing.assert_allclose(q_outer, outer, atol=1e-9)
    np.testing.assert_allclose(q_inner, inner, atol=1e-9)
    # by hand, for the index's middle joint, which flexes (travels up) to the grasp: range 0 .. pi/2
    j = JOINT_NAMES.index("rh_FFJ2")
    assert q_grasp[j] > q_open[j] + 0.1
    assert q_outer[j] == pytest.approx(q_grasp[j] + 0.25 * (0.0 - q_grasp[j]))
    assert q_inner[j] == pytest.approx(q_grasp[j] + 0.15 * (math.pi / 2 - q_grasp[j]))
    # abduction is left as the grasp has it
    k = JOINT_NAMES.index("rh_FFJ4")
    assert q_outer[k] == q_grasp[k] == q_inner[k]
    # the first segment is a straight line from the open hand to the outer posture
    mid = plan.q[int(np.argmin(np.abs(plan.times - 0.5)))]
    np.testing.assert_allclose(mid, (q_open + q_outer) / 2, atol=1e-6)


def test_a_contact_plan_file_round_trips_and_is_executed(cylinder_plan, tmp_path):
    path = cylinder_plan.save(tmp_path / "contact.json")
    data = json.loads(path.read_text())
    assert data["planner"] == "contact" and data["variant"] == 1
    loaded = Plan.load(path)
    assert (loaded.planner, loaded.variant) == ("contact", 1)
    np.testing.assert_allclose(loaded.q, cylinder_plan.q, atol=1e-8)
    assert loaded.palm_pose.position == pytest.approx(cylinder_plan.palm_pose.position, abs=1e-9)
    outcome = vmgrasp.evaluate(loaded)  # the matched 5 cm cylinder: held
    assert outcome.status == "success", outcome.reason
    again = vmgrasp.replan(loaded)
    np.testing.assert_allclose(again.q, loaded.q, atol=1e-6)
    data["planner"], data["variant"] = "vmc", 2
    (tmp_path / "bad.json").write_text(json.dumps(data))
    with pytest.raises(PlanFileError, match="variant is a contact-point plan's"):
        Plan.load(tmp_path / "bad.json")


def test_the_variant_option_is_the_contact_planners_alone():
    r = subprocess.run([sys.executable, "-m", "vmgrasp", "plan", "cylinder", "--diameter", "0.05", "--variant", "1"],
                       capture_output=True, text=True, timeout=120)  # fmt: skip
    assert r.returncode == 2
    message = "error: --variant is the contact planner's; the vmc planner makes one plan"
    assert r.stderr.strip().splitlines() == [message]


def _outcome(status, reason=""):
    return Outcome(protocol="lift", status=status, reason=reason)


def test_two_of_three_generated_grasps_make_a_success():
    assert variants_for("contact") == (0, 1, 2) and variants_for("vmc") == (0,)
    ok, bad = _outcome("success"), _outcome("failure", "the object rose 0.1 cm of the 10 cm lift")
    assert vote([ok, bad, ok]).success
    one = vote([bad, ok, _outcome("invalid", "no plan: x")])
    assert one.status == "failure"
    assert one.reason == "1 of 3 generated grasps succeeded (grasp 0: the object rose 0.1 cm of the 10 cm lift)"
    assert vote([bad]) is bad


def test_the_pairwise_count_on_a_hand_made_table():
    def combo(axis, widths):
        intervals = {p: None if w is None else Interval(-w / 2, w / 2) for p, w in widths.items()}
        return Combination("pose", "medium_wrap", 0.05, axis, intervals)

    combos = [combo("x", {"vmc": 0.04, "contact": 0.02}), combo("y", {"vmc": 0.02, "contact": 0.02}),
              combo("tilt_x", {"vmc": None, "contact": 0.01}), combo("z", {"vmc": 0.01, "contact": None})]  # fmt: skip
    assert pairwise(combos, "pose", "vmc", "contact") == (2, 1, 1)
    assert pairwise(combos, "size", "vmc", "contact") == (0, 0, 0)


def test_the_runner_votes_the_contact_planners_grasps_and_counts_an_unplannable_one(monkeypatch):
    from vmgrasp.errors import PlanningError
    from vmgrasp.sweeps import runner as runner_module
    from vmgrasp.sweeps.runner import TrialRunner
    from vmgrasp.sweeps.trials import Trial

    matched = vmgrasp.plan(vmgrasp.Cylinder(diameter=0.05))  # held when executed on its object
    asked = []

    def fake_plan(template, *, variant=0, **_):
        asked.append(variant)
        if variant == 2:
            raise PlanningError("the open hand touches the cylinder template at the start")
        return matched

    monkeypatch.setattr(runner_module, "make_plan", fake_plan)
    trial = Trial("pose", "medium_wrap", 0.05, 0.05, axis="x", value=0.0)
    contact = TrialRunner("lift", 0, 1, planner="contact")
    [(_, outcome)] = contact.run([trial])
    assert outcome.success and sorted(asked) == [0, 1, 2]
    assert contact.row(trial, outcome)["success"] == 1
    contact.run([trial])
    assert sorted(asked) == [0, 1, 2]  # plans, and the failure to plan, are cached
    monkeypatch.setattr(runner_module, "make_plan", lambda *a, **k: (_ for _ in ()).throw(PlanningError("no")))
    with pytest.raises(PlanningError):  # a one-plan planner's failure stops the sweep, as before
        TrialRunner("lift", 0, 1, planner="vmc").run([trial])
