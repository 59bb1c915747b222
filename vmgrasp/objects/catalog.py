"""Everyday objects: the shipped set (package data, with its manifest, licences and
provenance) and user-supplied meshes, loaded the same way.

An object is a folder of collision pieces (``collision.obj`` or ``collision_000.obj``,
``collision_001.obj`` ...; any trimesh format) or a single mesh file, in metres, +z up,
resting on a table at z = 0 in its natural pose. The shipped set lives in
``models/objects/`` (``vmgrasp.models``): ``manifest.csv`` (name, category, source,
licence, mass where the source gives one, extents), ``LICENSES.md`` (licences,
attribution and provenance caveats) and ``README.md``.
"""

from __future__ import annotations

import csv
import functools
import math
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path

import numpy as np

from vmgrasp.errors import TemplateError, UnknownNameError

MESH_SUFFIXES = (".obj", ".stl", ".ply", ".off", ".glb", ".gltf")
"""File types looked for in an object folder (trimesh reads them all)."""
MAX_EXTENT = 1.0
"""[m] an object longer than this on any axis is refused: no hand-held object is."""
DENSITY = {
    "fruit": 900.0,
    "bottle": 700.0,
    "can": 800.0,
    "mug": 1000.0,
    "box": 400.0,
    "tool": 1200.0,
    "toy": 600.0,
    "kitchen": 800.0,
    "other": 700.0,
}
"""[kg/m^3] density per category for objects whose source gives no mass: a filled
bottle or can counts as its average over the collision hull's volume, fruit as slightly
lighter than water, a packaged box as 400 (the sweeps' 3D-printed density)."""
DEFAULT_DENSITY = 700.0
"""[kg/m^3] a user's mesh without a category."""
MAX_MASS = 5.0
"""[kg] a user may give an object's mass up to this (no hand-held object is heavier; the
hand's grips carry 0.3-1.5 kg, benchmarks/results/payload.md)."""
USER_MANIFEST = "manifest.csv"
"""In a user's folder of objects (:func:`load_set`), an optional table of what is known
about them: a ``name`` column (an object's sub-folder or file stem) and optional
``category`` and ``mass_kg`` columns, as in the shipped manifest; an empty cell is unknown."""


@dataclass(frozen=True)
class EverydayObject:
    """An object's collision geometry and what is known about it.

    Attributes:
        name: the manifest's name (``ycb_mustard_bottle``) or the file or folder stem.
        pieces: the collision mesh files (MuJoCo collides each piece's convex hull).
        category: fruit, bottle, can, mug, box, tool, toy, kitchen, other, or "" (user mesh).
        mass: [kg] from the source, or None.
        source: where the geometry comes from (manifest ``source_repo``), or the path.
        licence: the manifest's licence text ("" for a user's mesh).
    """

    name: str
    pieces: tuple[Path, ...]
    category: str = ""
    mass: float | None = None
    source: str = ""
    licence: str = ""

    def meshes(self):
        """The pieces as trimesh meshes (loaded once, validated).

        Raises:
            TemplateError: a piece that is empty, not finite, or an object too large.
        """
        return list(self._loaded)

    @functools.cached_property
    def _loaded(self) -> tuple:
        meshes = tuple(_load_piece(p) for p in self.pieces)
        extents = np.ptp(np.vstack([m.vertices for m in meshes]), axis=0)
        if float(extents.max()) > MAX_EXTENT:
            raise TemplateError(
                f"object {self.name} is {extents.max():.2f} m long: not a hand-held object "
                f"(at most {MAX_EXTENT:g} m; are its units metres?)"
            )
        return meshes

    def mesh(self):
        """All pieces as one trimesh mesh, in the object's frame."""
        import trimesh

        return trimesh.util.concatenate(self.meshes())

    @property
    def density(self) -> float:
        """[kg/m^3] the density to simulate it with: the source's mass over the pieces'
        hull volume when the mass is known, the category's density otherwise."""
        if self.mass is not None:
            volume = sum(float(m.convex_hull.volume) for m in self.meshes())
            return self.mass / volume
        return DENSITY.get(self.category, DEFAULT_DENSITY)

    def real_object(self, pose=None, *, friction: float = 1.0):
        """The object for the physical world (vmgrasp.execution), its pieces at ``pose``
        (the object frame in the world; default: as shipped, resting at z = 0)."""
        from vmgrasp.execution import MeshShape, RealObject
        from vmgrasp.poses import Pose

        shape = MeshShape(pieces=tuple(str(p) for p in self.pieces), pose=pose if pose is not None else Pose())
        return RealObject(shape=shape, density=self.density, friction=friction)

    @property
    def extents(self) -> tuple[float, float, float]:
        """[m] the axis-aligned extents in the object's frame."""
        return tuple(float(v) for v in np.ptp(self.mesh().vertices, axis=0))  # type: ignore[return-value]


