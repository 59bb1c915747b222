"""Fit a template to a partial point cloud: one view of an object on a table.

A single view never sees the object's back, so the fit leans on the one prior a tabletop
scene gives for free: the object stands on the table plane. In two steps:

1. **Kind and rough pose: the everyday-objects rule on the completed cloud.** Every
   visible point is joined by its shadow on the table plane (what lies below a seen
   surface down to the table is taken as object), and the convex hull of the points and
   their shadows is fitted as a mesh (:func:`vmgrasp.objects.fit_template`): the kinds,
   their ranking and scores, the held part and the axes, exactly as for a mesh. From
   above, the hull recovers the footprint of an object whose top is seen; only the part
   hidden behind it is missing.
2. **Sizes from the visible surface, robustly.** Each candidate is refitted to the visible
   points by least squares with a soft-L1 loss (``scipy.optimize.least_squares``, scale
   ``loss_scale``: outliers and flying pixels weigh little), starting from step 1:

   * cylinder: an axis within ``upright_angle`` of the table's normal is snapped to it
     (objects stand upright), any other is laid parallel to the table and, for a held part
     at least ``lying_axis_elongation`` diameters long, turned ``lying_axis_refits`` times to
     the major principal direction of the visible points within its height (the bounding
     box of a T-shaped tool, a hammer, lies up to 20 deg off its handle); the circle of the
     section is fitted to the wall of the held band (less ``end_margin`` at each end)
     projected along the axis: the farthest point in each of ``angular_bins`` directions
     about the current centre, ``iterations`` times, the radius then the median over a
     thin ``shell`` about that circle (unbiased by noise). The arc seen fixes the radius, so
     the hidden back does not shrink it, and a top face seen inside the wall does not
     pull it in. Where that circle is wider than the hull's section, the hull's section
     stays: the circle through a flattened bottle's wide face is wider than the bottle is
     thick (the mustard bottle, 5.8 cm thick, fits 8-10 cm circles at some yaws), and the
     hull, whose top is seen whole, is short only of the unseen back. A section thinner
     than the wrap's least diameter is planned at it (``thin_handle``), and a lying one up
     to ``wide_section_margin`` wider than the wrap's largest at that (stop 42): one view's
     section comes out a few millimetres wide of the mesh fit's (the potted meat can's
     8.5-8.7 cm where the mesh fit's is 7.8), and the can then fell to a 10-12 cm sphere.
     An upright one keeps its section (``wide_section_upright`` False): an upright cup just
     over the limit is taken from above by its top (the placement's top-sphere rule), which
     holds it, where the wrap at 8.5 cm left it on the table (benchmarks/tune_pipeline.py,
     docs/decisions.md).
   * sphere: centre and radius fitted to all points.
   * box: the hull's axes; its faces at the ``box_percentile`` and 100 - ``box_percentile``
     percentiles of the points and their shadows along each axis (a top face seen whole
     spans the footprint; the table is the bottom), not at the noise's extremes.

   A candidate's ``residual`` becomes the RMS distance [m] of the visible points to the
   refitted surface, its graspability is checked again, and the ranking (step 1's scores)
   is kept, but for two cases (steps 2b and 3):
2b. **Scored on what the camera saw** (``visible_score``, given the camera's position). Step
   1's scores count what no camera sees: a primitive's back and underside, and the walls
   that the shadows put under a seen surface. A lying hammer's handle and head merge into
   one slab in the hull, which ranks a flat box first; the height field keeps the handle
   apart, but its cylinder covers little of that field (its lower half is in the air
   beside the columns' walls) and the box still wins. So each refitted candidate is scored
   again: the shape rule's term of step 1 times the mesh fit's fit factor measured on the
   camera-facing part of the primitive and the visible points
   (vmgrasp.perception.visible_score), and the candidates are ranked by that score. With
   ``fit_surface = "both"`` the height field's cylinder, where it lies, is refitted too and
   the better seen of the two cylinders is kept: the height field is there for a lying
   handle beside a head or a bowl; an upright object keeps the hull's candidates, whose
   section caps a flattened bottle's circle. Chosen on the pipeline's tuning objects and on
   generated shapes (benchmarks/tune_pipeline.py: a generated hammer and T-handle 10 of 10
   against 0).
2c. **A sphere no wider than the object.** The visible top of a flat object lies near a
   plane, and a free sphere through it comes out metres wide (2064 m on the large clamp
   seen from above, whose mesh fit's sphere is 7.2 cm): then the thick-box rule
   (``PlacementRules.thick_box_sphere``) has no sphere to take from above where the ground
   truth's fit has one, and the object is pinched at a table's edge. A refitted sphere
   wider than ``sphere_span_cap`` times the completed cloud's largest extent gives way to
   step 1's sphere on the height field (the least-squares sphere of the seen columns, the
   mesh fit's rule: 7.1-10.6 cm over the large clamp's five trials, three under the
   rule's 8 cm); the hull's, whose shadows fill the space under an open shape, is over
   it in all five (9.3-9.6 cm). Chosen on the pipeline's tuning objects, its shapes and the
   thick flat shapes of benchmarks/tune_thick_box.py (benchmarks/tune_pipeline.py).
3. **A ball is a ball.** A graspable sphere that fits the visible points within
   ``sphere_rms`` (about the depth noise) goes first. The shadows give a ball's completed
   hull vertical walls below its equator, so the hull alone can rank a cylinder above it
   (a racquetball at some yaws); the visible surface of a ball lies on a sphere to within
   the noise, and a cylinder's or a box's does not. Two options, measured on the tuning
   objects and on synthetic round shapes (benchmarks/tune_pipeline.py) and not adopted:
   ``sphere_margin``, a sphere goes first also when the visible points lie on their own
   free sphere within that margin of the first candidate's residual (the hull ranks a
   pear a cylinder); and ``sphere_on_table``, the sphere fitted resting on the table plane
   (its centre its radius above it), which keeps a non-ball's sphere near the object's
   size where a free sphere on one view comes out far too large (8.6-21 cm on the pear).

4. **Along the rays.** A depth camera errs along its rays, not across the surface, and the
   silhouette's farthest points (step 2) take the noise's outward tail on the side facing
   the camera: the circle comes out pulled towards the camera and 3-5 mm too thin (the
   1.7 cm flute fitted 1.3-1.4 cm, under what the wrap closes on; a 7.8 cm can 7.3-7.4 cm).
   Given the camera's position, a cylinder's section and a sphere are refitted to the
   points within ``ray_shell`` of them along their rays, by the signed distance along each
   point's ray to where it meets the surface (soft-L1, reselecting ``iterations`` times):
   the fit a depth camera's errors call for. A section the hull caps (step 2) keeps the
   hull's. Chosen on the pipeline's tuning objects (benchmarks/tune_pipeline.py).

5. **The back, by symmetry (an option, ``mirror_upright``; not adopted).** Given the
   camera's position, an object whose fit stands upright (a cylinder's axis, a box's faces
   within ``upright_angle`` of vertical) is fitted again (steps 1 to 4) with the completed
   cloud joined by its mirror image through the silhouette's plane: the vertical plane
   across the line of sight at the median depth of the points farthest across the view (the
   silhouette of a section symmetric about it lies there), each point in front of it
   reflected behind (:func:`mirror_image`). The shadows complete what lies under a seen
   surface; the back is never seen, and a flattened bottle seen from its narrow end
   otherwise looks as round as it is wide. The refit is kept when it still stands upright.
   Lying objects are left alone: their tops are seen whole, and a long one lying across the
   view at a slant would mirror into an X. Measured on the pipeline's tuning objects
   (benchmarks/tune_pipeline.py) and not adopted: a trial gained there, none on the shipped
   set, and the plane's depth is fragile (the silhouette's own extremes are grazing and
   lost; its seen points lie in front of it).

The sizes of a partial view are biased (a sphere seen from one side, a box's hidden
depth); the planner's tolerance absorbs that, and the pipeline's report measures the fit
errors against the ground truth (which the fit never sees).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from vmgrasp.errors import TemplateError
from vmgrasp.objects import TemplateCandidate, TemplateFit, fit_template
from vmgrasp.objects import fit as mesh_fit
from vmgrasp.objects.fit import make_candidate, rank
from vmgrasp.perception.height_field import height_field
from vmgrasp.perception.segmentation import Segmentation, SegmentationError
from vmgrasp.perception.visible_score import tolerance_for, visible_coverage, visible_score
from vmgrasp.templates import TEMPLATE_KINDS

FIT_SURFACES = ("hull", "height_field", "both")
"""What a partial cloud's templates are first fitted to (CloudFitSettings.fit_surface)."""


