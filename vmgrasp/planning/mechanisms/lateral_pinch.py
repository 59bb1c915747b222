"""Lateral pinch on a flat-box template.

Pre-grasp: the box's face normal (its local z, the thickness) is the palm's x axis, so
the curled index finger's radial side faces the box's -z face and the thumb comes down
on its +z face; the box's width (local x) runs along the fingers (palm z) and its length
(local y) points away from the palm (palm -y). The box's near edge lies ``edge_y`` in
front of the palm frame, its inner width edge ``inner_z`` along the fingers, and its
-z face ``face_gap`` beyond the index finger's radial skin. The index is pre-curled
(``index_posture``) under the near-edge region; the middle, ring and little fingers are
curled out of the way; the thumb starts above the +z face, in the posture of a fixed
grid (``thumb_grid``) whose skin clears the face by ``thumb_clearance`` and whose pad is
closest to the pinch point. Those numbers are the grasp's pre-grasp configuration,
vmgrasp.grasps.lateral_pinch.LateralPinchPregrasp.

Terminals: each on two slide joints in the face plane, one rest distance off the
mid-plane: the index's proximal, middle and distal points on the -z face, the thumb's
distal point on the +z face. Dead-zone springs (k_face) keep the terminals on the face.
Corner springs (k_corner) drive the index's proximal terminal towards the outer corner
of the near edge (at most MAX_SPAN from the inner one) and its distal terminal towards
the inner corner (maximising span), and
the thumb's terminal towards the centre of the grasped region, opposite the index (the
point of the face under the index's middle phalanx at the start; a pull towards the
box's own centre would drag the thumb away from the index on long boxes). The index
terminals also slide along the face normal on a soft spring (k_normal_index), so the
interface is soft along the normal for the index and stiff for the thumb, and the thumb
presses the box onto the index.
"""

from __future__ import annotations

import functools
import itertools

import mujoco
import numpy as np

from vmgrasp.errors import PlanningError
from vmgrasp.grasps.lateral_pinch import LateralPinchPregrasp
from vmgrasp.hand import load_hand_spec, skin_radius_of
from vmgrasp.params import Params
from vmgrasp.planning.mechanisms.base import (
    CORE_PLANE,
    Core,
    Mechanism,
    MechanismParts,
    PreGrasp,
    add_deadzone_spring,
    add_terminal,
)
from vmgrasp.planning.mechanisms.common import (
    add_template_geom,
    attract,
    quat_from_matrix,
    repulsions,
    terminal_starts,
)
from vmgrasp.poses import Pose
from vmgrasp.templates import FlatBox, Template

INDEX_SIDE_X = 0.042
"""x [m] of the index finger's radial skin in the palm frame (knuckle 0.033 + radius)."""
CORNER_INSET = 0.01
"""Corner targets sit this far [m] inside the face's edges."""
MAX_SPAN = 0.06
"""Longest span [m] between the index's corner targets: on wider boxes the outer target
stays within the curled index's reach instead of pulling it off the face."""
INDEX_ATTRACTED = ("proximal", "middle", "distal")
REPELLED = (
    "rh_rep_ffproximal",
    "rh_rep_ffmiddle",
    "rh_rep_ffdistal",
    "rh_rep_fftip",
    "rh_rep_thdistal",
    "rh_rep_thtip",
)

# Palm axes (columns) in the box frame: x_palm = z_b, y_palm = -y_b, z_palm = x_b.
_PALM_IN_TEMPLATE = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])


def _box_centre_in_palm(box: FlatBox, config: LateralPinchPregrasp) -> np.ndarray:
    return np.array(
        [
            INDEX_SIDE_X + config.face_gap + box.thickness / 2,
            config.edge_y - box.length / 2,
            config.inner_z + box.width / 2,
        ]
    )


def _palm_to_box(box: FlatBox, config: LateralPinchPregrasp, point_in_palm: np.ndarray) -> np.ndarray:
    """Coordinates in the box frame of a point given in the palm frame."""
    return _PALM_IN_TEMPLATE @ (np.asarray(point_in_palm) - _box_centre_in_palm(box, config))