def _load_piece(path: Path):
    import trimesh

    try:
        mesh = trimesh.load(str(path), force="mesh")
    except Exception as exc:  # trimesh raises many types for unreadable files
        detail = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise TemplateError(f"cannot read mesh {path}: {detail}") from None
    if not isinstance(mesh, trimesh.Trimesh) or mesh.is_empty or len(mesh.faces) == 0:
        raise TemplateError(f"mesh {path} has no triangles")
    if not np.all(np.isfinite(mesh.vertices)):
        raise TemplateError(f"mesh {path} has non-finite vertices")
    if float(np.ptp(mesh.vertices, axis=0).max()) <= 0.0:
        raise TemplateError(f"mesh {path} has no extent")
    return mesh


def objects_folder() -> Path:
    """The shipped set's folder (inside the installed package)."""
    return Path(str(resources.files("vmgrasp.models"))) / "objects"


@functools.cache
def _manifest() -> dict[str, dict[str, str]]:
    with (objects_folder() / "manifest.csv").open(newline="") as fh:
        return {row["name"]: row for row in csv.DictReader(fh)}


def names() -> tuple[str, ...]:
    """The shipped objects' names, in the manifest's order."""
    return tuple(_manifest())


def load(name_or_path: str | Path) -> EverydayObject:
    """A shipped object by name (``ycb_mustard_bottle``), or a user's object: a mesh file or
    a folder of mesh pieces laid out like the shipped set.

    Raises:
        UnknownNameError: a name that is neither a shipped object nor an existing path.
        TemplateError: a folder without mesh files.
    """
    text = str(name_or_path)
    manifest = _manifest()
    if text in manifest:
        row = manifest[text]
        mass = float(row["mass_kg"]) if row["mass_kg"].strip() else None
        pieces = _pieces(objects_folder() / text)
        return EverydayObject(name=text, pieces=pieces, category=row["category"], mass=mass,
                              source=row["source_repo"], licence=row["licence"])  # fmt: skip
    path = Path(name_or_path)
    if path.is_dir():
        return EverydayObject(name=path.name, pieces=_pieces(path), source=str(path))
    if path.is_file():
        return EverydayObject(name=path.stem, pieces=(path,), source=str(path))
    if any(sep in text for sep in ("/", "\\")) or path.suffix:
        raise TemplateError(f"no mesh file or folder at {text}")
    raise UnknownNameError("object", text, manifest)


