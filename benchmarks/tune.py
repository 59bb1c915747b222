"""Rerun a held-out pre-grasp search from its record: the tuning record as code.

Run: python benchmarks/tune.py benchmarks/tuning/NAME.toml [--workers 2] [--out DIR] [--only CANDIDATE ...]

A search file (TOML, see benchmarks/tuning/) names a grasp type, an evaluation protocol
and seed, a held-out case set (template sizes none of the grasp's reported sweeps use,
size errors with jittered repeats, pose offsets) and the candidates that were compared:
changes to the current registry default (``pregrasp``: pre-grasp fields, postures and
grids as tables of joints; ``params``: Params fields) with the score an earlier session
recorded (``note``); the one marked ``chosen = true`` is the current default itself.
When a default changes, rewrite the candidates relative to the new default.

Every candidate is planned per template (a planning error counts that template's trials
as not held: status "invalid", the message as reason) and evaluated on every case. One
row per finished trial is appended to OUT/results.csv after each template, so that an
interrupted run resumes where it stopped; a row counts only while its candidate resolves
to the same pre-grasp, parameters, protocol and seed (column ``config``). OUT/scores.md
gets the table of held cases per candidate, which is also printed. OUT defaults to
benchmarks/results/tuning/NAME/.
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import io
import json
import sys
import time
import tomllib
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import Progress

from vmgrasp import grasps
from vmgrasp.atomic import write_text_atomic
from vmgrasp.errors import VmgraspError
from vmgrasp.execution import PROTOCOLS
from vmgrasp.sweeps.runner import TrialRunner
from vmgrasp.sweeps.trials import Trial

RESULTS = Path(__file__).resolve().parent / "results" / "tuning"
"""Default parent of the output folders."""
COLUMNS = ("candidate", "trial_id", "status", "success", "reason", "config")
"""Columns of results.csv."""
CLOSURE_COLUMNS = ("candidate", "template_size", "closure_time", "config")
"""Columns of closures.csv: the closure time [s] of each candidate's plan per template (the plan's
duration: the simulated time, paced where the candidate sets Params.pace_floor)."""
SIZE_TOLERANCE = 1e-9
"""Template sizes closer than this [m] are the same size."""


class SearchError(ValueError):
    """A search file or results table that cannot be used."""


@dataclass(frozen=True)
class Candidate:
    """One configuration of a search.

    Attributes:
        name: unique name within the search.
        note: what an earlier session recorded for it (e.g. "recorded 2026-12: 124/144").
        pregrasp: pre-grasp fields to change from the registry default.
        params: Params fields to change from the grasp type's defaults.
        chosen: whether it is the current default (then it changes nothing).
    """

    name: str
    note: str
    pregrasp: Mapping[str, Any]
    params: Mapping[str, float]
    chosen: bool


@dataclass(frozen=True)
class Search:
    """A held-out search: its cases and candidates.

    Attributes:
        name: the search file's stem.
        grasp: grasp type.
        protocol: evaluation protocol.
        seed: seed of the size cases' placement jitter.
        description: what the search is and where its set comes from.
        trials: the held-out trials, in a fixed order (grouped by template).
        candidates: the configurations compared.
    """

    name: str
    grasp: str
    protocol: str
    seed: int
    description: str
    trials: tuple[Trial, ...]
    candidates: tuple[Candidate, ...]

    def candidate(self, name: str) -> Candidate:
        """The candidate of that name.

        Raises:
            SearchError: for a name the search does not have.
        """
        for c in self.candidates:
            if c.name == name:
                return c
        raise SearchError(f"{self.name}: no candidate {name!r}; known: {', '.join(c.name for c in self.candidates)}")

    def config(self, candidate: Candidate) -> str:
        """A short digest of what the candidate resolves to (full pre-grasp and parameters,
        protocol, seed): results rows count only while it is unchanged."""
        entry = grasps.get(self.grasp)
        resolved = {
            "protocol": self.protocol,
            "seed": self.seed,
            "pregrasp": entry.pregrasp.replace(**candidate.pregrasp).to_dict(),
            "params": entry.default_params().replace(**candidate.params).to_dict(),
        }
        return hashlib.sha256(json.dumps(resolved, sort_keys=True).encode()).hexdigest()[:12]


def _keys(table: Mapping[str, Any], allowed: Iterable[str], required: Iterable[str], where: str) -> None:
    unknown = sorted(set(table) - set(allowed))
    missing = [k for k in required if k not in table]
    problems = [f"unknown keys {', '.join(unknown)}"] if unknown else []
    problems += [f"missing {', '.join(missing)}"] if missing else []
    if problems:
        raise SearchError(f"{where}: {'; '.join(problems)}")


def case_trials(grasp: str, cases: Mapping[str, Any], where: str = "[cases]") -> list[Trial]:
    """The trials of a ``[cases]`` table: per template, each size error (object sizes
    clipped into ``object_range``, by default the template's limits, and rounded to
    0.1 mm) with ``repeats`` jittered placements, then every pose offset. Clipping can
    list a case twice (3.5 cm + 0.5 and + 1 cm in the pinch set): it then counts twice,
    as it did in the historical set, and runs once.

    Raises:
        SearchError: for a malformed table or a template size a reported sweep uses.
    """
    entry = grasps.get(grasp)
    _keys(cases, ("templates", "size_errors", "repeats", "pose", "object_range"), ("templates",), where)
    limits = entry.template.limits[entry.sweep.shaping_size]
    lo, hi = cases.get("object_range", limits)
    if not limits[0] <= lo < hi <= limits[1]:
        raise SearchError(f"{where}: object_range [{lo}, {hi}] is not within the template's limits {list(limits)}")
    out: list[Trial] = []
    for size in cases["templates"]:
        size = float(size)
        if any(abs(size - s) < SIZE_TOLERANCE for s in entry.sweep.template_sizes):
            raise SearchError(f"{where}: template {size} m is a reported sweep size, not held out")
        entry.template_for(size)  # raises for a size outside the limits
        for error in cases.get("size_errors", ()):
            obj = round(min(max(size + float(error), lo), hi), 4)
            out += [Trial("size", grasp, size, obj, repeat=r) for r in range(int(cases.get("repeats", 1)))]
        for pose in cases.get("pose", ()):
            _keys(pose, ("axis", "values"), ("axis", "values"), f"{where} pose")
            axis = entry.sweep.axis(pose["axis"]).name
            out += [Trial("pose", grasp, size, size, axis=axis, value=float(v)) for v in pose["values"]]
    return out


def load_search(path: str | Path) -> Search:
    """Read and check a search file: known keys, a registered grasp and protocol, held-out
    templates, unique candidate names, valid changes, exactly one chosen candidate and
    that one without changes.

    Raises:
        SearchError: for a file that cannot be read or run (VmgraspError for invalid values).
    """
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except (OSError, tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise SearchError(f"cannot read search file {path}: {exc}") from None
    where = path.name
    _keys(
        data,
        ("grasp", "protocol", "seed", "description", "cases", "candidates"),
        ("grasp", "cases", "candidates"),
        where,
    )
    entry = grasps.get(data["grasp"])
    protocol = data.get("protocol", "lift")
    if protocol not in PROTOCOLS:
        raise SearchError(f"{where}: unknown protocol {protocol!r}; known: {', '.join(PROTOCOLS)}")
    candidates = []
    for i, table in enumerate(data["candidates"]):
        _keys(table, ("name", "note", "pregrasp", "params", "chosen"), ("name", "note"), f"{where} candidate {i + 1}")
        changes = table.get("pregrasp", {}), table.get("params", {})
        c = Candidate(table["name"], table["note"], *changes, bool(table.get("chosen", False)))
        entry.pregrasp.replace(**c.pregrasp)
        entry.default_params().replace(**c.params)
        if c.chosen and (c.pregrasp or c.params):
            raise SearchError(f"{where}: the chosen candidate {c.name!r} must be the current default (no changes)")
        candidates.append(c)
    names = [c.name for c in candidates]
    if len(set(names)) != len(names):
        raise SearchError(f"{where}: candidate names must be unique")
    if sum(c.chosen for c in candidates) != 1:
        raise SearchError(f"{where}: exactly one candidate must have chosen = true")
    trials = tuple(case_trials(entry.name, data["cases"], f"{where} [cases]"))
    seed, description = int(data.get("seed", 0)), data.get("description", "").strip()
    return Search(path.stem, entry.name, protocol, seed, description, trials, tuple(candidates))


def read_results(path: Path, columns: tuple[str, ...] = COLUMNS) -> list[dict[str, str]]:
    """The rows of a results table (none if it does not exist). A torn last line (an
    interrupted write) is cut off the file and ignored.

    Raises:
        SearchError: for a file with other columns.
    """
    if not path.exists():
        return []
    text = path.read_text()
    if not text.endswith("\n"):
        text = text[: text.rfind("\n") + 1]
        write_text_atomic(path, text)
    reader = csv.DictReader(io.StringIO(text))
    if reader.fieldnames is not None and tuple(reader.fieldnames) != columns:
        raise SearchError(f"{path} is not a tuning results table (columns {reader.fieldnames})")
    return [row for row in reader if None not in row and None not in row.values()]


def append_results(path: Path, rows: list[dict[str, object]], columns: tuple[str, ...] = COLUMNS) -> None:
    """Append rows to the results table (with its header if it is new or empty)."""
    with path.open("a", newline="") as fh:
        writer = csv.DictWriter(fh, columns, lineterminator="\n")
        if fh.tell() == 0:
            writer.writeheader()
        writer.writerows(rows)


def run_candidate(
    search: Search,
    candidate: Candidate,
    workers: int,
    done: dict[tuple[str, str], dict[str, object]],
    results: Path,
    advance: Callable[[int], None],
    closures: dict[tuple[str, float], float] | None = None,
) -> int:
    """Run a candidate's unfinished trials, one template at a time, appending each
    template's rows to the results table and to ``done``, and each plan's closure
    time (its duration) to closures.csv beside it (and to ``closures``, by candidate and size).

    Returns:
        How many trials were run.
    """
    pregrasp = {search.grasp: dict(candidate.pregrasp)}
    runner = TrialRunner(search.protocol, search.seed, workers, overrides=dict(candidate.params), pregrasp=pregrasp)
    config = search.config(candidate)
    ran = 0
    for size in dict.fromkeys(t.template_size for t in search.trials):
        group = [t for t in search.trials if t.template_size == size]
        pending = list({t.trial_id: t for t in group if (candidate.name, t.trial_id) not in done}.values())
        if pending:
            try:
                closure = float(runner.plan_for(pending[0]).times[-1])
            except VmgraspError as exc:
                outcomes = [(t, "invalid", 0, " ".join(str(exc).split())) for t in pending]
            else:
                outcomes = [(t, o.status, int(o.success), " ".join(o.reason.split())) for t, o in runner.run(pending)]
                if closures is not None and (candidate.name, size) not in closures:
                    row = {"candidate": candidate.name, "template_size": size, "closure_time": closure}
                    append_results(results.with_name("closures.csv"), [{**row, "config": config}], CLOSURE_COLUMNS)
                    closures[(candidate.name, size)] = closure
            rows = [
                {
                    "candidate": candidate.name,
                    "trial_id": t.trial_id,
                    "status": status,
                    "success": success,
                    "reason": reason,
                    "config": config,
                }
                for t, status, success, reason in outcomes
            ]
            append_results(results, rows)
            done.update({(candidate.name, str(r["trial_id"])): r for r in rows})
            ran += len(pending)
        advance(len(group))
    return ran


def scores_markdown(
    search: Search,
    done: Mapping[tuple[str, str], Mapping[str, object]],
    closures: Mapping[tuple[str, float], float] | None = None,
) -> str:
    """The scores table: per candidate held / total, the invalid starts, the mean and
    longest closure time (the plans' durations) (where recorded), the recorded note."""
    total = len(search.trials)
    lines = [f"# Held-out search {search.name}: {search.grasp}, protocol {search.protocol}, seed {search.seed}", ""]
    if search.description:
        lines += [" ".join(search.description.split()), ""]
    lines += ["| candidate | held / total | invalid | closure mean / max [s] | recorded | |", "|" + "---|" * 6]
    for c in search.candidates:
        times = [t for (name, _), t in (closures or {}).items() if name == c.name]
        sizes = len({t.template_size for t in search.trials})
        closure = f"{sum(times) / len(times):.1f} / {max(times):.1f}" if times else ""
        if times and len(times) < sizes:  # sizes run before closure times were recorded, or with no plan
            closure += f" ({len(times)} of {sizes} templates)"
        rows = [done[(c.name, t.trial_id)] for t in search.trials if (c.name, t.trial_id) in done]
        held = sum(str(r["success"]) == "1" for r in rows)
        invalid = sum(r["status"] == "invalid" for r in rows)
        score = "not run" if not rows else f"{held}/{total}" if len(rows) == total else f"{held}/{len(rows)} run"
        name, mark = (f"**{c.name}**", "chosen") if c.chosen else (c.name, "")
        lines.append(f"| {name} | {score} | {invalid if rows else ''} | {closure} | {c.note} | {mark} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    """Run a search file's candidates (or some of them), write and print the scores.

    Returns:
        The exit status: 0, or 2 for a search file or results table that cannot be used.
    """
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("search", type=Path, help="a search file, e.g. benchmarks/tuning/lateral_pinch.toml")
    parser.add_argument("--workers", type=int, default=2, help="rollout threads (default 2)")
    parser.add_argument("--out", type=Path, help="output folder (default benchmarks/results/tuning/NAME/)")
    parser.add_argument("--only", nargs="+", metavar="CANDIDATE", help="run only these candidates")
    args = parser.parse_args(argv)
    err = Console(stderr=True)
    try:
        search = load_search(args.search)
        selected = [search.candidate(n) for n in args.only] if args.only else list(search.candidates)
        out = args.out or RESULTS / search.name
        out.mkdir(parents=True, exist_ok=True)
        results = out / "results.csv"
        configs = {c.name: search.config(c) for c in search.candidates}
        rows = read_results(results)
        done = {(r["candidate"], r["trial_id"]): r for r in rows if configs.get(r["candidate"]) == r["config"]}
        closures = {
            (r["candidate"], float(r["template_size"])): float(r["closure_time"])
            for r in read_results(out / "closures.csv", CLOSURE_COLUMNS)
            if configs.get(r["candidate"]) == r["config"]
        }
    except (SearchError, VmgraspError) as exc:
        err.print(f"error: {exc}", markup=False, highlight=False)
        return 2
    start, ran = time.perf_counter(), 0
    with Progress(console=err) as progress:
        task = progress.add_task(search.name, total=len(selected) * len(search.trials))
        for c in selected:
            progress.update(task, description=f"{search.name}: {c.name}")
            ran += run_candidate(search, c, args.workers, done, results, lambda n: progress.advance(task, n), closures)
    text = scores_markdown(search, done, closures)
    write_text_atomic(out / "scores.md", text)
    print(text, end="")
    err.print(f"{ran} trials run in {time.perf_counter() - start:.0f} s; results in {out}", highlight=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
