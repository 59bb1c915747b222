"""Fit a coarse template (cylinder, sphere or flat box) to an object's mesh.

The paper assigns an everyday object "a coarse template that matches its dominant
dimensions: a sphere for approximately isotropic objects, a cylinder for one dominant
dimension, and a flat box for two". This module makes that rule precise.

Extents. The object's oriented bounding box (OBB) gives its extents ``a >= b >= c`` [m]
and their axes (``TemplateFit.extents``, ``TemplateFit.axes``). It is computed here rather
than taken from trimesh's ``bounding_box_oriented``, which needs scipy's convex hull (not
a dependency of this package): the seeds are the principal axes of the surface (exact
area-weighted second moments of the triangles) and the mesh's own axes (shipped meshes are
upright and yaw-aligned), each turned about each of its axes to the rotation of least
rectangle area, the least volume winning. The turning settles what principal axes leave
open (a square plate, a cylinder's round section). Everything else comes from
``SAMPLE_COUNT`` area-weighted surface samples drawn with a fixed seed: a fit is
deterministic.

One fit per kind, each from the part of the object the hand would hold:

* cylinder: along each OBB axis in turn, the samples are cut into slices about
  ``SLICE_THICKNESS`` thick. A slice's outer silhouette (its farthest sample in each of
  ``ANGULAR_BINS`` directions) gets a least-squares circle with outliers trimmed (a mug's
  handle), and its radius is the median radius of the samples in a thin shell about that
  silhouette (``SHELL_WIDTH``: unbiased by surface noise, blind to a mug's inner wall or
  to inner faces of a convex decomposition). The held part is the longest run of
  consecutive slices whose diameters, and cross-section aspects, stay within a factor
  ``RUN_SPREAD`` of each other (a bottle's body, not its neck; a hammer's round handle,
  not its flat head); when that run is thinner than the wrap's smallest cylinder, the
  longest run among the slices at least that thick (a knife's handle, not its longer
  blade), unless that is too short to be wrapped and the thin run is at least
  ``THIN_HANDLE`` thick: then the thin run, at the wrap's smallest diameter (a toothbrush's
  handle, not its 3 cm head); the template's
  diameter is the median of that run's slice diameters, its height the run's length (an
  end that is the object's own end face is placed by the median of the samples just
  inside it, ``FACE_BAND``), and it is centred on the run. The
  axis whose cylinder scores best wins: the dominant axis for bottles, cans and handles, a
  squat mug's body axis where the handle makes the longest extent horizontal.
* sphere: a least-squares sphere through the outer silhouette (farthest sample in each of
  ``SPHERE_DIRECTIONS`` directions, outliers trimmed), its centre refined from the OBB's;
  the radius is the median radius of the samples in the same thin shell.
* box: the OBB itself: thickness = ``c`` along template local z, width = ``b`` along
  local x, length = ``a`` along local y (its extremes: noise of the vertices adds to them).

Score. Each candidate's ``score`` (in [0, 1], higher is better) is ``shape * fit``:

* ``shape`` is the rule, softened. With ``soft(r, r0)`` a logistic step in ``log r``
  centred on ``r0`` (0.5 at ``r0``, 0.73 at ``r0 * exp(RATIO_SOFTNESS)``):
  sphere ``1 - soft(a / c, ISOTROPY_RATIO)`` (roughly isotropic); cylinder
  ``soft(H / D, ELONGATION_RATIO) * (1 - soft(q, FLATNESS_RATIO)) * H / L`` (one dominant
  dimension: the held part of height ``H`` and diameter ``D`` is longer than wide, its
  cross-section of aspect ``q`` round rather than flat, and ``H / L`` is the share of the
  object's length ``L`` along the axis that it spans, so a short round feature such as a
  padlock's shackle does not outscore the body); box ``soft(b / c, FLATNESS_RATIO)`` (two
  dominant dimensions, a thin third).
* ``fit = coverage * exp(-residual_part / (RESIDUAL_SCALE * s))`` with ``s`` the geometric
  mean of the extents. ``residual_part`` is the mean distance of the surface samples to
  the primitive's surface over the samples the template spans: for the cylinder those
  within its height (a hammer's head does not count against its handle), for the sphere
  and box all of them. ``coverage`` is the fraction of the primitive's surface (the
  cylinder's side wall, the whole sphere or box) within ``max(COVERAGE_TOLERANCE * s,
  2 * sample spacing)`` of a mesh sample: a box around a hammer is close to every sample,
  yet most of its faces are in the air.

So the best candidate is both the rule's kind and a good fit. Scores equal to within 1e-9
are ordered by ``TIE_ORDER`` (cylinder, box, sphere). A candidate's ``residual`` is over all
samples (a hammer's cylinder counts the head there); its ``reason`` gives the ratios, the
residual and the coverage.

Whether a candidate is ``graspable`` (its sizes within its template class's ``limits``) does
not enter the score: a mesh too large for the hand still gets its candidates, marked not
graspable, with the size and the range in ``reason``. Bad meshes (empty, non-finite,
degenerate) raise :class:`~vmgrasp.errors.TemplateError`. Units are the mesh's, taken as
metres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np

from vmgrasp.errors import TemplateError, UnknownNameError
from vmgrasp.poses import Pose
from vmgrasp.templates import TEMPLATE_KINDS, Template

if TYPE_CHECKING:
    import trimesh

KINDS = ("cylinder", "sphere", "box")
"""The template kinds a fit produces (the keys of ``vmgrasp.templates.TEMPLATE_KINDS``)."""
TIE_ORDER = ("cylinder", "box", "sphere")
"""Order that breaks ties between equal scores: the cylinder (the common power grasp) first."""

ISOTROPY_RATIO = 1.3
"""[-] ratio a/c (largest over smallest extent) at which a shape is halfway between
isotropic (sphere) and not."""
ELONGATION_RATIO = 1.25
"""[-] ratio height/diameter of the cylinder's held part at which one dimension is halfway
to dominant."""
FLATNESS_RATIO = 1.7
"""[-] ratio b/c (middle over smallest extent) at which a shape is halfway to flat (two
dominant dimensions, a thin third); also the cross-section aspect at which a cylinder's
section is halfway from round to flat."""
RATIO_SOFTNESS = 0.12
"""[-] width of the logistic steps, in log ratio: a ratio ``exp(0.12)`` (13 %) beyond a
threshold scores 0.73 (0.27 as far below it)."""
RESIDUAL_SCALE = 0.1
"""[-] residual, as a fraction of the object's size (geometric mean extent), at which the
fit factor falls to 1/e."""
COVERAGE_TOLERANCE = 0.05
"""[-] a point of the primitive's surface counts as covered when a mesh sample lies within
this fraction of the object's size (or twice the sample spacing, if larger)."""

