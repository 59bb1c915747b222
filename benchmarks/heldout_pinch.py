"""Held-out lateral-pinch cases with the current defaults: the chosen candidate of
benchmarks/tuning/lateral_pinch.toml (144 lift trials, the set the pinch pre-grasp is
chosen on; the whole search and its record: benchmarks/tune.py on that file).

Run: python benchmarks/heldout_pinch.py [--workers 2] [--out DIR]
Writes results.csv and scores.md (default benchmarks/results/tuning/lateral_pinch/) and
prints the scores; results.csv gives every failed case's status and reason.
"""

from __future__ import annotations

import sys
from pathlib import Path

from tune import main  # benchmarks/ is on the path when this file is run as a script

if __name__ == "__main__":
    search = Path(__file__).resolve().parent / "tuning" / "lateral_pinch.toml"
    sys.exit(main([str(search), "--only", "chosen", *sys.argv[1:]]))