@dataclass(frozen=True)
class CloudFitSettings:
    """The partial-cloud fit's numbers (module docstring).

    Attributes:
        upright_angle: [deg] a cylinder axis within this of the table normal is snapped to it.
        loss_scale: [m] the soft-L1 loss's scale (about the depth noise).
        min_points: fewest object points a fit accepts.
        end_margin: [m] a cylinder's section is fitted to its held band less this at each
            end (not its top face, not the points next to the table).
        angular_bins: directions about the current centre; the section's wall is the
            farthest point in each (the seen arc of the silhouette, not a top face seen inside it).
        iterations: section refits, each about the last one's centre.
        box_percentile: [%] a box's faces lie at this percentile of the points and their
            shadows along each of its axes, and at 100 minus it.
        hull_caps_circle: a cylinder's circle wider than the hull's section gives way to
            the hull's (False: the circle always; chosen in benchmarks/tune_pipeline.py).
        seen_width_margin: [m] given the camera's position, the hull caps the circle only
            where the circle is wider than the held band's seen width across the view by
            more than this (negative: every wider circle is capped). A round section's
            silhouette across the view is seen whole, so it bounds the diameter; the hull's
            section lacks the unseen back, and a tapering bottle whose top is not seen
            whole has a hull thinner than its body (chosen in benchmarks/tune_pipeline.py).
        sphere_rms: [m] a graspable sphere fitting the visible points within this RMS
            distance is chosen whatever the hull's ranking (0: never; about the depth noise).
        shell: [m] the radius is the median distance of the band's points within this of
            the fitted circle (the farthest point of a direction is biased out by the noise).
        along_rays: the kinds whose fit, given the camera's position, is refitted by the
            distance along each point's ray (a cylinder's section, a sphere: step 4 of the
            module docstring; empty: none).
        ray_shell: [m] the along-ray refit uses the points within this of the surface along
            their rays (about twice the depth noise; chosen in benchmarks/tune_pipeline.py).
        fit_surface: what the templates are first fitted to (step 1): "hull", the convex
            hull of the points and their shadows, "height_field", the columns of
            vmgrasp.perception.height_field (which keep a lying handle apart from its head),
            or "both": the hull's candidates, and the height field's cylinder where it lies,
            the better seen of the two cylinders kept (needs ``visible_score``; step 2b;
            without the camera's position, the hull's alone).
        field_all_kinds: with ``fit_surface = "both"``, every kind's candidate (upright or
            lying) from either surface, the better seen kept (measured, not adopted: step 2b).
        field_cell: [m] the height field's column side.
        sphere_on_table: a sphere is fitted resting on the table plane (its centre its radius
            above the plane: two coordinates and the radius), not free (three and the radius).
            One view of a roundish object that is not a ball (a pear) fits a free sphere far
            too large; a ball on a table touches it. Then the rules of step 3 read the
            visible points' own free sphere's residual. (Not adopted: step 3.)
        mirror_upright: given the camera's position, an object whose first fit stands
            upright (a cylinder's axis, a box's faces within ``upright_angle`` of vertical)
            is fitted again with its unseen back completed by its front's mirror image
            (step 5; measured in benchmarks/tune_pipeline.py, not adopted).
        sphere_margin: [m] a graspable sphere whose visible points lie on a sphere within
            this of the first candidate's residual also goes first (negative: never): the
            visible surface, not the completed hull, decides between a round object's
            sphere and cylinder. (Not adopted: step 3.)
        visible_score: given the camera's position, each candidate is scored and ranked on
            what the camera could see of it (step 2b, vmgrasp.perception.visible_score).
        visible_tolerance: [m] the least distance within which a visible point covers a
            primitive's surface sample (the mesh fit's share of the object's size, at least this).
        visible_grazing: [deg] a primitive's sample whose normal lies further than this from
            its line of sight counts as unseen (the noise model drops grazing pixels).
        visible_floor: [m] a primitive's samples this near the table or lower count as unseen.
        lying_axis_refits: passes refitting a lying cylinder's axis to its held band's seen
            points (step 2; 0: the bounding box's axis stays).
        lying_axis_elongation: only a lying cylinder whose height is at least this many
            diameters has its axis refitted (a shorter band's principal direction is not its axis).
        thin_handle: a graspable cylinder whose refit is thinner than the wrap's least
            diameter but at least the mesh fit's ``THIN_HANDLE`` (vmgrasp.objects.fit) is
            planned at that least diameter, as the mesh fit plans a thin handle (False: it
            is left at its refitted diameter, not graspable).
        sphere_span_cap: a sphere refitted wider than this many times the completed cloud's
            largest extent gives way to the first fit's sphere on the height field (on the
            hull without the camera's position or the height field): step 2c of the module
            docstring (0: never; chosen in benchmarks/tune_pipeline.py).
        wide_section_margin: [m] a cylinder refitted wider than the wrap's largest diameter
            by at most this is planned at that diameter (0: off; step 2 of the module
            docstring): one view's section comes out a few millimetres wider than the mesh
            fit's, and a can just under the limit otherwise falls to its sphere (chosen in
            benchmarks/tune_pipeline.py at stop 42, with ``wide_section_upright`` False).
        wide_section_upright: the wide section applies to an upright cylinder too (False: only
            to a lying one; an upright cup just over the limit is then left to the top-sphere
            rule, vmgrasp.sweeps.placement.top_sphere, which holds it where the wrap did not).
    """

    upright_angle: float = 30.0
    loss_scale: float = 0.002
    min_points: int = 50
    end_margin: float = 0.01
    angular_bins: int = 72
    iterations: int = 3
    shell: float = 0.004
    box_percentile: float = 0.5
    hull_caps_circle: bool = True
    sphere_rms: float = 0.002
    along_rays: tuple[str, ...] = ("cylinder", "sphere")
    ray_shell: float = 0.003
    fit_surface: str = "both"
    field_cell: float = 0.004
    sphere_on_table: bool = False
    sphere_margin: float = -1.0
    seen_width_margin: float = 0.005
    mirror_upright: bool = False
    visible_score: bool = True
    lying_axis_refits: int = 3
    field_all_kinds: bool = False
    lying_axis_elongation: float = 1.5
    visible_tolerance: float = 0.004
    visible_grazing: float = 75.0
    visible_floor: float = 0.005
    thin_handle: bool = True
    sphere_span_cap: float = 2.0
    wide_section_margin: float = 0.01
    wide_section_upright: bool = False

    def __post_init__(self) -> None:
        kinds = ("cylinder", "sphere")
        if not isinstance(self.along_rays, tuple) or any(k not in kinds for k in self.along_rays):
            raise TemplateError(f"cloud fit along_rays must be a tuple of {', '.join(kinds)}, got {self.along_rays!r}")
        if self.fit_surface not in FIT_SURFACES:
            surfaces = ", ".join(FIT_SURFACES)
            raise TemplateError(f"cloud fit fit_surface must be one of {surfaces}, got {self.fit_surface!r}")
        if self.fit_surface == "both" and not self.visible_score:
            raise TemplateError("cloud fit fit_surface 'both' needs visible_score: the seen surface picks between them")
        if not self.field_cell > 0:
            raise TemplateError(f"cloud fit field_cell must be positive, got {self.field_cell!r} m")
        if not (np.isfinite(self.sphere_span_cap) and self.sphere_span_cap >= 0):
            raise TemplateError(f"cloud fit sphere_span_cap must be >= 0 (0: off), got {self.sphere_span_cap!r}")
        if not (np.isfinite(self.wide_section_margin) and self.wide_section_margin >= 0):
            margin = self.wide_section_margin
            raise TemplateError(f"cloud fit wide_section_margin must be >= 0 (0: off), got {margin!r} m")
        if not np.isfinite(self.sphere_margin):
            raise TemplateError(f"cloud fit sphere_margin must be finite (negative: off), got {self.sphere_margin!r} m")