SAMPLE_COUNT = 20000
"""Surface samples drawn from the mesh (area-weighted)."""
SAMPLE_SEED = 0
"""Seed of the surface sampling: fits are deterministic."""
COVERAGE_SAMPLES = 6000
"""Mesh samples (the first of the above) against which coverage is checked."""
SLICE_THICKNESS = 0.0025
"""[m] nominal slice thickness along a cylinder axis (clamped to MIN_SLICES..MAX_SLICES)."""
MIN_SLICES = 16
"""Fewest slices along a cylinder axis."""
MAX_SLICES = 120
"""Most slices along a cylinder axis."""
ANGULAR_BINS = 36
"""Directions (10 degrees each) of a slice's outer silhouette."""
MIN_BIN_FRACTION = 1 / 3
"""A slice needs samples in at least this fraction of its directions to be measured."""
RUN_SPREAD = 1.4
"""[-] the cylinder's run: consecutive slices whose diameters, and whose cross-section
aspects, each stay within this factor of each other (largest over smallest): a gently
tapered handle or cup still counts, a hammer's flat head does not join its round handle."""
THIN_HANDLE = 0.004
"""[m] a run thinner than the wrap's smallest cylinder but at least this thick is still the
held part, planned at that smallest diameter, when no run at least that thick is long
enough for the wrap (a toothbrush's handle, whose only thick slices are its 3 cm head);
0: never. The wrap closes past its template: generated handles and rods 0.7-1.4 cm thick
are held so (chosen on generated handles, benchmarks/tune_thin_handle.py)."""
THIN_ROD = True
"""Whether :data:`THIN_HANDLE` also takes a uniformly thin rod (a pencil), which has no
slice as thick as the wrap's smallest cylinder at all (benchmarks/tune_thin_handle.py)."""
SPHERE_DIRECTIONS = 200
"""Directions of a sphere fit's outer silhouette (a Fibonacci lattice)."""
SHELL_WIDTH = 0.05
"""[-] half width of the shell about the silhouette radius whose points' median radius is
the final radius, as a fraction of that radius (a mug's inner wall lies deeper)."""
SHELL_FLOOR = 0.0005
"""[m] least half width of that shell."""
FACE_BAND = 0.002
"""[m] depth of the band inside a cylinder's end (where its run reaches the object's end)
whose samples' median places that end."""
SHELL_ITERATIONS = 4
"""Re-centrings of the shell on its median (which may lower the silhouette's radius by at
most ``SHELL_WIDTH``, never raise it)."""
TRIM_FACTOR = 2.5
"""Silhouette points farther than this many mean residuals from a fitted circle or sphere
are dropped and the fit repeated (a handle, a stem)."""
CENTRE_ITERATIONS = 2
"""Silhouette-and-fit rounds that refine a slice's or sphere's centre."""
MIN_EXTENT = 1e-4
"""[m] a mesh whose smallest extent is below this is degenerate (flat or collapsed)."""
MAX_COORDINATE = 1e6
"""[m] a vertex farther than this from the mesh's origin is refused (the arithmetic would
overflow); a mesh merely too large for the hand is not an error."""