# Spheres (body, centre in the body frame, radius [m]) covering the thumb's collision
# shapes, for the clearance test of the open thumb against the box.
_THUMB_SPHERES = (
    ("rh_thproximal", (0, 0, 0.011), 0.0105),
    ("rh_thproximal", (0, 0, 0.020), 0.0105),
    ("rh_thproximal", (0, 0, 0.029), 0.0105),
    ("rh_thhub", (0, 0, 0), 0.011),
    ("rh_thmiddle", (0, 0, 0.003), 0.009),
    ("rh_thmiddle", (0, 0, 0.012), 0.009),
    ("rh_thmiddle", (0, 0, 0.021), 0.009),
    ("rh_thmiddle", (0, 0, 0.030), 0.010),
    ("rh_thdistal", (0, 0, 0.0), 0.0095),
    ("rh_thdistal", (0, 0, 0.009), 0.0095),
    ("rh_thdistal", (0, 0, 0.018), 0.0095),
)
_THUMB_SLAB_SITES = ("rh_rep_thdistal", "rh_rep_thtip")


@functools.lru_cache(maxsize=4)
def _thumb_grid(
    grid: tuple[tuple[str, tuple[float, ...]], ...],
) -> tuple[tuple[dict[str, float], ...], np.ndarray, np.ndarray, np.ndarray]:
    """Over the grid ((joint, angles) pairs), in the palm frame: the thumb's distal
    attracted point (N, 3), its repelled points (N, 2, 3) and the centres of the covering
    spheres (N, S, 3)."""
    model = load_hand_spec().compile()
    data = mujoco.MjData(model)
    palm = model.body("rh_palm").id
    att = model.site("rh_att_thdistal").id
    slab = [model.site(n).id for n in _THUMB_SLAB_SITES]
    bodies = [model.body(b).id for b, _, _ in _THUMB_SPHERES]
    local = np.array([c for _, c, _ in _THUMB_SPHERES], dtype=float)
    names = [name for name, _ in grid]
    postures, att_pos, slab_pos, sphere_pos = [], [], [], []
    for values in itertools.product(*(angles for _, angles in grid)):
        posture = dict(zip(names, map(float, values), strict=True))
        data.qpos[:] = 0
        for name, value in posture.items():
            data.qpos[model.joint(name).qposadr[0]] = value
        mujoco.mj_kinematics(model, data)
        rot, origin = data.xmat[palm].reshape(3, 3), data.xpos[palm]
        world = data.xpos[bodies] + np.einsum("sij,sj->si", data.xmat[bodies].reshape(-1, 3, 3), local)
        postures.append(posture)
        att_pos.append((data.site_xpos[att] - origin) @ rot)
        slab_pos.append((data.site_xpos[slab] - origin) @ rot)
        sphere_pos.append((world - origin) @ rot)
    return tuple(postures), np.array(att_pos), np.array(slab_pos), np.array(sphere_pos)


def thumb_open_posture(box: FlatBox, config: LateralPinchPregrasp) -> dict[str, float]:
    """The grid posture whose thumb clears the box by ``thumb_clearance`` (its repelled
    points above the +z face's plane, its shapes outside the box) and whose distal point
    is closest to its place on the face above the pinch point.

    Raises:
        PlanningError: if no posture of the grid clears the box by ``thumb_clearance``.
    """
    postures, att_pos, slab_pos, sphere_pos = _thumb_grid(tuple(config.thumb_grid.items()))
    clearance_needed = config.thumb_clearance
    top = INDEX_SIDE_X + config.face_gap + box.thickness
    skins = np.array([skin_radius_of(n) for n in _THUMB_SLAB_SITES])
    above = np.min(slab_pos[:, :, 0] - skins, axis=1) - top
    centre = _box_centre_in_palm(box, config)
    half = np.array([box.thickness, box.length, box.width]) / 2  # box half sizes along palm x, y, z
    outside = np.linalg.norm(np.maximum(np.abs(sphere_pos - centre) - half, 0.0), axis=2)
    radii = np.array([r for _, _, r in _THUMB_SPHERES])
    clearance = np.minimum(above, np.min(outside - radii, axis=1))
    if clearance.max() < clearance_needed:
        raise PlanningError(
            f"no open thumb posture clears a {box.thickness * 100:.1f} cm thick box"
            f" by {clearance_needed * 1000:g} mm (at most {clearance.max() * 1000:.1f} mm)"
        )
    target = np.array([top + skin_radius_of("rh_att_thdistal"), *config.pinch_point])
    error = np.linalg.norm(att_pos - target, axis=1)
    error[clearance < clearance_needed] = np.inf
    return postures[int(np.argmin(error))]


