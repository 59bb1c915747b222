"""Template fitting (vmgrasp.objects.fit) on analytic meshes at known sizes and poses,
on noisy, capped and composite meshes, on bad meshes, and on a few shipped objects.

Tolerance of a fitted size: 1.5 mm or 3 % of the true size, whichever is larger (``TOL``).
"""

import functools
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh
from trimesh.transformations import euler_matrix

from vmgrasp.errors import TemplateError, UnknownNameError
from vmgrasp.objects import fit as fitmod
from vmgrasp.objects.fit import fit_template
from vmgrasp.templates import Cylinder, FlatBox, Sphere

OBJECTS = Path("/work/shared/objects")


def close(value: float, true: float) -> bool:
    """Within 1.5 mm or 3 % of the true size [m], whichever is larger."""
    return abs(value - true) <= max(0.0015, 0.03 * true)


def _pose(name: str) -> np.ndarray:
    if name == "identity":
        return np.eye(4)
    t = euler_matrix(0.4, -0.7, 1.1)
    t[:3, 3] = [0.12, -0.2, 0.05]
    return t


def _moved(mesh: trimesh.Trimesh, pose: str) -> tuple[trimesh.Trimesh, np.ndarray]:
    m = mesh.copy()
    t = _pose(pose)
    m.apply_transform(t)
    return m, t


def _parallel(u, v) -> float:
    return abs(float(np.dot(u, v)) / (np.linalg.norm(u) * np.linalg.norm(v)))


@functools.cache
def _fit(key: str, pose: str = "identity"):
    meshes = {
        "cylinder": lambda: trimesh.creation.cylinder(radius=0.025, height=0.12, sections=64),
        "sphere": lambda: trimesh.creation.icosphere(subdivisions=3, radius=0.03),
        "box": lambda: trimesh.creation.box(extents=(0.08, 0.05, 0.02)),
    }
    mesh, t = _moved(meshes[key](), pose)
    return fit_template(mesh), t


# -- analytic primitives at known sizes and poses -------------------------------------


@pytest.mark.parametrize("pose", ["identity", "rotated"])
def test_cylinder_is_a_cylinder_of_the_right_size_along_its_axis(pose):
    fit, t = _fit("cylinder", pose)
    best = fit.best
    assert best.kind == "cylinder" and best.graspable
    assert close(best.sizes["diameter"], 0.05) and close(best.sizes["height"], 0.12)
    assert _parallel(best.pose.rotation[:, 2], t[:3, 2]) > 0.999  # template z = the mesh's axis
    assert np.allclose(best.pose.position, t[:3, 3], atol=0.0015)
    assert best.residual < 0.0005
    assert best.score > 0.8 and best.score > fit.candidates[1].score + 0.5


@pytest.mark.parametrize("pose", ["identity", "rotated"])
def test_sphere_is_a_sphere_of_the_right_diameter_at_its_centre(pose):
    fit, t = _fit("sphere", pose)
    best = fit.best
    assert best.kind == "sphere" and best.graspable
    assert close(best.sizes["diameter"], 0.06)
    assert np.allclose(best.pose.position, t[:3, 3], atol=0.0015)
    assert best.score > 0.8


@pytest.mark.parametrize("pose", ["identity", "rotated"])
def test_flat_box_maps_thickness_width_and_length_onto_the_mesh_axes(pose):
    fit, t = _fit("box", pose)  # extents 0.08 along mesh x, 0.05 along y, 0.02 along z
    best = fit.best
    assert best.kind == "box" and best.graspable
    sizes = best.sizes
    assert close(sizes["thickness"], 0.02) and close(sizes["width"], 0.05) and close(sizes["length"], 0.08)
    rot = best.pose.rotation
    assert _parallel(rot[:, 2], t[:3, 2]) > 0.999  # thickness: template z
    assert _parallel(rot[:, 0], t[:3, 1]) > 0.999  # width: template x
    assert _parallel(rot[:, 1], t[:3, 0]) > 0.999  # length: template y
    assert np.isclose(np.linalg.det(rot), 1.0)
    assert np.allclose(best.pose.position, t[:3, 3], atol=0.0015)
    assert best.residual < 1e-6 and best.score > 0.9


def test_extents_and_axes_are_the_oriented_box():
    fit, t = _fit("box", "rotated")
    assert np.allclose(fit.extents, (0.08, 0.05, 0.02), atol=1e-6)
    axes = fit.axes
    assert np.allclose(axes.T @ axes, np.eye(3), atol=1e-9) and np.isclose(np.linalg.det(axes), 1.0)
    for j, mesh_axis in enumerate((0, 1, 2)):
        assert _parallel(axes[:, j], t[:3, mesh_axis]) > 0.999
    assert not axes.flags.writeable


