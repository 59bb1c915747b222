"""MuJoCo Warp as an evaluation backend: many open-loop trials as parallel worlds.

:class:`WarpRunner` has the interface of the CPU judge's rollout runner
(vmgrasp.execution.evaluate._Runner): ``run(models, states, schedule, first, count, lift,
nsens, repeat)`` steps every case of a group from its full-physics state under the
protocol's servo targets and arm pose, and returns the final states and the sensors of
every step. The judge around it (the schedule, the sensors it reads, the contact summary
at the grasped state, the verdict) is the CPU judge's own, so only the physics differs.

Select it with ``evaluate_many(cases, backend="warp")``. It needs the optional extra
``pip install ".[gpu]"`` (mujoco-warp, which brings NVIDIA Warp); warp and mujoco_warp are
imported only when a WarpRunner is made. It runs on a CUDA device when Warp sees one,
else on Warp's CPU device (correct, but slow: about 10 ms per step of up to 16 worlds); the
environment variable VMGRASP_WARP_DEVICE names another.

Models of one group may differ in values (object size and pose, palm pose, a shake's
gravity, a support that stops colliding): the runner puts each distinct model on the
device once, compares the device models field by field, and batches into one set of worlds
the models whose differences lie only in fields that MuJoCo Warp indexes per world (its
array fields with a leading batch dimension: body and geom poses, sizes, masses,
gravity ...); a model that differs anywhere else (collision filters, say) gets a batch of
its own. Each batch steps all its worlds at once.

Differences from the CPU judge: MuJoCo Warp computes in float32 (the C judge in float64),
so trajectories drift apart over seconds of contact and a case near a limit can land on
the other side of it; an unstable world runs on to non-finite values (MuJoCo resets its
data and warns), which the judge reports as ``unstable`` too, with another reason.
"""

# no `from __future__ import annotations`: Warp reads the kernels' annotations as objects
import dataclasses
import functools
import hashlib
import os
from collections.abc import Sequence
from typing import Any

import mujoco
import numpy as np

from vmgrasp.errors import VmgraspError

CHUNK_STEPS = 1000
"""Steps whose controls are uploaded (and whose sensors are downloaded) at once."""
NCONMAX = 128
"""Contacts allotted per world (the pool is shared by the worlds of a batch)."""
NJMAX = 512
"""Constraint rows allotted per world."""
MAX_GROWTH = 3
"""How many times a batch that overflowed its contact or constraint arrays is run again
with doubled sizes before the runner gives up."""

_STATE_SPEC = mujoco.mjtState.mjSTATE_FULLPHYSICS


class WarpUnavailableError(VmgraspError, ImportError):
    """The warp backend was asked for, but mujoco-warp (or NVIDIA Warp) is not installed."""


class WarpUnsupportedError(VmgraspError, NotImplementedError):
    """A model uses a feature that MuJoCo Warp does not implement."""


class WarpOverflowError(VmgraspError, RuntimeError):
    """A batch kept overflowing MuJoCo Warp's contact or constraint arrays."""


def _import_warp() -> tuple[Any, Any]:
    """(warp, mujoco_warp), imported on first use."""
    try:
        import warp as wp

        wp.config.log_level = max(wp.config.log_level, wp.LOG_WARNING)  # no greeting, no module loads
        import mujoco_warp as mjw
    except ImportError as exc:
        raise WarpUnavailableError(
            f'the "warp" evaluation backend needs mujoco-warp, which is not installed ({exc}); '
            'install the extra: pip install ".[gpu]"'
        ) from exc
    return wp, mjw


DEVICE_VARIABLE = "VMGRASP_WARP_DEVICE"
"""Environment variable that names the Warp device of the warp backend ("cpu", "cuda:0" ...)."""


def default_device() -> str:
    """The device named by the environment variable VMGRASP_WARP_DEVICE, else ``"cuda"``
    when Warp sees a CUDA device, else ``"cpu"``.

    Raises:
        WarpUnavailableError: when mujoco-warp is not installed.
    """
    wp, _ = _import_warp()
    wp.init()
    named = os.environ.get(DEVICE_VARIABLE)
    if named:
        return str(wp.get_device(named))
    return "cuda" if wp.get_cuda_device_count() > 0 else "cpu"


