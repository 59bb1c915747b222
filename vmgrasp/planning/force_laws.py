"""The virtual elements' force laws, as plain vectorised numpy functions.

Sign convention: a positive force along an element pushes its two ends apart (it
increases the element length |z|), as for a MuJoCo tendon. These are the reference
laws; the planner's fast path (vmgrasp.native_callback) evaluates the same formulas
in compiled code, and the tests compare the two.
"""

from __future__ import annotations

import math

import numpy as np


def tau_from_d(d: float) -> float:
    """Decay length tau [m] of the exponential damping: tau = -d / ln(0.2).

    At distance d [m] the exponential term has fallen to 20 % of its peak.
    """
    return -d / math.log(0.2)


def relu_spring(distance: np.ndarray, rest: np.ndarray, k: float | np.ndarray) -> np.ndarray:
    """ReLU spring of the virtual object [N]: -k * min(|z| - z_rest, 0).

    Positive (pushing outwards) only while the point is closer than z_rest to the core.
    """
    return -np.asarray(k) * np.minimum(np.asarray(distance) - rest, 0.0)


def relu_spring_energy(distance: np.ndarray, rest: np.ndarray, k: float | np.ndarray) -> np.ndarray:
    """Potential [J] of the ReLU spring: k/2 * min(|z| - z_rest, 0)**2."""
    return 0.5 * np.asarray(k) * np.minimum(np.asarray(distance) - rest, 0.0) ** 2


def relu_damping_coefficient(
    distance: np.ndarray, rest: np.ndarray, c_max: float | np.ndarray, gamma: float | np.ndarray
) -> np.ndarray:
    """ReLU damping coefficient [N*s/m]: c_max / (gamma z_rest) * max(gamma z_rest - |z|, 0).

    Zero beyond gamma * z_rest (5 % outside the surface for gamma = 1.05), rising
    linearly to c_max at the core.
    """
    reach = np.asarray(gamma) * np.asarray(rest)
    return np.asarray(c_max) / reach * np.maximum(reach - np.asarray(distance), 0.0)


def exp_damping_coefficient(distance: np.ndarray, c0: float, c1: float | np.ndarray, d: float) -> np.ndarray:
    """Distance-dependent damping of a contractive spring [N*s/m]: c0 + c1 exp(-|z|/tau)."""
    return c0 + np.asarray(c1) * np.exp(-np.asarray(distance) / tau_from_d(d))


def contractive_force(
    length: np.ndarray, velocity: np.ndarray, k: np.ndarray, c0: float, c1: float | np.ndarray, d: float
) -> np.ndarray:
    """Force [N] of a contractive spring-damper of rest length 0: -k|z| - c(|z|) d|z|/dt."""
    length = np.asarray(length)
    return -np.asarray(k) * length - exp_damping_coefficient(length, c0, c1, d) * np.asarray(velocity)


def repulsive_force(
    distance: np.ndarray,
    rate: np.ndarray,
    rest: np.ndarray,
    k_obj: float | np.ndarray,
    c_max: float | np.ndarray,
    gamma: float | np.ndarray,
) -> np.ndarray:
    """Force [N] of a repelled point along z/|z|: ReLU spring minus ReLU damping * d|z|/dt."""
    return relu_spring(distance, rest, k_obj) - relu_damping_coefficient(distance, rest, c_max, gamma) * np.asarray(
        rate
    )
