"""The everyday-object set as package data, and user meshes loaded the same way."""

import csv
import subprocess
import sys

import numpy as np
import pytest

from vmgrasp import objects
from vmgrasp.errors import TemplateError, UnknownNameError
from vmgrasp.execution.world import build_world
from vmgrasp.poses import Pose

trimesh = pytest.importorskip("trimesh")


def test_the_shipped_set_is_complete_with_its_licences():
    folder = objects.objects_folder()
    assert (folder / "LICENSES.md").is_file() and (folder / "README.md").is_file()
    assert "Apache License" in (folder / "LICENSES.md").read_text()
    with (folder / "manifest.csv").open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == len(objects.names()) == 77
    for row in rows:
        obj = objects.load(row["name"])
        assert len(obj.pieces) == int(row["n_pieces"]) and obj.category == row["category"]
        assert obj.licence and obj.source == row["source_repo"]


def test_a_shipped_object_loads_with_its_mass_and_extents():
    bottle = objects.load("ycb_mustard_bottle")
    assert bottle.category == "bottle" and bottle.mass == pytest.approx(0.603) and len(bottle.pieces) == 4
    np.testing.assert_allclose(bottle.extents, (0.096962, 0.05849, 0.190542), atol=1e-5)
    hull_volume = sum(m.convex_hull.volume for m in bottle.meshes())
    assert bottle.density * hull_volume == pytest.approx(0.603)  # MuJoCo collides and weighs the hulls
    assert objects.load("cdb_apple").mass is None and objects.load("cdb_apple").density == 900.0  # fruit


def test_a_user_mesh_file_and_a_folder_of_pieces_load_alike(tmp_path):
    box = trimesh.creation.box(extents=(0.06, 0.04, 0.1))
    single = tmp_path / "brick.stl"
    box.export(single)
    folder = tmp_path / "two_bricks"
    folder.mkdir()
    for k, dz in enumerate((0.0, 0.1)):
        piece = box.copy()
        piece.apply_translation((0, 0, dz))
        piece.export(folder / f"collision_{k:03d}.obj")
    one, two = objects.load(single), objects.load(folder)
    assert (one.name, len(one.pieces)) == ("brick", 1) and (two.name, len(two.pieces)) == ("two_bricks", 2)
    np.testing.assert_allclose(one.extents, (0.06, 0.04, 0.1), atol=1e-9)
    np.testing.assert_allclose(two.extents, (0.06, 0.04, 0.2), atol=1e-9)
    assert one.density == objects.catalog.DEFAULT_DENSITY


def test_a_shipped_object_goes_into_the_physical_world_piece_by_piece():
    mug = objects.load("ycb_mug")
    real = mug.real_object(Pose((0.0, 0.0, 0.0)))
    assert real.shape.lowest_z() == pytest.approx(0.0, abs=1e-6)  # resting on the table as shipped
    world = build_world(Pose((-0.2, 0.0, 0.1)), real)
    assert len(world.object_geoms) == len(mug.pieces)
    mass = world.model.body_mass[world.object_body]
    assert mass == pytest.approx(mug.mass, rel=0.05)  # MuJoCo's hull volumes against trimesh's


def _write(path, text):
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda p: p / "missing.obj", "no mesh file or folder at"),
        (lambda p: (p / "empty").mkdir() or p / "empty", "holds no mesh files"),
        (lambda p: _write(p / "x.obj", ""), "x.obj"),
        (lambda p: _write(p / "nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n"), "nan.obj"),
    ],
)
def test_bad_meshes_are_refused_in_one_line(tmp_path, make, message):
    path = make(tmp_path)
    with pytest.raises(TemplateError, match=message) as info:
        objects.load(path).meshes()
    assert "\n" not in str(info.value)


def test_a_three_metre_object_is_refused(tmp_path):
    path = tmp_path / "beam.stl"
    trimesh.creation.box(extents=(3.0, 0.05, 0.05)).export(path)
    with pytest.raises(TemplateError, match="is 3.00 m long: not a hand-held object"):
        objects.load(path).meshes()


def test_unknown_object_names_list_the_shipped_ones():
    with pytest.raises(UnknownNameError, match="unknown object 'ycb_teapot'; known: cdb_airplane"):
        objects.load("ycb_teapot")


