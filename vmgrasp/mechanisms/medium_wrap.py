"""Medium wrap on a cylinder template.

Pre-grasp: the hand approaches the cylinder from its -x side, palm facing +x, thumb
towards the cylinder's +z end, fingers along -y, straight; the thumb is opposed (THJ4
near its upper limit) so that it closes over the far side of the cylinder. The axis
lies ``PALM_GAP`` beyond the palm's skin, level with the base of the proximal
phalanges.

Terminals: per attracted point, a body on the cylinder axis with a slide joint along the
axis and a hinge about it, carrying the terminal site one rest radius out. A weak
spring (k_slide) pulls each terminal back to its axial start. alpha > 1 makes the
thumb and index springs the stiffest, so a thumb-index pinch forms before the hand
encloses the cylinder.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from vmgrasp.mechanisms.base import (
    CORE_LINE,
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
from vmgrasp.mechanisms.common import HAND_REPELLED, WRAP_ATTRACTED, quat_from_matrix, repulsions, stiffness_for
from vmgrasp.params import Params
from vmgrasp.poses import Pose
from vmgrasp.templates import Cylinder, Template

PALM_SKIN_Y = -0.012
"""y [m] of the palm's palmar skin in the palm frame."""
PALM_GAP = 0.015
"""Gap [m] between the palm's skin and the cylinder surface at the start."""
AXIS_Z = 0.085
"""Height [m] of the cylinder axis along the fingers, in the palm frame."""
AXIS_X = 0.0
"""Position [m] of the cylinder's centre along the palm's x axis (thumb side +)."""

OPEN_POSTURE = {
    "rh_THJ5": -0.4,
    "rh_THJ4": 1.15,
    "rh_THJ2": 0.0,
    "rh_THJ1": 0.0,
}

# Palm axes expressed in the template frame: x_palm = z_t, y_palm = -x_t, z_palm = -y_t.
_PALM_IN_TEMPLATE = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])


class MediumWrap(Mechanism):
    """Cylinder -> medium wrap."""

    grasp = "medium_wrap"
    template_kind = "cylinder"

    def pregrasp(self, template: Template, params: Params) -> PreGrasp:
        assert isinstance(template, Cylinder)
        axis_in_palm = np.array([AXIS_X, PALM_SKIN_Y - PALM_GAP - template.radius, AXIS_Z])
        origin = -_PALM_IN_TEMPLATE @ axis_in_palm
        return PreGrasp(palm=Pose(tuple(origin), quat_from_matrix(_PALM_IN_TEMPLATE)), posture=dict(OPEN_POSTURE))

    def build(self, spec, template, params, sites):
        assert isinstance(template, Cylinder)
        frame = template.pose
        axis = frame.rotation[:, 2]
        core = Core(CORE_LINE, np.asarray(frame.position), axis, template.radius)
        parts = MechanismParts(core=core, repulsions=repulsions(HAND_REPELLED, template.radius, params.squeeze))
        half = template.height / 2
        for finger, phalanx in WRAP_ATTRACTED:
            site = f"rh_att_{finger}{phalanx}"
            skin = skin_of(site)
            local = frame.inverse().apply(sites[site])
            name = f"vm_{finger}{phalanx}"
            radius = template.radius + skin - params.squeeze - params.pull_depth
            body = add_terminal_body(spec, f"{name}_terminal", None, params.terminal_mass)
            slide = body.add_joint(name=f"{name}_axial", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1])
            slide.range = [-half, half]
            slide.limited = mujoco.mjtLimited.mjLIMITED_TRUE
            axial = float(np.clip(local[2], -half, half))
            slide.stiffness[0] = params.k_slide
            slide.springref = axial
            slide.damping[0] = params.c_terminal
            hinge = body.add_joint(name=f"{name}_angle", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1])
            hinge.limited = mujoco.mjtLimited.mjLIMITED_FALSE
            hinge.damping[0] = params.c_terminal * radius**2
            body.add_site(name=f"{name}_terminal", pos=[radius, 0, 0])
            body.add_geom(pos=[radius, 0, 0])
            set_terminal_inertia(body, np.array([radius, 0, 0]), params.terminal_mass)
            parts.terminal_qpos[slide.name] = axial
            parts.terminal_qpos[hinge.name] = math.atan2(local[1], local[0])
            k = stiffness_for(params, finger, phalanx)
            add_contractive(spec, name, site, f"{name}_terminal", k, params.c0)
            parts.attractions.append(Attraction(name, site, f"{name}_terminal", finger, phalanx, k, skin))
        geom = spec.body("template").add_geom(name="template_geom", default=spec.find_default("template"))
        geom.type = mujoco.mjtGeom.mjGEOM_CYLINDER
        geom.size = [template.radius, half, 0]
        return parts
