"""Export of the compiled coupled planning model as MJCF."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import mujoco

from vmgrasp.atomic import write_text_atomic
from vmgrasp.grasps import PregraspConfig
from vmgrasp.planning.coupled_model import build_coupled_model
from vmgrasp.planning.planner import resolve_grasp, resolve_params
from vmgrasp.templates import Template


def export_mjcf(
    template: Template,
    path: str | Path,
    *,
    grasp: str | None = None,
    overrides: dict[str, float] | None = None,
    pregrasp: PregraspConfig | Mapping[str, Any] | None = None,
) -> Path:
    """Write the coupled model (hand at its pre-grasp pose + virtual mechanism) as MJCF.

    The file loads in MuJoCo's own viewer; its keyframe ``pregrasp`` holds the initial
    state. Without vmgrasp's control callback only the native elements act there (the
    contractive springs' linear parts, joint and dead-zone springs); the repulsions and
    the distance-dependent damping are the callback's.
    """
    entry = resolve_grasp(template, grasp)
    params = resolve_params(entry, None, overrides)
    coupled = build_coupled_model(template, entry, params, entry.pregrasp_from(pregrasp))
    xml = coupled.spec.to_xml()
    mujoco.MjModel.from_xml_string(xml)  # the written file must load on its own
    write_text_atomic(path, xml)
    return Path(path)
