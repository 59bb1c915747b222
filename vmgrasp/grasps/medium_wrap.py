"""Medium wrap of a cylinder: pre-grasp configuration and registry entry."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vmgrasp.grasps.config import PregraspConfig, number, posture
from vmgrasp.grasps.entry import GraspType, PoseAxis, SweepConfig
from vmgrasp.templates import Cylinder


@dataclass(frozen=True)
class MediumWrapPregrasp(PregraspConfig):
    """Where the open hand starts around a cylinder template (palm frame: fingers +z,
    palmar side -y, thumb +x). The axis also lies ``Params.palm_gap`` beyond the palm's skin."""

    axis_height: float = number(0.085, "m", "height of the cylinder axis along the fingers (palm z)", lo=0.0, hi=0.2)
    axis_x: float = number(0.0, "m", "cylinder centre along the palm's x axis (thumb side +)", lo=-0.05, hi=0.05)
    wrist: dict[str, float] = posture(
        {"rh_WRJ2": 0.17},
        "wrist angles held during the grasp; WRJ2 at its radial limit raises the forearm away from the table "
        "(chosen with open_posture on held-out 4 and 6 cm cylinders, docs/pregrasp.md)",
    )
    open_posture: dict[str, float] = posture(
        {"rh_THJ5": -0.7, "rh_THJ4": 1.15, "rh_THJ2": -0.5, "rh_THJ1": -0.26},
        "open hand: fingers straight, thumb opposed but swung out with its distal joints extended, so that it "
        "clears a cylinder tilted or shifted towards it",
    )


ENTRY = GraspType(
    name="medium_wrap",
    title="medium wrap (cylinder)",
    template=Cylinder,
    mechanism="vmgrasp.planning.mechanisms.medium_wrap:MediumWrap",
    pregrasp=MediumWrapPregrasp(),
    paper_params=dict(k_obj=5.0, c_max=5.0, k0=0.05, alpha=1.5, beta=0.5, c0=0.05, c1=0.1, d=0.01),
    project_params=dict(squeeze=0.03, rest_floor=0.35, k0=0.2, c_joint=4e-5, settle_speed=0.1, thumb_sync=1.0),
    project_sources={
        "k0": "closure pace (benchmarks/tuning/medium_wrap_pace.toml, 42 held-out cases): 38/42 held in 5.6 s "
        "mean simulated closure against 37/42 in 15.9 s with the paper's 0.05 N/m and the earlier c_joint 1e-4, "
        "settle_speed 0.02; k0 0.15 / 0.3 held 38/42 in 5.9 / 6.4 s",
        "c_joint": "with k0 (same held-out search): the virtual hand's joint damping made the slow end of the closure",
        "settle_speed": "with squeeze and rest_floor (benchmarks/tuning/medium_wrap_grip.toml and the objects' "
        "tuning subset): the deeper grip settles slower (6.2 s mean against 5.6 s at 0.05 rad/s), 0.1 rad/s brings "
        "it to 5.1 s; k0 and c_joint's pace search (medium_wrap_pace.toml) chose 0.05 with them",
        "squeeze": "grip search (benchmarks/tuning/medium_wrap_grip.toml, 42 held-out cases; the objects' tuning "
        "subset, benchmarks/tuning/objects/placement.toml): 30 mm with rest_floor 0.35 and settle_speed 0.1 held "
        "38/42 (as 25 mm, 0.5, 0.05 did) and 11/20 objects, 46/100 trials against 10/20, 43/100; at friction 0.7 "
        "the held-out 4 / 6 cm wraps hold 1.25 / 1.5 kg against 1.5 / 1.0 kg (benchmarks/payload.py's ladder); "
        "earlier 25 mm (medium_wrap_squeeze.toml), 15 mm, 4 mm only caged",
        "thumb_sync": "stop 36: the thumb retimed to arrive with the first of the other fingers, as the power "
        "sphere's since stop 28 (vmgrasp.retiming.thumb_synced): generated lying screwdrivers and tall standing "
        "boxes with the pipeline search's shapes and the standing boxes as guards (benchmarks/"
        "tune_wrap_thumb_sync.py) 36 of 47 held, 174 of 235 trials, against 33, 164 on the simulation's timing "
        "(0.5: 36, 171); the wrap's 42 held-out cases (benchmarks/tuning/medium_wrap_sync*.toml) 38 / 37 under "
        "lift / shake6 against 37 / 36",
        "rest_floor": "with squeeze (same searches): at 0.5 the floor capped a 7 cm template's squeeze at 22 mm, so "
        "deeper squeezes changed nothing; 0.3 held 2 kg on the 7 cm but 9/20 objects, 42/100 trials; 0.4 lost a "
        "held-out case",
    },
    sweep=SweepConfig(
        shaping_size="diameter",
        size_label="diameter",
        template_sizes=(0.03, 0.05, 0.07),
        object_sizes=tuple(float(v) for v in np.round(np.arange(0.02, 0.0801, 0.005), 4)),
        pose_axes=(
            PoseAxis("x", "translation", "along the approach (negative: towards the palm)"),
            PoseAxis("y", "translation", "tangential, along the fingers"),
            PoseAxis("tilt_x", "rotation", "about the approach axis: the cylinder's axis tilts in the palm's plane"),
        ),
    ),
)
