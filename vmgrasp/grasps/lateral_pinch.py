"""Lateral pinch of a flat box: pre-grasp configuration and registry entry."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vmgrasp.grasps.config import PregraspConfig, grid, number, numbers, posture
from vmgrasp.grasps.entry import GraspType, PoseAxis, SweepConfig
from vmgrasp.templates import FlatBox


@dataclass(frozen=True)
class LateralPinchPregrasp(PregraspConfig):
    """Where the open hand starts around a flat-box template (palm frame: fingers +z,
    palmar side -y, thumb +x; the box's normal is the palm's x axis, its width runs along
    the fingers, its length points away from the palm). Chosen on held-out boxes
    (benchmarks/tuning/, docs/pregrasp.md)."""

    face_gap: float = number(
        0.008, "m", "gap between the index's radial skin and the box's -z face; about what the index can close",
        lo=0.0, hi=0.03,
    )  # fmt: skip
    edge_y: float = number(-0.04, "m", "the box's near edge, in front of the palm frame (palm y)", lo=-0.2, hi=0.0)
    inner_z: float = number(0.055, "m", "the box's inner width edge along the fingers (palm z)", lo=0.0, hi=0.2)
    pinch_point: tuple[float, float] = numbers(
        (-0.045, 0.085), "m", "(y, z) in the palm frame of the pinch point under the index's middle phalanx"
    )
    thumb_clearance: float = number(
        0.0105, "m", "least clearance of the open thumb above the +z face: a box 1 cm nearer the thumb starts clear",
        lo=0.0, hi=0.05,
    )  # fmt: skip
    index_posture: dict[str, float] = posture(
        {"rh_FFJ3": 1.5, "rh_FFJ2": 1.0, "rh_FFJ1": 1.0},
        "open index, curled under the near edge, near the posture every pinch plan ends in",
    )
    curled_posture: dict[str, float] = posture(
        {f"rh_{f}J{j}": v for f in ("MF", "RF", "LF") for j, v in ((3, 1.5), (2, 1.25), (1, 1.25))},
        "middle, ring and little fingers curled out of the way",
    )
    thumb_grid: dict[str, tuple[float, ...]] = grid(
        {
            "rh_THJ4": tuple(float(v) for v in np.round(np.arange(0.0, 1.2201, 0.1), 3)),
            "rh_THJ5": tuple(float(v) for v in np.round(np.arange(-1.04, 0.41, 0.1), 3)),
            "rh_THJ2": (-0.5, -0.25, 0.0, 0.25, 0.5),
            "rh_THJ1": (0.0, 0.25, 0.5),
        },
        "open thumb postures searched: the one that clears the box by thumb_clearance with its pad closest to "
        "the pinch point; THJ5 stays below 0.4 (beyond, the thumb comes down from the box's far side)",
    )


ENTRY = GraspType(
    name="lateral_pinch",
    title="lateral pinch (box)",
    template=FlatBox,
    mechanism="vmgrasp.planning.mechanisms.lateral_pinch:LateralPinch",
    pregrasp=LateralPinchPregrasp(),
    paper_params=dict(k_obj=5.0, c_max=5.0, k0=0.1, alpha=1.0, beta=1.0, c0=0.05, c1=0.1, d=0.005),
    project_params=dict(squeeze=0.012, k0=0.05, c_joint=4e-5, settle_speed=0.05),
    project_sources={
        "k0": "closure pace (benchmarks/tuning/lateral_pinch_pace.toml, 144 held-out cases): 129/144 held in 3.9 s "
        "mean simulated closure against 126/144 in 10.8 s with the paper's 0.1 N/m and the earlier c_joint 1e-4, "
        "settle_speed 0.02; stiffer pulls (0.15-0.2 N/m) held 98-106/144",
        "c_joint": "with k0 (same held-out search): the virtual hand's joint damping made the slow end of the closure",
        "settle_speed": "with k0 (same held-out search)",
        "squeeze": "chosen by lifting the matched boxes; above about 11 mm the rest-length cap decides on boxes "
        "up to 2.5 cm",
    },
    sweep=SweepConfig(
        shaping_size="thickness",
        size_label="thickness",
        template_sizes=(0.01, 0.02, 0.03),
        object_sizes=tuple(float(v) for v in np.round(np.arange(0.005, 0.0351, 0.005), 4)),
        pose_axes=(
            PoseAxis("z", "translation", "along the face normal (negative: towards the index)"),
            PoseAxis("x", "translation", "in the face plane, along the fingers"),
            PoseAxis("yaw_z", "rotation", "about the face normal"),
        ),
    ),
)
