"""A partial cloud's candidates scored on what the camera could see (vmgrasp.perception.visible_score),
and the lying handle beside its head that this scoring and the handle's refitted axis find."""

import math

import numpy as np
import pytest
import trimesh
from clouds import STOP29_FIT as STOP29
from clouds import UP, seen_from, segmentation_of

from vmgrasp.errors import TemplateError
from vmgrasp.objects.fit import RESIDUAL_SCALE, TemplateCandidate
from vmgrasp.perception.cloud_fit import CloudFitSettings, _band_axis, fit_cloud
from vmgrasp.perception.visible_score import primitive_samples, visible_coverage, visible_score
from vmgrasp.poses import Pose


def _candidate(kind, sizes, position=(0.0, 0.0, 0.0), quaternion=(1.0, 0.0, 0.0, 0.0), shape=1.0):
    return TemplateCandidate(kind, sizes, Pose(position, quaternion), 0.0, 0.0, True, "", shape=shape)


def test_primitive_samples_lie_on_the_surface_with_outward_normals():
    quarter = (math.cos(math.pi / 8), 0.0, math.sin(math.pi / 8), 0.0)  # 45 deg about y
    cyl = _candidate("cylinder", {"diameter": 0.04, "height": 0.1}, (0.1, 0.0, 0.05), quarter)
    pts, nrm = primitive_samples(cyl)
    axis = np.asarray(cyl.pose.rotation)[:, 2]
    rel = pts - [0.1, 0.0, 0.05]
    radial = rel - np.outer(rel @ axis, axis)
    np.testing.assert_allclose(np.linalg.norm(radial, axis=1), 0.02, atol=1e-12)
    assert np.abs(rel @ axis).max() <= 0.05
    np.testing.assert_allclose(nrm, radial / 0.02, atol=1e-12)
    ball = _candidate("sphere", {"diameter": 0.06}, (0.0, 0.0, 0.03))
    pts, nrm = primitive_samples(ball)
    np.testing.assert_allclose(pts, [0.0, 0.0, 0.03] + 0.03 * nrm, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(nrm, axis=1), 1.0, atol=1e-12)
    box = _candidate("box", {"width": 0.06, "length": 0.1, "thickness": 0.02})
    pts, nrm = primitive_samples(box)
    half = np.array([0.03, 0.05, 0.01])
    np.testing.assert_allclose(np.abs(np.einsum("ij,ij->i", pts, nrm)), np.abs(nrm) @ half, atol=1e-12)  # on its face
    assert np.all(np.abs(pts) <= half + 1e-12)


def test_the_seen_coverage_of_a_ball_counts_only_what_faces_the_camera():
    """A 10 cm ball resting on the table, seen straight from above, with points on its cap
    within 45 deg of the top. The camera faces the samples within 75 deg of the top (the
    grazing limit); the points cover those within 45 deg (plus the 0.5 mm tolerance, 0.6 deg):
    by the areas of the caps, (1 - cos 45.6) / (1 - cos 75) = 0.40."""
    rng = np.random.default_rng(0)
    v = rng.normal(size=(200000, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    cap = 0.05 * v[v[:, 2] >= math.cos(math.radians(45))] + [0.0, 0.0, 0.05]
    ball = _candidate("sphere", {"diameter": 0.1}, (0.0, 0.0, 0.05))
    camera = np.array([0.0, 0.0, 50.0])
    expected = (1 - math.cos(math.radians(45.6))) / (1 - math.cos(math.radians(75)))
    coverage = visible_coverage(ball, cap, segmentation_of(cap), camera, 0.0005, 75.0, 0.005)
    assert coverage == pytest.approx(expected, abs=0.03)
    # seen from below the table, nothing of it faces the camera above the floor
    assert visible_coverage(ball, cap, segmentation_of(cap), np.array([0.0, 0.0, -50.0]), 0.0005, 75.0, 0.005) == 0.0
    # the score: the shape term times coverage * exp(-residual / (RESIDUAL_SCALE * scale))
    shaped = _candidate("sphere", {"diameter": 0.1}, (0.0, 0.0, 0.05), shape=0.8)
    by_hand = 0.8 * 0.5 * math.exp(-0.002 / (RESIDUAL_SCALE * 0.1))
    assert visible_score(shaped, 0.5, 0.002, 0.1) == pytest.approx(by_hand)


def _hammer(rng, yaw_deg, d=0.03, length=0.20, head=0.10, n=40000):
    """A hammer lying on the table: a handle ``d`` thick and ``length`` long centred on the
    origin along the turned x axis, and a ``d`` x ``head`` x ``d`` head across its +x end.
    Returns surface samples [m], their normals and the handle's axis."""
    rod = trimesh.creation.cylinder(radius=d / 2, height=length, sections=64)
    rod.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0.0, 1.0, 0.0]))
    block = trimesh.creation.box(extents=(d, head, d))
    block.apply_translation([length / 2 + d / 2, 0.0, 0.0])
    pts, nrm = [], []
    for part in (rod, block):
        count = int(n * part.area / (rod.area + block.area))
        p, face = trimesh.sample.sample_surface(part, count, seed=int(rng.integers(1 << 30)))
        pts.append(p)
        nrm.append(part.face_normals[face])
    pts, nrm = np.vstack(pts), np.vstack(nrm)
    turn = trimesh.transformations.rotation_matrix(math.radians(yaw_deg), UP)[:3, :3]
    return pts @ turn.T + [0.0, 0.0, d / 2], nrm @ turn.T, turn[:, 0]


