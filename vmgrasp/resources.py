"""Paths to the data files that ship inside the package (hand model, MJCF skeletons).

In the source tree the files live in the top-level folders ``models/`` and
``templates_mjcf/``; the build maps them into the package as ``vmgrasp.models`` and
``vmgrasp.templates_mjcf``, so both an installed wheel and an editable install find
them through :mod:`importlib.resources`.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def _package_dir(package: str) -> Path:
    return Path(str(resources.files(package)))


def hand_model_path() -> Path:
    """The MJCF file of the right Shadow Hand."""
    path = _package_dir("vmgrasp.models") / "shadow_hand" / "right_hand.xml"
    if not path.is_file():
        raise FileNotFoundError(f"hand model missing from the installation: {path}")
    return path


def world_skeleton_path() -> Path:
    """The MJCF skeleton (options, defaults) of the physical evaluation world."""
    path = _package_dir("vmgrasp.templates_mjcf") / "world.xml"
    if not path.is_file():
        raise FileNotFoundError(f"MJCF skeleton missing from the installation: {path}")
    return path


def mechanism_skeleton_path(grasp: str) -> Path:
    """The MJCF skeleton (options, defaults, visuals) of one grasp type's virtual mechanism."""
    path = _package_dir("vmgrasp.templates_mjcf") / f"{grasp}.xml"
    if not path.is_file():
        raise FileNotFoundError(f"MJCF skeleton missing from the installation: {path}")
    return path