def test_objects_list_command():
    r = subprocess.run([sys.executable, "-m", "vmgrasp", "objects", "list"], capture_output=True, text=True,
                       timeout=300)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "ycb_mustard_bottle" in r.stdout and "77 objects in" in r.stdout


def test_objects_fit_command_json(tmp_path):
    r = subprocess.run([sys.executable, "-m", "vmgrasp", "objects", "fit", "ycb_tomato_soup_can", "--json"],
                       capture_output=True, text=True, timeout=300)  # fmt: skip
    assert r.returncode == 0, r.stderr
    import json

    out = json.loads(r.stdout)
    assert out["template"]["kind"] == "cylinder" and out["template"]["graspable"]
    assert out["template"]["sizes"]["diameter"] == pytest.approx(0.066, abs=0.002)
    assert [c["kind"] for c in out["alternatives"]][0] == "cylinder" and len(out["alternatives"]) == 3
    for args, message in ((["nope"], "unknown object 'nope'"), (["ycb_mug", "--template", "cone"],
                                                                "unknown template kind 'cone'")):  # fmt: skip
        r = subprocess.run([sys.executable, "-m", "vmgrasp", "objects", "fit", *args], capture_output=True,
                           text=True, timeout=300, cwd=tmp_path)  # fmt: skip
        assert r.returncode == 2 and r.stderr.startswith(f"error: {message}") and r.stderr.count("\n") == 1
    assert not list(tmp_path.iterdir())


def test_a_shipped_object_is_grasped_end_to_end():
    """Fitted (a 6.5 cm cylinder), planned for, executed on its 7-piece mesh, lifted."""
    import vmgrasp

    result = vmgrasp.grasp_object("ycb_tomato_soup_can")
    assert result.template.kind == "cylinder" and result.plan is not None
    assert result.success, result.outcome.reason
    assert result.to_dict()["template"]["kind"] == "cylinder" and result.to_dict()["success"] is True


def test_the_toothbrush_is_wrapped_along_its_thin_handle_and_lifted(monkeypatch):
    """Its handle (1.3 cm) is thinner than the wrap's least 1.5 cm and its only thicker
    slices are its 3 cm head: the fit holds it along the handle (fit.THIN_HANDLE); without
    that, it is a flat box pinched at one end, which rises 5.8 cm and slips."""
    import vmgrasp
    from vmgrasp.objects import fit

    result = vmgrasp.grasp_object("cdb_toothbrush")
    assert result.template.kind == "cylinder" and result.template.sizes["diameter"] == 0.015
    assert result.template.sizes["height"] > 0.1 and "thin handle" in result.template.reason
    assert result.success, result.outcome.reason
    monkeypatch.setattr(fit, "THIN_HANDLE", 0.0)
    pinched = vmgrasp.grasp_object("cdb_toothbrush")
    assert pinched.template.kind == "box" and pinched.placement.approach == "table edge"
    assert not pinched.success and "rose 5.8 cm" in pinched.outcome.reason


def test_user_meshes_are_grasped_like_shipped_ones(tmp_path):
    """A can-like cylinder as one STL file and as a folder of two stacked pieces."""
    import vmgrasp

    can = trimesh.creation.cylinder(radius=0.03, height=0.11, sections=48)
    can.apply_translation((0, 0, 0.055))  # resting on the table at z = 0
    single = tmp_path / "can.stl"
    can.export(single)
    folder = tmp_path / "can_in_pieces"
    folder.mkdir()
    for k, z in enumerate((0.0275, 0.0825)):
        piece = trimesh.creation.cylinder(radius=0.03, height=0.055, sections=48)
        piece.apply_translation((0, 0, z))
        piece.export(folder / f"collision_{k:03d}.obj")
    for path in (single, folder):
        result = vmgrasp.grasp_object(path)
        assert result.template.kind == "cylinder"
        assert result.template.sizes["diameter"] == pytest.approx(0.06, abs=0.0015)
        assert result.success, (path, result.outcome.reason)


