"""The simulated depth camera, its noise, segmentation and the partial-cloud fit."""

import dataclasses
import json
import math
import subprocess
import sys

import numpy as np
import pytest
from clouds import STOP29_FIT, seen_from, segmentation_of

from vmgrasp.errors import SegmentationError, TemplateError
from vmgrasp.execution import object_from_template
from vmgrasp.perception.camera import DepthCamera
from vmgrasp.perception.cloud_fit import CloudFitSettings, fit_cloud
from vmgrasp.perception.noise import DepthNoise
from vmgrasp.perception.scene import Table, camera_scene
from vmgrasp.perception.segmentation import SegmentationSettings, segment
from vmgrasp.poses import Pose
from vmgrasp.templates import Sphere

SMALL = DepthCamera(width=212, height=120)
UP = np.array([0.0, 0.0, 1.0])


def _world_rays(cam):
    return cam.pixel_directions() @ cam.rotation.T  # z-depth s puts the point at position + s * ray


def test_depth_of_the_table_plane_matches_ray_plane_intersection():
    model = camera_scene([], Table(size=(3.0, 3.0), height=0.0))
    depth, normals = SMALL.render(model)
    rays = _world_rays(SMALL)
    s = -SMALL.position[2] / rays[..., 2]  # z-depth where each ray meets z = 0
    hit = SMALL.position + s[..., None] * rays
    on_table = (s > 0) & np.all(np.abs(hit[..., :2]) < 1.4, axis=-1)
    assert on_table.mean() > 0.5
    np.testing.assert_allclose(depth[on_table], s[on_table], atol=1e-9)
    np.testing.assert_allclose(normals[on_table], np.broadcast_to(UP, normals[on_table].shape), atol=1e-9)
    # the hand-computed focal length of 212 px over 87 deg
    assert SMALL.fx == pytest.approx(106 / math.tan(math.radians(43.5)))


def test_depth_of_a_sphere_matches_ray_sphere_intersection():
    radius, centre = 0.04, np.array([0.01, -0.02, 0.04])
    ball = object_from_template(Sphere(diameter=2 * radius, pose=Pose(tuple(centre))))
    cam = DepthCamera(width=160, height=120, hfov=20.0, vfov=15.0, target=tuple(centre), distance=0.5)
    depth, _ = cam.render(camera_scene([ball], Table(height=0.0)))
    rays = _world_rays(cam)
    # |p + s r - c|^2 = R^2 with r the pixel ray (z component 1 in the camera frame)
    oc = cam.position - centre
    a = np.sum(rays * rays, axis=-1)
    b = 2 * np.sum(rays * oc, axis=-1)
    c = oc @ oc - radius**2
    disc = b * b - 4 * a * c
    hits = disc > 1e-6
    s = (-b - np.sqrt(np.where(hits, disc, 0.0))) / (2 * a)
    assert hits.mean() > 0.2
    np.testing.assert_allclose(depth[hits], s[hits], atol=1e-6)
    points = cam.points(np.where(hits, depth, 0.0))
    np.testing.assert_allclose(np.linalg.norm(points - centre, axis=1), radius, atol=1e-6)


def test_depth_noise_follows_the_stereo_formula_and_is_quantised():
    noise = DepthNoise(edge_dropout=0.0, dropout=0.0, depth_unit=0.0)
    fx = DepthCamera().fx
    # Intel's RMS formula, by hand: 0.65^2 * 0.08 / (446.8 px * 0.05 m) = 1.51 mm
    assert noise.sigma(0.65, fx) == pytest.approx(0.65**2 * 0.08 / (424 / math.tan(math.radians(43.5)) * 0.05))
    assert noise.sigma(0.65, fx) == pytest.approx(0.00151, abs=1e-5)
    depth = np.full((200, 300), 0.65)
    normals = np.zeros((200, 300, 3))
    normals[..., 2] = -1.0
    rays = np.zeros((200, 300, 3))
    rays[..., 2] = 1.0
    noisy = noise.apply(depth, normals, rays, fx, seed=1)
    err = (noisy - depth) / noise.sigma(0.65, fx)
    assert np.std(err) == pytest.approx(1.0, abs=0.03)
    assert abs(np.mean(err)) < 0.03
    assert np.array_equal(noise.apply(depth, normals, rays, fx, seed=1), noisy)  # seeded
    quantised = DepthNoise(edge_dropout=0.0, dropout=0.0).apply(depth, normals, rays, fx, seed=1)
    np.testing.assert_allclose(quantised * 1000, np.round(quantised * 1000), atol=1e-9)


def test_grazing_surfaces_edges_and_dropout_lose_pixels():
    shape = (100, 100)
    depth = np.full(shape, 0.6)
    depth[:, 50:] = 0.7  # a 10 cm depth edge down the middle
    rays = np.zeros((*shape, 3))
    rays[..., 2] = 1.0
    normals = np.zeros((*shape, 3))
    normals[..., 2] = -1.0
    tilt = math.radians(85.0)  # the top rows seen 85 deg from their normal
    normals[:10] = (math.sin(tilt), 0.0, -math.cos(tilt))
    noisy = DepthNoise(edge_dropout=1.0, dropout=0.0).apply(depth, normals, rays, 447.0, seed=0)
    assert np.all(noisy[:10] == 0)  # grazing: no depth
    assert np.all(noisy[10:, 49:51] == 0)  # both sides of the edge
    assert np.all(noisy[10:, :49] > 0) and np.all(noisy[10:, 51:] > 0)
    sparse = DepthNoise(edge_dropout=0.0, dropout=0.2).apply(depth, normals, rays, 447.0, seed=0)
    assert np.mean(sparse[10:] == 0) == pytest.approx(0.2, abs=0.02)


