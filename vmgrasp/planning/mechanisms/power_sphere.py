"""Power sphere on a sphere template.

Pre-grasp: as for the medium wrap, the hand approaches from the template's -x side,
palm facing +x, thumb towards +z, fingers along -y; fingers straight and spread, thumb
opposed. The centre lies ``palm_gap`` beyond the palm's skin, in front of the proximal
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

from vmgrasp.grasps.power_sphere import PowerSpherePregrasp
from vmgrasp.params import Params
from vmgrasp.planning.mechanisms.base import CORE_POINT, Core, Mechanism, MechanismParts, PreGrasp, add_terminal
from vmgrasp.planning.mechanisms.common import (
    HAND_REPELLED,
    PALM_SKIN_Y,
    SIDE_APPROACH,
    WRAP_ATTRACTED,
    add_free_hinge,
    add_template_geom,
    attract,
    frame_quat,
    repulsions,
    side_approach_palm,
    terminal_starts,
)
from vmgrasp.templates import Sphere, Template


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

    def pregrasp(self, template: Template, params: Params, config: PowerSpherePregrasp) -> PreGrasp:
        assert isinstance(template, Sphere)
        centre = np.array([config.centre_x, PALM_SKIN_Y - params.palm_gap - template.radius, config.centre_height])
        posture = {k: v for k, v in _spread_targets(params).items() if k != "rh_THJ5"}
        posture.update(config.open_posture)
        return PreGrasp(palm=side_approach_palm(centre), posture=posture)

    def build(self, spec, template, params, config, sites):
        assert isinstance(template, Sphere)
        core = Core(CORE_POINT, np.asarray(template.pose.position), np.zeros(3), template.radius)
        parts = MechanismParts(core=core, repulsions=repulsions(HAND_REPELLED, template.radius, params))
        for joint, target in _spread_targets(params).items():
            j = spec.joint(joint)
            j.stiffness[0] = params.k_spread
            j.springref = target
        flexion_axis = SIDE_APPROACH[:, 0]  # the palm's x axis in the template frame
        for t in terminal_starts(WRAP_ATTRACTED, template.pose, template.radius, sites, params):
            quat = frame_quat(t.local / np.linalg.norm(t.local), flexion_axis)
            body = add_terminal(spec, t.terminal, np.array([t.distance, 0.0, 0.0]), params.terminal_mass, quat)
            for axis, label in (([0, 0, 1], "flexion"), ([0, 1, 0], "lateral")):
                hinge = add_free_hinge(body, f"{t.name}_{label}", axis, params.c_terminal * t.distance**2)
                parts.terminal_qpos[hinge.name] = 0.0
            attract(spec, parts, params, t.finger, t.phalanx, t.terminal)
        add_template_geom(spec, mujoco.mjtGeom.mjGEOM_SPHERE, [template.radius, 0, 0])
        return parts
