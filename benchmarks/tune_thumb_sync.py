"""Choose the power sphere's thumb timing on balls on a table: synthetic balls, never a
reported object.

In the power sphere's planning simulation the thumb, which starts nearest the ball,
reaches it 1.2-1.9 s before the other fingers. ``Params.thumb_sync`` retimes the thumb's
commands to take back that share of its lead (vmgrasp.retiming.thumb_synced; 1: it
arrives with the first of the other fingers). The held-out searches
benchmarks/tuning/power_sphere_sync*.toml put the ball on a bead stand, which holds it
against an early thumb; a ball on a table is free to roll. The balls are icospheres
generated here (BALLS, from 3.5 to 11 cm: the power sphere's range on a table), resting on
the table, loaded as a user's mesh (default density 700 kg/m^3, friction 1.0), each grasped
as in ``vmgrasp objects run``: placed and planned once, then executed at the nominal
placement and at 4 jittered ones (seed 0); a candidate's score is its successful trials.

    python benchmarks/tune_thumb_sync.py [--workers 2]

writes benchmarks/results/tuning/thumb_sync/scores.md (about 3 minutes on two cores).
"""

from __future__ import annotations

from pathlib import Path

from tune_large_sphere import run_balls

from vmgrasp.sweeps.placement import PlanSettings

BALLS = (0.035, 0.04, 0.045, 0.05, 0.06, 0.07, 0.08, 0.085, 0.09, 0.095, 0.10, 0.105, 0.11)
"""[m] the synthetic balls' diameters."""
CANDIDATES = {
    "0 (the simulation's timing; the default before)": 0.0,
    "0.5": 0.5,
    "1 (chosen: with the first finger)": 1.0,
}
"""Candidate ``thumb_sync`` shares of the power sphere."""
OUT = Path(__file__).parent / "results" / "tuning" / "thumb_sync" / "scores.md"


def main() -> None:
    run_balls(
        BALLS,
        {name: PlanSettings(overrides={"power_sphere": {"thumb_sync": share}}) for name, share in CANDIDATES.items()},
        title="The power sphere's thumb timing on balls on a table: synthetic balls",
        script="tune_thumb_sync.py",
        column="`thumb_sync`",
        out=OUT,
    )


if __name__ == "__main__":
    main()