@functools.cache
def _kernels() -> tuple[Any, Any, Any]:
    """The runner's own kernels: write one step's controls into the worlds, store one
    step's sensors, advance the step counter (a device counter, so that a step launches
    the same work every time and can be captured in a CUDA graph)."""
    wp, _ = _import_warp()

    @wp.kernel(enable_backward=False)
    def apply_controls(
        controls: wp.array3d(dtype=float),
        step: wp.array(dtype=int),
        nu: int,
        nmocap: int,
        ctrl: wp.array2d(dtype=float),
        mocap_pos: wp.array2d(dtype=wp.vec3),
        mocap_quat: wp.array2d(dtype=wp.quat),
    ):
        w = wp.tid()
        k = step[0]
        for j in range(nu):
            ctrl[w, j] = controls[k, w, j]
        for b in range(nmocap):
            a = nu + 3 * b
            mocap_pos[w, b] = wp.vec3(controls[k, w, a], controls[k, w, a + 1], controls[k, w, a + 2])
        for b in range(nmocap):
            a = nu + 3 * nmocap + 4 * b
            # MuJoCo order (w, x, y, z), as mujoco_warp stores quaternions
            mocap_quat[w, b] = wp.quat(
                controls[k, w, a], controls[k, w, a + 1], controls[k, w, a + 2], controls[k, w, a + 3]
            )

    @wp.kernel(enable_backward=False)
    def store_sensors(sensordata: wp.array2d(dtype=float), step: wp.array(dtype=int), out: wp.array3d(dtype=float)):
        w, j = wp.tid()
        out[step[0], w, j] = sensordata[w, j]

    @wp.kernel(enable_backward=False)
    def advance(step: wp.array(dtype=int)):
        step[0] = step[0] + 1

    return apply_controls, store_sensors, advance


def _fields(obj: Any, prefix: str = ""):
    """(dotted name, value, array spec or None) of every field of a mujoco_warp Model."""
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name, None)
        if dataclasses.is_dataclass(value) and not isinstance(value, type):
            yield from _fields(value, f"{prefix}{f.name}.")
        else:
            yield f"{prefix}{f.name}", value, f.type


def _batchable(spec: Any) -> bool:
    """Whether MuJoCo Warp indexes a Model array field per world (leading dimension "*")."""
    shape = getattr(spec, "shape", ())
    return bool(shape) and shape[0] == "*"


def _digest(value: Any, digest: Any, wp: Any) -> None:
    """Feed ``value`` (an array, a dataclass, a tuple of them, a scalar) into ``digest``."""
    if isinstance(value, wp.array):
        host = value.numpy()
        digest.update(f"{host.dtype}{host.shape}".encode())
        digest.update(np.ascontiguousarray(host).tobytes())
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        for f in dataclasses.fields(value):
            digest.update(f"{f.name}:".encode())
            _digest(getattr(value, f.name, None), digest, wp)
    elif isinstance(value, tuple | list):
        digest.update(f"({len(value)}".encode())
        for item in value:
            _digest(item, digest, wp)
    else:
        digest.update(f"{value!r};".encode())


def _describe(model: Any, wp: Any) -> tuple[str, dict[str, np.ndarray]]:
    """A digest of a device model's fields that must be shared by all worlds of a batch,
    and the values of its per-world fields."""
    digest = hashlib.sha1()
    per_world: dict[str, np.ndarray] = {}
    for name, value, spec in _fields(model):
        if isinstance(value, wp.array) and _batchable(spec) and value.shape[0] == 1:
            per_world[name] = value.numpy()
            continue
        digest.update(f"{name}=".encode())
        _digest(value, digest, wp)
    return digest.hexdigest(), per_world


def _put_model(mjw: Any, m: mujoco.MjModel) -> Any:
    """``mjw.put_model(m)`` on the current Warp device, its refusals as WarpUnsupportedError."""
    if m.npluginstate:
        raise WarpUnsupportedError("the warp backend does not run models with plugin state")
    try:
        return mjw.put_model(m)
    except NotImplementedError as exc:
        raise WarpUnsupportedError(f"MuJoCo Warp cannot run this model: {exc}") from exc


def _set_field(model: Any, name: str, value: Any) -> None:
    *path, last = name.split(".")
    for part in path:
        model = getattr(model, part)
    setattr(model, last, value)


def _get_field(model: Any, name: str) -> Any:
    for part in name.split("."):
        model = getattr(model, part)
    return model


def _size_overflows(mjw: Any) -> int:
    """The bits of MuJoCo Warp's overflow mask that larger contact and constraint arrays
    cure (its mask also flags solver iteration limits, which doubling cannot)."""
    flags = mjw.OverflowType if hasattr(mjw, "OverflowType") else None
    if flags is None:
        from mujoco_warp._src.types import OverflowType as flags  # noqa: N813
    return int(flags.NEFC | flags.NJMAX_NNZ | flags.BROADPHASE | flags.NARROWPHASE | flags.CCD)


@dataclasses.dataclass
class _Batch:
    """Worlds that step together: their indices in the group, the device model, its data."""

    indices: np.ndarray
    model: Any
    data: Any = None
    sizes: tuple[int, int] = (NCONMAX, NJMAX)


