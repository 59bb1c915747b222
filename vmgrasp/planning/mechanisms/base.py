"""What every virtual mechanism provides, and the element records it produces.

A mechanism turns a template into (1) a pre-grasp pose of the palm and an open
posture, fixed relative to the template, and (2) the virtual object and virtual
interface added to an MjSpec that already holds the virtual hand:

* repelled points: ReLU springs and dampers along the distance from a hand site to the
  template's core (its axis, centre or mid-plane);
* attracted points: each joined by a contractive tendon (rest length 0) to its own
  sliding terminal, a light body on slide/hinge joints that moves on the surface;
* grasp-specific springs, written as MuJoCo joint springs or fixed tendons.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field

import mujoco
import numpy as np

from vmgrasp.grasps.config import PregraspConfig
from vmgrasp.params import Params
from vmgrasp.poses import Pose
from vmgrasp.templates import Template

CORE_POINT, CORE_LINE, CORE_PLANE = 0, 1, 2
"""Kinds of template core a repelled point measures its distance to."""


@dataclass(frozen=True)
class PreGrasp:
    """Where the hand starts, relative to the template.

    Attributes:
        palm: the palm frame's pose in the template frame.
        posture: open posture, joint name -> angle [rad]; joints not named are at 0.
        wrist: the wrist joints' angles [rad], held for the whole motion; not named: 0.
            They place the forearm relative to the palm (the palm pose stays as given).
    """

    palm: Pose
    posture: dict[str, float]
    wrist: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class Core:
    """The template core in world coordinates and the surface's distance from it.

    Attributes:
        kind: CORE_POINT (sphere centre), CORE_LINE (cylinder axis), CORE_PLANE (box mid-plane).
        origin: a point of the core [m].
        direction: the axis (line) or the normal (plane), unit; unused for a point.
        surface: distance [m] from the core to the template surface (radius, half thickness).
    """

    kind: int
    origin: np.ndarray
    direction: np.ndarray
    surface: float

    def offset(self, points: np.ndarray) -> np.ndarray:
        """Vectors z (..., 3) from the core to ``points``: the element coordinates."""
        rel = np.asarray(points) - self.origin
        if self.kind == CORE_POINT:
            return rel
        along = rel @ self.direction
        if self.kind == CORE_LINE:
            return rel - along[..., None] * self.direction
        return along[..., None] * self.direction

    def distance(self, points: np.ndarray) -> np.ndarray:
        """|z| [m] for each point."""
        return np.linalg.norm(self.offset(points), axis=-1)


@dataclass(frozen=True)
class Repulsion:
    """One repelled point: a ReLU spring and ReLU damper on its distance to the core.

    Attributes:
        site: hand site name.
        rest: rest length z_rest [m] (surface + skin radius - squeeze).
        skin: skin radius [m] of the link around the site.
        finger: finger prefix ('ff' ... 'th', or 'palm').
    """

    site: str
    rest: float
    skin: float
    finger: str


@dataclass(frozen=True)
class Attraction:
    """One attracted point joined to its terminal by a contractive spring.

    Attributes:
        name: tendon name (also the actuator carrying the nonlinear damping).
        site: hand site name.
        terminal_site: the terminal's site name.
        finger: finger prefix.
        phalanx: 'distal', 'middle' or 'proximal'.
        stiffness: k_ij [N/m] (a native MuJoCo tendon spring, rest length 0).
        skin: skin radius [m] of the link around the site.
    """

    name: str
    site: str
    terminal_site: str
    finger: str
    phalanx: str
    stiffness: float
    skin: float


@dataclass
class MechanismParts:
    """What :meth:`Mechanism.build` added to the spec."""

    core: Core
    repulsions: list[Repulsion] = field(default_factory=list)
    attractions: list[Attraction] = field(default_factory=list)
    terminal_qpos: dict[str, float] = field(default_factory=dict)
    """Initial coordinate of every terminal joint, by joint name."""


class Mechanism(ABC):
    """A virtual mechanism for one grasp type (its registry entry names it)."""

    @abstractmethod
    def pregrasp(self, template: Template, params: Params, config: PregraspConfig) -> PreGrasp:
        """The palm pose relative to the template and the open posture, from the grasp
        type's pre-grasp configuration."""

    @abstractmethod
    def build(
        self,
        spec: mujoco.MjSpec,
        template: Template,
        params: Params,
        config: PregraspConfig,
        sites: dict[str, np.ndarray],
    ) -> MechanismParts:
        """Add the virtual object and interface to ``spec``.

        Args:
            spec: holds the virtual hand at its pre-grasp pose and a static body
                named ``template`` at the template's pose.
            template: the template.
            params: the parameters.
            config: the pre-grasp configuration.
            sites: world position [m] of every hand site in the open posture.
        """


def add_contractive(
    spec: mujoco.MjSpec,
    name: str,
    hand_site: str,
    terminal_site: str,
    stiffness: float,
    damping: float,
) -> None:
    """A contractive spring (rest length 0) from a hand site to a terminal site.

    The linear parts (stiffness k_ij, uniform damping c0) are MuJoCo's own tendon spring
    and damper, integrated implicitly; an actuator of unit gain on the same tendon
    carries the distance-dependent damping computed in the control callback.
    """
    tendon = spec.add_tendon(name=name, default=spec.find_default("contractive"))
    tendon.wrap_site(hand_site)
    tendon.wrap_site(terminal_site)
    tendon.stiffness[0] = stiffness
    tendon.damping[0] = damping
    tendon.springlength = [0.0, 0.0]
    act = spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_TENDON)
    act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
    act.gainprm[0] = 1.0
    act.biastype = mujoco.mjtBias.mjBIAS_NONE
    act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
    act.forcelimited = mujoco.mjtLimited.mjLIMITED_FALSE


def add_deadzone_spring(
    spec: mujoco.MjSpec, name: str, joint: str, lower: float, upper: float, stiffness: float
) -> None:
    """A spring on one joint that pulls only when the joint leaves [lower, upper].

    A fixed tendon with a two-value spring length is MuJoCo's native dead-band spring.
    """
    tendon = spec.add_tendon(name=name, default=spec.find_default("deadzone"))
    tendon.wrap_joint(joint, 1.0)
    tendon.stiffness[0] = stiffness
    tendon.springlength = [lower, upper]


def add_terminal(
    spec: mujoco.MjSpec, name: str, offset: np.ndarray, mass: float, quat: np.ndarray | None = None
) -> mujoco.MjsBody:
    """A sliding terminal: a body at the template origin (child of the static ``template``
    body) carrying a point mass, a marker geom and the site ``name`` at ``offset`` [m] in
    its frame. The caller adds its slide/hinge joints."""
    body = spec.body("template").add_body(name=name, childclass="terminal")
    if quat is not None:
        body.quat = np.asarray(quat, dtype=float)
    offset = np.asarray(offset, dtype=float)
    body.explicitinertial = True
    body.mass = mass
    body.ipos = offset
    body.inertia = np.full(3, mass * 1e-5)
    body.add_site(name=name, pos=offset)
    body.add_geom(pos=offset)
    return body
