"""results.csv of a sweep: one row per finished trial, appended as trials finish,
resumed by reading what is there."""

from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from vmgrasp.atomic import write_text_atomic
from vmgrasp.errors import VmgraspError

COLUMNS = (
    "trial_id", "sweep", "grasp", "template_size", "object_size", "axis", "value", "repeat", "param", "factor",
    "protocol", "seed", "status", "success", "reason", "height_gained", "drift", "rotation", "shakes_passed",
    "contacts", "normal_force", "deepest_penetration", "plan_j1_over_j2", "plan_closure_time", "plan_settled",
    "vmgrasp_version", "mujoco_version",
)  # fmt: skip
"""Columns of results.csv: every input of a trial and every measured outcome value."""

class SweepError(VmgraspError):
    """A results table cannot be resumed (other columns, protocol or seed)."""


@dataclass
class ResultsTable:
    """results.csv in a sweep's output folder: rows keyed by trial id."""

    path: Path
    rows: dict[str, dict[str, str]]
    columns: tuple[str, ...] = COLUMNS

    @staticmethod
    def open(folder: Path, protocol: str, seed: int, columns: tuple[str, ...] = COLUMNS) -> ResultsTable:
        """Read the finished trials of an earlier run. A line torn by an interruption is cut
        off the file (so that the next append starts on a fresh line, however often a run
        is interrupted).

        Raises:
            SweepError: if the table belongs to another protocol or seed, or has other columns.
        """
        path = folder / "results.csv"
        rows: dict[str, dict[str, str]] = {}
        if path.exists():
            truncate_torn_tail(path)
            with path.open(newline="") as fh:
                reader = csv.DictReader(fh)
                if reader.fieldnames is not None and tuple(reader.fieldnames) != columns:
                    raise SweepError(f"{path} has other columns than this version writes; use another --out")
                for row in reader:
                    if None in row or None in row.values() or not row.get("mujoco_version"):
                        continue  # a damaged line (an older version glued rows onto a torn one): rerun it
                    if row["protocol"] != protocol or row["seed"] != str(seed):
                        raise SweepError(
                            f"{path} holds a sweep with protocol {row['protocol']} and seed {row['seed']}; "
                            f"use another --out for protocol {protocol}, seed {seed}"
                        )
                    rows[row["trial_id"]] = row
        return ResultsTable(path, rows, columns)

    def append(self, new_rows: list[dict[str, object]]) -> None:
        """Append finished trials and flush them to disk."""
        fresh = not self.path.exists() or self.path.stat().st_size == 0
        with self.path.open("a", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=self.columns)
            if fresh:
                writer.writeheader()
            for row in new_rows:
                writer.writerow(row)
                self.rows[str(row["trial_id"])] = {k: str(v) for k, v in row.items()}
            fh.flush()
            os.fsync(fh.fileno())

    def rewrite_sorted(self, order: Sequence[str]) -> None:
        """Rewrite the table atomically in a fixed trial order (the same for a resumed run)."""
        rank = {tid: i for i, tid in enumerate(order)}
        rows = sorted(self.rows.values(), key=lambda r: (rank.get(r["trial_id"], math.inf), r["trial_id"]))
        buffer = io.StringIO()
        writer = csv.DictWriter(buffer, fieldnames=self.columns, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
        write_text_atomic(self.path, buffer.getvalue())


def truncate_torn_tail(path: Path) -> int:
    """Cut everything after the last newline of ``path`` (a row whose write was
    interrupted); return the number of bytes cut."""
    with path.open("rb+") as fh:
        size = fh.seek(0, os.SEEK_END)
        if size == 0:
            return 0
        block = min(size, 1 << 16)
        fh.seek(size - block)
        tail = fh.read(block)
        last = tail.rfind(b"\n")
        keep = size - block + last + 1 if last >= 0 else 0
        if last < 0 and block < size:  # one line longer than the block: search the whole file
            fh.seek(0)
            keep = fh.read().rfind(b"\n") + 1
        if keep < size:
            fh.truncate(keep)
            fh.flush()
            os.fsync(fh.fileno())
        return size - keep


class SweepLock:
    """The single-writer lock of a sweep folder: an exclusive ``flock`` on DIR/.lock, which
    the operating system releases when the holder exits, however it exits. The file names
    the holder (process id, host, start time) for the refusal message.

    Raises:
        SweepError: on entry, if another process holds the folder.
    """

    def __init__(self, folder: Path) -> None:
        self.path = Path(folder) / ".lock"
        self._fh = None

    def __enter__(self) -> SweepLock:
        import fcntl
        import socket
        import time

        fh = self.path.open("a+")
        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            fh.seek(0)
            holder = fh.read().strip() or "another process"
            fh.close()
            raise SweepError(
                f"{self.path.parent} is being written by another sweep ({holder}); wait for it to finish "
                "or use another --out"
            ) from None
        fh.seek(0)
        fh.truncate()
        fh.write(f"pid {os.getpid()} on {socket.gethostname()}, since {time.strftime('%Y-%m-%d %H:%M:%S')}\n")
        fh.flush()
        self._fh = fh
        return self

    def __exit__(self, *exc: object) -> None:
        import fcntl

        if self._fh is not None:
            self._fh.seek(0)
            self._fh.truncate()
            fcntl.flock(self._fh.fileno(), fcntl.LOCK_UN)
            self._fh.close()
            self._fh = None


def _recorded(folder: Path, name: str, has_rows: bool, default: str) -> str | None:
    """What the folder's file ``name`` records; ``default`` for a folder with trials and no
    such file (written before it was recorded); None for a new folder."""
    path = folder / name
    return path.read_text().strip() if path.is_file() else (default if has_rows else None)


PLANNER_FILE = "planner.txt"
"""The planner a results folder's trials were planned with (absent: "vmc", as before it was recorded)."""


def check_planner(folder: Path, planner: str, has_rows: bool) -> None:
    """Refuse a folder whose trials another planner made; record the planner otherwise.

    Raises:
        SweepError: the folder holds another planner's trials.
    """
    recorded = _recorded(folder, PLANNER_FILE, has_rows, "vmc")
    if recorded is not None and recorded != planner:
        raise SweepError(f"{folder} holds trials planned with {recorded}; use another --out for planner {planner}")
    if not (folder / PLANNER_FILE).is_file():
        write_text_atomic(folder / PLANNER_FILE, planner + "\n")


PHYSICS_FILE = "physics.txt"
"""Which simulator judged a results folder's trials, written only for MuJoCo Warp
("mujoco-warp"); absent: C MuJoCo."""


def check_physics(folder: Path, physics: str, has_rows: bool) -> None:
    """Refuse to mix two simulators' verdicts in one folder (MuJoCo Warp runs in float32 and
    can judge a case near a limit otherwise); record MuJoCo Warp in a new folder.

    Args:
        folder: the results folder.
        physics: "mujoco" (the C judge) or "mujoco-warp".
        has_rows: whether the folder already holds trials.

    Raises:
        SweepError: the folder holds the other simulator's trials.
    """
    recorded = _recorded(folder, PHYSICS_FILE, has_rows, "mujoco")
    if recorded is not None and recorded != physics:
        raise SweepError(f"{folder} holds trials judged by {recorded}; use another --out for {physics}")
    if physics != "mujoco" and not (folder / PHYSICS_FILE).is_file():
        write_text_atomic(folder / PHYSICS_FILE, physics + "\n")