def test_square_plate_is_not_cut_diagonally():
    """Principal axes are undetermined in a square's plane: the box search settles them."""
    mesh, _ = _moved(trimesh.creation.box(extents=(0.08, 0.08, 0.01)), "rotated")
    fit = fit_template(mesh)
    assert fit.best.kind == "box"
    s = fit.best.sizes
    assert close(s["thickness"], 0.01) and close(s["width"], 0.08) and close(s["length"], 0.08)


def test_candidates_cover_the_three_kinds_with_valid_scores():
    fit, _ = _fit("cylinder")
    assert sorted(c.kind for c in fit.candidates) == ["box", "cylinder", "sphere"]
    assert fit.best is fit.candidates[0]
    scores = [c.score for c in fit.candidates]
    assert scores == sorted(scores, reverse=True)
    for c in fit.candidates:
        assert 0.0 <= c.score <= 1.0 and c.residual >= 0.0 and 0.0 <= c.coverage <= 1.0
        assert c.reason and "\n" not in c.reason
    json.dumps(fit.to_dict())


def test_fit_is_deterministic():
    mesh = trimesh.creation.capsule(height=0.06, radius=0.02)
    a, b = fit_template(mesh), fit_template(mesh)
    for ca, cb in zip(a.candidates, b.candidates, strict=True):
        assert ca.kind == cb.kind and ca.sizes == cb.sizes and ca.pose == cb.pose and ca.score == cb.score


def test_template_builds_the_vmgrasp_template():
    for key, cls in (("cylinder", Cylinder), ("sphere", Sphere), ("box", FlatBox)):
        fit, _ = _fit(key, "rotated")
        template = fit.best.template()
        assert type(template) is cls
        assert template.sizes == pytest.approx(fit.best.sizes)
        assert template.pose == fit.best.pose


# -- noisy, capped and composite meshes ----------------------------------------------


def _jittered(mesh: trimesh.Trimesh, sigma: float, seed: int) -> trimesh.Trimesh:
    m = mesh.copy()
    m.vertices = m.vertices + np.random.default_rng(seed).normal(0.0, sigma, m.vertices.shape)
    return m


def test_noisy_cylinder_and_sphere_keep_their_kind_and_sizes():
    """Vertices jittered by 0.5 mm (standard deviation per axis, so 0.8 mm on average)."""
    cyl = trimesh.creation.cylinder(radius=0.02, height=0.10, sections=48).subdivide().subdivide()
    cyl, t = _moved(_jittered(cyl, 0.0005, seed=3), "rotated")
    best = fit_template(cyl).best
    assert best.kind == "cylinder"
    assert close(best.sizes["diameter"], 0.04) and close(best.sizes["height"], 0.10)
    assert _parallel(best.pose.rotation[:, 2], t[:3, 2]) > 0.995

    ball = _jittered(trimesh.creation.icosphere(subdivisions=3, radius=0.035), 0.0005, seed=4)
    best = fit_template(ball).best
    assert best.kind == "sphere" and close(best.sizes["diameter"], 0.07)


def test_capsule_is_a_cylinder_of_the_capsule_diameter():
    mesh, t = _moved(trimesh.creation.capsule(height=0.08, radius=0.015), "rotated")
    best = fit_template(mesh).best
    assert best.kind == "cylinder"
    assert close(best.sizes["diameter"], 0.03)
    assert 0.08 <= best.sizes["height"] <= 0.11  # the straight part, and a little of the caps
    assert _parallel(best.pose.rotation[:, 2], t[:3, 2]) > 0.999
    assert np.allclose(best.pose.position, t[:3, 3], atol=0.002)


def test_hammer_cylinder_takes_the_handle_not_the_head():
    handle = trimesh.creation.cylinder(radius=0.0125, height=0.25, sections=48)  # z from -0.125 to 0.125
    head = trimesh.creation.box(extents=(0.10, 0.03, 0.03))
    head.apply_translation([0.0, 0.0, 0.125 + 0.015])
    hammer, t = _moved(trimesh.util.concatenate([handle, head]), "rotated")
    fit = fit_template(hammer)
    cyl = fit.candidate("cylinder")
    assert close(cyl.sizes["diameter"], 0.025)  # the handle's, not the head's 0.10 or 0.03
    assert close(cyl.sizes["height"], 0.25)
    assert _parallel(cyl.pose.rotation[:, 2], t[:3, 2]) > 0.999
    assert np.allclose(cyl.pose.position, t[:3, 3], atol=0.004)  # centred on the handle
    assert fit.best.kind == "cylinder"
    assert cyl.residual > 0.003  # the head counts in the reported residual


