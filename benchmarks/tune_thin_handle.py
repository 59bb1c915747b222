"""Choose when the fit takes a handle thinner than the wrap's smallest cylinder as the held
part: generated handles, never a reported object.

The fit's cylinder is the longest run of slices of one diameter (vmgrasp.objects.fit).
When that run is thinner than the wrap closes on (1.5 cm), the fit takes the longest run
among the thicker slices instead, which is a knife's handle beside its blade, but a
toothbrush's 3 cm head beside its handle: too short to wrap, so the toothbrush is pinched
at one end as a flat box, and slips. ``vmgrasp.objects.fit.THIN_HANDLE`` keeps the thin
run as the held part, planned at the wrap's smallest diameter, when it is at least that
thick and no thicker run is long enough to wrap; ``THIN_ROD`` extends that to rods with no
thick slice at all (a pencil). Each candidate is a pair of them (0: off, as before).

The handles are generated here (HANDLES: a thin handle lying on the table with a head at
one end, or a plain rod; none the size of a shipped object's fit), loaded as a user's
mesh at a tool's density (1200 kg/m^3, friction 1.0), each grasped as in ``vmgrasp
objects run``: placed and planned once, then executed at the nominal placement and at 4
jittered ones (seed 0); a candidate's score is its successful trials, and a handle is held
when 3 or more of its 5 succeed. The generated shapes of the other flat and lying searches
(benchmarks/tune_long_box.py's bars at both densities, benchmarks/tune_pipeline.py's
SHAPES) are fitted under every candidate; those whose fit any candidate changes are
grasped beside the handles, and the others are counted as unchanged.

    python benchmarks/tune_thin_handle.py [--workers 2]

writes benchmarks/results/tuning/thin_handle/scores.md (about 6 minutes on two cores).
"""

from __future__ import annotations

import argparse
import contextlib
import tempfile
import time
from pathlib import Path
from unittest import mock

import mujoco
import numpy as np
import trimesh
from pinned import (  # benchmarks/ is on the path
    STOP40_PINNED,
    STOP43_PINNED,
    STOP45_PINNED,
)
from tune_large_sphere import score, write_held_table
from tune_long_box import BARS, CATEGORIES, flat_bar
from tune_pipeline import export_pieces, shape_objects, slug

import vmgrasp
from vmgrasp.objects import EverydayObject, fit
from vmgrasp.sweeps.placement import PlacementRules

HANDLES = {
    # name: (handle (length, width, thickness) [m] or a rod's (length, diameter), head or None)
    # a brush: a flat handle and a taller head at its end (bristles up)
    "brush 13 x 1.1 x 1 cm, 3.5 cm head": ("bar", (0.13, 0.011, 0.010), (0.035, 0.014, 0.022)),
    "brush 14 x 1.3 x 1.2 cm, 3 cm head": ("bar", (0.14, 0.013, 0.012), (0.030, 0.020, 0.018)),
    "brush 11 x 1 x 0.9 cm, 2.5 cm head": ("bar", (0.11, 0.010, 0.009), (0.025, 0.016, 0.020)),
    # a spanner: a flat handle and a wide jaw
    "spanner 14 x 1.6 x 0.7 cm, 4 cm jaw": ("bar", (0.14, 0.016, 0.007), (0.035, 0.040, 0.009)),
    "spanner 16 x 1.4 x 0.9 cm, 3 cm jaw": ("bar", (0.16, 0.014, 0.009), (0.030, 0.032, 0.011)),
    # a spatula: a flat handle and a wide thin blade
    "spatula 15 x 1.4 x 1 cm, 6 cm blade": ("bar", (0.15, 0.014, 0.010), (0.06, 0.055, 0.004)),
    # a round handle and a block at its end (a paintbrush, a drumstick's head)
    "paintbrush 1.2 x 14 cm, 3 cm ferrule": ("rod", (0.14, 0.012), (0.030, 0.018, 0.018)),
    "stick 1.1 x 18 cm, 3 cm head": ("rod", (0.18, 0.011), (0.030, 0.025, 0.025)),
    "stick 1.4 x 12 cm, 2.5 cm head": ("rod", (0.12, 0.014), (0.025, 0.022, 0.022)),
    # plain rods: no thick slice at all (THIN_ROD)
    "rod 1 x 16 cm": ("rod", (0.16, 0.010), None),
    "rod 1.2 x 18 cm": ("rod", (0.18, 0.012), None),
    "rod 1.4 x 14 cm": ("rod", (0.14, 0.014), None),
    # between the candidates' thresholds
    "rod 0.9 x 15 cm": ("rod", (0.15, 0.009), None),
    "brush 14 x 0.8 x 0.8 cm, 3 cm head": ("bar", (0.14, 0.008, 0.008), (0.030, 0.016, 0.020)),
    # thinner still (a chopstick, a skewer)
    "rod 0.7 x 20 cm": ("rod", (0.20, 0.007), None),
    "brush 15 x 0.7 x 0.6 cm, 3 cm head": ("bar", (0.15, 0.007, 0.006), (0.030, 0.015, 0.018)),
    "rod 0.5 x 18 cm": ("rod", (0.18, 0.005), None),
    "rod 0.4 x 20 cm": ("rod", (0.20, 0.004), None),
    "brush 15 x 0.5 x 0.5 cm, 3 cm head": ("bar", (0.15, 0.005, 0.005), (0.030, 0.015, 0.018)),
    # thin flat things lying flat (a ruler, a card)
    "ruler 30 x 3 x 0.3 cm": ("bar", (0.30, 0.03, 0.003), None),
    "ruler 15 x 2.5 x 0.4 cm": ("bar", (0.15, 0.025, 0.004), None),
    "card 9 x 5.5 x 0.3 cm": ("bar", (0.09, 0.055, 0.003), None),
}
"""The generated handles."""
CANDIDATES = {
    "off: the thick part first (before)": (0.0, False),
    "6 mm": (0.006, False),
    "8 mm": (0.008, False),
    "10 mm": (0.010, False),
    "12 mm": (0.012, False),
    "4 mm, plain rods too (chosen)": (0.004, True),
    "5 mm, plain rods too": (0.005, True),
    "6 mm, plain rods too": (0.006, True),
    "8 mm, plain rods too": (0.008, True),
    "10 mm, plain rods too": (0.010, True),
}
"""Candidate (``THIN_HANDLE`` [m], ``THIN_ROD``)."""
OUT = Path(__file__).parent / "results" / "tuning" / "thin_handle" / "scores.md"


