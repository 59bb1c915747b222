"""The trials of the robustness sweeps: what is planned, what it is executed on.

Three sweeps reproduce the paper's experiments (method.md, section 6) in simulation:

* size: per grasp type three template sizes, each executed on a range of object sizes,
  REPEATS times with a small seeded jitter of the object's placement (+-JITTER_MM on
  each axis, +-JITTER_DEG about the template's z) so that no outcome is the accident of
  one exact pose.
* pose: per grasp type three perturbation axes (the registry's pose_axes), the three matched objects,
  increasing perturbations both ways until the first failure. The pose error moves the
  hand, not the object: the object rests on its support at its nominal pose and the
  template the plan was made for is displaced by the inverse perturbation, so the
  object's pose *in the template's frame* is the perturbation (an upright cylinder
  stays upright on its table when the template is tilted).
* params: each stiffness and damping parameter scaled by PARAM_FACTORS on the nine
  matched objects, one at a time.
"""

from __future__ import annotations

import dataclasses
import hashlib
from dataclasses import dataclass

import numpy as np

from vmgrasp import grasps

SWEEPS = ("size", "pose", "params")

REPEATS = 3
JITTER_MM = 2.0
JITTER_DEG = 3.0

POSE_STEP = {"translation": 0.005, "rotation": 5.0}
"""Perturbation step: 0.5 cm, 5 degrees."""
POSE_MAX = {"translation": 0.06, "rotation": 90.0}
"""Largest perturbation tried."""

PARAMS_SWEPT = ("k_obj", "k0", "alpha", "beta", "c_max", "c0", "c1")
"""The stiffness (k_obj, k0, alpha, beta) and damping (c_max, c0, c1) parameters."""
PARAM_FACTORS = (0.75, 0.875, 1.125, 1.25)


@dataclass(frozen=True)
class Trial:
    """One planned motion executed on one object.

    Attributes:
        sweep: "size", "pose" or "params".
        grasp: grasp type.
        template_size: the template's shaping size [m].
        object_size: the object's shaping size [m].
        axis: pose sweep: perturbation axis name ("" otherwise).
        value: pose sweep: perturbation along the axis [m or deg].
        repeat: size sweep: repeat index.
        param: params sweep: the parameter scaled ("" otherwise).
        factor: params sweep: its scale factor (1 otherwise).
    """

    sweep: str
    grasp: str
    template_size: float
    object_size: float
    axis: str = ""
    value: float = 0.0
    repeat: int = 0
    param: str = ""
    factor: float = 1.0

    @property
    def trial_id(self) -> str:
        """A stable identifier, the key under which a finished trial is stored."""
        return (
            f"{self.sweep}/{self.grasp}/t{self.template_size:.4f}/o{self.object_size:.4f}/"
            f"{self.axis or '-'}{self.value:+.4f}/r{self.repeat}/{self.param or '-'}x{self.factor:.4f}"
        )

    @property
    def axis_kind(self) -> str:
        """ "translation" or "rotation" for a pose trial ("" otherwise)."""
        return grasps.get(self.grasp).sweep.axis(self.axis).kind if self.axis else ""

    def jitter(self, seed: int) -> tuple[tuple[float, float, float], tuple[tuple[str, float], ...]]:
        """The seeded placement jitter of a size-sweep repeat: offset [m] and rotation [deg]."""
        if self.sweep != "size":
            return (0.0, 0.0, 0.0), ()
        digest = hashlib.sha256(f"{seed}/{self.trial_id}".encode()).digest()
        rng = np.random.default_rng(int.from_bytes(digest[:8], "little"))
        offset = tuple(float(v) for v in rng.uniform(-JITTER_MM, JITTER_MM, 3) / 1000)
        return offset, (("z", float(rng.uniform(-JITTER_DEG, JITTER_DEG))),)

    def overrides(self) -> dict[str, float]:
        """Parameter overrides of the plan (params sweep)."""
        return {}

    def to_row(self) -> dict[str, object]:
        """The trial's inputs as table columns."""
        return {"trial_id": self.trial_id, **dataclasses.asdict(self)}


def size_trials(grasp_names: tuple[str, ...], quick: bool = False) -> list[Trial]:
    """The size sweep's trials."""
    out = []
    for grasp in grasp_names:
        config = grasps.get(grasp).sweep
        sizes = config.template_sizes[1:2] if quick else config.template_sizes
        for t in sizes:
            objects = config.object_sizes
            if quick:
                step = objects[1] - objects[0]
                objects = (round(t - 2 * step, 4), round(t, 4), round(t + 2 * step, 4))
            for o in objects:
                for r in range(1 if quick else REPEATS):
                    out.append(Trial("size", grasp, t, float(o), repeat=r))
    return out


def pose_values(kind: str, quick: bool = False) -> list[float]:
    """Perturbation magnitudes of one direction, increasing, without zero."""
    step, top = POSE_STEP[kind], POSE_MAX[kind]
    n = 1 if quick else int(round(top / step))
    return [round(step * (k + 1), 6) for k in range(n)]


def pose_series(grasp_names: tuple[str, ...], quick: bool = False) -> list[tuple[Trial, list[Trial]]]:
    """The pose sweep as series: per (grasp, object, axis) the zero trial and, per
    direction, the trials of increasing magnitude (run in order until the first failure)."""
    out = []
    for grasp in grasp_names:
        config = grasps.get(grasp).sweep
        sizes = config.template_sizes[1:2] if quick else config.template_sizes
        axes = config.pose_axes[:1] if quick else config.pose_axes
        for size in sizes:
            for axis in axes:
                zero = Trial("pose", grasp, size, size, axis=axis.name, value=0.0)
                for sign in (1.0, -1.0):
                    steps = [
                        Trial("pose", grasp, size, size, axis=axis.name, value=sign * v)
                        for v in pose_values(axis.kind, quick)
                    ]
                    out.append((zero, steps))
    return out


@dataclass(frozen=True)
class ParamsTrial(Trial):
    """A params-sweep trial (its plan uses the scaled parameter)."""

    def overrides(self) -> dict[str, float]:
        base = getattr(grasps.get(self.grasp).default_params(), self.param)
        return {self.param: base * self.factor}


def params_trials(grasp_names: tuple[str, ...], quick: bool = False) -> list[Trial]:
    """The params sweep's trials."""
    out: list[Trial] = []
    for grasp in grasp_names:
        template_sizes = grasps.get(grasp).sweep.template_sizes
        sizes = template_sizes[1:2] if quick else template_sizes
        params = PARAMS_SWEPT[:1] if quick else PARAMS_SWEPT
        factors = PARAM_FACTORS[-1:] if quick else PARAM_FACTORS
        for size in sizes:
            for param in params:
                for factor in factors:
                    out.append(ParamsTrial("params", grasp, size, size, param=param, factor=factor))
    return out


def check_grasps(grasp_names: tuple[str, ...]) -> tuple[str, ...]:
    """Validate grasp type names.

    Raises:
        UnknownNameError: for an unknown name.
    """
    for g in grasp_names:
        grasps.get(g)
    return grasp_names