@dataclass(frozen=True, eq=False)
class CloudFit:
    """The result of :func:`fit_cloud`.

    Attributes:
        fit: the candidates, refitted, in the world frame (best first).
        hull_vertices: (N, 3) [m] the completed cloud's convex hull, in the world.
        hull_faces: (M, 3) its triangles.
        points: how many visible points were fitted.
    """

    fit: TemplateFit
    hull_vertices: np.ndarray
    hull_faces: np.ndarray
    points: int

    @property
    def best(self) -> TemplateCandidate:
        """The chosen candidate."""
        return self.fit.best


def completed_cloud(seg: Segmentation) -> np.ndarray:
    """The object's points and their shadows on the table plane [m] (2N, 3)."""
    pts = seg.object_points
    return np.vstack([pts, pts - seg.height(pts)[:, None] * seg.normal[None, :]])


def fit_cloud(
    seg: Segmentation,
    *,
    kind: str | None = None,
    settings: CloudFitSettings | None = None,
    viewpoint: np.ndarray | tuple[float, float, float] | None = None,
) -> CloudFit:
    """Fit the three templates to a segmented object's points (module docstring).

    Args:
        seg: the segmentation (the object's points and the table plane, world frame).
        kind: force this template kind.
        settings: the fit's numbers.
        viewpoint: [m] the camera's position in the world (the rays' origin, for the
            along-ray refit; None: no refit).

    Raises:
        SegmentationError: too few points to fit.
        TemplateError: the completed cloud is degenerate (flat or collapsed).
    """
    s = settings or CloudFitSettings()
    pts = np.asarray(seg.object_points, dtype=float)
    if len(pts) < s.min_points:
        raise SegmentationError(f"the object has {len(pts)} points, too few to fit a template")
    view = None if viewpoint is None else np.asarray(viewpoint, dtype=float)
    completed = completed_cloud(seg)
    first = _fit_pass(seg, pts, completed, kind, s, view)
    if not s.mirror_upright or view is None or not _upright(first.best, seg.normal, s.upright_angle):
        return first
    # an upright object: its unseen back completed by its mirror image (step 5)
    mirrored = _fit_pass(seg, pts, np.vstack([completed, mirror_image(completed, seg.normal, view)]), kind, s, view)
    return mirrored if _upright(mirrored.best, seg.normal, s.upright_angle) else first


