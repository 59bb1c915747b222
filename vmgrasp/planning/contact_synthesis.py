"""Contact-point grasp synthesis: the conventional baseline's static grasp on a template.

The family D(R,O) Grasp, DexGraspNet and BODex belong to: a palm pose and finger joints
chosen so that the hand's contact points lie on the object's surface without
penetration, with a grasp-quality term, inside the joint limits. Here it is solved on the
template (never the true object), by bounded nonlinear least squares (scipy's
``least_squares``, trust-region reflective) from seeded starts near the grasp type's
pre-grasp; each start gives one grasp, so the starts give distinct grasps.

Decision variables: the joints of every finger that has a contact point (all 22 for the
wrap and the sphere grasp, the index and the thumb for the lateral pinch), and a small
rigid offset of the palm from the pre-grasp palm (translation and rotation vector, in the
palm frame, bounded by ``ContactSettings.palm_shift`` / ``palm_turn``). The other
fingers keep their pre-grasp posture.

Residuals (each weighted by ``ContactSettings``):

* contact: the skin of every contact point (the grasp type's attracted points: fingertip
  pads and phalanx points, as those methods use) on the surface, ``sdf(x) - skin``;
* penetration: every repelled point's skin outside the surface, ``max(0, skin - sdf)``,
  every collision geom of a link without such points (the knuckles, the thumb's base, the
  fingers a grasp does not use) outside it, and every other collision geom at most
  ``skinned_geom_allowance`` inside it, by MuJoCo's exact ``mj_geomDistance``, in the
  grasp; and with ``start_clearance``, skins and every collision geom, in the open
  pre-grasp posture at the same palm (the hand must start clear of the template);
* grasp quality: the residual wrench of the best non-negative contact forces of unit mean
  along the inward normals, ``min ||G c||`` over ``c >= 0``, ``mean(c) = 1`` (scipy's
  NNLS; torques about the template's centre, divided by its size): zero when the normals
  can balance each other, the frictionless force-closure condition DexGraspNet's E_fc
  approximates;
* J1 <= J2 on the coupled fingers (the real hand keeps it), and a light pull of the palm
  offset to zero.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import mujoco
import numpy as np
from scipy.optimize import least_squares, nnls
from scipy.spatial.transform import Rotation

from vmgrasp.errors import ParameterError
from vmgrasp.hand import COUPLED_FINGERS, JOINT_NAMES, ROOT_BODY
from vmgrasp.planning.coupled_model import CoupledModel
from vmgrasp.planning.template_sdf import closest_surface_point, signed_distance
from vmgrasp.poses import Pose

VARIANTS = 3
"""Grasps generated per template for the comparison's two-of-three rule (the paper's)."""


@dataclass(frozen=True)
class ContactSettings:
    """What the contact-point synthesis optimises and how (weights are dimensionless
    multipliers of residuals in metres, or of the normalised wrench).

    Attributes:
        contact_weight: weight of each contact point's skin-to-surface distance.
        penetration_weight: weight of each penetration depth (grasp and open start).
        quality_weight: weight of the residual wrench (force-closure term).
        coupling_weight: weight of J1 - J2 above 0 [rad] on the coupled fingers.
        palm_weight: weight of the palm offset (translation / palm_shift, rotation / palm_turn).
        skinned_geom_allowance: [m] how far a collision geom of a link with skin points may
            reach inside the shrunk surface (the phalanges' collision capsules and the
            thumb's middle-tip sphere are a few millimetres thicker than the skins there).
        contact_depth: [m] the grasp is synthesised on the template shrunk by this much
            (its skins planned that far inside the true surface), a squeeze built into the
            grasp as the VMC plan's ``squeeze`` is into its closure; 0: on the surface.
        start_clearance: [m] the open hand's repelled skins and collision geoms stay this
            far outside the template at the start (above the planner's 2 mm
            START_CLEARANCE); None: as far as at the grasp type's own pre-grasp (the open
            hand no closer to the template than the VMC plan starts).
        palm_shift: [m] bound of the palm offset's translation on each axis.
        palm_turn: [rad] bound of the palm offset's rotation vector on each axis.
        start_joint_spread: [rad] seeded starts (variant >= 1) draw each free joint
            uniformly this far around its pre-grasp angle (clipped to its limits).
        start_shift: [m] and start_turn: [rad]: the same for the palm offset (0: the
            starts differ in the joints alone, which lifted more of the tuning cases'
            grasps than starts that also move the palm, 8 mm / 0.1 rad).
        max_evaluations: residual evaluations allowed per start.
    """

    contact_weight: float = 1.0
    penetration_weight: float = 10.0
    quality_weight: float = 0.02
    coupling_weight: float = 0.05
    palm_weight: float = 0.005
    skinned_geom_allowance: float = 0.004
    contact_depth: float = 0.01
    start_clearance: float | None = 0.01
    palm_shift: float = 0.02
    palm_turn: float = 0.25
    start_joint_spread: float = 0.3
    start_shift: float = 0.0
    start_turn: float = 0.0
    max_evaluations: int = 6000

    def __post_init__(self) -> None:
        for name in ("contact_weight", "penetration_weight", "quality_weight", "coupling_weight", "palm_weight",
                     "contact_depth", "skinned_geom_allowance", "palm_shift", "palm_turn", "start_joint_spread",
                     "start_shift", "start_turn"):  # fmt: skip
            value = getattr(self, name)
            if not (isinstance(value, int | float) and np.isfinite(value) and value >= 0):
                raise ParameterError(f"contact setting {name} must be a finite number >= 0, got {value!r}")
        n = self.max_evaluations
        if isinstance(n, bool) or not isinstance(n, int) or n < 100:
            raise ParameterError(f"contact setting max_evaluations must be an integer >= 100, got {n!r}")
        c = self.start_clearance
        if c is not None and not (isinstance(c, int | float) and np.isfinite(c) and c >= 0):
            raise ParameterError(f"contact setting start_clearance must be None or a finite number >= 0, got {c!r}")


@dataclass(frozen=True, eq=False)
class ContactGrasp:
    """A synthesised static grasp.

    Attributes:
        variant: which seeded start produced it (0: the pre-grasp itself).
        q: the 24 joint angles [rad] of the grasp (JOINT_NAMES order; wrist as held).
        palm_offset: the palm's offset from the pre-grasp palm, in the palm frame.
        palm: the grasp's palm pose in the world.
        contact_sites: the contact points' site names.
        contact_points: where each touches the template (its skin's nearest surface point) [m].
        contact_gaps: each contact point's skin-to-surface distance [m] (negative: inside).
        penetration: [m] the deepest skin point inside the template surface shrunk by
            ``contact_depth``, or collision geom beyond what it may reach (0: none).
        start_gap: [m] the open hand's closest skin point or collision geom to the
            template at the start, at the grasp's palm.
        wrench_residual: the force-closure residual (0: the normals balance).
        cost: the final least-squares cost; evaluations: residual evaluations used.
    """

    variant: int
    q: np.ndarray
    palm_offset: Pose
    palm: Pose
    contact_sites: tuple[str, ...]
    contact_points: np.ndarray
    contact_gaps: np.ndarray
    penetration: float
    start_gap: float
    wrench_residual: float
    cost: float
    evaluations: int


class _Problem:
    """The residual function of one template and grasp type (see the module docstring)."""

    def __init__(self, coupled: CoupledModel, settings: ContactSettings) -> None:
        self.coupled, self.s = coupled, settings
        model = coupled.model
        self.model, self.data = model, mujoco.MjData(model)
        parts = coupled.parts
        self.template = coupled.template
        self.att_sites = np.array([model.site(a.site).id for a in parts.attractions])
        self.att_skin = np.array([a.skin for a in parts.attractions])
        self.rep_sites = np.array([model.site(r.site).id for r in parts.repulsions])
        self.rep_skin = np.array([r.skin for r in parts.repulsions])
        fingers = {a.finger for a in parts.attractions}
        self.free = [j for j, n in enumerate(JOINT_NAMES)
                     if coupled.hand_qpos[j] >= 0 and n.removeprefix("rh_")[:2].lower() in fingers]  # fmt: skip
        self.q_pre = coupled.hand_q(coupled.qpos0)[0]
        ranges = np.array([model.jnt_range[model.joint(JOINT_NAMES[j]).id] for j in self.free])
        self.lo, self.hi = ranges[:, 0], ranges[:, 1]
        self.pairs = [(JOINT_NAMES.index(f"rh_{f}J1"), JOINT_NAMES.index(f"rh_{f}J2")) for f in COUPLED_FINGERS
                      if f"rh_{f}J1" in [JOINT_NAMES[j] for j in self.free]]  # fmt: skip
        self.palm = coupled.palm
        open_sites = self._sites(self.q_pre)
        self.open_rep = open_sites[self.rep_sites]
        self._start_geoms()
        if settings.start_clearance is None:
            no_offset = (np.eye(3), np.zeros(3))
            own = np.concatenate([signed_distance(self.template, self.open_rep) - self.rep_skin,
                                  self.geom_gaps(self.q_pre, *no_offset, self.start_geoms)])  # fmt: skip
            self.start_clearance = float(np.min(own))
        else:
            self.start_clearance = float(settings.start_clearance)
        self.scale = max(self.template.sizes.get("diameter", 0.0), self.template.sizes.get("thickness", 0.0),
                         0.02) / 2  # fmt: skip
        self.centre = np.asarray(self.template.pose.position)
        self.evaluations = 0

    def _start_geoms(self) -> None:
        """The open hand's collision geoms that a palm offset can bring near the template,
        measured exactly (mj_geomDistance) with the template moved by the inverse offset."""
        model = self.model
        self.start_model = copy.copy(model)
        self.start_data = mujoco.MjData(self.start_model)
        self.start_data.qpos[:] = self.coupled.qpos0
        mujoco.mj_kinematics(self.start_model, self.start_data)
        self.template_geom = model.geom("template_geom").id
        self.template_body = int(model.geom_bodyid[self.template_geom])
        self.template_pos = model.body_pos[self.template_body].copy()
        self.template_quat = model.body_quat[self.template_body].copy()
        hand_root = model.body_rootid[model.body(ROOT_BODY).id]
        reach = 2 * self.s.palm_shift + 0.05
        fromto = np.zeros(6)
        self.hand_geoms = [g for g in range(model.ngeom)
                           if model.body_rootid[model.geom_bodyid[g]] == hand_root
                           and model.geom_bodyid[g] != self.template_body]  # fmt: skip
        skin_bodies = {int(model.site_bodyid[i]) for i in (*self.att_sites, *self.rep_sites)}
        skinned = np.array([int(model.geom_bodyid[g]) in skin_bodies for g in self.hand_geoms])
        # how deep each geom may go: unskinned links not at all, skinned ones the depth and the allowance
        self.geom_allowance = np.where(skinned, self.s.contact_depth + self.s.skinned_geom_allowance, 0.0)
        self.start_geoms = [g for g in self.hand_geoms
                            if mujoco.mj_geomDistance(model, self.start_data, g, self.template_geom, reach,
                                                      fromto) < reach]  # fmt: skip

    def geom_gaps(self, q: np.ndarray, rot: np.ndarray, t: np.ndarray, geoms: list[int]) -> np.ndarray:
        """[m] each geom's distance to the template, the hand at posture ``q`` (24 joints)
        and the palm offset (rot, t) applied; distances beyond 5 cm read 5 cm."""
        if not geoms:
            return np.zeros(0)
        m, d = self.start_model, self.start_data
        d.qpos[:] = self.coupled.qpos_of(q)
        # moving the hand by (rot, t) is moving the template by its inverse
        inv_rot = rot.T
        tmat = np.zeros(9)
        mujoco.mju_quat2Mat(tmat, self.template_quat)
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, (inv_rot @ tmat.reshape(3, 3)).ravel())
        m.body_pos[self.template_body] = inv_rot @ (self.template_pos - t)
        m.body_quat[self.template_body] = quat
        mujoco.mj_kinematics(m, d)
        fromto = np.zeros(6)
        return np.array([mujoco.mj_geomDistance(m, d, g, self.template_geom, 0.05, fromto) for g in geoms])

    def _sites(self, q: np.ndarray) -> np.ndarray:
        self.data.qpos[:] = self.coupled.qpos_of(q)
        mujoco.mj_kinematics(self.model, self.data)
        return self.data.site_xpos.copy()

    def full_q(self, x: np.ndarray) -> np.ndarray:
        q = self.q_pre.copy()
        q[self.free] = x[: len(self.free)]
        return q

    def offset(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The world transform (R, t) of the palm offset in ``x``: x_world -> R x + t."""
        shift, turn = x[len(self.free) : len(self.free) + 3], x[len(self.free) + 3 :]
        p_rot = self.palm.rotation
        p_pos = np.asarray(self.palm.position)
        d_rot = Rotation.from_rotvec(turn).as_matrix()
        rot = p_rot @ d_rot @ p_rot.T
        return rot, p_pos + p_rot @ shift - rot @ p_pos

    def wrench_residual(self, points: np.ndarray, normals: np.ndarray) -> np.ndarray:
        """G c of the best non-negative contact forces of unit mean along the inward normals."""
        inward = -normals
        torque = np.cross(points - self.centre, inward) / self.scale
        grasp_matrix = np.vstack([inward.T, torque.T])
        m = len(points)
        lam = 10.0
        a = np.vstack([grasp_matrix, np.full((1, m), lam)])
        b = np.concatenate([np.zeros(6), [lam * m]])
        c, _ = nnls(a, b)
        return grasp_matrix @ c / m

    def evaluate(self, x: np.ndarray) -> dict[str, np.ndarray]:
        self.evaluations += 1
        q = self.full_q(x)
        rot, t = self.offset(x)
        sites = self._sites(q) @ rot.T + t
        att = sites[self.att_sites]
        rep = sites[self.rep_sites]
        depth = self.s.contact_depth
        gaps = signed_distance(self.template, att) + depth - self.att_skin
        rep_depth = np.maximum(0.0, self.rep_skin - depth - signed_distance(self.template, rep))
        att_depth = np.maximum(0.0, -gaps)
        start = signed_distance(self.template, self.open_rep @ rot.T + t) - self.rep_skin
        start = np.concatenate([start, self.geom_gaps(self.q_pre, rot, t, self.start_geoms)])
        geom_depth = np.maximum(0.0, -self.geom_allowance - self.geom_gaps(q, rot, t, self.hand_geoms))
        points, normals = closest_surface_point(self.template, att)
        return {"q": q, "gaps": gaps, "rep_depth": rep_depth, "geom_depth": geom_depth, "att_depth": att_depth,
                "start": start, "points": points,
                "wrench": self.wrench_residual(points, normals)}  # fmt: skip

    def residuals(self, x: np.ndarray) -> np.ndarray:
        s = self.s
        e = self.evaluate(x)
        q = e["q"]
        coupling = [max(0.0, q[j1] - q[j2]) for j1, j2 in self.pairs]
        n = len(self.free)
        return np.concatenate([
            s.contact_weight * e["gaps"],
            s.penetration_weight * e["rep_depth"],
            s.penetration_weight * e["att_depth"],
            s.penetration_weight * e["geom_depth"],
            s.penetration_weight * np.maximum(0.0, self.start_clearance - e["start"]),
            s.quality_weight * e["wrench"],
            s.coupling_weight * np.asarray(coupling),
            s.palm_weight * x[n : n + 3] / max(s.palm_shift, 1e-9),
            s.palm_weight * x[n + 3 :] / max(s.palm_turn, 1e-9),
        ])  # fmt: skip

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        s = self.s
        box = np.array([s.palm_shift] * 3 + [s.palm_turn] * 3)
        return np.concatenate([self.lo, -box]), np.concatenate([self.hi, box])

    def start(self, variant: int) -> np.ndarray:
        s = self.s
        x = np.concatenate([self.q_pre[self.free], np.zeros(6)])
        if variant > 0:
            rng = np.random.default_rng(variant)
            n = len(self.free)
            x[:n] += rng.uniform(-s.start_joint_spread, s.start_joint_spread, n)
            x[n : n + 3] = rng.uniform(-s.start_shift, s.start_shift, 3)
            x[n + 3 :] = rng.uniform(-s.start_turn, s.start_turn, 3)
        lo, hi = self.bounds()
        span = hi - lo
        return np.clip(x, lo + 1e-6 * span, hi - 1e-6 * span)


def synthesise(coupled: CoupledModel, variant: int = 0, settings: ContactSettings | None = None) -> ContactGrasp:
    """Synthesise the static grasp of one seeded start on the coupled model's template.

    Args:
        coupled: the grasp type's coupled model of the template (only its hand, its
            pre-grasp and its named contact and repelled points are used; nothing is
            simulated).
        variant: the start: 0 is the pre-grasp itself, k >= 1 a start drawn with seed k.
        settings: weights, bounds and starts (default ContactSettings()).

    Returns:
        The grasp, with its contact points, gaps, penetration and wrench residual.

    Raises:
        ParameterError: for a negative variant.
    """
    settings = settings or ContactSettings()
    if isinstance(variant, bool) or not isinstance(variant, int | np.integer) or variant < 0:
        raise ParameterError(f"variant must be an integer >= 0, got {variant!r}")
    problem = _Problem(coupled, settings)
    lo, hi = problem.bounds()
    n = len(problem.free)
    x_scale = np.concatenate([np.full(n, 0.3), np.full(3, 0.01), np.full(3, 0.1)])
    budget = settings.max_evaluations // (len(lo) + 1)
    result = least_squares(problem.residuals, problem.start(int(variant)), bounds=(lo, hi), method="trf",
                           x_scale=x_scale, diff_step=1e-4, max_nfev=budget)  # fmt: skip
    x = result.x
    e = problem.evaluate(x)
    shift, turn = x[n : n + 3], x[n + 3 :]
    x_, y_, z_, w_ = Rotation.from_rotvec(turn).as_quat()  # scipy's order is (x, y, z, w)
    quat = (w_, x_, y_, z_)
    offset = Pose(tuple(shift), tuple(quat))
    return ContactGrasp(
        variant=int(variant),
        q=e["q"],
        palm_offset=offset,
        palm=coupled.palm.compose(offset),
        contact_sites=tuple(a.site for a in coupled.parts.attractions),
        contact_points=e["points"],
        contact_gaps=e["gaps"],
        penetration=float(np.max(np.concatenate([e["rep_depth"], e["att_depth"], e["geom_depth"]]), initial=0.0)),
        start_gap=float(np.min(e["start"])),
        wrench_residual=float(np.linalg.norm(e["wrench"])),
        cost=float(result.cost),
        evaluations=problem.evaluations,
    )