class LateralPinch(Mechanism):
    """Flat box -> lateral pinch."""

    def pregrasp(self, template: Template, params: Params, config: LateralPinchPregrasp) -> PreGrasp:
        assert isinstance(template, FlatBox)
        origin = -_PALM_IN_TEMPLATE @ _box_centre_in_palm(template, config)
        posture = {**config.index_posture, **config.curled_posture, **thumb_open_posture(template, config)}
        return PreGrasp(palm=Pose(tuple(origin), quat_from_matrix(_PALM_IN_TEMPLATE)), posture=posture)

    def build(self, spec, template, params, config, sites):
        assert isinstance(template, FlatBox)
        frame = template.pose
        half_t, half_w, half_l = template.thickness / 2, template.width / 2, template.length / 2
        core = Core(CORE_PLANE, np.asarray(frame.position), frame.rotation[:, 2], half_t)
        parts = MechanismParts(core=core, repulsions=repulsions(REPELLED, half_t, params))
        near_y = -half_l + CORNER_INSET
        pinch = _palm_to_box(template, config, np.array([0.0, *config.pinch_point]))
        targets = {
            ("ff", "proximal"): (min(half_w - CORNER_INSET, -half_w + MAX_SPAN), near_y),  # outer corner
            ("ff", "distal"): (-half_w + CORNER_INSET, near_y),  # inner corner
            ("th", "distal"): (float(pinch[0]), float(pinch[1])),  # centre of the grasped region
        }
        points = (*(("ff", p) for p in INDEX_ATTRACTED), ("th", "distal"))
        for t in terminal_starts(points, frame, half_t, sites, params):
            finger, name = t.finger, t.name
            side = -1.0 if finger == "ff" else 1.0  # the index's terminals on the -z face, the thumb's on +z
            body = add_terminal(spec, t.terminal, np.array([0.0, 0.0, side * t.distance]), params.terminal_mass)
            start = np.clip(t.local[:2], [-half_w, -half_l], [half_w, half_l])
            target = targets.get((finger, t.phalanx))
            for axis, label, coord, half in ((0, "x", start[0], half_w), (1, "y", start[1], half_l)):
                joint = body.add_joint(name=f"{name}_{label}", type=mujoco.mjtJoint.mjJNT_SLIDE)
                joint.axis = np.eye(3)[axis]
                joint.damping[0] = params.c_terminal
                if target is not None:
                    joint.stiffness[0] = params.k_corner
                    joint.springref = target[axis]
                add_deadzone_spring(spec, f"{name}_{label}_face", joint.name, -half, half, params.k_face)
                parts.terminal_qpos[joint.name] = float(coord)
            if finger == "ff":
                normal = body.add_joint(name=f"{name}_normal", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1])
                normal.stiffness[0] = params.k_normal_index
                normal.damping[0] = params.c_terminal
                parts.terminal_qpos[normal.name] = 0.0
            attract(spec, parts, params, finger, t.phalanx, t.terminal)
        add_template_geom(spec, mujoco.mjtGeom.mjGEOM_BOX, [half_w, half_l, half_t])
        return parts