def mirror_image(points: np.ndarray, normal: np.ndarray, view: np.ndarray, tail: float = 2.0) -> np.ndarray:
    """[m] ``points`` in front of the silhouette's plane, mirrored through it (step 5 of the
    module docstring): the vertical plane (containing the table's ``normal``) across the
    horizontal line of sight from the camera at ``view`` [m], at the median depth of the points
    in the ``tail`` [%] at either end across the view, where the silhouette lies."""
    normal = np.asarray(normal, dtype=float)
    look = view - points.mean(axis=0)
    look = look - (look @ normal) * normal
    if np.linalg.norm(look) < 1e-9:  # looking straight down: every side is seen
        return np.empty((0, 3))
    look /= np.linalg.norm(look)
    across = points @ np.cross(normal, look)
    depth = points @ look  # larger: nearer the camera
    lo, hi = np.percentile(across, [tail, 100.0 - tail])
    plane = float(np.median(depth[(across <= lo) | (across >= hi)]))
    front = depth > plane
    return points[front] - 2.0 * (depth[front] - plane)[:, None] * look[None, :]


def _upright(c: TemplateCandidate, normal: np.ndarray, angle: float) -> bool:
    """Whether a candidate stands upright on the table: a cylinder whose axis, or a box whose
    faces (thickness axis), lies within ``angle`` [deg] of the normal, resp. of the table."""
    rot = np.asarray(c.pose.rotation)
    up = abs(float(rot[:, 2] @ normal))
    if c.kind == "cylinder":
        return up >= np.cos(np.radians(angle))
    return c.kind == "box" and up <= np.sin(np.radians(angle))


