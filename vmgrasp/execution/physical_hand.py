"""The executed ("physical") hand: position servos with the real hand's gains and force
limits, and the J1/J2 coupling through one J0 command, as on the real Shadow Hand."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco

from vmgrasp.hand import COMMANDED_JOINTS, COUPLED_FINGERS, J0_RANGE


@dataclass(frozen=True)
class Servo:
    """A position servo: stiffness kp [N*m/rad] and force limit [N*m]."""

    kp: float
    force: float


SERVOS: dict[str, Servo] = {name: Servo(1.0, 1.0) for name in COMMANDED_JOINTS}
"""Servo of every commanded joint (kinematics page): kp 1, +-1 for most joints."""
SERVOS.update(
    {
        "rh_THJ5": Servo(0.4, 3.0),
        "rh_THJ4": Servo(1.0, 2.0),
        "rh_THJ3": Servo(0.5, 1.0),
        "rh_THJ2": Servo(1.5, 1.0),
        "rh_WRJ2": Servo(10.0, 10.0),
        "rh_WRJ1": Servo(8.0, 5.0),
        **{f"rh_{f}J0": Servo(0.5, 1.0) for f in COUPLED_FINGERS},
    }
)

COUPLING_STIFFNESS = 0.5
"""[N*m/rad] spring on J1 - J2: unobstructed, J1 and J2 move together under the J0 tendon."""
J1_LIMIT_STIFFNESS = 5.0
"""[N*m/rad] stiff one-sided spring resisting J1 > J2 (the real hand keeps J1 <= J2)."""


def add_servos(spec: mujoco.MjSpec) -> None:
    """Add the J0 tendons, the coupling springs and one position servo per commanded joint.

    J0 = J1 + J2 is a fixed tendon driven by one servo. The split between J1 and J2 is
    left to passive mechanics, as in the real hand's underactuated finger: a spring
    keeps J1 and J2 together when nothing blocks them, and a stiff one-sided spring
    keeps J1 <= J2. A plan whose J1 exceeds J2 therefore cannot be tracked as planned.
    """
    for finger in COUPLED_FINGERS:
        j0 = spec.add_tendon(name=f"rh_{finger}J0")
        j0.wrap_joint(f"rh_{finger}J1", 1.0)
        j0.wrap_joint(f"rh_{finger}J2", 1.0)
        for suffix, stiffness, band in (("couple", COUPLING_STIFFNESS, [0.0, 0.0]),
                                        ("J1_le_J2", J1_LIMIT_STIFFNESS, [-10.0, 0.0])):  # fmt: skip
            tendon = spec.add_tendon(name=f"rh_{finger}_{suffix}")
            tendon.wrap_joint(f"rh_{finger}J1", 1.0)
            tendon.wrap_joint(f"rh_{finger}J2", -1.0)
            tendon.stiffness[0] = stiffness
            tendon.springlength = band
    for name in COMMANDED_JOINTS:
        servo = SERVOS[name]
        is_j0 = name.endswith("J0")
        act = spec.add_actuator(
            name=f"servo_{name}",
            target=name,
            trntype=mujoco.mjtTrn.mjTRN_TENDON if is_j0 else mujoco.mjtTrn.mjTRN_JOINT,
        )
        act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
        act.gainprm[0] = servo.kp
        act.biastype = mujoco.mjtBias.mjBIAS_AFFINE
        act.biasprm[0] = 0.0
        act.biasprm[1] = -servo.kp
        act.biasprm[2] = 0.0
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-servo.force, servo.force]
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.ctrlrange = list(J0_RANGE) if is_j0 else list(spec.joint(name).range)