class WarpRunner:
    """Open-loop rollouts of a group of cases as MuJoCo Warp worlds (the interface of the
    CPU judge's runner).

    Args:
        nthread: ignored (kept for the CPU runner's interface; Warp parallelises over worlds).
        record_stride: with a stride, every stride-th state of every run (counted within each
            chunk of CHUNK_STEPS, as the CPU runner does) is kept in ``recorded``.
        device: a Warp device ("cuda", "cuda:1", "cpu"); default: :func:`default_device`.
        nconmax: contacts allotted per world (doubled automatically on overflow).
        njmax: constraint rows allotted per world (doubled automatically on overflow).
        chunk_steps: steps per upload of controls and download of sensors.
        cuda_graph: on a CUDA device, capture one step (controls, physics, sensors) in a CUDA
            graph and replay it; the default is off (not yet measured on a GPU).

    Raises:
        WarpUnavailableError: when mujoco-warp is not installed.
    """

    def __init__(
        self,
        nthread: int = 1,
        record_stride: int | None = None,
        *,
        device: str | None = None,
        nconmax: int = NCONMAX,
        njmax: int = NJMAX,
        chunk_steps: int = CHUNK_STEPS,
        cuda_graph: bool = False,
    ) -> None:
        self.wp, self.mjw = _import_warp()
        self.nthread = max(1, nthread)
        self.record_stride = record_stride
        self.recorded: list[np.ndarray] = []
        """With a record stride: every stride-th state of every run, (nbatch, nstate) each."""
        self.device = device or default_device()
        self.sizes = (nconmax, njmax)
        self.chunk_steps = chunk_steps
        self.cuda_graph = cuda_graph
        self.steps = 0
        """World-steps simulated so far (worlds x steps)."""
        self._key: tuple | None = None
        self._models: Sequence[mujoco.MjModel] = ()
        self._batches: list[_Batch] = []

    # -- batching ---------------------------------------------------------------------

    def _prepare(self, models: Sequence[mujoco.MjModel]) -> list[_Batch]:
        """The batches of ``models`` (cached for the same list of models: the grasp and the
        lift of a group run on the same models)."""
        key = tuple(id(m) for m in models)
        if key == self._key:
            return self._batches
        wp, mjw = self.wp, self.mjw
        distinct: dict[int, int] = {}  # id(model) -> index into described
        described: list[tuple[str, dict[str, np.ndarray]]] = []
        owner = np.zeros(len(models), dtype=int)
        with wp.ScopedDevice("cpu"):  # inspection only: the values, not the device arrays
            for i, m in enumerate(models):
                if id(m) not in distinct:
                    distinct[id(m)] = len(described)
                    described.append(_describe(_put_model(mjw, m), wp))
                owner[i] = distinct[id(m)]
        by_digest: dict[str, list[int]] = {}
        for i in range(len(models)):
            by_digest.setdefault(described[owner[i]][0], []).append(i)
        batches = []
        for indices in by_digest.values():
            with wp.ScopedDevice(self.device):
                model = _put_model(mjw, models[indices[0]])
                model.opt.warn_overflow = 0  # the runner checks d.overflow itself
                values = [described[owner[i]][1] for i in indices]
                for name, first in values[0].items():
                    if all(np.array_equal(v[name], first, equal_nan=True) for v in values[1:]):
                        continue
                    stacked = np.concatenate([v[name] for v in values], axis=0)
                    dtype = _get_field(model, name).dtype
                    _set_field(model, name, wp.array(stacked, dtype=dtype))
            batches.append(_Batch(np.array(indices), model, sizes=self.sizes))
        self._key, self._models, self._batches = key, models, batches
        return batches

    def _data(self, batch: _Batch, mjm: mujoco.MjModel) -> Any:
        if batch.data is None:
            with self.wp.ScopedDevice(self.device):
                nconmax, njmax = batch.sizes
                batch.data = self.mjw.put_data(
                    mjm, mujoco.MjData(mjm), nworld=len(batch.indices), nconmax=nconmax, njmax=njmax
                )
        return batch.data

    # -- stepping ---------------------------------------------------------------------

    def run(self, models, states, schedule, first: int, count: int, lift: bool, nsens: int, repeat=1):
        """Roll ``count`` steps from ``states``.

        Args:
            models: one MjModel per world (nbatch), alike in sizes.
            states: full-physics states (nbatch, nstate) to start from (mjSTATE_FULLPHYSICS).
            schedule: the protocol's commands (vmgrasp.execution.evaluate.Schedule).
            first: index of the first step (of the protocol's timeline).
            count: steps to roll.
            lift: whether the arm follows the lift.
            nsens: sensor values per step (model.nsensordata).
            repeat: each schedule row drives this many consecutive worlds.

        Returns:
            (final full-physics states (nbatch, nstate), sensors (nbatch, count, nsens)), float64.

        Raises:
            WarpOverflowError: when a batch overflows its contact or constraint arrays even
                after MAX_GROWTH doublings.
        """
        states = np.asarray(states, dtype=float)
        nb = len(models)
        out_states = np.zeros_like(states)
        sensors = np.zeros((nb, count, nsens))
        records = []
        for batch in self._prepare(models):
            for attempt in range(MAX_GROWTH + 1):
                self._data(batch, models[batch.indices[0]])
                recorded: list[np.ndarray] = []
                if self._run_batch(batch, states, schedule, first, count, lift, nsens, repeat, out_states, sensors,
                                   recorded):  # fmt: skip
                    break
                if attempt == MAX_GROWTH:
                    raise WarpOverflowError(
                        f"MuJoCo Warp overflowed its contact or constraint arrays with nconmax, njmax = "
                        f"{batch.sizes}; pass larger ones to WarpRunner"
                    )
                batch.sizes = (2 * batch.sizes[0], 2 * batch.sizes[1])
                batch.data = None
            records.append((batch.indices, recorded))
        if self.record_stride:
            for j in range(len(records[0][1])):
                rows = np.zeros_like(states)
                for indices, recorded in records:
                    rows[indices] = recorded[j]
                self.recorded.append(rows)
        return out_states, sensors

    def _run_batch(self, batch, states, schedule, first, count, lift, nsens, repeat, out_states, sensors,
                   recorded) -> bool:  # fmt: skip
        """Step one batch; fill its rows of ``out_states`` and ``sensors``. False on overflow."""
        wp, mjw = self.wp, self.mjw
        apply_controls, store_sensors, advance = _kernels()
        m, d = batch.model, batch.data
        idx = batch.indices
        nw = len(idx)
        mjm = self._models[idx[0]]
        chunk = min(self.chunk_steps, count)
        ncontrol = mjm.nu + 7 * mjm.nmocap
        with wp.ScopedDevice(self.device):
            d.overflow.zero_()
            start = wp.array(states[idx], dtype=float)
            mjw.set_state(m, d, start, int(_STATE_SPEC))
            controls = wp.zeros((chunk, nw, ncontrol), dtype=float)
            sens = wp.zeros((chunk, nw, nsens), dtype=float)
            counter = wp.zeros(1, dtype=int)
            state_out = wp.zeros((nw, states.shape[1]), dtype=float)

            def one_step():
                wp.launch(apply_controls, dim=nw, inputs=[controls, counter, mjm.nu, mjm.nmocap],
                          outputs=[d.ctrl, d.mocap_pos, d.mocap_quat])  # fmt: skip
                mjw.step(m, d)
                wp.launch(store_sensors, dim=(nw, nsens), inputs=[d.sensordata, counter], outputs=[sens])
                wp.launch(advance, dim=1, inputs=[counter])

            graph = None
            use_graph = self.cuda_graph and wp.get_device().is_cuda and not self.record_stride
            done = 0
            while done < count:
                n = min(chunk, count - done)
                rows = schedule.controls(first + done, n, lift, repeat)[idx]  # (nw, n, ncontrol)
                host = np.zeros((chunk, nw, ncontrol), dtype=np.float32)
                host[:n] = rows.transpose(1, 0, 2)
                wp.copy(controls, wp.array(host, dtype=float, device="cpu"))
                counter.zero_()
                d.qacc_warmstart.zero_()  # as mujoco.rollout starts every call cold
                if use_graph and graph is None:
                    with wp.ScopedCapture() as capture:
                        one_step()
                    graph = capture.graph
                    counter.zero_()
                for k in range(n):
                    if graph is not None:
                        wp.capture_launch(graph)
                    else:
                        one_step()
                    if self.record_stride and (k + 1) % self.record_stride == 0:
                        mjw.get_state(m, d, state_out, int(_STATE_SPEC))
                        recorded.append(state_out.numpy().astype(float))
                sensors[idx, done : done + n] = sens.numpy()[:n].transpose(1, 0, 2)
                if int(d.overflow.numpy().max(initial=0)) & _size_overflows(mjw):
                    return False  # (solver iteration limits and the like are not a lack of room)
                done += n
            mjw.get_state(m, d, state_out, int(_STATE_SPEC))
            out_states[idx] = state_out.numpy()
        self.steps += nw * count
        return True

    def close(self) -> None:
        """Release the device models and data."""
        self._key, self._models, self._batches = None, (), []