def handle(folder: Path, name: str, kind: str, sizes: tuple[float, ...],
           head: tuple[float, float, float] | None) -> EverydayObject:  # fmt: skip
    """A handle along x lying on the table, with a ``head`` box (length, width, height [m])
    whose end is the handle's +x end, both resting on z = 0; two convex pieces, a tool's
    density."""
    if kind == "bar":
        length, width, thick = sizes
        part = trimesh.creation.box((length, width, thick))
        part.apply_translation((0.0, 0.0, thick / 2))
    else:
        length, diameter = sizes
        part = trimesh.creation.cylinder(radius=diameter / 2, height=length, sections=32)
        part.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0.0, 1.0, 0.0]))
        part.apply_translation((0.0, 0.0, diameter / 2))
    parts = [part]
    if head is not None:
        block = trimesh.creation.box(head)
        block.apply_translation((length / 2 - head[0] / 2, 0.0, head[2] / 2))
        parts.append(block)
    return export_pieces(folder, slug(name), parts, "tool")


@contextlib.contextmanager
def candidate_fit(name: str):
    """The fit with candidate ``name``'s ``THIN_HANDLE`` and ``THIN_ROD``, for the duration."""
    thin, rod = CANDIDATES[name]
    with mock.patch.object(fit, "THIN_HANDLE", thin), mock.patch.object(fit, "THIN_ROD", rod):
        yield


def fits_under(objects: list[EverydayObject]) -> dict[str, list[tuple]]:
    """Each candidate's fitted candidates (kind, rounded sizes) per object."""
    out = {}
    for name in CANDIDATES:
        with candidate_fit(name):
            out[name] = [tuple((c.kind, tuple(round(v, 5) for v in c.sizes.values())) for c in
                               fit.fit_template(o.mesh()).candidates) for o in objects]  # fmt: skip
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="vmgrasp-handles-") as tmp:
        folder = Path(tmp)
        objects = [handle(folder, name, *spec) for name, spec in HANDLES.items()]
        others = [flat_bar(folder, f"bar {cat} {a * 100:g} x {b * 100:g} x {c * 100:g} cm", a, b, c, category=cat)
                  for cat in CATEGORIES for a, b, c in BARS]  # fmt: skip
        others += shape_objects(folder)
        fitted = fits_under(others)
        changed = [o for k, o in enumerate(others) if len({str(f[k]) for f in fitted.values()}) > 1]
        objects += changed
        names = list(HANDLES) + [o.name for o in changed]
        table = {}
        for name in CANDIDATES:
            with candidate_fit(name):
                pinned = PlacementRules(**STOP40_PINNED, **STOP43_PINNED, **STOP45_PINNED)
                table.update(score(objects, {name: pinned}, args.workers))
    wall = time.perf_counter() - start
    lines = [
        "# When a thin handle is the held part: generated handles",
        "",
        f"vmgrasp {vmgrasp.__version__}, MuJoCo {mujoco.__version__}; `python benchmarks/tune_thin_handle.py "
        f"--workers {args.workers}`, {wall:.0f} s. Handles generated by the script, lying on the table (a user's "
        "mesh at a tool's 1200 kg/m^3; friction 1.0), each placed and planned once and executed at its nominal "
        "placement and 4 jittered ones (seed 0); successful trials of 5 per handle, and handles held (3 or more "
        "of 5). A candidate is `vmgrasp.objects.fit.THIN_HANDLE` (and `THIN_ROD`): a run of slices thinner than "
        "the wrap's smallest cylinder but at least that thick is the held part when no thicker run is long "
        "enough to wrap.",
        "",
        f"The other generated flat and lying shapes ({len(others)}: benchmarks/tune_long_box.py's bars at both "
        f"densities and benchmarks/tune_pipeline.py's SHAPES) were fitted under every candidate: "
        f"{len(changed)} fit differently under some candidate"
        + (f" and are grasped beside the handles ({', '.join(o.name for o in changed)})" if changed else "")
        + f"; {len(others) - len(changed)} fit the same under all, so grasp the same.",
        "",
    ]
    write_held_table(OUT, lines, "candidate", names, table, "handles")


if __name__ == "__main__":
    main()
