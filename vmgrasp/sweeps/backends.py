"""Where a batch of trials is evaluated: rollout threads in this process, Ray tasks, or
MuJoCo Warp worlds.

Every backend takes the same cases and returns their outcomes in order; the driver (the
sweep runner) appends them to the results table, so the single-writer lock and resumption
work the same whichever evaluates. A case's outcome does not depend on which other cases
share its batch (each rollout is its own simulation), so threads and Ray give the same
table; warp's physics is MuJoCo Warp's, so a folder records it
(vmgrasp.sweeps.table.PHYSICS_FILE) and is not resumed by the other simulator.

``threads`` (the default): ``vmgrasp.execution.evaluate_many`` with ``workers`` rollout
threads (MuJoCo's own ``mujoco.rollout``, in C).

The object runs and the pipeline batches use Ray differently (``RayBackend.map_unordered``):
one task per object (fit, place, plan and evaluate its trials) or per pipeline trial, each
result handed back to the driver as it finishes, which appends it.

``ray``: the batch is cut into chunks of ``CHUNK`` consecutive cases (the runner orders
trials so that consecutive cases share a plan), one Ray task per chunk, each evaluating its
chunk with one rollout thread. A task's cases travel through Ray's object store (Ray puts
large arguments there), and the cases of one chunk that share a plan share one copy of it
and one batched rollout. ``address`` None starts a local Ray instance with ``workers`` CPUs
for the sweep and stops it afterwards; "auto" or "HOST:PORT" joins an existing cluster
(``ray start --head``, ``ray up``, KubeRay), where ``workers`` is the number of tasks per
batch in flight.

``warp`` (sweeps only; the optional extra ``pip install ".[gpu]"``): each batch's cases
stepped at once as MuJoCo Warp worlds (vmgrasp.execution.warp_runner), on a GPU when Warp
sees one; ``workers`` scales the batch (BATCH x workers cases per call, up to
``MAX_WARP_WORKERS``), as a GPU wants thousands of worlds; within a call, the cases that
share a plan and a model's structure step together, one such group after another. Its physics is MuJoCo Warp's, in
float32, so a case near a limit can be judged otherwise than by the C judge
(benchmarks/warp_agreement.py measures how often).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

from vmgrasp.errors import ParameterError
from vmgrasp.execution import Case, evaluate_many
from vmgrasp.outcome import Outcome

BACKENDS = ("threads", "ray", "warp")
"""The evaluation backends, the default first."""

TRIAL_BACKENDS = ("threads", "ray")
"""The backends of the object runs and the pipeline batches (one task per object or trial)."""

CHUNK = 8
"""Cases per Ray task (the runner's batch is CHUNK x workers cases: one task per worker)."""

MAX_RAY_WORKERS = 4096
"""Largest number of Ray tasks per batch a sweep may ask for."""

MAX_WARP_WORKERS = 4096
"""Largest batch multiplier of the warp backend (BATCH x this many worlds per call)."""


class ThreadBackend:
    """Rollout threads in this process.

    Args:
        workers: rollout threads.
    """

    name = "threads"

    def __init__(self, workers: int) -> None:
        self.workers = workers

    def evaluate(self, cases: Sequence[Case], protocol: str) -> list[Outcome]:
        """The outcomes of ``cases`` under ``protocol``, in order."""
        return evaluate_many(cases, protocol=protocol, nthread=self.workers)

    def close(self) -> None:
        """Nothing to release."""


class WarpBackend:
    """MuJoCo Warp worlds in this process (module docstring).

    Args:
        workers: the batch multiplier (the runner's batches are BATCH x workers cases).
    """

    name = "warp"

    def __init__(self, workers: int) -> None:
        from vmgrasp.execution.warp_runner import default_device

        self.workers = workers
        try:  # before any folder is made: a broken install or a bad device name is one error
            self.device = default_device()
        except Exception as exc:  # noqa: BLE001 - Warp raises plain errors for a bad device
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            raise ParameterError(f"the warp backend cannot start: {first}") from None

    def evaluate(self, cases: Sequence[Case], protocol: str) -> list[Outcome]:
        """The outcomes of ``cases`` under ``protocol``, in order."""
        return evaluate_many(cases, protocol=protocol, backend="warp")

    def close(self) -> None:
        """Nothing to release (the runner frees its device arrays)."""


def _evaluate_chunk(cases: list[Case], protocol: str) -> list[Outcome]:
    """A Ray task's work: one chunk of cases with one rollout thread."""
    return evaluate_many(cases, protocol=protocol, nthread=1)


class RayBackend:
    """Ray tasks, one per chunk of CHUNK cases (module docstring).

    Args:
        workers: CPUs of the local instance it starts, or tasks per batch on a cluster.
        address: None (start a local instance), "auto" or "HOST:PORT" (join a cluster).

    Raises:
        ParameterError: Ray is not installed, or it cannot start or connect.
    """

    name = "ray"

    def __init__(self, workers: int, address: str | None = None) -> None:
        try:
            import ray
        except ImportError:
            raise ParameterError("the ray backend needs Ray: pip install 'vmgrasp[ray]'") from None
        self._ray = ray
        self.workers = workers
        self._owns = False
        if not ray.is_initialized():
            try:
                if address is None:
                    ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
                else:
                    ray.init(address=address, log_to_driver=False)
            except (ConnectionError, RuntimeError, ValueError) as exc:
                where = "a local Ray instance" if address is None else f"the Ray cluster at {address}"
                first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
                raise ParameterError(f"could not start or reach {where}: {first}") from None
            self._owns = True
        self._task = ray.remote(num_cpus=1)(_evaluate_chunk)

    def evaluate(self, cases: Sequence[Case], protocol: str) -> list[Outcome]:
        """The outcomes of ``cases`` under ``protocol``, in order (gathered by the driver)."""
        chunks = [list(cases[i : i + CHUNK]) for i in range(0, len(cases), CHUNK)]
        futures = [self._task.remote(chunk, protocol) for chunk in chunks]
        return [o for part in self._ray.get(futures) for o in part]

    def map_unordered(self, fn: Callable[..., Any], calls: Sequence[tuple]) -> Iterator[Any]:
        """``fn(*args)`` for every ``args`` in ``calls``, one Ray task (one CPU) each, at
        most ``workers`` in flight; the results as the tasks finish, in any order. Closing
        the iterator early (an error or an interruption in the driver) cancels the tasks
        not yet finished."""
        task = self._ray.remote(num_cpus=1)(fn)
        waiting = iter(calls)
        pending: list = []
        try:
            while True:
                pending += [task.remote(*args) for args in itertools.islice(waiting, self.workers - len(pending))]
                if not pending:
                    return
                done, pending = self._ray.wait(pending, num_returns=1)
                yield self._ray.get(done[0])
        finally:
            for ref in pending:
                try:
                    self._ray.cancel(ref, force=True)
                except Exception:  # noqa: BLE001 - a task that cannot be cancelled has ended; keep the first error
                    pass

    def close(self) -> None:
        """Stop the local instance this backend started (a joined cluster keeps running)."""
        if self._owns and self._ray.is_initialized():
            self._ray.shutdown()
        self._owns = False


def check_backend(
    name: str, workers: int, address: str | None = None, kinds: Sequence[str] = BACKENDS
) -> None:
    """Refuse a backend that cannot be made, before anything is started or written.

    Args:
        name: the backend.
        workers: its worker count.
        address: a Ray cluster's address (ray only).
        kinds: the backends the caller runs on (TRIAL_BACKENDS: no warp).

    Raises:
        UnknownNameError: an unknown backend.
        ParameterError: a backend this caller does not run on, an address for a backend
            other than ray, a bad worker count, or Ray or mujoco-warp not installed.
    """
    import importlib.util

    from vmgrasp.errors import UnknownNameError
    from vmgrasp.sweeps.runner import check_workers

    if name not in BACKENDS:
        raise UnknownNameError("backend", str(name), BACKENDS)
    if name not in kinds:
        raise ParameterError(f"the {name} backend evaluates sweeps (vmgrasp sweep, vmgrasp compare pose|size|all); "
                             f"this command takes {' or '.join(kinds)}")  # fmt: skip
    if name in ("threads", "warp") and address is not None:
        raise ParameterError("--ray-address is for the ray backend (add --backend ray)")
    if name == "threads":
        check_workers(workers)
        return
    limit = MAX_WARP_WORKERS if name == "warp" else MAX_RAY_WORKERS
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= limit:
        raise ParameterError(f"workers must be 1 to {limit} for the {name} backend, got {workers}")
    if name == "warp":
        if importlib.util.find_spec("mujoco_warp") is None:
            raise ParameterError("the warp backend needs mujoco-warp: pip install '.[gpu]' (or 'vmgrasp[gpu]')")
        return
    if address is not None and (not isinstance(address, str) or not address.strip()):
        raise ParameterError(f"--ray-address must be auto or HOST:PORT, got {address!r}")
    try:
        import ray  # noqa: F401
    except ImportError:
        raise ParameterError("the ray backend needs Ray: pip install 'vmgrasp[ray]'") from None


Backend = ThreadBackend | RayBackend | WarpBackend


def make_backend(name: str, workers: int, address: str | None = None, kinds: Sequence[str] = BACKENDS) -> Backend:
    """The backend called ``name`` ("threads", "ray" or "warp"), started.

    Raises:
        UnknownNameError, ParameterError: as :func:`check_backend`, or Ray unreachable.
    """
    check_backend(name, workers, address, kinds)
    if name == "warp":
        return WarpBackend(workers)
    return ThreadBackend(workers) if name == "threads" else RayBackend(workers, address)


@contextmanager
def started_backend(
    name: str, workers: int, address: str | None = None, kinds: Sequence[str] = BACKENDS
) -> Iterator[Backend]:
    """:func:`make_backend`, closed on leaving the block (a local Ray instance is stopped
    whatever happens inside). Callers start it before they create their output folder, so
    that a Ray cluster that cannot be reached leaves nothing on disk."""
    backend = make_backend(name, workers, address, kinds)
    try:
        yield backend
    finally:
        backend.close()