def test_a_large_ball_on_a_table_is_held_when_the_thumb_arrives_with_the_fingers(tmp_path):
    """A 10 cm ball (a user's mesh) taken from above: with the thumb retimed to arrive with the
    other fingers (the power sphere's thumb_sync 1) it is lifted; with the planning
    simulation's own timing the thumb reaches it about 1.4 s before them and it stays on the
    table (measured, stop 28: benchmarks/tune_thumb_sync.py, 5 of 5 trials against 0 of 5)."""
    import vmgrasp
    from vmgrasp.sweeps.placement import PlacementRules, PlanSettings

    ball = trimesh.creation.icosphere(subdivisions=3, radius=0.05)
    ball.apply_translation((0, 0, 0.05))
    path = tmp_path / "ball.stl"
    ball.export(path)
    # the registry's open thumb (the stop-37 rule, which turns it out here for the perception
    # error, off: a thumb that starts further out also reaches the ball later)
    rules = PlacementRules(jitter_shift=0.0, jitter_yaw=0.0, jitter_thumb=0.0)
    synced = vmgrasp.grasp_object(path, rules=rules)
    assert synced.template.kind == "sphere" and synced.plan.params.thumb_sync == 1.0
    assert synced.success, synced.outcome.reason
    early = vmgrasp.grasp_object(path, rules=rules,
                                 settings=PlanSettings(overrides={"power_sphere": {"thumb_sync": 0.0}}))
    assert early.outcome.status == "failure" and "rose" in early.outcome.reason


def test_a_lying_screwdriver_is_held_when_the_wrap_s_thumb_arrives_with_the_fingers(tmp_path):
    """A screwdriver (two convex pieces: a 3.5 x 8 cm handle and a 0.8 x 13 cm shaft) lying on the
    table, wrapped by its handle: with the wrap's thumb retimed to arrive with the other
    fingers (the medium wrap's thumb_sync 1, stop 36) it is lifted; on the planning
    simulation's own timing it is not (benchmarks/tune_wrap_thumb_sync.py: 5 of 5 trials
    against 1 of 5)."""
    import vmgrasp
    from vmgrasp.sweeps.placement import PlanSettings

    pieces = []
    for k, (d, length, x) in enumerate(((0.035, 0.08, -0.13 / 2), (0.008, 0.13 + 0.004, 0.08 / 2 - 0.002))):
        part = trimesh.creation.cylinder(radius=d / 2, height=length, sections=32)
        part.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0.0, 1.0, 0.0]))
        part.apply_translation((x, 0.0, 0.035 / 2))
        pieces.append(tmp_path / f"screwdriver_{k}.obj")
        part.export(pieces[-1])
    path = objects.EverydayObject(name="screwdriver", pieces=tuple(pieces), category="tool", source="generated")
    synced = vmgrasp.grasp_object(path)
    assert synced.template.kind == "cylinder" and synced.plan.params.thumb_sync == 1.0
    assert synced.success, synced.outcome.reason
    early = vmgrasp.grasp_object(path, settings=PlanSettings(overrides={"medium_wrap": {"thumb_sync": 0.0}}))
    assert early.template == synced.template and early.plan.params.thumb_sync == 0.0
    assert not early.success, early.outcome.reason


def test_an_object_too_large_for_the_hand_is_judged_not_refused():
    import vmgrasp

    # a teapot fitted as a 14.3 cm sphere; the sphere template stops at 12 cm, 13.5 with the placement's
    # oversize margin (PlacementRules.oversize_sphere)
    result = vmgrasp.grasp_object("cdb_teapot")
    assert result.outcome.status == "failure" and result.plan is None
    assert "no fitted template is within what the hand can grasp (the best, a sphere: diameter" in result.outcome.reason


def test_objects_grasp_command_prints_one_json_object(tmp_path):
    import json

    r = subprocess.run([sys.executable, "-m", "vmgrasp", "objects", "grasp", "ycb_tomato_soup_can", "--json"],
                       capture_output=True, text=True, timeout=300, cwd=tmp_path)  # fmt: skip
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert {"success", "status", "reason", "template"} <= set(out) and out["success"] is True
    assert out["template"]["kind"] == "cylinder"
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda p: p / "missing.obj", "error: no mesh file or folder at"),
        (lambda p: _write(p / "x.obj", ""), "error: "),
        (lambda p: _write(p / "nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n"), "error: "),
        (lambda p: trimesh.creation.box(extents=(3.0, 0.05, 0.05)).export(p / "beam.stl") and p / "beam.stl",
         "error: "),
    ],
)  # fmt: skip
@pytest.mark.parametrize("command", ["fit", "grasp"])
def test_bad_meshes_get_one_line_and_exit_2_on_the_command_line(tmp_path, make, message, command):
    path = make(tmp_path)
    r = subprocess.run([sys.executable, "-m", "vmgrasp", "objects", command, str(path)],
                       capture_output=True, text=True, timeout=120, cwd=tmp_path)  # fmt: skip
    assert r.returncode == 2, r.stderr
    assert r.stderr.startswith(message) and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert "Traceback" not in r.stderr


