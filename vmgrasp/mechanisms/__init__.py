"""One virtual mechanism per grasp type."""

from __future__ import annotations

from vmgrasp.mechanisms.base import Mechanism
from vmgrasp.mechanisms.lateral_pinch import LateralPinch
from vmgrasp.mechanisms.medium_wrap import MediumWrap
from vmgrasp.mechanisms.power_sphere import PowerSphere

MECHANISMS: dict[str, Mechanism] = {m.grasp: m for m in (MediumWrap(), PowerSphere(), LateralPinch())}
"""Mechanisms by grasp type name."""
