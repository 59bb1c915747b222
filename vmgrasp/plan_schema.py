"""The JSON Schema of the plan file ``vmgrasp.plan/1``, with limits on sizes and magnitudes.

Checked with jsonschema before the plan's own semantic checks (vmgrasp.plan_file), so that
a malformed file is refused with a message naming the field, never with a traceback, and
a file cannot ask for unbounded memory or simulation time.
"""

from __future__ import annotations

from typing import Any

from vmgrasp.templates import WORKSPACE  # positions within this distance [m] of the origin on each axis

MAX_VARIANT = 1000
"""Largest contact-point variant (seeded start) a plan file may name."""

MAX_DURATION = 130.0
"""[s] longest plan a file may hold (the planner's max_time is at most 120 s)."""
MAX_SAMPLES = 130_001
"""Most samples a file may hold (130 s at the planner's highest sample rate, 1000 Hz)."""
MAX_JOINT_ANGLE = 10.0
"""[rad] no joint angle beyond this (the hand's joints span at most about 3.2 rad)."""
MAX_FILE_BYTES = 200 * 1024 * 1024
"""A plan file of 130,001 samples takes about 60 MB; larger files are refused unread."""

_NUMBER = {"type": "number"}
_VECTOR3 = {"type": "array", "minItems": 3, "maxItems": 3, "items": {"type": "number", "minimum": -WORKSPACE,
                                                                     "maximum": WORKSPACE}}  # fmt: skip
_QUATERNION = {"type": "array", "minItems": 4, "maxItems": 4, "items": {"type": "number", "minimum": -1e3,
                                                                        "maximum": 1e3}}  # fmt: skip
_POSE = {
    "type": "object",
    "required": ["position", "quaternion"],
    "properties": {"position": _VECTOR3, "quaternion": _QUATERNION},
}
_NAMED_NUMBERS = {"type": "object", "additionalProperties": {"type": ["number", "null"]}, "maxProperties": 200}

PLAN_SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "vmgrasp plan file",
    "type": "object",
    "required": ["format", "hand", "grasp", "template", "palm_pose", "joint_names", "times", "positions", "params"],
    "properties": {
        "format": {"type": "string"},
        "vmgrasp_version": {"type": "string", "maxLength": 64},
        "mujoco_version": {"type": "string", "maxLength": 64},
        "hand": {"type": "string", "maxLength": 64},
        "grasp": {"type": "string", "minLength": 1, "maxLength": 64},
        "planner": {"type": "string", "maxLength": 64},
        "variant": {"type": "integer", "minimum": 0, "maximum": MAX_VARIANT},
        "template": {
            "type": "object",
            "required": ["kind", "position", "quaternion"],
            "properties": {"kind": {"type": "string", "maxLength": 64}, "position": _VECTOR3,
                           "quaternion": _QUATERNION},  # fmt: skip
            "additionalProperties": _NUMBER,
        },
        "palm_pose": _POSE,
        "joint_names": {"type": "array", "maxItems": 64, "items": {"type": "string", "maxLength": 64}},
        "times": {
            "type": "array",
            "minItems": 2,
            "maxItems": MAX_SAMPLES,
            "items": {"type": "number", "minimum": 0.0, "maximum": MAX_DURATION},
        },
        # the rows' numbers are checked with numpy (shape, finiteness, MAX_JOINT_ANGLE): faster
        "positions": {"type": "array", "maxItems": MAX_SAMPLES, "items": {"type": "array", "maxItems": 64}},
        "controller": {"type": "object"},
        "params": {"type": "object", "additionalProperties": _NUMBER, "maxProperties": 200},
        "pregrasp": {"type": "object", "maxProperties": 200},
        "diagnostics": {
            "type": "object",
            "properties": {
                "settled": {"type": "boolean"},
                "steps": {"type": "integer", "minimum": 0},
                "backend": {"type": "string", "maxLength": 64},
                "final_gap": _NAMED_NUMBERS,
                "penetration": _NAMED_NUMBERS,
                "arrival_time": _NAMED_NUMBERS,
                **{
                    k: _NUMBER
                    for k in ("closure_time", "compute_time", "step_time", "rest_violation", "energy_initial",
                              "energy_final", "energy_growth", "j1_over_j2")
                },  # fmt: skip
            },
        },
    },
}
"""The schema (draft 2020-12)."""