def test_a_user_s_mass_and_category_set_the_simulated_density(tmp_path):
    """A 6 x 4 x 10 cm brick (240 cm^3): a given mass over its hull volume; a category's density."""
    path = tmp_path / "brick.stl"
    trimesh.creation.box(extents=(0.06, 0.04, 0.1)).export(path)
    brick = objects.load(path)
    assert objects.with_properties(brick, mass=0.48).density == pytest.approx(0.48 / 240e-6)
    assert objects.with_properties(brick, category="tool").density == objects.catalog.DENSITY["tool"]
    assert objects.with_properties(brick) is brick
    for bad in (0.0, -0.1, float("nan"), float("inf"), 5.5):
        with pytest.raises(TemplateError, match=r"mass of brick must be in \(0, 5\] kg"):
            objects.with_properties(brick, mass=bad)
    with pytest.raises(UnknownNameError, match="unknown category 'metal'; known: fruit, bottle"):
        objects.with_properties(brick, category="metal")


def test_a_user_s_folder_manifest_gives_categories_and_masses(tmp_path):
    box = trimesh.creation.box(extents=(0.06, 0.04, 0.1))
    for name in ("a", "b", "c"):
        box.export(tmp_path / f"{name}.stl")
    _write(tmp_path / "manifest.csv", "name,category,mass_kg\na,tool,0.48\nb,box,\n")
    got = {o.name: (o.category, o.mass, o.density) for o in objects.load_set(tmp_path)}
    assert got["a"][:2] == ("tool", 0.48) and got["a"][2] == pytest.approx(2000.0)
    assert got["b"] == ("box", None, 400.0)
    assert got["c"] == ("", None, objects.catalog.DEFAULT_DENSITY)  # not in the manifest: as before
    for text, message in (("name,mass_kg\nd,1\n", r"line 2: no object 'd' in the folder \(objects: a, b, c\)"),
                          ("name,mass_kg\na,heavy\n", "line 2: mass_kg 'heavy' is not a number"),
                          ("object,mass_kg\na,1\n", "has no 'name' column"),
                          ("name,mass_kg\na,9\n", r"mass of a must be in \(0, 5\] kg")):  # fmt: skip
        _write(tmp_path / "manifest.csv", text)
        with pytest.raises(TemplateError, match=message):
            objects.load_set(tmp_path)


def test_the_mass_a_user_gives_decides_whether_the_grasp_holds(tmp_path):
    """The same 5 x 5 x 10 cm block, wrapped from the side: held at 0.1 kg, not at 3 kg (the
    wraps carry 0.8-1.5 kg, benchmarks/results/payload.md); --mass NaN is refused."""
    import json

    block = trimesh.creation.box(extents=(0.05, 0.05, 0.1))
    block.apply_translation((0, 0, 0.05))
    path = tmp_path / "block.stl"
    block.export(path)
    held = {}
    for mass in ("0.1", "3"):
        r = subprocess.run([sys.executable, "-m", "vmgrasp", "objects", "grasp", str(path), "--mass", mass, "--json"],
                           capture_output=True, text=True, timeout=300, cwd=tmp_path)  # fmt: skip
        assert r.returncode == 0, r.stderr
        held[mass] = json.loads(r.stdout)["success"]
    assert held == {"0.1": True, "3": False}
    r = subprocess.run([sys.executable, "-m", "vmgrasp", "objects", "grasp", str(path), "--mass", "nan"],
                       capture_output=True, text=True, timeout=120, cwd=tmp_path)  # fmt: skip
    assert r.returncode == 2 and r.stderr.strip() == "error: mass of block must be in (0, 5] kg, got nan", r.stderr