def _fit_pass(
    seg: Segmentation,
    pts: np.ndarray,
    completed: np.ndarray,
    kind: str | None,
    s: CloudFitSettings,
    view: np.ndarray | None,
) -> CloudFit:
    """Steps 1 to 4 on the completed cloud ``completed`` [m] (the visible points ``pts`` [m])."""
    import trimesh

    hull = trimesh.convex.convex_hull(completed)
    camera = view if s.visible_score and view is not None else None
    surfaces = []
    if s.fit_surface in ("hull", "both"):
        surfaces.append(hull)
    if s.fit_surface == "height_field" or (s.fit_surface == "both" and camera is not None):
        try:
            surfaces.append(height_field(seg, s.field_cell).mesh())
        except ValueError as exc:  # every point on or below the table plane
            if not surfaces:
                raise TemplateError(f"the cloud has no height field to fit: {exc}") from None
    fits = [fit_template(surface, kind=kind) for surface in surfaces]
    fit = fits[0]
    scale = float(np.prod(fit.extents) ** (1 / 3))
    refined = []
    cos_up = np.cos(np.radians(s.upright_angle))
    surface_sphere = fits[-1].candidate("sphere")  # what a seen sphere too wide for the cloud gives way to (2c)
    for c in fit.candidates:
        options = [c]
        if s.fit_surface == "both" and len(fits) > 1 and (s.field_all_kinds or c.kind == "cylinder"):
            other = fits[1].candidate(c.kind)  # a lying handle beside its head: the better seen of the two stays
            if s.field_all_kinds or abs(other.pose.rotation[:, 2] @ seg.normal) < cos_up:
                options.append(other)
        options = [_refined(o, pts, completed, seg, s, view if o.kind in s.along_rays else None, camera, scale,
                            max(fit.extents), surface_sphere) for o in options]  # fmt: skip
        refined.append(max(options, key=lambda o: o.score))
    if camera is not None:  # ranked by what the camera could see of each (step 2b); a forced kind stays first
        refined = rank(refined, kind)
    if kind is None and (s.sphere_rms > 0 or s.sphere_margin >= 0):
        surface_rms = None  # how round the visible surface is: the free sphere's residual
        sphere = next((c for c in fit.candidates if c.kind == "sphere"), None)
        if s.sphere_on_table and sphere is not None:
            free = dataclasses.replace(s, sphere_on_table=False)
            sphere_view = view if "sphere" in s.along_rays else None
            surface_rms = _refined(sphere, pts, completed, seg, free, sphere_view).residual
        refined = _sphere_first(refined, s.sphere_rms, s.sphere_margin, surface_rms)
    return CloudFit(
        fit=dataclasses.replace(fit, best=refined[0], candidates=tuple(refined)),
        hull_vertices=np.asarray(hull.vertices),
        hull_faces=np.asarray(hull.faces),
        points=len(pts),
    )


def _sphere_first(
    cands: list[TemplateCandidate], rms: float, margin: float = -1.0, surface_rms: float | None = None
) -> list[TemplateCandidate]:
    """The candidates with a graspable sphere moved to the front where the visible points lie
    on a sphere within ``rms``, or within ``margin`` of the first candidate's residual (step 3
    of the module docstring; a negative margin: that test is off). ``surface_rms``: the
    visible points' RMS distance to their own free sphere (None: the sphere candidate's)."""
    for k, c in enumerate(cands):
        if c.kind == "sphere" and c.graspable and k > 0:
            r = c.residual if surface_rms is None else surface_rms
            if r <= rms or (margin >= 0 and r <= cands[0].residual + margin):
                return [c, *cands[:k], *cands[k + 1 :]]
    return cands


