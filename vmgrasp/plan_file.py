"""The Plan: a planned closing motion, and its JSON file format ``vmgrasp.plan/1``."""

from __future__ import annotations

import functools
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from vmgrasp.atomic import write_json_atomic
from vmgrasp.diagnostics import Diagnostics
from vmgrasp.errors import PlanFileError, VmgraspError
from vmgrasp.hand import COMMANDED_JOINTS, HAND_NAME, JOINT_NAMES, WRIST_JOINTS, j0_columns
from vmgrasp.params import Params
from vmgrasp.plan_schema import MAX_FILE_BYTES, MAX_JOINT_ANGLE, MAX_VARIANT, PLAN_SCHEMA
from vmgrasp.poses import Pose
from vmgrasp.templates import Template

FORMAT = "vmgrasp.plan/1"

"""The plan file format this version writes and reads."""

PLANNERS = ("vmc", "interp", "contact")
"""What can make a plan's q(t): the virtual-mechanism closure, its straight-interpolation
ablation (vmgrasp.planning.interp), and the contact-point baseline
(vmgrasp.planning.contact)."""


@dataclass(frozen=True, eq=False)
class Plan:
    """A planned closing motion.

    Attributes:
        hand: hand model name.
        grasp: grasp type.
        template: the template it was planned for, with its pose.
        palm_pose: pose of the palm frame in the world at the start (held fixed).
        joint_names: the 24 joints, columns of ``q``.
        times: sample times [s], shape (T,), from 0.
        q: joint positions [rad], shape (T, 24).
        params: the parameters used.
        diagnostics: measurements of the planning simulation (its times are the plan's:
            paced where ``params.pace_floor`` is set).
        pregrasp: the pre-grasp configuration it was planned with (its JSON form, field
            name -> value; see vmgrasp.grasps), or None for files written before it was
            recorded.
        planner: what made q(t) (PLANNERS): "vmc", the virtual-mechanism closure (files
            written before this field was recorded are "vmc"); "interp", the ablation that
            reaches the VMC plan's final posture by straight joint-space interpolation;
            "contact", the contact-point baseline (a synthesised static grasp executed
            through its outer, grasp and inner postures).
        variant: which of the contact-point baseline's seeded starts made the grasp
            (0 for the other planners).
    """

    hand: str
    grasp: str
    template: Template
    palm_pose: Pose
    joint_names: tuple[str, ...]
    times: np.ndarray
    q: np.ndarray
    params: Params
    diagnostics: Diagnostics
    pregrasp: dict[str, Any] | None = None
    planner: str = "vmc"
    variant: int = 0

    def j0(self) -> dict[str, np.ndarray]:
        """J0 = J1 + J2 [rad] per coupled finger, the real hand's commands."""
        return j0_columns(self.joint_names, self.q)

    def commanded(self) -> tuple[tuple[str, ...], np.ndarray]:
        """The real hand's commands over time: names (J3/J4/J0 per finger, thumb, wrist)
        and positions [rad], shape (T, len(names))."""
        index = {n: i for i, n in enumerate(self.joint_names)}
        j0 = self.j0()
        cols = [j0[n] if n in j0 else self.q[:, index[n]] for n in COMMANDED_JOINTS]
        return COMMANDED_JOINTS, np.column_stack(cols)

    def wrist(self) -> dict[str, float]:
        """The wrist joints' angles [rad] at the start; they place the forearm behind the palm."""
        index = {n: i for i, n in enumerate(self.joint_names)}
        return {n: float(self.q[0, index[n]]) for n in WRIST_JOINTS}

    def final_posture(self) -> dict[str, float]:
        """The last sample, by joint name [rad]."""
        return dict(zip(self.joint_names, map(float, self.q[-1]), strict=True))

    def to_dict(self) -> dict[str, Any]:
        """The file's JSON object."""
        import mujoco

        from vmgrasp import __version__

        names, commands = self.commanded()
        return {
            "format": FORMAT,
            "vmgrasp_version": __version__,
            "mujoco_version": mujoco.__version__,
            "hand": self.hand,
            "grasp": self.grasp,
            "planner": self.planner,
            **({"variant": self.variant} if self.planner == "contact" else {}),
            "template": self.template.to_dict(),
            "palm_pose": {"position": list(self.palm_pose.position), "quaternion": list(self.palm_pose.quaternion)},
            "joint_names": list(self.joint_names),
            "times": [round(float(t), 9) for t in self.times],
            "positions": np.round(self.q, 9).tolist(),
            "controller": {
                "note": "commands of the real hand: J0 = J1 + J2 for FF, MF, RF, LF",
                "joint_names": list(names),
                "positions": np.round(commands, 9).tolist(),
            },
            "params": self.params.to_dict(),
            **({} if self.pregrasp is None else {"pregrasp": self.pregrasp}),
            "diagnostics": self.diagnostics.to_dict(),
        }

    def save(self, path: str | Path) -> Path:
        """Write the plan as JSON, atomically (a temporary file renamed into place)."""
        return write_json_atomic(path, self.to_dict())

    @staticmethod
    def load(path: str | Path) -> Plan:
        """Read and validate a plan file.

        Raises:
            PlanFileError: naming the first problem found.
        """
        path = Path(path)
        try:
            if path.is_dir():
                raise PlanFileError(f"{path} is a folder, not a plan file")
            if path.stat().st_size > MAX_FILE_BYTES:
                raise PlanFileError(f"{path} is larger than a plan file can be ({MAX_FILE_BYTES // 2**20} MB)")
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise PlanFileError(f"cannot read plan file {path}: {exc.strerror}") from None
        except UnicodeDecodeError:
            raise PlanFileError(f"{path} is not a plan file: not UTF-8 text") from None
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise PlanFileError(f"{path} is not a plan file: invalid JSON ({exc.msg} at line {exc.lineno})") from None
        except RecursionError:
            raise PlanFileError(f"{path} is not a plan file: JSON nested too deeply") from None
        return Plan.from_dict(data, source=str(path))

    @staticmethod
    def from_dict(data: Any, source: str = "plan") -> Plan:
        """Validate a decoded plan file.

        Raises:
            PlanFileError: naming the first problem found.
        """

        def fail(msg: str) -> PlanFileError:
            return PlanFileError(f"{source}: {msg}")

        if not isinstance(data, dict):
            raise fail("the top level must be a JSON object")
        if data.get("format") != FORMAT:
            raise fail(f"format must be {FORMAT!r}, got {_short(data.get('format'))}")
        for key in ("hand", "grasp", "template", "palm_pose", "joint_names", "times", "positions", "params"):
            if key not in data:
                raise fail(f"missing field {key!r}")
        problem = _schema_problem(data)
        if problem is not None:
            raise fail(problem)
        if data["hand"] != HAND_NAME:
            raise fail(f"hand must be {HAND_NAME!r}, got {data['hand']!r}")
        if not isinstance(data["grasp"], str) or not data["grasp"]:
            raise fail(f"grasp must be a grasp type's name, got {data['grasp']!r}")
        planner = data.get("planner", "vmc")
        if planner not in PLANNERS:
            raise fail(f"planner must be one of {', '.join(PLANNERS)}, got {_short(planner)}")
        variant = data.get("variant", 0)
        if isinstance(variant, bool) or not isinstance(variant, int) or not 0 <= variant <= MAX_VARIANT:
            raise fail(f"variant must be an integer from 0 to {MAX_VARIANT}, got {_short(variant)}")
        if variant and planner != "contact":
            raise fail(f"variant is a contact-point plan's; a {planner} plan has none (got {variant})")
        pregrasp = data.get("pregrasp")
        if pregrasp is not None and not isinstance(pregrasp, dict):
            raise fail("pregrasp must be an object (field name -> value)")
        if list(data["joint_names"]) != list(JOINT_NAMES):
            raise fail("joint_names must be the hand's 24 joints in order")
        try:
            template = Template.from_dict(data["template"])
            pose = Pose(tuple(data["palm_pose"]["position"]), tuple(data["palm_pose"]["quaternion"]))
            params = Params(**data["params"])
        except VmgraspError as exc:
            raise fail(str(exc)) from None
        except (TypeError, KeyError) as exc:
            raise fail(f"malformed template, palm_pose or params ({exc})") from None
        try:
            times = np.asarray(data["times"], dtype=float)
            q = np.asarray(data["positions"], dtype=float)
        except (TypeError, ValueError):
            raise fail("times and positions must be numbers") from None
        if times.ndim != 1 or len(times) < 2:
            raise fail("times must be a list of at least two numbers")
        if q.shape != (len(times), len(JOINT_NAMES)):
            raise fail(f"positions must have shape ({len(times)}, {len(JOINT_NAMES)}), got {q.shape}")
        if not (np.all(np.isfinite(times)) and np.all(np.isfinite(q))):
            raise fail("times and positions must be finite")
        if np.max(np.abs(q)) > MAX_JOINT_ANGLE:
            raise fail(f"positions must be joint angles within +-{MAX_JOINT_ANGLE:g} rad")
        if times[0] != 0.0 or np.any(np.diff(times) <= 0):
            raise fail("times must start at 0 and increase strictly")
        try:
            diagnostics = Diagnostics.from_dict(data.get("diagnostics") or {})
        except (TypeError, KeyError) as exc:
            raise fail(f"malformed diagnostics ({exc})") from None
        return Plan(
            hand=data["hand"],
            grasp=data["grasp"],
            template=template,
            palm_pose=pose,
            joint_names=JOINT_NAMES,
            times=times,
            q=q,
            params=params,
            diagnostics=diagnostics,
            pregrasp=pregrasp,
            planner=planner,
            variant=variant,
        )


def _short(value: Any) -> str:
    """A value for a one-line message (long texts cut)."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _schema_problem(data: dict[str, Any]) -> str | None:
    """The first violation of PLAN_SCHEMA, as 'at FIELD: what' (None when valid)."""
    import jsonschema

    error = jsonschema.exceptions.best_match(_validator().iter_errors(data))
    if error is None:
        return None
    where = "/".join(str(p) for p in list(error.absolute_path)[:4]) or "the top level"
    if error.validator in ("maxItems", "minItems", "maxProperties"):
        bound = "at most" if str(error.validator).startswith("max") else "at least"
        message = f"{len(error.instance)} entries, {bound} {error.validator_value} allowed"
    else:
        message = error.message if len(error.message) <= 100 else error.message[:97] + "..."
    return f"at {where}: {message}"


@functools.cache
def _validator():
    import jsonschema

    return jsonschema.Draft202012Validator(PLAN_SCHEMA)


load_plan = Plan.load
"""Read and validate a plan file (raises PlanFileError)."""
