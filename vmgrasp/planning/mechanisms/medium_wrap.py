"""Medium wrap on a cylinder template.

Pre-grasp: the hand approaches the cylinder from its -x side, palm facing +x, thumb
towards the cylinder's +z end, fingers along -y, straight; the thumb is opposed (THJ4
near its upper limit) so that it closes over the far side of the cylinder, and the
wrist is deviated radially so that the forearm rises behind the hand. The axis
lies ``palm_gap`` beyond the palm's skin, level with the base of the proximal
phalanges. The numbers are the grasp's pre-grasp configuration,
vmgrasp.grasps.medium_wrap.MediumWrapPregrasp.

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

from vmgrasp.grasps.medium_wrap import MediumWrapPregrasp
from vmgrasp.params import Params
from vmgrasp.planning.mechanisms.base import CORE_LINE, Core, Mechanism, MechanismParts, PreGrasp, add_terminal
from vmgrasp.planning.mechanisms.common import (
    HAND_REPELLED,
    PALM_SKIN_Y,
    WRAP_ATTRACTED,
    add_free_hinge,
    add_template_geom,
    attract,
    repulsions,
    side_approach_palm,
    terminal_starts,
)
from vmgrasp.templates import Cylinder, Template


class MediumWrap(Mechanism):
    """Cylinder -> medium wrap."""

    def pregrasp(self, template: Template, params: Params, config: MediumWrapPregrasp) -> PreGrasp:
        assert isinstance(template, Cylinder)
        axis_in_palm = np.array([config.axis_x, PALM_SKIN_Y - params.palm_gap - template.radius, config.axis_height])
        return PreGrasp(
            palm=side_approach_palm(axis_in_palm), posture=dict(config.open_posture), wrist=dict(config.wrist)
        )

    def build(self, spec, template, params, config, sites):
        assert isinstance(template, Cylinder)
        frame = template.pose
        core = Core(CORE_LINE, np.asarray(frame.position), frame.rotation[:, 2], template.radius)
        parts = MechanismParts(core=core, repulsions=repulsions(HAND_REPELLED, template.radius, params))
        half = template.height / 2
        for t in terminal_starts(WRAP_ATTRACTED, frame, template.radius, sites, params):
            body = add_terminal(spec, t.terminal, np.array([t.distance, 0.0, 0.0]), params.terminal_mass)
            slide = body.add_joint(name=f"{t.name}_axial", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1])
            slide.range = [-half, half]
            slide.limited = mujoco.mjtLimited.mjLIMITED_TRUE
            axial = float(np.clip(t.local[2], -half, half))
            slide.stiffness[0] = params.k_slide
            slide.springref = axial
            slide.damping[0] = params.c_terminal
            hinge = add_free_hinge(body, f"{t.name}_angle", [0, 0, 1], params.c_terminal * t.distance**2)
            parts.terminal_qpos[slide.name] = axial
            parts.terminal_qpos[hinge.name] = math.atan2(t.local[1], t.local[0])
            attract(spec, parts, params, t.finger, t.phalanx, t.terminal)
        add_template_geom(spec, mujoco.mjtGeom.mjGEOM_CYLINDER, [template.radius, half, 0])
        return parts
