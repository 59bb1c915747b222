"""Power sphere on a sphere template.

Pre-grasp: as for the medium wrap, the hand approaches from the template's -x side,
palm facing +x, thumb towards +z, fingers along -y; fingers straight and spread, thumb
opposed. The centre lies ``PALM_GAP`` beyond the palm's skin, in front of the proximal
phalanges.

Terminals: per attracted point, a body at the sphere centre whose x axis points at the
point's start; a first hinge about the axis closest to the palm's x (the fingers'
flexion axis) and a second, orthogonal hinge carry the terminal site one rest radius
out, so each terminal has two angular degrees of freedom on the sphere and starts far
from its gimbal's singularity. alpha = 1 closes all fingers symmetrically; weak angular
springs on the abduction joints (k_spread) keep the fingers spread and the thumb
rotated (thumb_rotation), which promotes enclosure.
"""

from __future__ import annotations

import mujoco
import numpy as np

from vmgrasp.mechanisms.base import (
    CORE_POINT,
    Attraction,
    Core,
    Mechanism,
    MechanismParts,
    PreGrasp,
    add_contractive,
    add_terminal_body,
    set_terminal_inertia,
    skin_of,
)
from vmgrasp.mechanisms.common import (
    HAND_REPELLED,
    WRAP_ATTRACTED,
    frame_quat,
    quat_from_matrix,
    repulsions,
    stiffness_for,
)
from vmgrasp.mechanisms.medium_wrap import PALM_SKIN_Y
from vmgrasp.params import Params
from vmgrasp.poses import Pose
from vmgrasp.templates import Sphere, Template

PALM_GAP = 0.015
"""Gap [m] between the palm's skin and the sphere at the start."""
CENTRE_Z = 0.08
"""Height [m] of the centre along the fingers, in the palm frame."""
CENTRE_X = 0.01
"""Offset [m] of the centre towards the thumb side, in the palm frame."""

_PALM_IN_TEMPLATE = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])


def _spread_targets(params: Params) -> dict[str, float]:
    """Rest angles [rad] of the abduction springs: outer fingers spread, thumb rotated."""
    return {
        "rh_FFJ4": -params.spread,
        "rh_MFJ4": 0.0,
        "rh_RFJ4": -params.spread,
        "rh_LFJ4": -params.spread,
        "rh_THJ5": params.thumb_rotation,
    }


class PowerSphere(Mechanism):
    """Sphere -> power sphere."""

    grasp = "power_sphere"
    template_kind = "sphere"

    def pregrasp(self, template: Template, params: Params) -> PreGrasp:
        assert isinstance(template, Sphere)
        centre = np.array([CENTRE_X, PALM_SKIN_Y - PALM_GAP - template.radius, CENTRE_Z])
        origin = -_PALM_IN_TEMPLATE @ centre
        posture = {k: v for k, v in _spread_targets(params).items() if k != "rh_THJ5"}
        posture.update({"rh_THJ4": 1.15, "rh_THJ5": -0.4})
        return PreGrasp(palm=Pose(tuple(origin), quat_from_matrix(_PALM_IN_TEMPLATE)), posture=posture)

    def build(self, spec, template, params, sites):
        assert isinstance(template, Sphere)
        centre = np.asarray(template.pose.position)
        core = Core(CORE_POINT, centre, np.zeros(3), template.radius)
        parts = MechanismParts(core=core, repulsions=repulsions(HAND_REPELLED, template.radius, params.squeeze))
        for joint, target in _spread_targets(params).items():
            j = spec.joint(joint)
            j.stiffness[0] = params.k_spread
            j.springref = target
        # the palm's x axis (fingers' flexion axis) in the template frame
        palm_x = template.pose.rotation.T @ (template.pose.rotation @ _PALM_IN_TEMPLATE[:, 0])
        for finger, phalanx in WRAP_ATTRACTED:
            site = f"rh_att_{finger}{phalanx}"
            skin = skin_of(site)
            local = template.pose.inverse().apply(sites[site])
            direction = local / np.linalg.norm(local)
            name = f"vm_{finger}{phalanx}"
            radius = template.radius + skin - params.squeeze - params.pull_depth
            body = add_terminal_body(spec, f"{name}_terminal", frame_quat(direction, palm_x), params.terminal_mass)
            for axis, label in (([0, 0, 1], "flexion"), ([0, 1, 0], "lateral")):
                hinge = body.add_joint(name=f"{name}_{label}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=axis)
                hinge.limited = mujoco.mjtLimited.mjLIMITED_FALSE
                hinge.damping[0] = params.c_terminal * radius**2
                parts.terminal_qpos[hinge.name] = 0.0
            body.add_site(name=f"{name}_terminal", pos=[radius, 0, 0])
            body.add_geom(pos=[radius, 0, 0])
            set_terminal_inertia(body, np.array([radius, 0, 0]), params.terminal_mass)
            k = stiffness_for(params, finger, phalanx)
            add_contractive(spec, name, site, f"{name}_terminal", k, params.c0)
            parts.attractions.append(Attraction(name, site, f"{name}_terminal", finger, phalanx, k, skin))
        geom = spec.body("template").add_geom(name="template_geom", default=spec.find_default("template"))
        geom.type = mujoco.mjtGeom.mjGEOM_SPHERE
        geom.size = [template.radius, 0, 0]
        return parts