def _refined(
    c: TemplateCandidate,
    pts: np.ndarray,
    completed: np.ndarray,
    seg: Segmentation,
    s: CloudFitSettings,
    view: np.ndarray | None,
    camera: np.ndarray | None = None,
    scale: float = 0.0,
    span: float = 0.0,
    surface_sphere: TemplateCandidate | None = None,
) -> TemplateCandidate:
    """Step 2 (and 4 given the along-ray ``view`` [m]) for one candidate; given the ``camera``'s
    position [m], its score is what the camera could see of it (step 2b; ``scale`` [m]: the
    completed cloud's size; ``span`` [m]: its largest extent, and ``surface_sphere`` the sphere
    that a refitted one wider than ``s.sphere_span_cap`` times it gives way to: step 2c)."""
    rot = c.pose.rotation
    centre = np.asarray(c.pose.position, dtype=float)
    why = c.reason.split("; residual")[0] + "; refitted to the visible points"
    if c.kind == "sphere":
        rest = _TableRest(seg) if s.sphere_on_table else None
        centre, radius = _fit_sphere(pts, centre, c.sizes["diameter"] / 2, s.loss_scale, rest)
        if view is not None:
            centre, radius, _ = _fit_along_rays(pts, _unit(pts - view), centre, radius, s, rest)
        if surface_sphere is not None and s.sphere_span_cap > 0 and 2 * radius > s.sphere_span_cap * span:
            why += (
                f"; the seen points' sphere ({200 * radius:.3g} cm) is wider than {s.sphere_span_cap:g} x the "
                f"completed cloud ({100 * span:.3g} cm): the fitted surface's sphere instead"
            )
            centre, radius = np.asarray(surface_sphere.pose.position, dtype=float), surface_sphere.sizes["diameter"] / 2
        res = np.linalg.norm(pts - centre, axis=1) - radius
        sizes = {"diameter": 2 * radius}
    elif c.kind == "cylinder":
        axis = rot[:, 2]
        up = seg.normal
        upright = abs(axis @ up) >= np.cos(np.radians(s.upright_angle))
        if upright:
            axis = up.copy()
        else:
            axis = axis - (axis @ up) * up
            axis /= np.linalg.norm(axis)
            if c.sizes["height"] >= s.lying_axis_elongation * c.sizes["diameter"]:
                for _ in range(s.lying_axis_refits):
                    axis = _band_axis(pts, centre, axis, up, c.sizes["height"] / 2)
        half = c.sizes["height"] / 2
        along = (pts - centre) @ axis
        band = pts[(along >= -half + s.end_margin) & (along <= half - s.end_margin)]
        if len(band) < s.min_points:
            band = pts[np.abs(along) <= half]
        if len(band) < s.min_points:
            band = pts
        u = np.cross(axis, rot[:, 0]) if abs(axis @ rot[:, 0]) < 0.9 else np.cross(axis, rot[:, 1])
        u /= np.linalg.norm(u)
        v = np.cross(axis, u)
        flat = np.column_stack([(band - centre) @ u, (band - centre) @ v])
        (cu, cv), radius = np.zeros(2), c.sizes["diameter"] / 2
        for _ in range(s.iterations):
            wall = _silhouette(flat, np.array([cu, cv]), s.angular_bins)
            (cu, cv), radius = _fit_circle(wall, np.array([cu, cv]), radius, s.loss_scale)
        dist = np.linalg.norm(flat - [cu, cv], axis=1)
        shell = np.abs(dist - radius) <= s.shell
        refitted = False
        if view is not None:  # the noise lies along the rays: the silhouette's circle is pulled towards the camera
            rays = _unit(band - view)
            rays = np.column_stack([rays @ u, rays @ v])  # in the section plane
            across = np.linalg.norm(rays, axis=1) > 1e-3  # (a ray along the axis says nothing of the section)
            (cu, cv), radius, refitted = _fit_along_rays(flat[across], _unit(rays[across]), np.array([cu, cv]),
                                                         radius, s)  # fmt: skip
        if not refitted and np.count_nonzero(shell) >= s.min_points:
            radius = float(np.median(dist[shell]))  # the silhouette's farthest points carry the noise's tail
        keep = radius <= c.sizes["diameter"] / 2 or not s.hull_caps_circle
        if not keep and view is not None and s.seen_width_margin >= 0:
            keep = 2 * radius <= _seen_width(flat, view - centre, u, v) + s.seen_width_margin
        if keep:
            centre = centre + cu * u + cv * v
        else:  # a flattened section seen across its wide face: the hull's section is nearer its thickness
            radius = c.sizes["diameter"] / 2
        rel = pts - centre
        along = rel @ axis
        radial = np.linalg.norm(rel - np.outer(along, axis), axis=1)
        q = np.column_stack([radial - radius, np.abs(along) - half])  # distance to the capped cylinder
        res = (np.linalg.norm(np.maximum(q, 0.0), axis=1) + np.minimum(q.max(axis=1), 0.0))[np.abs(along) <= half]
        rot = np.column_stack([u, v, axis])
        least, most = TEMPLATE_KINDS["cylinder"].limits["diameter"]
        if s.thin_handle and c.graspable and 0 < mesh_fit.THIN_HANDLE <= 2 * radius < least:
            why += f"; a thin handle ({2000 * radius:.1f} mm) planned at the wrap's smallest diameter"
            radius = least / 2
        wide = s.wide_section_margin > 0 and (s.wide_section_upright or not upright)
        if wide and most < 2 * radius <= most + s.wide_section_margin:
            why += f"; a section {2000 * radius:.1f} mm wide planned at the wrap's largest diameter"
            radius = most / 2
        sizes = {"diameter": 2 * radius, "height": c.sizes["height"]}
    else:
        # the hull's box has the noise's extremes in its extents: robust ones from the points and their shadows
        local = (completed - centre) @ rot
        lo, hi = np.percentile(local, [s.box_percentile, 100 - s.box_percentile], axis=0)
        centre = centre + rot @ ((lo + hi) / 2)
        half = (hi - lo) / 2
        res = _box_distance((pts - centre) @ rot, half)
        sizes = {"width": 2 * half[0], "length": 2 * half[1], "thickness": 2 * half[2]}
    rms = float(np.sqrt(np.mean(res**2))) if len(res) else 0.0
    out = make_candidate(c.kind, sizes, centre, rot, c.score, rms, c.coverage, why, c.shape)
    if camera is None:
        return out
    coverage = visible_coverage(out, pts, seg, camera, tolerance_for(scale, s.visible_tolerance), s.visible_grazing,
                                s.visible_floor)  # fmt: skip
    mean = float(np.mean(np.abs(res))) if len(res) else 0.0
    score = visible_score(out, coverage, mean, scale)
    why += f"; seen: coverage {coverage:.0%}, mean distance {mean * 1000:.2g} mm, score {score:.2f}"
    return make_candidate(c.kind, sizes, centre, rot, score, rms, coverage, why, c.shape)