def test_knife_cylinder_takes_the_handle_the_hand_can_hold_not_the_longer_blade():
    # a 12 cm blade 8 mm round (thinner than the wrap's 1.5 cm) and a 2.2 cm handle 8 cm long
    blade = trimesh.creation.cylinder(radius=0.004, height=0.12, sections=48)  # z from -0.06 to 0.06
    handle = trimesh.creation.cylinder(radius=0.011, height=0.08, sections=48)
    handle.apply_translation([0.0, 0.0, 0.10])  # z from 0.06 to 0.14
    knife, t = _moved(trimesh.util.concatenate([blade, handle]), "rotated")
    cyl = fit_template(knife).candidate("cylinder")
    assert cyl.graspable
    assert close(cyl.sizes["diameter"], 0.022)
    assert cyl.sizes["height"] == pytest.approx(0.08, abs=0.01)
    centre = np.linalg.inv(t) @ np.array([*cyl.pose.position, 1.0])
    assert centre[2] == pytest.approx(0.10, abs=0.006)  # on the handle


def test_a_tapered_handle_straddling_the_wraps_least_diameter_is_held_along_its_length():
    # 1.3 to 1.8 cm over 14 cm (a fork's handle): its slices lie either side of the wrap's
    # 1.5 cm, their median above it, so the held part is the whole handle, not its thick end
    rod = trimesh.creation.cylinder(radius=1.0, height=0.14, sections=48).subdivide().subdivide()
    v = np.asarray(rod.vertices)
    r = (0.0155 + (v[:, 2] / 0.14) * 0.005) / 2  # radius 6.5 mm at z = -0.07, 9 mm at +0.07
    rod = trimesh.Trimesh(np.column_stack([v[:, 0] * r, v[:, 1] * r, v[:, 2]]), rod.faces)
    cyl = fit_template(rod).candidate("cylinder")
    assert cyl.graspable and cyl.sizes["height"] == pytest.approx(0.14, abs=0.005)


def _brush() -> trimesh.Trimesh:
    """A 13 cm handle 1.1 x 1 cm (thinner than the wrap's 1.5 cm) with a 3.5 cm head 2.2 cm
    tall at its +x end: a toothbrush, lying on the table."""
    handle = trimesh.creation.box((0.13, 0.011, 0.010))
    handle.apply_translation((0.0, 0.0, 0.005))
    head = trimesh.creation.box((0.035, 0.014, 0.022))
    head.apply_translation((0.065 - 0.0175, 0.0, 0.011))
    return trimesh.util.concatenate([handle, head])


def test_a_thin_handle_whose_only_thick_part_is_too_short_to_wrap_is_held_along_its_length(monkeypatch):
    fit = fit_template(_brush())
    cyl = fit.candidate("cylinder")
    assert fit.best is cyl and cyl.graspable
    # planned at the wrap's smallest diameter, along the handle: from its free end (x = -6.5 cm)
    # to where the head's slices begin to widen it
    assert cyl.sizes["diameter"] == Cylinder.limits["diameter"][0]
    assert 0.08 <= cyl.sizes["height"] <= 0.10
    assert _parallel(cyl.pose.rotation[:, 2], (1.0, 0.0, 0.0)) > 0.999
    assert cyl.pose.position[0] - cyl.sizes["height"] / 2 == pytest.approx(-0.065, abs=0.003)
    assert "a thin handle (1" in cyl.reason and "planned at the wrap's smallest diameter" in cyl.reason
    # without the rule the held part is the 3.5 cm head, too short to wrap, and the brush a flat box
    monkeypatch.setattr(fitmod, "THIN_HANDLE", 0.0)
    before = fit_template(_brush())
    assert not before.candidate("cylinder").graspable
    assert before.candidate("cylinder").sizes["height"] == pytest.approx(0.035, abs=0.004)
    assert before.best.kind == "box"


def test_a_thin_rod_is_held_at_the_wraps_least_diameter_down_to_the_threshold(monkeypatch):
    rod = trimesh.creation.cylinder(radius=0.005, height=0.16, sections=32)  # 1 cm, as a pencil
    cyl = fit_template(rod).candidate("cylinder")
    assert cyl.graspable and cyl.sizes["diameter"] == 0.015
    assert cyl.sizes["height"] == pytest.approx(0.16, abs=0.003)
    # a 3 mm wire is below fitmod.THIN_HANDLE (4 mm): its measured diameter, not graspable
    wire = fit_template(trimesh.creation.cylinder(radius=0.0015, height=0.16, sections=32)).candidate("cylinder")
    assert not wire.graspable and close(wire.sizes["diameter"], 0.003)
    monkeypatch.setattr(fitmod, "THIN_ROD", False)  # rods off: handles only
    off = fit_template(rod).candidate("cylinder")
    assert not off.graspable and close(off.sizes["diameter"], 0.010)
    assert fit_template(_brush()).candidate("cylinder").graspable


