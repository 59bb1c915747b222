"""MuJoCo's warnings, captured instead of printed (and instead of MuJoCo's default of
appending them to MUJOCO_LOG.TXT in the working folder)."""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import contextmanager

import mujoco

_LOCK = threading.RLock()


@contextmanager
def captured_warnings() -> Iterator[list[str]]:
    """Collect the texts of MuJoCo warnings raised inside the block (from any thread,
    rollouts included); the previous handler is restored afterwards."""
    texts: list[str] = []
    with _LOCK:
        previous = mujoco.get_mju_user_warning()
        mujoco.set_mju_user_warning(lambda text: texts.append(str(text).strip()))
        try:
            yield texts
        finally:
            mujoco.set_mju_user_warning(previous)
