"""One grasp type's registry entry: every fact about it, in one frozen record."""

from __future__ import annotations

import functools
import importlib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from vmgrasp.errors import ParameterError, UnknownNameError
from vmgrasp.grasps.config import PregraspConfig
from vmgrasp.params import Params
from vmgrasp.templates import Template

if TYPE_CHECKING:
    from vmgrasp.planning.mechanisms.base import Mechanism


@dataclass(frozen=True)
class PoseAxis:
    """A perturbation axis of the pose sweep, in the template's frame.

    Attributes:
        name: axis name as written in tables ("x", "tilt_x", "yaw_z" ...); its last
            letter is the template axis moved along or turned about.
        kind: "translation" [m] or "rotation" [deg].
        doc: what the axis means for this grasp type (negative direction included).
    """

    name: str
    kind: str
    doc: str

    @property
    def template_axis(self) -> str:
        """The template axis ("x", "y" or "z") of the perturbation."""
        return self.name[-1]


@dataclass(frozen=True)
class SweepConfig:
    """What the robustness sweeps try for a grasp type.

    Attributes:
        shaping_size: the template size the size sweep varies ("diameter", "thickness").
        size_label: how charts name that size.
        template_sizes: template sizes [m] of the sweeps (the middle one is the quick grid's).
        object_sizes: object sizes [m] tried against every template of the size sweep.
        pose_axes: the pose sweep's perturbation axes.
    """

    shaping_size: str
    size_label: str
    template_sizes: tuple[float, ...]
    object_sizes: tuple[float, ...]
    pose_axes: tuple[PoseAxis, ...]

    def axis(self, name: str) -> PoseAxis:
        """The pose axis of that name."""
        for a in self.pose_axes:
            if a.name == name:
                return a
        raise UnknownNameError("pose axis", name, [a.name for a in self.pose_axes])


@dataclass(frozen=True)
class GraspType:
    """A grasp type of the registry.

    Attributes:
        name: registry name ("medium_wrap").
        title: display title ("medium wrap (cylinder)").
        template: the template class it plans for.
        mechanism: "module:Class" of its virtual mechanism (imported when first planned,
            so that the registry loads no planning code).
        pregrasp: the default pre-grasp configuration.
        paper_params: the paper's parameter table for this grasp type.
        project_params: the values this project chose instead of the Params defaults.
        project_sources: one line per project-chosen value: how it was chosen.
        sweep: what the sweeps try.
    """

    name: str
    title: str
    template: type[Template]
    mechanism: str
    pregrasp: PregraspConfig
    paper_params: Mapping[str, float]
    project_params: Mapping[str, float]
    project_sources: Mapping[str, str]
    sweep: SweepConfig

    def default_params(self) -> Params:
        """The paper's table with the project's choices applied."""
        return Params(**{**self.paper_params, **self.project_params})

    def template_for(self, size: float, **sizes: float) -> Template:
        """The template with its shaping size [m] (other sizes at their defaults unless given)."""
        return self.template(**{self.sweep.shaping_size: size, **sizes})

    def pregrasp_from(self, value: PregraspConfig | Mapping[str, Any] | None) -> PregraspConfig:
        """The pre-grasp to plan with: the default, a full configuration, or the default
        with the fields of a mapping changed.

        Raises:
            ParameterError, UnknownNameError: for a configuration of another grasp type
                or invalid fields.
        """
        if value is None:
            return self.pregrasp
        if isinstance(value, PregraspConfig):
            if type(value) is not type(self.pregrasp):
                raise ParameterError(
                    f"{self.name} needs a {type(self.pregrasp).__name__}, not a {type(value).__name__}"
                )
            return value
        return self.pregrasp.replace(**dict(value))

    def load_mechanism(self) -> Mechanism:
        """The mechanism instance (imported on first use)."""
        return _mechanism(self.mechanism)


@functools.cache
def _mechanism(path: str) -> Mechanism:
    module, _, cls = path.partition(":")
    return getattr(importlib.import_module(module), cls)()