def test_forced_kind_becomes_best():
    mesh = trimesh.creation.cylinder(radius=0.02, height=0.10, sections=48)
    fit = fit_template(mesh, kind="box")
    assert fit.best.kind == "box" and fit.candidates[0] is fit.best
    assert fit.candidates[1].kind == "cylinder"  # the rest by score
    s = fit.best.sizes
    assert close(s["thickness"], 0.04) and close(s["width"], 0.04) and close(s["length"], 0.10)
    assert fit_template(mesh, kind="sphere").best.kind == "sphere"
    with pytest.raises(UnknownNameError, match="template kind"):
        fit_template(mesh, kind="cone")


def test_too_large_object_is_not_graspable_and_says_why():
    fit = fit_template(trimesh.creation.icosphere(subdivisions=3, radius=0.2))  # a 40 cm ball
    best = fit.best
    assert best.kind == "sphere" and close(best.sizes["diameter"], 0.40)
    assert not best.graspable
    assert "not graspable" in best.reason and "diameter" in best.reason and "0.03 to 0.12 m" in best.reason
    assert "\n" not in best.reason
    assert not any(c.graspable for c in fit.candidates)
    with pytest.raises(TemplateError, match="not graspable"):
        best.template()


# -- bad meshes ------------------------------------------------------------------------


def _nan_box() -> trimesh.Trimesh:
    box = trimesh.creation.box(extents=(0.05, 0.05, 0.05))
    vertices = np.array(box.vertices)
    vertices[0, 1] = np.nan
    return trimesh.Trimesh(vertices=vertices, faces=box.faces, process=False)


def _flat_quad() -> trimesh.Trimesh:
    v = [[0, 0, 0], [0.05, 0, 0], [0.05, 0.05, 0], [0, 0.05, 0]]
    return trimesh.Trimesh(vertices=v, faces=[[0, 1, 2], [0, 2, 3]], process=False)


def _point() -> trimesh.Trimesh:
    return trimesh.Trimesh(vertices=[[0.1, 0.1, 0.1]] * 3, faces=[[0, 1, 2]], process=False)


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (trimesh.Trimesh, "empty"),
        (_nan_box, "non-finite"),
        (_flat_quad, "degenerate"),
        (_point, "degenerate"),
    ],
    ids=["empty", "nan-vertex", "flat", "point"],
)
def test_bad_meshes_raise_a_one_line_template_error(make, message):
    with pytest.raises(TemplateError, match=message) as info:
        fit_template(make())
    assert "\n" not in str(info.value)


def test_coverage_is_the_same_without_scipy(monkeypatch):
    rng = np.random.default_rng(0)
    query, ref = rng.random((300, 3)) * 0.1, rng.random((2000, 3)) * 0.1
    fast = fitmod._nearest_distance(query, ref, 0.004) <= 0.004
    monkeypatch.setitem(sys.modules, "scipy.spatial", None)  # the import now fails
    slow = fitmod._nearest_distance(query, ref, 0.004) <= 0.004
    assert np.array_equal(fast, slow)


# -- shipped objects ---------------------------------------------------------------------


def _shipped(name: str) -> trimesh.Trimesh:
    pieces = sorted((OBJECTS / name).glob("collision*.obj"))
    return trimesh.util.concatenate([trimesh.load(str(p), force="mesh") for p in pieces])


@pytest.mark.skipif(not OBJECTS.is_dir(), reason=f"{OBJECTS} is not here")
@pytest.mark.parametrize(
    ("name", "kind", "size", "true"),
    [
        ("ycb_tennis_ball", "sphere", "diameter", 0.064),
        ("ycb_orange", "sphere", "diameter", 0.072),
        ("ycb_tomato_soup_can", "cylinder", "diameter", 0.066),
        ("ycb_chips_can", "cylinder", "diameter", 0.078),
        ("ycb_gelatin_box", "box", "thickness", 0.028),
        ("ycb_sugar_box", "box", "thickness", 0.046),
    ],
)
def test_shipped_objects_get_the_obvious_template(name, kind, size, true):
    if not (OBJECTS / name).is_dir():
        pytest.skip(f"{name} is not shipped")
    fit = fit_template(_shipped(name))
    print(name, fit.best.kind, {k: round(v, 4) for k, v in fit.best.sizes.items()}, fit.best.reason)
    assert fit.best.kind == kind
    assert math.isclose(fit.best.sizes[size], true, rel_tol=0.05, abs_tol=0.002)