@dataclass(frozen=True)
class TemplateCandidate:
    """One kind's fitted template.

    Attributes:
        kind: "cylinder", "sphere" or "box".
        sizes: the template's sizes [m] by name (``diameter``, ``height``; ``diameter``;
            ``thickness``, ``width``, ``length``).
        pose: the template's pose in the mesh frame.
        score: [0, 1], higher is better: the shape rule times the fit (module docstring).
        residual: [m] mean distance of the mesh's surface samples to the primitive's surface.
        coverage: [0, 1] fraction of the primitive's surface within tolerance of the mesh.
        graspable: the sizes are within the template class's ``limits``.
        reason: one line: why this score; if not graspable, which size is out of which range.
        shape: [0, 1] the shape rule's part of the score (the score is ``shape`` times the fit).
        derived_from: the kind of the fitted candidate this one was made from by a
            placement rule ("cylinder": the sphere on a wide can's top,
            vmgrasp.sweeps.placement.top_sphere); empty for a fitted candidate.
    """

    kind: str
    sizes: dict[str, float]
    pose: Pose
    score: float
    residual: float
    graspable: bool
    reason: str
    coverage: float = 1.0
    shape: float = 1.0
    derived_from: str = ""

    def template(self) -> Template:
        """The vmgrasp template of this candidate.

        Raises:
            TemplateError: if it is not graspable (or its pose is outside the workspace).
        """
        if not self.graspable:
            why = self.reason.split("; not graspable: ")[-1]
            raise TemplateError(f"the fitted {self.kind} is not graspable: {why}")
        return TEMPLATE_KINDS[self.kind](**self.sizes, pose=self.pose)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready description."""
        return {
            "kind": self.kind,
            **{k: float(v) for k, v in self.sizes.items()},
            "position": list(self.pose.position),
            "quaternion": list(self.pose.quaternion),
            "score": self.score,
            "residual": self.residual,
            "coverage": self.coverage,
            "graspable": self.graspable,
            "reason": self.reason,
            **({"derived_from": self.derived_from} if self.derived_from else {}),
        }


@dataclass(frozen=True, eq=False)
class TemplateFit:
    """The result of :func:`fit_template`.

    Attributes:
        best: the chosen candidate (the forced kind's, if a kind was forced).
        candidates: the three kinds' candidates, best first (then by score).
        extents: [m] the oriented bounding box's extents, sorted descending.
        axes: 3x3, the unit axes of those extents as columns, in the mesh frame (det +1).
        centre: [m] the oriented bounding box's centre, in the mesh frame.
    """

    best: TemplateCandidate
    candidates: tuple[TemplateCandidate, ...]
    extents: tuple[float, float, float]
    axes: np.ndarray
    centre: tuple[float, float, float] = field(default=(0.0, 0.0, 0.0))

    def candidate(self, kind: str) -> TemplateCandidate:
        """The candidate of one kind.

        Raises:
            UnknownNameError: for an unknown kind.
        """
        for c in self.candidates:
            if c.kind == kind:
                return c
        raise UnknownNameError("template kind", kind, KINDS)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready description."""
        return {
            "best": self.best.kind,
            "extents": list(self.extents),
            "axes": self.axes.tolist(),
            "centre": list(self.centre),
            "candidates": [c.to_dict() for c in self.candidates],
        }


def fit_template(mesh: trimesh.Trimesh, *, kind: str | None = None) -> TemplateFit:
    """Fit the three templates to a mesh and pick the best (module docstring: the rule).

    Args:
        mesh: the object's surface in its own frame [m] (all pieces concatenated).
        kind: force this kind ("cylinder", "sphere" or "box"): it becomes ``best``.

    Returns:
        The fit: candidates of all three kinds, best first, and the bounding box.

    Raises:
        TemplateError: for an empty, non-finite or degenerate mesh.
        UnknownNameError: for an unknown ``kind``.
    """
    if kind is not None and kind not in KINDS:
        raise UnknownNameError("template kind", str(kind), KINDS)
    vertices, faces = _checked_arrays(mesh)
    tri = vertices[faces]
    areas = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    total = float(areas.sum())
    centre, axes, extents = _oriented_box(vertices[np.unique(faces)], tri, areas)
    if extents[2] < MIN_EXTENT:
        mm = " x ".join(f"{e * 1000:.3g}" for e in extents)
        raise TemplateError(f"mesh is degenerate: its extents are {mm} mm (flat or collapsed), not a solid")
    if total <= 0.0:
        raise TemplateError("mesh is degenerate: its faces have no area")

    samples = _sample_surface(tri, areas, SAMPLE_COUNT, SAMPLE_SEED)
    ctx = _Context(
        samples=samples,
        centre=centre,
        axes=axes,
        extents=extents,
        scale=float(np.prod(extents) ** (1 / 3)),
        tolerance=max(COVERAGE_TOLERANCE * float(np.prod(extents) ** (1 / 3)), 2 * math.sqrt(total / COVERAGE_SAMPLES)),
    )
    ranked = rank([_fit_cylinder(ctx), _fit_sphere(ctx), _fit_box(ctx)], kind)
    return TemplateFit(
        best=ranked[0],
        candidates=tuple(ranked),
        extents=tuple(float(e) for e in extents),  # type: ignore[arg-type]
        axes=_readonly(axes),
        centre=tuple(float(v) for v in centre),  # type: ignore[arg-type]
    )


# ---------------------------------------------------------------------------------------
# Checks, bounding box and sampling


def rank(cands: list[TemplateCandidate], kind: str | None = None) -> list[TemplateCandidate]:
    """The candidates best first: by score, scores equal to within 1e-9 in ``TIE_ORDER``; a
    forced ``kind`` first, the rest by score."""
    ranked = sorted(cands, key=lambda c: (-round(c.score, 9), TIE_ORDER.index(c.kind)))
    if kind is not None:
        ranked.sort(key=lambda c: c.kind != kind)  # stable: the forced kind first, then by score
    return ranked


def _checked_arrays(mesh: Any) -> tuple[np.ndarray, np.ndarray]:
    """The mesh's vertices [m] (n, 3) and triangles (m, 3), checked.

    Raises:
        TemplateError: for a non-mesh, an empty mesh, bad indices or non-finite or huge
            coordinates (one-line messages).
    """
    try:
        vertices = np.asarray(mesh.vertices, dtype=float)
        faces = np.asarray(mesh.faces, dtype=np.int64)
    except (AttributeError, TypeError, ValueError):
        raise TemplateError(f"expected a triangle mesh (trimesh.Trimesh), got {type(mesh).__name__}") from None
    if faces.size == 0 or vertices.size == 0:
        raise TemplateError("mesh is empty: it has no triangles")
    if vertices.ndim != 2 or vertices.shape[1] != 3 or faces.ndim != 2 or faces.shape[1] != 3:
        raise TemplateError(f"mesh must have (n, 3) vertices and faces, got {vertices.shape} and {faces.shape}")
    if faces.min() < 0 or faces.max() >= len(vertices):
        raise TemplateError("mesh has faces that index missing vertices")
    bad = int(np.count_nonzero(~np.all(np.isfinite(vertices), axis=1)))
    if bad:
        raise TemplateError(f"mesh has {bad} vertices with non-finite coordinates (NaN or inf)")
    far = float(np.abs(vertices).max())
    if far > MAX_COORDINATE:
        raise TemplateError(f"mesh has a vertex {far:.3g} m from its origin (more than {MAX_COORDINATE:g} m)")
    return vertices, faces


def _readonly(a: np.ndarray) -> np.ndarray:
    """A read-only float copy of ``a``."""
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def _oriented_box(points: np.ndarray, tri: np.ndarray, areas: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Centre [m], axes (columns, extents descending, det +1) and extents [m] of the box.

    Seeds: the principal axes of the surface (exact second moments of the triangles) and
    the mesh's own axes. Each seed is turned about each of its axes to the in-plane rotation
    of least rectangle area; the least volume wins and is refined twice more the same way.
    """
    total = areas.sum()
    if total > 0:
        mean = (areas @ tri.sum(axis=1)) / (3 * total)
        t = tri - mean
        s = t.sum(axis=1)
        second = np.einsum("n,ni,nj->ij", areas, s, s) + np.einsum("n,nki,nkj->ij", areas, t, t)
        cov = second / (12 * total)
    else:
        mean = points.mean(axis=0)
        cov = np.cov((points - mean).T) if len(points) > 1 else np.eye(3)
    if not np.all(np.isfinite(cov)):
        cov = np.eye(3)
    _, vecs = np.linalg.eigh(cov)
    p = points - mean
    # seeds: the principal axes and the mesh's own axes (shipped meshes are upright and
    # yaw-aligned); each refined about its axes, then the best refined twice more
    best = min((_refined(seed, p) for seed in (vecs, np.eye(3))), key=lambda b: b[0])
    for _ in range(2):
        again = _refined(best[1], p)
        if again[0] < best[0] * (1 - 1e-9):
            best = again
    frame = best[1]
    proj = p @ frame
    ext = np.ptp(proj, axis=0)
    centre = mean + frame @ (0.5 * (proj.min(axis=0) + proj.max(axis=0)))
    order = np.argsort(-ext, kind="stable")
    axes = frame[:, order]
    for j in range(3):  # canonical signs: each axis's largest component positive
        if axes[np.argmax(np.abs(axes[:, j])), j] < 0:
            axes[:, j] = -axes[:, j]
    if np.linalg.det(axes) < 0:
        axes[:, 2] = -axes[:, 2]
    return centre, axes, ext[order]


def _refined(frame: np.ndarray, p: np.ndarray) -> tuple[float, np.ndarray]:
    """The least-volume box (volume [m^3], axes) among ``frame`` rotated about each of its axes."""
    best: tuple[float, np.ndarray] = (float(np.prod(np.ptp(p @ frame, axis=0))), frame)
    for k in range(3):
        e1, e2 = frame[:, (k + 1) % 3], frame[:, (k + 2) % 3]
        phi = _min_area_angle(np.stack([p @ e1, p @ e2], axis=1))
        c, s = math.cos(phi), math.sin(phi)
        rotated = np.stack([frame[:, k], c * e1 + s * e2, -s * e1 + c * e2], axis=1)
        vol = float(np.prod(np.ptp(p @ rotated, axis=0)))
        if vol < best[0] * (1 - 1e-9):
            best = (vol, rotated)
    return best


def _min_area_angle(xy: np.ndarray) -> float:
    """[rad] rotation in [0, pi/2) of the least-area rectangle around 2-D points."""

    def areas(angles: np.ndarray) -> np.ndarray:
        d1 = np.stack([np.cos(angles), np.sin(angles)])
        d2 = np.stack([-np.sin(angles), np.cos(angles)])
        return np.ptp(xy @ d1, axis=0) * np.ptp(xy @ d2, axis=0)

    coarse = np.radians(np.arange(0.0, 90.0, 1.5))
    a0 = coarse[int(np.argmin(areas(coarse)))]
    fine = a0 + np.radians(np.linspace(-1.5, 1.5, 61))
    a = areas(fine)
    if a.min() >= areas(np.zeros(1))[0] * (1 - 1e-9):
        return 0.0  # keep the principal axes where rotating gains nothing
    return float(fine[int(np.argmin(a))])


def _sample_surface(tri: np.ndarray, areas: np.ndarray, count: int, seed: int) -> np.ndarray:
    """Area-weighted uniform samples [m] of the triangles (seeded)."""
    rng = np.random.default_rng(seed)
    face = rng.choice(len(tri), size=count, p=areas / areas.sum())
    u, v = rng.random((2, count))
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    t = tri[face]
    return t[:, 0] + u[:, None] * (t[:, 1] - t[:, 0]) + v[:, None] * (t[:, 2] - t[:, 0])


@dataclass(frozen=True, eq=False)
class _Context:
    """What every kind's fit shares: samples [m], the box (centre [m], axes, extents [m]),
    the size scale ``s`` [m] and the coverage tolerance [m]."""

    samples: np.ndarray
    centre: np.ndarray
    axes: np.ndarray
    extents: np.ndarray
    scale: float
    tolerance: float


def _soft(ratio: float, threshold: float) -> float:
    """Logistic step in log ratio: 0.5 at ``threshold``."""
    x = (math.log(max(ratio, 1e-12)) - math.log(threshold)) / RATIO_SOFTNESS
    return 1.0 / (1.0 + math.exp(-max(-60.0, min(60.0, x))))


def _fit_factor(residual: float, coverage: float, scale: float) -> float:
    """``coverage * exp(-residual / (RESIDUAL_SCALE * scale))``; residual and scale in [m]."""
    return coverage * math.exp(-residual / (RESIDUAL_SCALE * scale))


def _coverage(surface: np.ndarray, ctx: _Context) -> float:
    """Fraction of ``surface`` points within ``ctx.tolerance`` of a mesh sample (exact: a
    k-d tree where scipy is installed, else brute force in numpy; the same answer)."""
    ref = ctx.samples[:COVERAGE_SAMPLES]
    lo, hi = surface.min(axis=0) - ctx.tolerance, surface.max(axis=0) + ctx.tolerance
    ref = ref[np.all((ref >= lo) & (ref <= hi), axis=1)]  # only samples that can be near
    if len(ref) == 0 or len(surface) == 0:
        return 0.0
    return float(np.count_nonzero(_nearest_distance(surface, ref, ctx.tolerance) <= ctx.tolerance)) / len(surface)


def _nearest_distance(query: np.ndarray, ref: np.ndarray, bound: float) -> np.ndarray:
    """[m] distance from each query point to its nearest ``ref`` point (inf beyond ``bound``
    when a k-d tree answers)."""
    try:
        from scipy.spatial import cKDTree
    except ImportError:  # pragma: no cover - scipy is optional
        cKDTree = None  # noqa: N806
    if cKDTree is not None:
        return cKDTree(ref).query(query, distance_upper_bound=bound * (1 + 1e-9))[0]
    origin = query.mean(axis=0)
    q, r = query - origin, ref - origin
    r2 = np.einsum("ij,ij->i", r, r)
    q2 = np.einsum("ij,ij->i", q, q)
    out = np.empty(len(q))
    for i in range(0, len(q), 256):  # |q - r|^2 = q^2 - max_r (2 q.r - r^2)
        out[i : i + 256] = q2[i : i + 256] - (q[i : i + 256] @ (2 * r.T) - r2).max(axis=1)
    return np.sqrt(np.maximum(out, 0.0))


def _quaternion(rot: np.ndarray) -> tuple[float, float, float, float]:
    """Unit quaternion (w, x, y, z) of a rotation matrix (its x column flipped if improper)."""
    if np.linalg.det(rot) < 0:
        rot = rot.copy()
        rot[:, 0] = -rot[:, 0]
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(rot, dtype=float).reshape(-1))
    return tuple(float(v) for v in q)  # type: ignore[return-value]


def make_candidate(
    kind: str,
    sizes: dict[str, float],
    position: np.ndarray,
    rot: np.ndarray,
    score: float,
    residual: float,
    coverage: float,
    why: str,
    shape: float = 1.0,
) -> TemplateCandidate:
    """A candidate with its graspability checked against the template class's limits.

    Args:
        kind: template kind.
        sizes: template sizes [m].
        position: template centre [m] in the mesh frame.
        rot: 3x3 template orientation (columns: its local axes in the mesh frame).
        score: [0, 1].
        residual: [m] mean distance of all samples to the primitive.
        coverage: [0, 1].
        why: the start of the reason line.
        shape: [0, 1] the shape rule's part of the score.
    """
    limits = TEMPLATE_KINDS[kind].limits
    outside = [
        f"{name} {sizes[name]:.4g} m outside {lo:g} to {hi:g} m"
        for name, (lo, hi) in limits.items()
        if not lo <= sizes[name] <= hi
    ]
    reason = f"{why}; residual {residual * 1000:.2g} mm, coverage {coverage:.0%}, score {score:.2f}"
    if outside:
        reason += "; not graspable: " + ", ".join(outside)
    return TemplateCandidate(
        kind=kind,
        sizes={k: float(v) for k, v in sizes.items()},
        pose=Pose(tuple(float(v) for v in position), _quaternion(rot)),  # type: ignore[arg-type]
        score=float(min(1.0, max(0.0, score))),
        residual=float(residual),
        graspable=not outside,
        reason=reason,
        coverage=float(coverage),
        shape=float(min(1.0, max(0.0, shape))),
    )


# ---------------------------------------------------------------------------------------
# Cylinder


def _fit_cylinder(ctx: _Context) -> TemplateCandidate:
    """The best-scoring cylinder along one of the three box axes (the longest on ties)."""
    best: TemplateCandidate | None = None
    for j in range(3):
        cand = _cylinder_along(ctx, j)
        if best is None or cand.score > best.score + 1e-9:
            best = cand
    assert best is not None
    return best


def _cylinder_along(ctx: _Context, j: int) -> TemplateCandidate:
    """The cylinder whose axis is box axis ``j`` (0: longest extent): slices, run, score."""
    axis = ctx.axes[:, j]
    others = [k for k in range(3) if k != j]
    u, v = ctx.axes[:, others[0]], ctx.axes[:, others[1]]
    rot = np.stack([u, v, axis], axis=1)
    p = ctx.samples - ctx.centre
    z, x, y = p @ axis, p @ u, p @ v
    length = float(ctx.extents[j])
    prof = _slice_profile(z, x, y, length)
    diam, valid = prof["diameter"], prof["valid"]
    if not np.any(valid):  # no measurable section: a token candidate that scores nothing
        sizes = {"diameter": float(np.median(ctx.extents[others])), "height": length}
        res = _cylinder_distance(z, np.hypot(x, y), sizes["diameter"] / 2, length / 2)
        why = "no measurable section"
        return make_candidate("cylinder", sizes, ctx.centre, rot, 0.0, float(res.mean()), 0.0, why, 0.0)
    # the held part is one the hand can hold: when the longest run is thinner than the wrap
    # closes on (a knife's blade), the longest run of slices at least that thick (its handle);
    # unless that is too short to wrap and the thin run is not too thin (THIN_HANDLE)
    values = np.stack([diam, prof["aspect"]])
    start, stop = _longest_band(values, valid, RUN_SPREAD)
    least = TEMPLATE_KINDS["cylinder"].limits["diameter"][0]
    holdable = valid & (diam >= least)
    t = prof["thickness"]
    thin = False
    if stop > start and np.median(diam[start:stop]) < least:
        held = _longest_band(values, holdable, RUN_SPREAD) if holdable.any() else (0, 0)
        shortest = TEMPLATE_KINDS["cylinder"].limits["height"][0]
        thin = (THIN_HANDLE > 0 and np.median(diam[start:stop]) >= THIN_HANDLE
                and (held[1] - held[0]) * t < shortest <= (stop - start) * t
                and (holdable.any() or THIN_ROD))  # fmt: skip
        if not thin and holdable.any():
            start, stop = held
    measured = float(np.median(diam[start:stop]))
    d = least if thin else measured
    # the run's ends: slice boundaries, or the object's own end faces (robust to noise)
    z_lo = _face(z, -length / 2) if start == 0 else -length / 2 + start * t
    z_hi = _face(z, length / 2) if stop == len(diam) else -length / 2 + stop * t
    h, zc = z_hi - z_lo, 0.5 * (z_lo + z_hi)
    c2 = np.median(prof["centre"][start:stop], axis=0)
    aspect = float(np.median(prof["aspect"][start:stop]))
    position = ctx.centre + zc * axis + c2[0] * u + c2[1] * v

    zl, rl = z - zc, np.hypot(x - c2[0], y - c2[1])
    dist = _cylinder_distance(zl, rl, d / 2, h / 2)
    held = np.abs(zl) <= h / 2 + 1e-12
    residual, residual_part = float(dist.mean()), float(dist[held].mean()) if np.any(held) else float(dist.mean())
    coverage = _coverage(cylinder_wall(position, rot, d / 2, h), ctx)
    elong, flat = _soft(h / d, ELONGATION_RATIO), _soft(aspect, FLATNESS_RATIO)
    share = h / length  # the share of the object's length the held part spans
    shape = elong * (1 - flat) * share
    score = shape * _fit_factor(residual_part, coverage, ctx.scale)
    which = ("longest", "middle", "shortest")[j]
    why = (
        f"cylinder along the {which} extent: held part height/diameter {h / d:.2f} "
        f"({'one dominant dimension' if elong >= 0.5 else 'not elongated'}, threshold {ELONGATION_RATIO:g}), "
        f"cross-section aspect {aspect:.2f} ({'round' if flat < 0.5 else 'flat'}, threshold {FLATNESS_RATIO:g}), "
        f"spans {share:.0%} of the length"
    )
    if thin:
        why += f", a thin handle ({measured * 1000:.1f} mm) planned at the wrap's smallest diameter"
    sizes = {"diameter": d, "height": h}
    return make_candidate("cylinder", sizes, position, rot, score, residual, coverage, why, shape)


def _slice_profile(z: np.ndarray, x: np.ndarray, y: np.ndarray, length: float) -> dict[str, Any]:
    """Per-slice silhouette diameter [m], centre (x, y) [m], cross-section aspect, validity."""
    n = int(np.clip(round(length / SLICE_THICKNESS), MIN_SLICES, MAX_SLICES))
    t = length / n
    k = np.clip(np.floor((z + length / 2) / t).astype(np.int64), 0, n - 1)
    counts = np.bincount(k, minlength=n).astype(float)
    safe = np.maximum(counts, 1)
    cx, cy = np.bincount(k, x, n) / safe, np.bincount(k, y, n) / safe
    ok = counts > 0
    for _ in range(CENTRE_ITERATIONS):
        idx, s = _silhouette(k, x - cx[k], y - cy[k], ANGULAR_BINS)
        ccx, ccy, fitted, keep = _fit_circles(x[idx] - cx[s], y[idx] - cy[s], s, n)
        cx, cy = cx + np.where(fitted, ccx, 0.0), cy + np.where(fitted, ccy, 0.0)
    idx, s = _silhouette(k, x - cx[k], y - cy[k], ANGULAR_BINS)
    sx, sy = x[idx] - cx[s], y[idx] - cy[s]
    r = np.hypot(sx, sy)
    bins = np.bincount(s, minlength=n)
    valid = ok & fitted & (bins >= MIN_BIN_FRACTION * ANGULAR_BINS)
    rall = np.hypot(x - cx[k], y - cy[k])
    diameter = 2 * _shell_median(rall, k, _group_median(r, s, n), n)
    # cross-section aspect: extents of the trimmed silhouette along its principal directions
    _, _, _, keep = _fit_circles(sx, sy, s, n)
    aspect = _group_aspect(sx[keep], sy[keep], s[keep], n)
    return {
        "diameter": diameter,
        "valid": valid & np.isfinite(diameter) & (diameter > 0),
        "centre": np.stack([cx, cy], axis=1),
        "aspect": aspect,
        "thickness": t,
    }


def _silhouette(group: np.ndarray, x: np.ndarray, y: np.ndarray, bins: int) -> tuple[np.ndarray, np.ndarray]:
    """Indices of the farthest point per (group, direction bin), and their groups."""
    r = np.hypot(x, y)
    b = np.floor((np.arctan2(y, x) + math.pi) / (2 * math.pi) * bins).astype(np.int64) % bins
    g = group * bins + b
    order = np.argsort(g + r / (2 * float(r.max()) + 1e-300), kind="stable")  # by group, then radius
    gs = g[order]
    last = np.ones(len(gs), dtype=bool)
    last[:-1] = gs[1:] != gs[:-1]
    idx = order[last]
    return idx, g[idx] // bins


def _fit_circles(
    x: np.ndarray, y: np.ndarray, s: np.ndarray, n: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Batched least-squares circles (one per group ``s``), one outlier-trimming pass.

    Returns centre x, centre y [m] per group, whether each group was fitted, and the mask
    of points kept.
    """
    keep = np.ones(len(x), dtype=bool)
    cx = cy = np.zeros(n)
    fitted = np.zeros(n, dtype=bool)
    for rnd in range(2):
        w = keep.astype(float)
        a = np.stack([x, y, np.ones_like(x)], axis=1)
        rhs = x * x + y * y
        m = np.zeros((n, 3, 3))
        vec = np.zeros((n, 3))
        for i in range(3):
            vec[:, i] = np.bincount(s, w * a[:, i] * rhs, n)
            for j in range(i, 3):
                m[:, i, j] = m[:, j, i] = np.bincount(s, w * a[:, i] * a[:, j], n)
        npts = np.bincount(s, w, n)
        det = np.linalg.det(m)
        fitted = (npts >= 3) & (np.abs(det) > 1e-30)
        m[~fitted] = np.eye(3)
        vec[~fitted] = 0.0
        sol = np.linalg.solve(m, vec[..., None])[..., 0]
        cx, cy = sol[:, 0] / 2, sol[:, 1] / 2
        rad = np.sqrt(np.maximum(sol[:, 2] + cx**2 + cy**2, 0.0))
        if rnd == 1:
            break
        res = np.abs(np.hypot(x - cx[s], y - cy[s]) - rad[s])
        mean = np.bincount(s, res, n) / np.maximum(np.bincount(s, minlength=n), 1)
        keep = res <= np.maximum(TRIM_FACTOR * mean, 0.01 * rad)[s]
    return cx, cy, fitted, keep


def _face(u: np.ndarray, extreme: float) -> float:
    """[m] the position of an end face along a direction: the median coordinate ``u`` of the
    samples within ``FACE_BAND`` inside the ``extreme`` (which moves with every noisy vertex);
    at most ``FACE_BAND`` inside it."""
    m = np.abs(u - extreme) <= FACE_BAND
    m &= (u <= extreme) if extreme > 0 else (u >= extreme)
    return float(np.median(u[m])) if m.any() else float(extreme)


def _shell_median(r: np.ndarray, group: np.ndarray, start: np.ndarray, n: int) -> np.ndarray:
    """Per group, the median radius [m] of the points in a thin shell about the outer
    surface, re-centred ``SHELL_ITERATIONS`` times from ``start`` (the silhouette's median):
    unbiased by surface noise, blind to inner walls, handles and caps."""
    start = np.asarray(start, dtype=float)
    rad = start.copy()
    for _ in range(SHELL_ITERATIONS):
        ref = rad[group]
        m = np.abs(r - ref) <= np.maximum(SHELL_WIDTH * ref, SHELL_FLOOR)
        med = _group_median(r[m], group[m], n)
        # the silhouette overestimates under noise: only lower it, by at most the shell
        rad = np.clip(np.where(np.isfinite(med), med, rad), start * (1 - SHELL_WIDTH), start)
    return rad


def _group_median(values: np.ndarray, groups: np.ndarray, n: int) -> np.ndarray:
    """Median of ``values`` per group (NaN for empty groups)."""
    order = np.lexsort((values, groups))
    v = values[order]
    cnt = np.bincount(groups, minlength=n)
    start = np.cumsum(cnt) - cnt
    out = np.full(n, np.nan)
    has = cnt > 0
    lo, hi = start[has] + (cnt[has] - 1) // 2, start[has] + cnt[has] // 2
    out[has] = 0.5 * (v[lo] + v[hi])
    return out


def _group_aspect(x: np.ndarray, y: np.ndarray, s: np.ndarray, n: int) -> np.ndarray:
    """Per group: ratio of the point set's extents along its two principal directions (>= 1)."""
    cnt = np.maximum(np.bincount(s, minlength=n), 1).astype(float)
    mx, my = np.bincount(s, x, n) / cnt, np.bincount(s, y, n) / cnt
    dx, dy = x - mx[s], y - my[s]
    sxx, syy, sxy = (np.bincount(s, q, n) / cnt for q in (dx * dx, dy * dy, dx * dy))
    ang = 0.5 * np.arctan2(2 * sxy, sxx - syy)  # principal direction per group
    c, sn = np.cos(ang)[s], np.sin(ang)[s]
    p1, p2 = dx * c + dy * sn, -dx * sn + dy * c
    ext = []
    for p in (p1, p2):
        hi, lo = np.full(n, -np.inf), np.full(n, np.inf)
        np.maximum.at(hi, s, p)
        np.minimum.at(lo, s, p)
        ext.append(hi - lo)
    e1, e2 = ext
    with np.errstate(divide="ignore", invalid="ignore"):
        aspect = np.maximum(e1, e2) / np.minimum(e1, e2)
    return np.where(np.isfinite(aspect), aspect, 1.0)


def _longest_band(values: np.ndarray, usable: np.ndarray, spread: float) -> tuple[int, int]:
    """[start, stop) of the longest run of consecutive usable slices along which each row of
    ``values`` (k, n) stays within a factor ``spread`` (largest over smallest); the first of
    equal runs."""
    best = (0, 0)
    n = values.shape[1]
    for i in np.flatnonzero(usable):
        if n - i <= best[1] - best[0]:
            break
        ok = usable[i:]
        end = i + (int(np.argmin(ok)) if not ok.all() else len(ok))
        seg = values[:, i:end]
        good = np.all(np.maximum.accumulate(seg, axis=1) <= spread * np.minimum.accumulate(seg, axis=1), axis=0)
        length = int(np.argmin(good)) if not good.all() else len(good)
        if length > best[1] - best[0]:
            best = (int(i), int(i) + length)
    return best


def _cylinder_distance(z: np.ndarray, r: np.ndarray, radius: float, half: float) -> np.ndarray:
    """[m] distance of points (axial z, radial r, in the cylinder's frame) to its surface."""
    dr, dz = r - radius, np.abs(z) - half
    outside = np.hypot(np.maximum(dr, 0.0), np.maximum(dz, 0.0))
    return np.where((dr < 0) & (dz < 0), np.minimum(-dr, -dz), outside)


def cylinder_wall(
    position: np.ndarray, rot: np.ndarray, radius: float, height: float, max_rows: int = 24
) -> np.ndarray:
    """Grid points [m] on a cylinder's side wall (48 around, 4 to ``max_rows`` along, about
    square cells), in the mesh frame."""
    nz = int(np.clip(round(height / (2 * math.pi * radius / 48)), 4, max_rows))
    th = np.linspace(0, 2 * math.pi, 48, endpoint=False)
    zz = (np.arange(nz) + 0.5) / nz * height - height / 2
    th, zz = np.meshgrid(th, zz)
    local = np.stack([radius * np.cos(th).ravel(), radius * np.sin(th).ravel(), zz.ravel()], axis=1)
    return position + local @ rot.T


# ---------------------------------------------------------------------------------------
# Sphere


def fibonacci_directions(n: int) -> np.ndarray:
    """``n`` near-uniform unit directions (Fibonacci lattice)."""
    i = np.arange(n) + 0.5
    zz = 1 - 2 * i / n
    th = math.pi * (1 + math.sqrt(5)) * i
    rr = np.sqrt(1 - zz * zz)
    return np.stack([rr * np.cos(th), rr * np.sin(th), zz], axis=1)


def _fit_sphere(ctx: _Context) -> TemplateCandidate:
    """The sphere: least-squares centre through the outer silhouette, shell-median radius."""
    dirs = fibonacci_directions(SPHERE_DIRECTIONS)
    p = ctx.samples
    c = ctx.centre.copy()
    for _ in range(CENTRE_ITERATIONS):
        q = p - c
        r = np.linalg.norm(q, axis=1)
        b = np.argmax(q @ dirs.T, axis=1)
        order = np.lexsort((r, b))
        bs = b[order]
        last = np.ones(len(bs), dtype=bool)
        last[:-1] = bs[1:] != bs[:-1]
        sil = q[order[last]]
        keep = np.ones(len(sil), dtype=bool)
        for rnd in range(2):
            a = np.hstack([2 * sil[keep], np.ones((int(keep.sum()), 1))])
            sol, *_ = np.linalg.lstsq(a, np.einsum("ij,ij->i", sil[keep], sil[keep]), rcond=None)
            cc = sol[:3]
            rad = math.sqrt(max(float(sol[3] + cc @ cc), 0.0))
            if rnd == 0:
                res = np.abs(np.linalg.norm(sil - cc, axis=1) - rad)
                keep = res <= max(TRIM_FACTOR * float(res.mean()), 0.01 * rad)
                if keep.sum() < 4:
                    break
        c = c + cc
    q = p - c
    r = np.linalg.norm(q, axis=1)
    b = np.argmax(q @ dirs.T, axis=1)
    rmax = np.zeros(SPHERE_DIRECTIONS)
    np.maximum.at(rmax, b, r)
    r0 = float(np.median(rmax[np.bincount(b, minlength=SPHERE_DIRECTIONS) > 0]))
    radius = float(_shell_median(r, np.zeros(len(r), dtype=np.int64), np.array([r0]), 1)[0])
    residual = float(np.abs(r - radius).mean())
    coverage = _coverage(c + radius * fibonacci_directions(400), ctx)
    ratio = float(ctx.extents[0] / ctx.extents[2])
    iso = 1 - _soft(ratio, ISOTROPY_RATIO)
    score = iso * _fit_factor(residual, coverage, ctx.scale)
    why = (
        f"sphere: extents ratio largest/smallest {ratio:.2f} "
        f"({'roughly isotropic' if iso >= 0.5 else 'not isotropic'}, threshold {ISOTROPY_RATIO:g})"
    )
    return make_candidate("sphere", {"diameter": 2 * radius}, c, ctx.axes, score, residual, coverage, why, iso)


# ---------------------------------------------------------------------------------------
# Box


def _fit_box(ctx: _Context) -> TemplateCandidate:
    """The flat box: the oriented bounding box, thickness along template z."""
    a, b, c = (float(e) for e in ctx.extents)
    # template local x = width (middle extent), y = length (largest), z = thickness (smallest)
    rot = np.stack([-ctx.axes[:, 1], ctx.axes[:, 0], ctx.axes[:, 2]], axis=1)
    centre, half = ctx.centre, np.array([b, a, c]) / 2
    q = (ctx.samples - centre) @ rot
    d = np.abs(q) - half
    outside = np.linalg.norm(np.maximum(d, 0.0), axis=1)
    inside = np.all(d < 0, axis=1)
    dist = np.where(inside, -d.max(axis=1), outside)
    residual = float(dist.mean())
    coverage = _coverage(centre + box_surface(half) @ rot.T, ctx)
    ratio = float(ctx.extents[1] / ctx.extents[2])
    flat = _soft(ratio, FLATNESS_RATIO)
    score = flat * _fit_factor(residual, coverage, ctx.scale)
    why = (
        f"box: extents ratio middle/smallest {ratio:.2f} "
        f"({'two dominant dimensions, thin third' if flat >= 0.5 else 'not flat'}, threshold {FLATNESS_RATIO:g})"
    )
    sizes = {"thickness": c, "width": b, "length": a}
    return make_candidate("box", sizes, centre, rot, score, residual, coverage, why, flat)


def box_surface(half: np.ndarray, count: int = 800) -> np.ndarray:
    """Grid points on the surface of a box of half sizes ``half`` [m], about ``count`` of them."""
    size = 2 * half
    area = 2 * (size[0] * size[1] + size[1] * size[2] + size[0] * size[2])
    step = math.sqrt(area / count)
    out = []
    for k in range(3):
        i, j = (k + 1) % 3, (k + 2) % 3
        ni, nj = (max(2, int(math.ceil(size[m] / step))) for m in (i, j))
        gi = ((np.arange(ni) + 0.5) / ni - 0.5) * size[i]
        gj = ((np.arange(nj) + 0.5) / nj - 0.5) * size[j]
        gi, gj = np.meshgrid(gi, gj)
        for sign in (-1.0, 1.0):
            pts = np.zeros((gi.size, 3))
            pts[:, i], pts[:, j], pts[:, k] = gi.ravel(), gj.ravel(), sign * half[k]
            out.append(pts)
    return np.vstack(out)
