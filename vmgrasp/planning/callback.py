"""Installing the virtual-force control callback for the duration of a simulation.

MuJoCo's ``mjcb_control`` is global to the process. :func:`virtual_forces_installed`
installs it for one model/data pair and always removes it, even on errors, so nothing is
left behind for another model.
"""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import contextmanager

import mujoco

from vmgrasp.errors import PlanningError, UnknownNameError
from vmgrasp.planning.element_table import ElementTable

BACKENDS = ("native", "numpy")
"""Callback implementations: compiled (numba, the default) and plain numpy (reference)."""

_LOCK = threading.Lock()


@contextmanager
def virtual_forces_installed(
    model: mujoco.MjModel, data: mujoco.MjData, table: ElementTable, backend: str = "native"
) -> Iterator[None]:
    """Install the control callback that applies the virtual forces; remove it on exit.

    Raises:
        UnknownNameError: for an unknown backend.
        PlanningError: if another control callback is already installed.
    """
    if backend not in BACKENDS:
        raise UnknownNameError("callback backend", backend, BACKENDS)
    if not _LOCK.acquire(blocking=False):
        raise PlanningError("a vmgrasp plan is already running in this process (the callback is global)")
    try:
        if mujoco.get_mjcb_control() is not None:
            raise PlanningError("another MuJoCo control callback is installed; refusing to replace it")
        if backend == "native":
            from vmgrasp.planning import native_callback

            binding = native_callback.Binding(model, data, table)
            binding.fill()
            mujoco.set_mjcb_control(native_callback.function_pointer())
        else:
            from vmgrasp.planning.numpy_callback import make_numpy_callback

            binding = None
            mujoco.set_mjcb_control(make_numpy_callback(table))
        try:
            yield
        finally:
            mujoco.set_mjcb_control(None)
            if binding is not None:
                binding.clear()
    finally:
        _LOCK.release()