def _plane(rng, half=0.25, spacing=0.004):
    xs = np.arange(-half, half, spacing)
    x, y = np.meshgrid(xs, xs)
    return np.column_stack([x.ravel(), y.ravel(), rng.normal(0.0, 0.001, x.size)])


def _sphere_cap(rng, centre, radius, n=3000, towards=(-1.0, 0.0, 1.0)):
    """Points of the sphere's half that faces ``towards`` (a camera's side), 1 mm noise."""
    v = rng.normal(size=(4 * n, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    v = v[v @ np.asarray(towards) > 0][:n]
    return np.asarray(centre) + v * (radius + rng.normal(0.0, 0.001, (len(v), 1)))


def test_segmentation_finds_the_plane_and_the_largest_cluster():
    rng = np.random.default_rng(0)
    big = _sphere_cap(rng, (0.05, 0.02, 0.04), 0.04)
    small = _sphere_cap(rng, (-0.15, -0.1, 0.02), 0.02, n=600)
    cloud = np.vstack([_plane(rng), big, small, [[0.0, 0.0, 2.0]]])  # and one stray point far above
    seg = segment(cloud)
    assert seg.normal @ UP == pytest.approx(1.0, abs=1e-4)
    assert abs(seg.offset) < 5e-4
    assert len(seg.clusters) == 2 and seg.clusters[0] > seg.clusters[1]
    above = big[big[:, 2] > SegmentationSettings().table_margin + 0.001]
    assert seg.clusters[0] == pytest.approx(len(above), rel=0.02)
    np.testing.assert_allclose(seg.object_points.mean(axis=0)[:2], big.mean(axis=0)[:2], atol=0.003)


def test_segmentation_of_an_empty_cloud_or_a_bare_table_is_an_error():
    rng = np.random.default_rng(1)
    with pytest.raises(SegmentationError, match="no table in view"):
        segment(np.zeros((0, 3)))
    with pytest.raises(SegmentationError, match="no object on the table"):
        segment(_plane(rng))
    outside = _sphere_cap(rng, (0.6, 0.0, 0.04), 0.04)  # beyond the workspace
    with pytest.raises(SegmentationError, match="no object on the table"):
        segment(np.vstack([_plane(rng), outside]))


CAMERA = (-0.5, 0.0, 0.5)
HULL = STOP29_FIT


def _seen(points, normals, camera=CAMERA):
    return seen_from(points, normals, camera)


def test_fit_of_a_half_seen_upright_cylinder():
    rng = np.random.default_rng(2)
    r, h, c = 0.03, 0.12, np.array([0.02, -0.01])
    theta = rng.uniform(0, 2 * np.pi, 8000)
    z = rng.uniform(0, h, 8000)
    wall = np.column_stack([c[0] + r * np.cos(theta), c[1] + r * np.sin(theta), z])
    n_wall = np.column_stack([np.cos(theta), np.sin(theta), np.zeros_like(z)])
    rho, phi = r * np.sqrt(rng.uniform(0, 1, 2000)), rng.uniform(0, 2 * np.pi, 2000)
    top = np.column_stack([c[0] + rho * np.cos(phi), c[1] + rho * np.sin(phi), np.full(2000, h)])
    pts = np.vstack([_seen(wall, n_wall), top])
    pts = pts + rng.normal(0.0, 0.001, pts.shape)
    fit = fit_cloud(segmentation_of(pts)).fit
    best = fit.best
    assert best.kind == "cylinder"
    assert best.sizes["diameter"] == pytest.approx(2 * r, abs=0.003)
    assert best.sizes["height"] == pytest.approx(h, abs=0.008)
    np.testing.assert_allclose(best.pose.position[:2], c, atol=0.003)
    assert abs(best.pose.rotation[:, 2] @ UP) == pytest.approx(1.0, abs=1e-9)  # snapped upright
    assert 0.0005 < best.residual < 0.003  # the 1 mm noise, robustly


def test_fit_of_a_half_seen_sphere_on_the_table():
    rng = np.random.default_rng(3)
    r, c = 0.035, np.array([0.0, 0.03, 0.035])
    v = rng.normal(size=(12000, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    pts = _seen(c + r * v, v)
    pts = pts + rng.normal(0.0, 0.001, pts.shape)
    best = fit_cloud(segmentation_of(pts)).fit.best
    assert best.kind == "sphere"
    assert best.sizes["diameter"] == pytest.approx(2 * r, abs=0.003)
    np.testing.assert_allclose(best.pose.position, c, atol=0.003)


def _lying_box_faces(rng, half, n):
    """``n`` points and their normals on each of the six faces of a box of half-extents ``half``
    [m] lying on the table z = 0, face by face."""
    faces = []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            p = rng.uniform(-1, 1, (n, 3)) * half
            p[:, axis] = sign * half[axis]
            normals = np.zeros((n, 3))
            normals[:, axis] = sign
            faces.append((p + [0.0, 0.0, half[2]], normals))
    return faces


def test_fit_of_a_flat_box_seen_from_one_side():
    rng = np.random.default_rng(4)
    half = np.array([0.06, 0.04, 0.0125])  # 12 x 8 x 2.5 cm lying flat, its centre 1.25 cm up
    pts = np.vstack([_seen(p, n) for p, n in _lying_box_faces(rng, half, 5000)])
    pts = pts + rng.normal(0.0, 0.001, pts.shape)
    best = fit_cloud(segmentation_of(pts)).fit.best
    assert best.kind == "box"
    assert best.sizes["thickness"] == pytest.approx(0.025, abs=0.004)
    assert sorted([best.sizes["width"], best.sizes["length"]]) == pytest.approx([0.08, 0.12], abs=0.005)


def test_a_seen_sphere_wider_than_the_object_gives_way_to_the_height_field_s():
    """A 10 x 7 x 3.5 cm box lying flat, seen from one side with noise along the rays: the free
    sphere through its top and near side comes out 28.7 cm wide, outside what the hand can
    grasp, so the thick-box rule would have no sphere to take it from above. By default, wider
    than twice the completed cloud's largest extent, it gives way to the height field's
    least-squares sphere: 8.0 cm, near the 7.8 cm of the box mesh's own fit."""
    import trimesh

    from vmgrasp.objects import fit_template

    rng = np.random.default_rng(5)
    half = np.array([0.05, 0.035, 0.0175])
    faces = _lying_box_faces(rng, half, 6000)
    seg = segmentation_of(_noisy_along_rays(np.vstack([_seen(p, n) for p, n in faces]), rng))
    free = fit_cloud(seg, settings=CloudFitSettings(sphere_span_cap=0.0), viewpoint=CAMERA).fit.candidate("sphere")
    assert free.sizes["diameter"] > 0.2 and not free.graspable
    capped = fit_cloud(seg, viewpoint=CAMERA).fit
    assert CloudFitSettings().sphere_span_cap == 2.0
    assert capped.best.kind == "box"  # the ranking is the hull's and the seen surface's, as before
    sphere = capped.candidate("sphere")
    assert sphere.graspable and "the fitted surface's sphere instead" in sphere.reason
    mesh = trimesh.creation.box(2 * half)
    mesh.apply_translation([0.0, 0.0, half[2]])
    own = fit_template(mesh).candidate("sphere").sizes["diameter"]
    assert sphere.sizes["diameter"] == pytest.approx(own, abs=0.006)
    with pytest.raises(TemplateError, match="sphere_span_cap must be >= 0"):
        CloudFitSettings(sphere_span_cap=-1.0)


def test_an_upright_seen_section_just_over_the_wrap_s_largest_keeps_its_size():
    """An upright 8.7 x 10 cm can seen from one side, noise along the rays: its section refits
    to 8.7 cm, over the wrap's 8.5 cm, and by default stays so, not graspable (the wide section
    is for a lying cylinder only: an upright cup just over the limit is left to the top-sphere
    rule); with the margin for upright cans too (``wide_section_upright``, measured at stop 41
    and not adopted) it is planned at 8.5 cm, and the reason says so."""
    rng = np.random.default_rng(11)
    r, h = 0.0435, 0.10
    theta, z = rng.uniform(0, 2 * np.pi, 9000), rng.uniform(0, h, 9000)
    wall = np.column_stack([r * np.cos(theta), r * np.sin(theta), z])
    normals = np.column_stack([np.cos(theta), np.sin(theta), np.zeros_like(z)])
    rho, phi = r * np.sqrt(rng.uniform(0, 1, 3000)), rng.uniform(0, 2 * np.pi, 3000)
    top = np.column_stack([rho * np.cos(phi), rho * np.sin(phi), np.full(3000, h)])
    seg = segmentation_of(_noisy_along_rays(np.vstack([_seen(wall, normals), top]), rng))
    default = fit_cloud(seg, viewpoint=CAMERA).fit
    assert (CloudFitSettings().wide_section_margin, CloudFitSettings().wide_section_upright) == (0.01, False)
    assert default.candidate("cylinder").sizes["diameter"] == pytest.approx(2 * r, abs=0.001)
    assert not default.candidate("cylinder").graspable
    any_can = CloudFitSettings(wide_section_margin=0.005, wide_section_upright=True)
    fit = fit_cloud(seg, settings=any_can, viewpoint=CAMERA).fit
    assert fit.best.kind == "cylinder" and fit.best.graspable
    assert fit.best.sizes["diameter"] == 0.085
    assert "a section 87.0 mm wide planned at the wrap's largest diameter" in fit.best.reason
    with pytest.raises(TemplateError, match="wide_section_margin must be >= 0"):
        CloudFitSettings(wide_section_margin=-0.001)


def test_a_lying_seen_section_just_over_the_wrap_s_largest_is_planned_at_it():
    """A lying 8.7 x 12 cm can (its axis along y, across the camera's view), seen from one side
    with noise along the rays: its section refits to 8.7 cm, over the wrap's 8.5; by default
    (``wide_section_margin`` 10 mm, a lying cylinder) it is planned at 8.5 cm, and without the
    margin it is not graspable."""
    rng = np.random.default_rng(12)
    r, length = 0.0435, 0.12
    theta, y = rng.uniform(0, 2 * np.pi, 12000), rng.uniform(-length / 2, length / 2, 12000)
    wall = np.column_stack([r * np.cos(theta), y, r + r * np.sin(theta)])
    normals = np.column_stack([np.cos(theta), np.zeros_like(y), np.sin(theta)])
    seg = segmentation_of(_noisy_along_rays(_seen(wall, normals), rng))
    off = fit_cloud(seg, settings=CloudFitSettings(wide_section_margin=0.0), viewpoint=CAMERA).fit
    cylinder = off.candidate("cylinder")
    assert abs(cylinder.pose.rotation[1, 2]) == pytest.approx(1.0, abs=1e-6)  # lying along y
    assert cylinder.sizes["diameter"] == pytest.approx(2 * r, abs=0.001) and not cylinder.graspable
    lying = fit_cloud(seg, viewpoint=CAMERA).fit.candidate("cylinder")
    assert lying.graspable and lying.sizes["diameter"] == 0.085
    assert "a section 87.0 mm wide planned at the wrap's largest diameter" in lying.reason


def _noisy_along_rays(points, rng, sigma=0.0015, camera=CAMERA):
    """A depth camera's error: along each point's ray from the camera."""
    rays = points - np.asarray(camera)
    rays /= np.linalg.norm(rays, axis=1, keepdims=True)
    return points + rng.normal(0.0, sigma, len(points))[:, None] * rays


def test_fit_along_the_rays_removes_the_silhouettes_pull_towards_the_camera():
    """Depth noise along the rays: a lying 1.7 cm rod (a flute); the hand-set answers: its
    diameter and axis height. The silhouette fit alone comes out more than 2 mm thin (3-5 mm
    on the shipped flute's images). Then a ball: the refit keeps it within 1 mm (the radial
    fit alone is near that too on a ball: this half guards the sphere's refit, it does not
    show a gain). And the settings refuse what is not a tuple of kinds."""
    rng = np.random.default_rng(5)
    r, length = 0.0085, 0.2
    theta = rng.uniform(0, 2 * np.pi, 20000)
    y = rng.uniform(-length / 2, length / 2, 20000)
    normals = np.column_stack([np.cos(theta), np.zeros_like(y), np.sin(theta)])
    rod = np.column_stack([r * np.cos(theta), y, r + r * np.sin(theta)])
    pts = _noisy_along_rays(_seen(rod, normals), rng)
    along = fit_cloud(segmentation_of(pts), kind="cylinder", viewpoint=CAMERA).fit.best
    silhouette = fit_cloud(segmentation_of(pts), kind="cylinder").fit.best
    assert along.sizes["diameter"] == pytest.approx(2 * r, abs=0.001)
    assert silhouette.sizes["diameter"] < 2 * r - 0.002  # the bias the along-ray fit removes
    assert along.pose.position[2] == pytest.approx(r, abs=0.001)
    assert abs(along.pose.position[0]) < 0.001  # not pulled towards the camera (at -x)

    rb, c = 0.035, np.array([0.0, 0.03, 0.035])
    v = rng.normal(size=(12000, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    ball = _noisy_along_rays(_seen(c + rb * v, v), rng)
    best = fit_cloud(segmentation_of(ball), viewpoint=CAMERA).fit.best
    assert best.kind == "sphere"
    assert best.sizes["diameter"] == pytest.approx(2 * rb, abs=0.001)
    np.testing.assert_allclose(best.pose.position, c, atol=0.001)
    with pytest.raises(TemplateError, match="along_rays must be a tuple of cylinder, sphere, got True"):
        CloudFitSettings(along_rays=True)


def _upright_revolved(rng, profile, squash=1.0, n=40000):
    """Points on a surface of revolution about the vertical (``profile``: (radius, z) corners [m],
    bottom to top), its y squashed by ``squash`` (an oval section), with their normals."""
    import trimesh

    mesh = trimesh.creation.revolve(np.asarray(profile, dtype=float), sections=96)
    mesh.apply_scale([1.0, squash, 1.0])
    pts, faces = trimesh.sample.sample_surface(mesh, n, seed=int(rng.integers(2**31)))
    return np.asarray(pts), mesh.face_normals[faces]


def test_the_hull_caps_a_cylinder_s_circle_only_beyond_its_seen_width():
    """Hand-set answers. A 6 cm bottle whose shoulder tapers to a 2.5 cm neck, seen from the
    camera at 45 deg: its top is not seen whole, so the completed hull's section is thinner
    than the body; the circle fitted along the rays is the body's 6 cm, within the 6 cm the
    silhouette spans across the view, and is kept. Capped whenever it is wider than the hull
    (the rule before), the bottle came out more than 5 mm thin. A flattened bottle (9.7 x
    5.8 cm, its wide face to the camera) still gives way to the hull: its wide face's circle
    is far wider than the 9.7 cm the view spans."""
    rng = np.random.default_rng(11)
    bottle = [(0.0, 0.0), (0.03, 0.0), (0.03, 0.091), (0.0125, 0.129), (0.0125, 0.14), (0.0, 0.14)]
    pts, normals = _upright_revolved(rng, bottle)
    seen = _noisy_along_rays(_seen(pts, normals), rng, sigma=0.001)
    one_pass = CloudFitSettings()  # (the default: the hull of what is seen, no mirrored back)
    kept = fit_cloud(segmentation_of(seen), kind="cylinder", viewpoint=CAMERA, settings=one_pass).fit.best
    capped = fit_cloud(segmentation_of(seen), kind="cylinder", viewpoint=CAMERA,
                       settings=CloudFitSettings(seen_width_margin=-1.0)).fit.best  # fmt: skip
    assert kept.sizes["diameter"] == pytest.approx(0.06, abs=0.003)
    assert capped.sizes["diameter"] < 0.06 - 0.005
    # the oval: 9.7 cm along y (across the view from -x), 5.8 cm along x (towards the camera)
    oval = [(0.0, 0.0), (0.029, 0.0), (0.029, 0.14), (0.0, 0.14)]
    pts, normals = _upright_revolved(rng, oval, squash=0.0485 / 0.029)
    seen = _noisy_along_rays(_seen(pts, normals), rng, sigma=0.001)
    flat = fit_cloud(segmentation_of(seen), kind="cylinder", viewpoint=CAMERA, settings=one_pass).fit.best
    assert flat.sizes["diameter"] < 0.085  # the hull's section, not the wide face's circle (over 10 cm)
    with_rule_off = fit_cloud(segmentation_of(seen), kind="cylinder", viewpoint=CAMERA,
                              settings=CloudFitSettings(hull_caps_circle=False)).fit.best  # fmt: skip
    assert with_rule_off.sizes["diameter"] > 0.1


def test_an_upright_object_s_back_is_its_front_mirrored_through_the_silhouette():
    """Hand-set answers. Seen from the camera at -x: a circle's front arc mirrors through the
    plane x = 0 (its silhouette, at y = -+r), the nearest point (-r, 0) to (r, 0), and the
    points behind the plane stay as they are (not mirrored). (An option of the fit, not
    adopted: CloudFitSettings.mirror_upright.)"""
    from vmgrasp.perception.cloud_fit import mirror_image

    theta = np.linspace(np.pi / 2, 3 * np.pi / 2, 181)  # the arc facing -x
    arc = np.column_stack([0.03 * np.cos(theta), 0.03 * np.sin(theta), np.full_like(theta, 0.05)])
    back = mirror_image(arc, UP, np.array([-0.5, 0.0, 0.5]), tail=0.0)  # the plane through the extremes
    np.testing.assert_allclose(np.sort(back[:, 0])[-1], 0.03, atol=1e-9)
    assert np.all(back[:, 0] >= -1e-9) and 179 <= len(back) <= 180  # the front; the extremes lie on the plane
    np.testing.assert_allclose(np.hypot(back[:, 0], back[:, 1]), 0.03, atol=1e-9)  # the same circle


def _lying_spheroid(rng, yaw_deg, semi=(0.052, 0.033, 0.033), centre=(0.01, 0.02, 0.033)):
    """The seen half of a prolate spheroid (a pear's 10.4 x 6.6 x 6.6 cm) lying on the table,
    its long axis turned ``yaw_deg`` from the camera's line of sight, noisy along the rays."""
    t = np.radians(yaw_deg)
    rot = np.array([[np.cos(t), -np.sin(t), 0.0], [np.sin(t), np.cos(t), 0.0], [0.0, 0.0, 1.0]])
    v = rng.normal(size=(20000, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    a = np.asarray(semi)
    normals = (v / a) @ rot.T
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return _noisy_along_rays(_seen(np.asarray(centre) + (v * a) @ rot.T, normals), rng)


def test_a_sphere_resting_on_the_table_and_the_visible_surface_s_choice_of_kind():
    """Hand-set answers: a resting sphere's centre lies its radius above the table, and on
    one view of a lying 10.4 x 6.6 x 6.6 cm spheroid its diameter is near the 6.6 cm the
    spheroid stands (the free sphere: 8.7-11 cm). With its long axis across the line of
    sight, the visible surface lies nearer a sphere than the hull's first candidate, a
    cylinder (5.2 mm RMS against 4.6 free), so with ``sphere_margin`` 0 the sphere goes first;
    with the axis along the line of sight the cylinder fits better (3.7 against 4.2 mm) and
    stays first; a ball stays a ball, its size within 1 mm. (The cylinder's circle capped by
    the hull wherever wider, as when these options were compared: ``seen_width_margin`` -1,
    and ranked by the hull's scores: stop 29's fit, ``HULL``.)"""
    rng = np.random.default_rng(7)
    resting = dataclasses.replace(HULL, sphere_on_table=True, sphere_margin=0.0, seen_width_margin=-1.0)
    free = dataclasses.replace(HULL, sphere_on_table=False, sphere_margin=-1.0, seen_width_margin=-1.0)
    across = segmentation_of(_lying_spheroid(rng, 90.0))  # (the camera looks along +x)
    assert fit_cloud(across, settings=free, viewpoint=CAMERA).fit.best.kind == "cylinder"
    chosen = fit_cloud(across, settings=resting, viewpoint=CAMERA).fit.best
    assert chosen.kind == "sphere"
    assert chosen.pose.position[2] == pytest.approx(chosen.sizes["diameter"] / 2, abs=1e-9)
    assert chosen.sizes["diameter"] == pytest.approx(0.066, abs=0.008)
    loose = next(c for c in fit_cloud(across, settings=free, viewpoint=CAMERA).fit.candidates if c.kind == "sphere")
    assert loose.sizes["diameter"] > 0.085  # what the resting fit avoids
    along = segmentation_of(_lying_spheroid(rng, 0.0))
    assert fit_cloud(along, settings=resting, viewpoint=CAMERA).fit.best.kind == "cylinder"
    rb, c = 0.035, np.array([0.0, 0.03, 0.035])
    v = rng.normal(size=(12000, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    seen = segmentation_of(_noisy_along_rays(_seen(c + rb * v, v), rng))
    ball = fit_cloud(seen, settings=resting, viewpoint=CAMERA).fit.best
    assert ball.kind == "sphere"
    assert ball.sizes["diameter"] == pytest.approx(2 * rb, abs=0.001)
    np.testing.assert_allclose(ball.pose.position, c, atol=0.001)
    with pytest.raises(TemplateError, match="sphere_margin must be finite"):
        CloudFitSettings(sphere_margin=float("nan"))


def test_the_seen_centre_of_mass_of_a_knife_lies_near_its_handle():
    """A knife lying flat, seen from above: a 2 cm high, 8 cm long handle and a 2 mm blade
    12 cm long, both 2 cm wide. By hand, the volume's centre lies (8 * 2 * 4 + 12 * 0.2 * 14) /
    (8 * 2 + 12 * 0.2) = 5.30 cm from the handle's end, 0.89 cm up; the completed cloud's hull
    (which fills the wedge between the handle's top and the blade's tip) puts it further
    towards the blade."""
    import trimesh

    from vmgrasp.perception.cloud_fit import completed_cloud
    from vmgrasp.perception.seen_mass import seen_centre_of_mass

    rng = np.random.default_rng(6)
    handle = np.column_stack([rng.uniform(0.0, 0.08, 4000), rng.uniform(-0.01, 0.01, 4000), np.full(4000, 0.02)])
    blade = np.column_stack([rng.uniform(0.08, 0.20, 6000), rng.uniform(-0.01, 0.01, 6000), np.full(6000, 0.002)])
    seg = segmentation_of(np.vstack([handle, blade]))
    com = seen_centre_of_mass(seg, cell=0.005)
    assert com[0] == pytest.approx(0.0530, abs=0.002)
    assert com[1] == pytest.approx(0.0, abs=0.001)
    up = (0.08 * 0.02 * 0.01 + 0.12 * 0.002 * 0.001) / (0.08 * 0.02 + 0.12 * 0.002)
    assert com[2] == pytest.approx(up, abs=0.001)
    hull = trimesh.convex.convex_hull(completed_cloud(seg))
    assert hull.center_mass[0] > com[0] + 0.01  # the hull's centroid: a centimetre and more towards the blade


def test_the_height_field_of_a_seen_box_is_its_volume():
    """The top of a 4 x 3 x 2 cm box seen from above: its columns make a closed surface of
    4 x 3 x 2 = 24 cm^3 (the 4 mm cells align with the box's corners here) centred 1 cm up."""
    from vmgrasp.perception.height_field import height_field

    rng = np.random.default_rng(8)
    top = np.column_stack([rng.uniform(0.0, 0.04, 6000), rng.uniform(0.0, 0.03, 6000), np.full(6000, 0.02)])
    field = height_field(segmentation_of(np.clip(top, 0.0, [0.0399, 0.0299, 1.0])), 0.005)
    mesh = field.mesh()
    assert mesh.is_watertight
    assert mesh.volume == pytest.approx(0.04 * 0.03 * 0.02, rel=1e-6)
    np.testing.assert_allclose(field.centre_of_mass(), [0.02, 0.015, 0.01], atol=1e-6)
    with pytest.raises(ValueError, match="positive cell"):
        height_field(segmentation_of(top), 0.0)


def test_a_lying_spoon_s_height_field_keeps_its_handle():
    """A spoon lying on the table: a 1.6 cm rod 10 cm long (its handle, along x from 0) and a
    half-ellipsoid bowl 6 x 4.4 x 2 cm beyond it, seen from three sides. The convex hull of
    the points and their shadows fills the wedge between them and fits a box; the height
    field keeps the handle a ridge, and the cylinder found is the handle (by hand: 10 cm long,
    centred at x = 5 cm, along x; its diameter biased up by the unseen underside, measured
    2.0-2.1 cm)."""
    rng = np.random.default_rng(7)
    r, length = 0.008, 0.10
    theta, x = rng.uniform(0, 2 * np.pi, 15000), rng.uniform(0, length, 15000)
    rod = np.column_stack([x, r * np.cos(theta), r + r * np.sin(theta)])
    n_rod = np.column_stack([np.zeros_like(x), np.cos(theta), np.sin(theta)])
    v = rng.normal(size=(20000, 3))
    v = v[v[:, 2] > 0] / np.linalg.norm(v[v[:, 2] > 0], axis=1, keepdims=True)
    semi = np.array([0.03, 0.022, 0.02])
    bowl, n_bowl = v * semi + [length + 0.03, 0.0, 0.0], v / semi
    for camera in (CAMERA, (0.0, -0.5, 0.5), (0.4, 0.3, 0.5)):
        pts = np.vstack([_seen(rod, n_rod, camera), _seen(bowl, n_bowl, camera)])
        seg = segmentation_of(pts + rng.normal(0.0, 0.001, pts.shape))
        hull = fit_cloud(seg, settings=HULL, viewpoint=camera).fit.best
        field = fit_cloud(seg, settings=dataclasses.replace(HULL, fit_surface="height_field"), viewpoint=camera)
        field = field.fit.best
        assert hull.kind == "box"
        assert field.kind == "cylinder"
        assert fit_cloud(seg, viewpoint=camera).fit.best.kind == "cylinder"  # both surfaces, scored on the seen one
        assert abs(field.pose.rotation[:, 2] @ [1.0, 0.0, 0.0]) > 0.99
        assert field.pose.position[0] == pytest.approx(0.05, abs=0.01)
        assert field.sizes["height"] == pytest.approx(0.10, abs=0.015)
        assert 0.015 <= field.sizes["diameter"] <= 0.022
    with pytest.raises(TemplateError, match="fit_surface must be one of hull, height_field, both, got 'mesh'"):
        CloudFitSettings(fit_surface="mesh")
    flat = np.column_stack([rng.uniform(0, 0.1, 500), rng.uniform(0, 0.1, 500), np.full(500, -0.001)])
    below = segmentation_of(np.vstack([flat, flat + [0.0, 0.0, 0.0005]]))  # every point under the table plane
    with pytest.raises(TemplateError, match="no height field to fit: a height field needs points above the table"):
        fit_cloud(below, settings=CloudFitSettings(fit_surface="height_field"))


def test_two_touching_objects_are_one_cluster_and_fit_as_one():
    a = object_from_template(Sphere(diameter=0.06, pose=Pose((0.0, -0.03, 0.03))))
    b = object_from_template(Sphere(diameter=0.06, pose=Pose((0.0, 0.03, 0.03))))
    cam = DepthCamera(width=424, height=240)
    cloud = cam.points(cam.capture(camera_scene([a, b]), DepthNoise(), seed=0))
    seg = segment(cloud)
    assert len(seg.clusters) == 1  # they touch: one cluster
    spread = np.ptp(seg.object_points[:, 1])
    assert spread > 0.1  # both spheres' points
    best = fit_cloud(seg).fit.best
    assert best.kind != "sphere" or best.sizes["diameter"] > 0.09  # not one 6 cm ball


def test_a_wide_can_s_sphere_on_its_top_is_scored_against_the_same_rule_on_the_mesh():
    from vmgrasp.objects import fit_template, load
    from vmgrasp.sweeps.pipeline import fit_errors
    from vmgrasp.sweeps.placement import PlacementRules, top_sphere

    can = load("ycb_master_chef_can")
    pose = Pose((0.03, -0.02, 0.0), (math.cos(0.3), 0.0, 0.0, math.sin(0.3)))
    rules = PlacementRules()
    own = top_sphere(fit_template(can.mesh(), kind="cylinder").best, pose, rules)
    seen = dataclasses.replace(own, pose=pose.compose(own.pose))  # as the pipeline sees it: in the world
    exact = fit_errors(can, pose, seen, rules)
    assert exact.kind == "sphere" and exact.centre < 1e-9 and exact.sizes["diameter"] == 0.0
    # not the mesh's own sphere fit (12.6 cm across, centred on the can's middle)
    higher = dataclasses.replace(seen, pose=Pose((*seen.pose.position[:2], seen.pose.position[2] + 0.01)))
    assert fit_errors(can, pose, higher, rules).centre == pytest.approx(0.01, abs=1e-9)


def test_pipeline_trial_end_to_end():
    from vmgrasp.sweeps.pipeline import run_trial

    trial = run_trial("ycb_apple", seed=3)
    assert trial.stage == "execution"
    assert trial.success, trial.outcome.reason
    assert trial.template.kind == "sphere"
    assert trial.fit_errors.centre < 0.005
    assert abs(trial.fit_errors.sizes["diameter"]) < 0.008
    # carried up 8.9 cm of the 10 cm lift (the judge asks 8 cm): with the faster closures of
    # issue 14 the apple slides about 1 cm in the hand, where it slid under 1 cm before
    assert trial.outcome.height_gained > 0.085
    again = run_trial("ycb_apple", seed=3)
    assert again.yaw == trial.yaw and again.outcome.height_gained == pytest.approx(trial.outcome.height_gained)


def test_a_seen_thin_handle_is_planned_at_the_wraps_least_diameter_after_the_refit():
    import dataclasses

    from vmgrasp.perception.cloud_fit import CloudFitSettings
    from vmgrasp.sweeps.pipeline import PipelineSettings, run_trial
    from vmgrasp.sweeps.pipeline_run import trial_seed

    # the toothbrush's handle seen from one side: the mesh fit's thin handle at 1.5 cm, its
    # refit to the visible points 1.15 cm, thinner than the wrap takes
    trial = run_trial("cdb_toothbrush", seed=trial_seed(0, 1))
    assert trial.template.kind == "cylinder" and trial.template.sizes["diameter"] == 0.015
    assert "a thin handle (11.5 mm) planned at the wrap's smallest diameter" in trial.template.reason
    assert trial.success, trial.outcome.reason
    # left at its refit, the cylinder is not graspable: the toothbrush is pinched at an end, and slips
    off = PipelineSettings(fit=dataclasses.replace(CloudFitSettings(), thin_handle=False))
    pinched = run_trial("cdb_toothbrush", seed=trial_seed(0, 1), settings=off)
    assert pinched.template.kind == "box" and pinched.placement.approach == "table edge"
    assert not pinched.success and "rose 6.0 cm" in pinched.outcome.reason


def test_pipeline_trial_on_the_ground_truth_skips_perception():
    import dataclasses

    from vmgrasp.objects import fit_template, load
    from vmgrasp.sweeps.pipeline import PipelineSettings, run_trial

    truth = dataclasses.replace(PipelineSettings(), ground_truth=True)
    trial = run_trial("ycb_gelatin_box", seed=2, settings=truth)
    seen = run_trial("ycb_gelatin_box", seed=2)
    assert trial.pose == seen.pose  # the same scene
    assert trial.stage == "execution" and trial.cloud_points == 0 and trial.fit_errors is None
    mesh_fit = fit_template(load("ycb_gelatin_box").mesh())
    # standing on edge, the box is taken by the fit's cylinder (PlacementRules.standing_box_wrap)
    assert mesh_fit.best.kind == "box" and trial.template.kind == "cylinder"
    assert trial.template.sizes == mesh_fit.candidate("cylinder").sizes
    # where no approach clears, the truth's reason names the object, not a camera it did not use
    blocked = run_trial("cdb_binoculars", seed=0, settings=truth)
    assert blocked.stage == "placement" and blocked.outcome.status == "invalid"
    assert blocked.outcome.reason.startswith("placement: no approach clears the object (")


def test_a_seen_large_ball_is_approached_straight_from_above_and_a_known_one_tilted(tmp_path):
    import dataclasses

    import trimesh

    from vmgrasp.sweeps.pipeline import PipelineSettings, run_trial
    from vmgrasp.sweeps.placement import PlacementRules

    ball = trimesh.creation.icosphere(subdivisions=3, radius=0.045)
    ball.apply_translation((0, 0, 0.045))
    path = tmp_path / "ball9.stl"
    ball.export(path)
    # what the camera saw keeps every sphere straight from above first (seen_large_sphere);
    # the ground truth's fit uses the objects' rule: 9 cm is tilted 30 deg first
    seen = run_trial(path, seed=1)
    truth = run_trial(path, seed=1, settings=dataclasses.replace(PipelineSettings(), ground_truth=True))
    assert seen.template.kind == truth.template.kind == "sphere"
    assert seen.template.template().diameter >= PlacementRules().large_sphere
    assert seen.placement.approach == "above, tilt 0 deg"
    assert truth.placement.approach == "above, tilt 30 deg"
    objects_rule = dataclasses.replace(PipelineSettings(), seen_large_sphere=PlacementRules().large_sphere)
    assert run_trial(path, seed=1, settings=objects_rule).placement.approach == "above, tilt 30 deg"


def test_a_seen_flat_object_s_pinch_is_sized_from_the_points_under_it(tmp_path):
    import trimesh

    from vmgrasp.objects import EverydayObject
    from vmgrasp.sweeps.pipeline import PipelineSettings, run_trial

    # a 12 x 7 cm plate 8 mm thick with a 2.6 cm block on its middle: two convex pieces
    plate = trimesh.creation.box(extents=(0.12, 0.07, 0.008))
    plate.apply_translation((0, 0, 0.004))
    block = trimesh.creation.box(extents=(0.04, 0.04, 0.026))
    block.apply_translation((0, 0, 0.013))
    pieces = []
    for k, part in enumerate((plate, block)):
        pieces.append(tmp_path / f"plate_{k}.obj")
        part.export(pieces[-1])
    obj = EverydayObject(name="plate_with_block", pieces=tuple(pieces), category="box", source="generated")
    seen = run_trial(obj, seed=1)
    assert seen.template.kind == "box" and seen.placement.approach == "table edge"
    # the pinched end is the plate's 8 mm, as the camera's points there say (their 95th
    # percentile above the table: the noise adds a millimetre or two) ...
    assert seen.placement.template.thickness == pytest.approx(0.008, abs=0.002)
    assert seen.success, seen.outcome.reason
    # ... where the completed cloud's hull slopes from the block down to the plate's end
    hull = run_trial(obj, seed=1, settings=dataclasses.replace(PipelineSettings(), seen_pinch_surface="hull"))
    assert hull.placement.template.thickness > 0.013
    with pytest.raises(ValueError, match="seen_pinch_surface"):
        PipelineSettings(seen_pinch_surface="points")


def test_pipeline_trial_with_the_object_outside_the_view_is_a_segmentation_failure():
    import dataclasses

    from vmgrasp.sweeps.pipeline import PipelineSettings, run_trial

    far = PipelineSettings()
    far = dataclasses.replace(far, segmentation=dataclasses.replace(far.segmentation, centre=(0.45, 0.3)))
    trial = run_trial("ycb_apple", seed=0, settings=far)
    assert trial.stage == "segmentation"
    assert trial.outcome.status == "failure"
    assert trial.outcome.reason.startswith("segmentation: ")
    assert trial.template is None and trial.fit_errors is None


def test_pipeline_command_prints_one_json_object_and_refuses_bad_input(tmp_path):
    png = tmp_path / "trial.png"
    r = subprocess.run([sys.executable, "-m", "vmgrasp", "pipeline", "ycb_gelatin_box", "--seed", "1", "--json",
                        "--png", str(png)], capture_output=True, text=True, timeout=300)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    out = json.loads(r.stdout)
    for key in ("success", "status", "reason", "template", "fit_errors", "stage"):
        assert key in out
    assert out["template"]["kind"] == "cylinder"  # the gelatin box stands on edge: wrapped by its cylinder
    for args, message in ((["no_such_object"], "error: unknown object"), (["ycb_apple", "--yaw", "nan"], "--yaw"),
                          (["ycb_apple", "--template", "cone"], "unknown template kind"),
                          (["ycb_apple", "--png", str(tmp_path / "no" / "x.png")], "error: ")):  # fmt: skip
        r = subprocess.run([sys.executable, "-m", "vmgrasp", "pipeline", *args], capture_output=True, text=True,
                           timeout=120)  # fmt: skip
        assert r.returncode == 2, (args, r.stdout, r.stderr)
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0], lines
        assert "Traceback" not in r.stderr
    assert not (tmp_path / "no").exists()