def _band_axis(pts: np.ndarray, centre: np.ndarray, axis: np.ndarray, up: np.ndarray, half: float) -> np.ndarray:
    """A lying cylinder's axis, in the table plane, refitted to its held band: the major
    principal direction of the visible points [m] within ``half`` [m] of ``centre`` [m] along
    ``axis`` (unit), projected on the table plane (normal ``up``); ``axis`` when too few."""
    rel = pts - centre
    band = rel[np.abs(rel @ axis) <= half]
    if len(band) < 3:
        return axis
    flat = band - np.outer(band @ up, up)
    flat = flat - flat.mean(axis=0)
    _, vecs = np.linalg.eigh(flat.T @ flat)
    major = vecs[:, -1] - (vecs[:, -1] @ up) * up
    major /= np.linalg.norm(major)
    return major if major @ axis >= 0 else -major


def _seen_width(flat: np.ndarray, to_view: np.ndarray, u: np.ndarray, v: np.ndarray) -> float:
    """[m] the extent of section points ``flat`` (in the section's (u, v) coordinates) across
    the direction to the camera ``to_view`` (projected onto the section plane), between the
    0.5th and 99.5th percentiles: the silhouette's width, which one view sees whole."""
    look = np.array([to_view @ u, to_view @ v])
    if np.linalg.norm(look) < 1e-9:  # looking along the axis: the whole section is seen
        return float(np.ptp(flat, axis=0).max())
    across = np.array([-look[1], look[0]]) / np.linalg.norm(look)
    lo, hi = np.percentile(flat @ across, [0.5, 99.5])
    return float(hi - lo)


def _silhouette(xy: np.ndarray, centre: np.ndarray, bins: int) -> np.ndarray:
    """The farthest point from ``centre`` in each of ``bins`` directions (empty ones skipped)."""
    rel = xy - centre
    angle = np.floor((np.arctan2(rel[:, 1], rel[:, 0]) + np.pi) / (2 * np.pi) * bins).astype(int) % bins
    radius = np.linalg.norm(rel, axis=1)
    order = np.lexsort((-radius, angle))
    first = np.ones(len(order), dtype=bool)
    first[1:] = angle[order][1:] != angle[order][:-1]
    wall = xy[order[first]]
    return wall if len(wall) >= 3 else xy


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def along_ray_residual(points: np.ndarray, rays: np.ndarray, centre: np.ndarray, radius: float) -> np.ndarray:
    """Signed distance [m] from each point along its unit ray to where the ray first meets
    the circle or sphere (``centre``, ``radius``) (positive: the point lies in front of it);
    for a ray that misses it, the distance to the ray's closest approach, combined with how
    far it misses (continuous at a tangent ray)."""
    w = centre - points
    tc = np.sum(w * rays, axis=1)  # along the ray to its closest approach to the centre
    miss = np.sqrt(np.maximum(np.sum(w * w, axis=1) - tc**2, 0.0))
    hits = miss <= radius
    front = tc - np.sqrt(np.maximum(radius**2 - miss**2, 0.0))
    return np.where(hits, front, np.sign(tc) * np.hypot(tc, miss - radius))


