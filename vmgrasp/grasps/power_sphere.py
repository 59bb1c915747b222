"""Power sphere grasp of a sphere: pre-grasp configuration and registry entry."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vmgrasp.grasps.config import PregraspConfig, number, posture
from vmgrasp.grasps.entry import GraspType, PoseAxis, SweepConfig
from vmgrasp.templates import Sphere


@dataclass(frozen=True)
class PowerSpherePregrasp(PregraspConfig):
    """Where the open hand starts around a sphere template (palm frame: fingers +z,
    palmar side -y, thumb +x). The centre also lies ``Params.palm_gap`` beyond the palm's
    skin; the outer fingers start spread at ``Params.spread``."""

    centre_height: float = number(0.08, "m", "height of the centre along the fingers (palm z)", lo=0.0, hi=0.2)
    centre_x: float = number(
        0.02, "m", "centre towards the thumb side (palm x); 1 -> 2 cm chosen on held-out 6-8 cm templates",
        lo=-0.05, hi=0.05,
    )  # fmt: skip
    open_posture: dict[str, float] = posture(
        {"rh_THJ4": 1.15, "rh_THJ5": -0.4},
        "open thumb: opposed (THJ4) and rotated back (THJ5); the abduction joints start at their spring rests",
    )


ENTRY = GraspType(
    name="power_sphere",
    title="power sphere (sphere)",
    template=Sphere,
    mechanism="vmgrasp.planning.mechanisms.power_sphere:PowerSphere",
    pregrasp=PowerSpherePregrasp(),
    paper_params=dict(k_obj=5.0, c_max=5.0, k0=0.05, alpha=1.0, beta=0.1, c0=0.15, c1=0.2, d=0.01),
    project_params=dict(squeeze=0.02, palm_gap=0.012, spread=0.2, thumb_rotation=0.9, c0=0.075, c_joint=4e-5,
                        settle_speed=0.05, pace_floor=1.0, final_hold=2.0, thumb_sync=1.0),  # fmt: skip
    project_sources={
        "c0": "closure pace (benchmarks/tuning/power_sphere_pace.toml, 168 held-out cases): 142/168 held in 9.2 s "
        "mean simulated closure against 132/168 in 20.0 s with the paper's 0.15 N*s/m and the earlier c_joint 1e-4, "
        "settle_speed 0.02; a stiffer pull (k0 0.15-0.2) closed in 6.8-7.0 s but held 136-139/168",
        "c_joint": "with c0 (same held-out search): lighter joint and contractive damping together",
        "settle_speed": "with c0 (same held-out search)",
        "pace_floor": "closure pace (stop 23; held-out cases: power_sphere_pace.toml under lift, its 168 cases under "
        "shake6 (power_sphere_pace_shake6.toml) and 96 farther ones (power_sphere_pace_far.toml)): with final_hold, "
        "306 of 432 held in 5.1 s mean against 306 in 9.2 s unpaced; paced without the hold 304 in 3.1 s "
        "(0.5 / 0.75 rad/s: 302 / 301 in 5.0 / 3.8 s)",
        "final_hold": "with pace_floor (same searches): 2 s held 306 of 432, 1 s 304, 0.5 s 303, none 304; the "
        "paced closure ends sooner and the servos need the time to reach the final posture",
        "squeeze": "held-out 6 and 8 cm spheres, smaller and displaced: 16/22 held at 20 mm, 10 at 15 mm, "
        "14 at 25-30 mm",
        "palm_gap": "held-out 6 and 8 cm templates: 28/28 size and pose cases held against 24/28 at 15 mm",
        "spread": "stop 27, held-out searches benchmarks/tuning/power_sphere_spread*.toml (the 168 cases under lift "
        "and shake6, the 96 farther ones): 0.2 rad held 311 of 432 against 304 at the earlier 0.35 (lift 139 "
        "against 141, shake6 127 against 121); 0.15 rad and less held up to 321 but let the closure push the free "
        "matched 5 and 7 cm spheres out of the hand (benchmarks/closure_displacement.py), so the closest spread "
        "that keeps them was taken; payload at friction 0.7 (benchmarks/payload.py --held-out): 6 / 8 cm spheres "
        "0.8 / 0.6 kg against 0.6 / 0.3 kg. Before: with centre_x and thumb_rotation, held-out 6/6.5/7.5/8 cm "
        "templates: 27/28 held against 21/28 at 0.35",
        "thumb_rotation": "with centre_x and spread (same held-out search)",
        "thumb_sync": "stop 28: the simulated thumb reaches the ball 1.2-1.9 s before the other fingers and, "
        "executed, pushes a ball that nothing else holds yet; retimed to arrive with the first of them "
        "(vmgrasp.retiming.thumb_synced), the free matched 5 / 7 / 9 cm spheres end 1.3 / 0.8 / 0.5 cm from "
        "their start (the 9 cm was pushed 34 cm out of the hand) and synthetic balls on a table "
        "(3.5-11 cm, 65 trials) are held in 52 trials against 33; the objects' tuning subset 10/20, 49/100 "
        "against 9/20, 44/100 (0.5: 10/20, 50/100, synthetic balls 42); the bead-stand held-out searches "
        "benchmarks/tuning/power_sphere_sync*.toml 305 of 432 against 311 (0.5: 306, 0.8: 302); held-out "
        "payload at friction 0.7 / 1.0, 8 cm sphere: 0.8 / 1.0 kg against 0.6 / 0.8",
    },
    sweep=SweepConfig(
        shaping_size="diameter",
        size_label="diameter",
        template_sizes=(0.05, 0.07, 0.09),
        object_sizes=tuple(float(v) for v in np.round(np.arange(0.04, 0.1001, 0.005), 4)),
        pose_axes=(
            PoseAxis("x", "translation", "along the approach (negative: towards the palm)"),
            PoseAxis("y", "translation", "along the fingers"),
            PoseAxis("z", "translation", "towards the thumb"),
        ),
    ),
)
