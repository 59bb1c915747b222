"""The Shadow Hand model: names, the files it comes from, and the J0 coupling facts."""

from __future__ import annotations

import mujoco
import numpy as np

from vmgrasp.poses import Pose, quat_from_axis_angle
from vmgrasp.resources import hand_model_path

HAND_NAME = "shadow_hand_right"
PREFIX = "rh_"
ROOT_BODY = "rh_forearm"
PALM_BODY = "rh_palm"

FINGERS = ("ff", "mf", "rf", "lf", "th")
"""Finger prefixes: first (index), middle, ring, little, thumb."""

JOINT_NAMES: tuple[str, ...] = (
    "rh_WRJ2", "rh_WRJ1",
    "rh_FFJ4", "rh_FFJ3", "rh_FFJ2", "rh_FFJ1",
    "rh_MFJ4", "rh_MFJ3", "rh_MFJ2", "rh_MFJ1",
    "rh_RFJ4", "rh_RFJ3", "rh_RFJ2", "rh_RFJ1",
    "rh_LFJ5", "rh_LFJ4", "rh_LFJ3", "rh_LFJ2", "rh_LFJ1",
    "rh_THJ5", "rh_THJ4", "rh_THJ3", "rh_THJ2", "rh_THJ1",
)  # fmt: skip
"""All 24 joints, in the model's order (wrist, then FF, MF, RF, LF, TH)."""

WRIST_JOINTS = ("rh_WRJ2", "rh_WRJ1")

COUPLED_FINGERS = ("FF", "MF", "RF", "LF")
"""Fingers whose J1 and J2 the real hand drives together as J0 = J1 + J2."""

J0_RANGE = (0.0, 3.1415)
"""Range [rad] of the commanded J0 = J1 + J2."""

COMMANDED_JOINTS: tuple[str, ...] = tuple(
    n for n in JOINT_NAMES if not any(n in (f"rh_{f}J1", f"rh_{f}J2") for f in COUPLED_FINGERS)
) + tuple(f"rh_{f}J0" for f in COUPLED_FINGERS)
"""The real hand's 20 commands: the two wrist joints, J4 and J3 (and LFJ5) of each
finger, the thumb's five joints, and J0 = J1 + J2 of each coupled finger."""

SKIN_RADIUS = {
    "proximal": 0.009,
    "middle": 0.009,
    "distal": 0.0085,
    "tip": 0.0085,
    "thproximal": 0.0105,
    "thmiddle": 0.009,
    "thdistal": 0.0095,
    "thtip": 0.0095,
}
"""Radius [m] of the link's skin around each kind of attracted/repelled site."""


def attracted_site(finger: str, phalanx: str) -> str:
    """Name of the attracted point on ``finger`` ('ff' ... 'th'), ``phalanx`` ('distal' ...)."""
    return f"rh_att_{finger}{phalanx}"


def repelled_site(finger: str, part: str) -> str:
    """Name of a repelled point, e.g. ``repelled_site('ff', 'tip')``."""
    return f"rh_rep_{finger}{part}"


def skin_radius_of(site: str) -> float:
    """Radius [m] of the link's skin around an attracted or repelled site, by its name."""
    part = site.removeprefix("rh_att_").removeprefix("rh_rep_")
    if part.startswith("th"):
        return SKIN_RADIUS.get(part, 0.0095)
    for key in ("proximal", "middle", "distal", "tip"):
        if part.endswith(key):
            return SKIN_RADIUS[key]
    return 0.009


def load_hand_spec() -> mujoco.MjSpec:
    """A fresh MjSpec of the right hand (every call parses the file again)."""
    spec = mujoco.MjSpec.from_file(str(hand_model_path()))
    spec.compiler.degree = False
    return spec


WRIST_AXES = {"rh_WRJ2": ("rh_wrist", (0.0, 1.0, 0.0)), "rh_WRJ1": (PALM_BODY, (1.0, 0.0, 0.0))}
"""Each wrist joint's body and axis (in that body's frame, through its origin), as in the model."""


def wrist_rotation(name: str, angle: float) -> Pose:
    """The rotation a wrist joint at ``angle`` [rad] adds to its body's frame."""
    return Pose((0.0, 0.0, 0.0), tuple(quat_from_axis_angle(WRIST_AXES[name][1], angle)))


def _wrist_body_in_parent(spec: mujoco.MjSpec, name: str, angle: float) -> Pose:
    """Pose of wrist joint ``name``'s body in its parent's frame, the joint at ``angle`` [rad]."""
    body = spec.body(WRIST_AXES[name][0])
    return Pose(tuple(body.pos), tuple(body.quat)).compose(wrist_rotation(name, angle))


def forearm_pose_for_palm(spec: mujoco.MjSpec, palm: Pose, wrist: dict[str, float] | None = None) -> Pose:
    """Pose of the hand's root (forearm) that puts the palm frame at ``palm`` with the
    wrist joints at ``wrist`` (joint name -> angle [rad]; zero when not named)."""
    wrist = wrist or {}
    palm_in_forearm = _wrist_body_in_parent(spec, "rh_WRJ2", wrist.get("rh_WRJ2", 0.0)).compose(
        _wrist_body_in_parent(spec, "rh_WRJ1", wrist.get("rh_WRJ1", 0.0))
    )
    return palm.compose(palm_in_forearm.inverse())


def place_hand(spec: mujoco.MjSpec, palm: Pose, wrist: dict[str, float] | None = None) -> Pose:
    """Move the hand's root in ``spec`` so that the palm frame is at ``palm`` with the wrist
    joints at ``wrist`` [rad]; return the root's pose."""
    forearm = forearm_pose_for_palm(spec, palm, wrist)
    root = spec.body(ROOT_BODY)
    root.pos = np.asarray(forearm.position)
    root.quat = np.asarray(forearm.quaternion)
    return forearm


def lock_wrist(spec: mujoco.MjSpec, wrist: dict[str, float]) -> None:
    """Delete the wrist joints from ``spec``, baking their angles [rad] into the bodies."""
    for name, (body_name, _) in WRIST_AXES.items():
        spec.body(body_name).quat = np.asarray(_wrist_body_in_parent(spec, name, wrist.get(name, 0.0)).quaternion)
        spec.delete(spec.joint(name))


def j0_columns(joint_names: tuple[str, ...] | list[str], q: np.ndarray) -> dict[str, np.ndarray]:
    """The commanded J0 = J1 + J2 [rad] of each coupled finger, over the rows of ``q``."""
    index = {n: i for i, n in enumerate(joint_names)}
    q = np.asarray(q)
    return {f"rh_{f}J0": q[:, index[f"rh_{f}J1"]] + q[:, index[f"rh_{f}J2"]] for f in COUPLED_FINGERS}
