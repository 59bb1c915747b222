"""Progress of a long, resumable job on stderr, and its interruption."""

from __future__ import annotations

from pathlib import Path

import typer


class ResumableProgress:
    """A rich progress bar shown from the first finished item on (a job refused before any
    work shows none); Ctrl-C stops it, says where the finished work is and exits 130.

    Args:
        title: the bar's label.
        results: the file that holds the finished work.
        items: what the job finishes ("trials", "objects"), for the interruption message.
    """

    def __init__(self, title: str, results: Path, items: str) -> None:
        from rich.console import Console
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )

        self.console = Console(stderr=True)
        columns = (TextColumn(title), BarColumn(), MofNCompleteColumn(), TextColumn("{task.fields[note]}"),
                   TimeElapsedColumn(), TimeRemainingColumn())  # fmt: skip
        self.progress = Progress(*columns, console=self.console, transient=False)
        self.results = results
        self.items = items
        self.task = None

    def update(self, done: int, total: int | None, note: str = "") -> None:
        """``done`` of ``total`` items finished; ``note`` is shown beside the bar."""
        if self.task is None:
            self.progress.start()
            self.task = self.progress.add_task(self.items, total=None, note="")
        self.progress.update(self.task, completed=done, total=total, note=note)

    def __enter__(self) -> ResumableProgress:
        return self

    def __exit__(self, kind, value, traceback) -> bool:
        if self.task is not None:
            self.progress.stop()
        if kind is KeyboardInterrupt:
            self.console.print(f"interrupted: finished {self.items} are in {self.results}; "
                               "rerun the same command to resume")  # fmt: skip
            raise typer.Exit(code=130) from None
        return False