def _fit_along_rays(
    points: np.ndarray,
    rays: np.ndarray,
    c0: np.ndarray,
    r0: float,
    s: CloudFitSettings,
    rest: _TableRest | None = None,
) -> tuple[np.ndarray, float, bool]:
    """The circle or sphere refitted to the points within ``s.ray_shell`` of it along their rays
    (soft-L1, ``s.iterations`` rounds, each reselecting): a depth camera's noise lies along
    the rays, so this is the fit its errors call for. Returns (centre, radius, whether a
    round fitted): the last good fit, ``c0`` and ``r0`` when too few points are near them
    or the first round diverges. For a cylinder's section (points and rays projected into
    the plane across its axis) the distances are in that plane: along the rays times the
    cosine of their angle to the plane. ``rest``: a sphere resting on the table plane."""
    from scipy.optimize import least_squares

    shape = rest or _Free(points.shape[1])
    x = shape.params(c0, r0)
    fitted = False
    for _ in range(s.iterations):
        near = np.abs(along_ray_residual(points, rays, *shape.sphere(x))) <= s.ray_shell
        if np.count_nonzero(near) < s.min_points:
            break
        p, d = points[near], rays[near]
        sol = least_squares(lambda y, p=p, d=d: along_ray_residual(p, d, *shape.sphere(y)), x, loss="soft_l1",
                            f_scale=s.loss_scale)  # fmt: skip
        if not (np.all(np.isfinite(sol.x)) and sol.x[-1] > 0):
            break  # diverged (a surface far from this kind): the last good fit stands
        x, fitted = sol.x, True
    centre, radius = shape.sphere(x)
    return centre, radius, fitted


class _Free:
    """A circle's or sphere's parameters: the centre's ``k`` coordinates, then the radius."""

    def __init__(self, k: int) -> None:
        self.k = k

    def params(self, centre: np.ndarray, radius: float) -> np.ndarray:
        return np.array([*centre, max(radius, 1e-3)], dtype=float)

    def sphere(self, x: np.ndarray) -> tuple[np.ndarray, float]:
        return x[: self.k], float(x[self.k])


class _TableRest:
    """A sphere resting on the table plane: its centre's two coordinates in the plane, then
    the radius (the centre lies its radius above the plane)."""

    def __init__(self, seg: Segmentation) -> None:
        self.normal = np.asarray(seg.normal, dtype=float)
        self.origin = self.normal * seg.offset  # the plane's point nearest the world's origin
        self.basis = np.column_stack(seg.plane_axes())

    def params(self, centre: np.ndarray, radius: float) -> np.ndarray:
        return np.array([*((np.asarray(centre) - self.origin) @ self.basis), max(radius, 1e-3)], dtype=float)

    def sphere(self, x: np.ndarray) -> tuple[np.ndarray, float]:
        return self.origin + self.basis @ x[:2] + x[2] * self.normal, float(x[2])


def _fit_circle(xy: np.ndarray, c0: np.ndarray, r0: float, scale: float) -> tuple[np.ndarray, float]:
    from scipy.optimize import least_squares

    def residual(x: np.ndarray) -> np.ndarray:
        return np.linalg.norm(xy - x[:2], axis=1) - x[2]

    sol = least_squares(residual, np.array([c0[0], c0[1], max(r0, 1e-3)]), loss="soft_l1", f_scale=scale)
    if not (np.all(np.isfinite(sol.x)) and sol.x[2] > 0):
        raise TemplateError("the circle fit to the cloud diverged")
    return sol.x[:2], float(sol.x[2])


def _fit_sphere(
    pts: np.ndarray, c0: np.ndarray, r0: float, scale: float, rest: _TableRest | None = None
) -> tuple[np.ndarray, float]:
    from scipy.optimize import least_squares

    shape = rest or _Free(3)

    def residual(x: np.ndarray) -> np.ndarray:
        centre, radius = shape.sphere(x)
        return np.linalg.norm(pts - centre, axis=1) - radius

    sol = least_squares(residual, shape.params(c0, r0), loss="soft_l1", f_scale=scale)
    if not (np.all(np.isfinite(sol.x)) and sol.x[-1] > 0):
        raise TemplateError("the sphere fit to the cloud diverged")
    return shape.sphere(sol.x)


def _box_distance(local: np.ndarray, half: np.ndarray) -> np.ndarray:
    """Distance of points (box frame) to the box's surface [m]."""
    q = np.abs(local) - half
    outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
    inside = np.minimum(np.max(q, axis=1), 0.0)
    return outside + inside