def with_properties(obj: EverydayObject, *, mass: float | None = None, category: str | None = None) -> EverydayObject:
    """``obj`` with what a user knows about it: its ``mass`` [kg] (simulated at that mass
    over its pieces' hull volume) and its ``category`` (the density used when the mass is
    unknown, :data:`DENSITY`); None keeps the object's own.

    Raises:
        TemplateError: a mass that is not a number in (0, ``MAX_MASS``] kg.
        UnknownNameError: a category that is not one of :data:`DENSITY`'s.
    """
    changes: dict[str, object] = {}
    if category is not None:
        if category not in DENSITY:
            raise UnknownNameError("category", category, DENSITY)
        changes["category"] = category
    if mass is not None:
        if not (isinstance(mass, (int, float)) and math.isfinite(mass) and 0.0 < mass <= MAX_MASS):
            raise TemplateError(f"mass of {obj.name} must be in (0, {MAX_MASS:g}] kg, got {mass!r}")
        changes["mass"] = float(mass)
    return replace(obj, **changes) if changes else obj


def load_set(folder: str | Path) -> list[EverydayObject]:
    """A user's set of objects: every sub-folder holding mesh files (one object of pieces)
    and every mesh file directly in ``folder`` (one object each), sorted by name; with the
    categories and masses of the folder's ``manifest.csv`` (:data:`USER_MANIFEST`) when it
    has one.

    Raises:
        TemplateError: a path that is not a folder, a folder with no object in it, or a
            manifest that cannot be read, names no object of the folder, or gives a bad mass.
        UnknownNameError: a manifest's unknown category.
    """
    root = Path(folder)
    if not root.is_dir():
        raise TemplateError(f"no folder of objects at {folder}")
    found = []
    for entry in sorted(root.iterdir()):
        if entry.is_dir() and any(p.suffix.lower() in MESH_SUFFIXES for p in entry.iterdir()):
            found.append(load(entry))
        elif entry.is_file() and entry.suffix.lower() in MESH_SUFFIXES:
            found.append(load(entry))
    if not found:
        raise TemplateError(f"folder {folder} holds no objects (sub-folders of mesh pieces, or mesh files)")
    known = _user_manifest(root / USER_MANIFEST, [o.name for o in found])
    return [with_properties(o, **known.get(o.name, {})) for o in found]


def _user_manifest(path: Path, objects: list[str]) -> dict[str, dict[str, object]]:
    """A user's manifest (:data:`USER_MANIFEST`): object name -> ``with_properties``
    arguments (empty when there is no manifest)."""
    if not path.is_file():
        return {}
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            reader = csv.DictReader(fh)
            rows = list(reader)
            columns = reader.fieldnames or []
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise TemplateError(f"cannot read {path}: {exc}") from None
    if "name" not in columns:
        raise TemplateError(f"{path} has no 'name' column (columns: name, category, mass_kg)")
    out: dict[str, dict[str, object]] = {}
    for line, row in enumerate(rows, start=2):
        name = (row.get("name") or "").strip()
        if name not in objects:
            raise TemplateError(f"{path} line {line}: no object {name!r} in the folder (objects: {', '.join(objects)})")
        known: dict[str, object] = {}
        category = (row.get("category") or "").strip()
        if category:
            known["category"] = category
        mass = (row.get("mass_kg") or "").strip()
        if mass:
            try:
                known["mass"] = float(mass)
            except ValueError:
                raise TemplateError(f"{path} line {line}: mass_kg {mass!r} is not a number") from None
        out[name] = known
    return out


def _pieces(folder: Path) -> tuple[Path, ...]:
    pieces = tuple(sorted(p for p in folder.iterdir() if p.suffix.lower() in MESH_SUFFIXES and p.is_file()))
    if not pieces:
        raise TemplateError(f"folder {folder} holds no mesh files ({', '.join(MESH_SUFFIXES)})")
    return pieces


def describe(obj: EverydayObject) -> dict[str, object]:
    """JSON-ready facts of an object (extents in m, density in kg/m^3)."""
    ex = obj.extents
    return {
        "name": obj.name,
        "category": obj.category,
        "pieces": len(obj.pieces),
        "extents": [round(v, 4) for v in ex],
        "mass": obj.mass,
        "density": round(obj.density, 1) if math.isfinite(obj.density) else None,
        "source": obj.source,
    }