def test_a_lying_hammer_s_handle_is_found_beside_its_head():
    """A 3 cm x 20 cm handle with a 10 cm head across its end, seen from three sides at three
    yaws. The completed hull merges handle and head into one slab, and the fit before the seen
    surface scored it ranked a flat box first at every view. Now the height field's lying
    cylinder, scored on what the camera saw, is the handle: its axis within 2 deg of the
    handle's, centred on it, 18-20.5 cm long (the run of slices ends at the head), 3.0-3.6 cm
    thick (the unseen underside biases it up, measured 3.36-3.43 cm)."""
    rng = np.random.default_rng(3)
    for yaw in (25.0, 110.0, 160.0):
        for camera in ((-0.5, 0.0, 0.5), (0.0, -0.5, 0.5), (0.4, 0.3, 0.5)):
            pts, nrm, axis = _hammer(rng, yaw)
            seen = seen_from(pts, nrm, camera)
            seg = segmentation_of(seen + rng.normal(0.0, 0.001, seen.shape))
            assert fit_cloud(seg, settings=STOP29, viewpoint=camera).fit.best.kind == "box"
            best = fit_cloud(seg, viewpoint=camera).fit.best
            assert best.kind == "cylinder"
            assert abs(best.pose.rotation[:, 2] @ axis) > math.cos(math.radians(2.0))
            assert abs(np.asarray(best.pose.position) @ axis) < 0.015
            assert 0.18 <= best.sizes["height"] <= 0.205
            assert 0.030 <= best.sizes["diameter"] <= 0.036
            assert "seen: coverage" in best.reason


def test_a_lying_cylinder_s_axis_is_refitted_to_its_held_band():
    """The seen top of a 3 cm x 20 cm handle along x with a head across its +x end, and a
    first axis 15 deg off (the bounding box's of a T-shaped tool). Each pass takes the major
    principal direction of the points within the held part's 9 cm of the centre: the head
    (beyond 10 cm) drops out and the axis comes back to within 1 deg of x in three passes."""
    rng = np.random.default_rng(5)
    pts, nrm, axis = _hammer(rng, 0.0)
    seen = seen_from(pts, nrm, (0.0, 0.0, 0.5))
    off = np.array([math.cos(math.radians(15)), math.sin(math.radians(15)), 0.0])
    refit = off
    for _ in range(3):
        refit = _band_axis(seen, np.array([0.0, 0.0, 0.015]), refit, UP, 0.09)
    assert abs(refit @ axis) > math.cos(math.radians(1.0))
    assert refit @ off > 0  # the sign kept
    assert abs(refit @ UP) < 1e-12  # in the table plane
    few = seen[:2]
    np.testing.assert_array_equal(_band_axis(few, np.zeros(3), off, UP, 0.09), off)  # too few points: unchanged


def test_both_surfaces_need_the_seen_score_to_choose_between_them():
    with pytest.raises(TemplateError, match="fit_surface 'both' needs visible_score"):
        CloudFitSettings(fit_surface="both", visible_score=False)
