"""Choices of the pipeline's perception, compared on objects kept apart from the reported ones.

The tuning objects are the everyday objects' tuning subset (vmgrasp.sweeps.object_run.tuning_subset)
less the paper set the pipeline reports on (vmgrasp.sweeps.pipeline_run.PAPER_SET); the trial
seeds (100 to 104) are not the batch's. Each candidate is a change of PipelineSettings.

    python benchmarks/tune_pipeline.py [--workers 2] [--only NAME ...] [--set tuning|shapes|thick|wide|handles|oversize]
        [--fresh]

writes benchmarks/results/tuning/pipeline/scores.md (trials succeeded per candidate, and per object);
``--set shapes`` runs the synthetic SHAPES instead (round objects that are not balls, and guards)
and writes scores_shapes.md; ``--set thick`` (stop 41) the thick flat shapes of
benchmarks/tune_thick_box.py, each as a packaged box and as a tool, and writes scores_thick.md;
``--set wide`` (stop 41) the WIDE sections near the wrap's largest diameter (scores_wide.md);
``--set handles`` (stop 42) the lying screwdrivers of HANDLES (scores_handles.md); ``--set
oversize`` (stop 43) the balls and jars of benchmarks/tune_oversize_sphere.py, just over the
power sphere's largest (scores_oversize.md).
Each finished trial is appended to trials.csv beside it, keyed by its candidate's settings and
MuJoCo's version: an interrupted run resumes where it stopped, and a candidate whose settings
changed is rerun. After a change of the code (not of the settings), rerun with ``--fresh``.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import hashlib
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import mujoco
import numpy as np
from rich.console import Console
from rich.progress import Progress

from vmgrasp.objects import EverydayObject
from vmgrasp.sweeps.object_run import tuning_subset
from vmgrasp.sweeps.pipeline import PipelineSettings, run_trial
from vmgrasp.sweeps.pipeline_run import PAPER_SET
from vmgrasp.sweeps.placement import PlacementRules
from vmgrasp.sweeps.table import truncate_torn_tail

SEEDS = (100, 101, 102, 103, 104)
OUT = Path(__file__).parent / "results" / "tuning" / "pipeline"
ADOPTED = "a can from 7 cm taken by its top first, straight down (adopted)"
"""Today's defaults (stop 45), the candidate whose settings are ``PipelineSettings()``."""
COLUMNS = ("candidate", "config", "mujoco", "object", "seed", "success", "stage", "kind")


STOP29_FIT = {"fit_surface": "hull", "lying_axis_refits": 0, "visible_score": False, "field_all_kinds": False}
"""The cloud fit's stop-30 choices, off: the candidates compared before them keep their meaning."""


STOP30 = {"seen_pinch_surface": "hull"}
"""The pipeline's stop-31 choice, off: the candidates compared before it keep their meaning."""


STOP31_RULES = {"top_sphere": False}
"""The placement rule's stop-32 choice (a wide can's top as a sphere), off: the candidates
compared before it keep their meaning."""


STOP32_RULES = {"ball_centre_height": 0.0}
"""The placement rule's stop-33 choice (a small ball's centre further out along the
fingers), off: the candidates compared before it keep their meaning."""
STOP32_REPR = ", ball_centre_height=0.0, ball_centre_below=0.08"
"""Those fields' repr where they keep the earlier behaviour: left out of a candidate's key
(``_config``), so that its cached trials, run before the fields existed, still count."""


STOP33_RULES = {"standing_box_wrap": False, "long_box_ratio": 0.0}
"""The placement rule's stop-34 choices (a box standing on edge and a long flat box wrapped
first), off: the candidates compared before them keep their meaning."""
STOP33_REPR = ", preferred_clearance=0.0, standing_box_wrap=False, long_box_ratio=0.0"
"""The stop-34 fields' repr where they keep the earlier behaviour (left out of the key as
``STOP32_REPR`` is)."""


STOP34_RULES = {"long_box_ratio": 2.0, "long_box_span": 0.0}
"""The placement rule's long-box fields as stop 34 left them."""
STOP34_FIT = {"thin_handle": False}
"""The cloud fit's stop-35 choice (a thin refitted handle planned at the wrap's least
diameter), off: the candidates compared before it keep their meaning."""
STOP34_REPR = (", long_box_span=0.0", ", thin_handle=False")
"""The stop-35 fields' reprs where they keep the earlier behaviour (left out of the key as
``STOP32_REPR`` is)."""


STOP35_PLAN = {"medium_wrap": {"thumb_sync": 0.0}}
"""The medium wrap's thumb as every plan had it until stop 36 (Params.thumb_sync 0, the
registry's default then; 1 since): the candidates compared before keep their meaning."""
STOP35_REPR = ("overrides={'medium_wrap': {'thumb_sync': 0.0}}", "overrides={}")
"""That override's repr and what it stands in for in the key: the candidates' cached trials,
run when it was the registry's default, still count."""


STOP36_REPR = ", jitter_shift=0.0, jitter_yaw=0.0"
"""The placement rule's stop-36 fields (the jitter clearance, compared and not adopted) where
they keep the earlier behaviour (left out of the key as ``STOP32_REPR`` is)."""
STOP37_REPR = ", jitter_search=True, jitter_thumb=0.0"
"""The placement rule's stop-37 fields (the jitter search switch and the wider open thumb)
where they keep the earlier behaviour (left out of the key as ``STOP32_REPR`` is)."""
STOP38_REPR = ", thick_box_sphere=0.0, thick_box_sphere_below=0.08"
"""The placement rule's stop-38 fields (a thick flat box taken from above by the power sphere)
where they keep the earlier behaviour (left out of the key as ``STOP32_REPR`` is)."""
STOP39_REPR = (", thick_box_sphere_least=0.0", ", section_width_share=0.0", ", section_far_share=0.0")
"""The placement rule's stop-39 fields (the thick-box rule's sphere enlarged to a floor, the
wrap's share of a flattened section's width) where they keep the earlier behaviour (left out
of the key as ``STOP32_REPR`` is)."""

STOP40_REPR = ", sphere_span_cap=0.0"
"""The cloud fit's stop-41 field (a seen sphere too wide for the cloud gives way to the fitted
surface's) where it keeps the earlier behaviour (left out of the key as ``STOP32_REPR`` is)."""
STOP41_REPR = ", wide_section_margin=0.0"
"""The cloud fit's second stop-41 field (a seen section just over the wrap's largest diameter
planned at it) where it keeps the earlier behaviour (left out of the key as ``STOP32_REPR`` is)."""
STOP42_REPR = ", wide_section_upright=True"
"""The cloud fit's stop-42 field (the wide section for a lying cylinder only) where it keeps the
earlier behaviour (left out of the key as ``STOP32_REPR`` is)."""
STOP43_REPR = (", oversize_sphere_ranked=True", ", oversize_sphere=0.0")
"""The placement rule's stop-43 fields (a sphere just over the power sphere's largest planned at
it, in the fit's ranking) where they keep the earlier behaviour (left out of the key as
``STOP32_REPR`` is)."""
STOP44_REPR = (", thick_box_centre_height=0.0", ", oversize_centre_height=0.0")
"""The placement rule's stop-44 fields (the thick-box rule's sphere placed along the fingers on its
own, searched and not adopted; the oversize sphere's centre along the fingers) where they keep
the earlier behaviour (left out of the key as ``STOP32_REPR`` is)."""
STOP45_REPR = ", top_sphere_from=0.0, top_sphere_tilts=()"
"""The placement rule's stop-45 fields (an upright cylinder from 7.6 cm taken by the sphere on its
top first, straight down first) where they keep the earlier behaviour (left out of the key as
``STOP32_REPR`` is)."""


STOP36_RULES = {"jitter_shift": 0.0, "jitter_yaw": 0.0, "jitter_search": True, "jitter_thumb": 0.0}
"""The placement rule's stop-37 choice (the open thumb turned out where the perception error's
corners need it), off: the candidates compared before it keep their meaning (their repr is
then ``STOP36_REPR`` and ``STOP37_REPR``, left out of the key)."""


STOP37_RULES = {"thick_box_sphere": 0.0, "thick_box_sphere_below": 0.08}
"""The placement rule's stop-38 choice (a thick flat box taken from above by the power sphere),
off: the candidates compared before it keep their meaning (their repr is then ``STOP38_REPR``,
left out of the key)."""


STOP39_RULES = {"section_far_share": 0.0}
"""The placement rule's stop-40 choice (an upright cylinder's wrap moved towards its fingers'
side by half of how far its held section reaches beyond the template's circle there), off:
the candidates compared before it keep their meaning (their repr is then ``STOP39_REPR``'s,
left out of the key)."""


STOP40_FIT = {"sphere_span_cap": 0.0}
"""The cloud fit's stop-41 choice (a seen sphere wider than twice the completed cloud's largest
extent gives way to the height field's), off: the candidates compared before it keep their
meaning (their repr is then ``STOP40_REPR``'s, left out of the key)."""


STOP41_FIT = {"wide_section_margin": 0.0, "wide_section_upright": True}
"""The cloud fit's stop-42 choice (a lying seen section up to 10 mm over the wrap's largest
diameter planned at it), off: the candidates compared before it keep their meaning (their repr
is then ``STOP41_REPR``'s and ``STOP42_REPR``'s, left out of the key)."""


STOP42_RULES = {"oversize_sphere": 0.0}
"""The placement rule's stop-43 choice (a sphere up to 15 mm over the power sphere's largest
planned at it), off: the candidates compared before it keep their meaning (their repr is then
``STOP43_REPR``'s, left out of the key)."""


STOP43_RULES = {"oversize_centre_height": 0.0}
"""The placement rule's stop-44 choice (the oversize sphere's centre further out along the open
fingers), off (the registry's 8 cm): the candidates compared before it keep their meaning (their
repr is then ``STOP44_REPR``'s, left out of the key)."""


STOP44_RULES = {"top_sphere_from": 0.0, "top_sphere_tilts": ()}
"""The placement rule's stop-45 choice (an upright cylinder from 7.6 cm taken by the sphere on its
top first, straight down first), off: the candidates compared before it keep their meaning
(their repr is then ``STOP45_REPR``'s, left out of the key)."""


STOP45_RULES = {"top_sphere_from": 0.076}
"""The placement rule's stop-45 threshold as first adopted (7.6 cm; lowered to 7 cm the same
stop): the candidate run with it keeps its meaning."""


def _before_stop45(s: PipelineSettings) -> PipelineSettings:
    """``s`` with the placement rule's stop-45 top sphere only for a cylinder too wide to wrap."""
    return dataclasses.replace(s, rules=dataclasses.replace(s.rules, **STOP44_RULES))


def _before_stop44(s: PipelineSettings) -> PipelineSettings:
    """``s`` with the placement rule's stop-44 oversize sphere's centre at the registry's."""
    return _before_stop45(dataclasses.replace(s, rules=dataclasses.replace(s.rules, **STOP43_RULES)))


def _before_stop43(s: PipelineSettings) -> PipelineSettings:
    """``s`` with the placement rule's stop-43 oversize sphere off (and stop 44's centre)."""
    return _before_stop44(dataclasses.replace(s, rules=dataclasses.replace(s.rules, **STOP42_RULES)))


def _before_stop42(s: PipelineSettings) -> PipelineSettings:
    """``s`` with the cloud fit's stop-42 lying wide section and the stop-43 oversize sphere off."""
    return _before_stop43(dataclasses.replace(s, fit=dataclasses.replace(s.fit, **STOP41_FIT)))


def _before_stop41(s: PipelineSettings) -> PipelineSettings:
    """``s`` with the cloud fit's stop-41 cap on a seen sphere and the stop-42 choices off."""
    return _before_stop42(dataclasses.replace(s, fit=dataclasses.replace(s.fit, **STOP40_FIT)))


def _before_stop40(s: PipelineSettings) -> PipelineSettings:
    """``s`` with the placement rule's stop-40 wrap moved for a flattened section and the cloud
    fit's stop-41 cap on a seen sphere off."""
    return _before_stop41(dataclasses.replace(s, rules=dataclasses.replace(s.rules, **STOP39_RULES)))


def _before_stop38(s: PipelineSettings) -> PipelineSettings:
    """``s`` with the placement rule's stop-38 thick flat box rule and stop-40 wrap move off."""
    return _before_stop40(dataclasses.replace(s, rules=dataclasses.replace(s.rules, **STOP37_RULES)))


def _before_stop37(s: PipelineSettings) -> PipelineSettings:
    """``s`` with the placement rule's stop-37 open thumb and stop-38 thick flat box rule off."""
    return _before_stop38(dataclasses.replace(s, rules=dataclasses.replace(s.rules, **STOP36_RULES)))


def _before_stop36(s: PipelineSettings) -> PipelineSettings:
    """``s`` with the medium wrap's stop-36 thumb timing off (its plans' thumb on the planning
    simulation's timing, as every candidate before stop 36 was run) and the stop-37 open thumb."""
    overrides = {grasp: {**s.plan.overrides.get(grasp, {}), **fields} for grasp, fields in STOP35_PLAN.items()}
    return _before_stop37(dataclasses.replace(s, plan=dataclasses.replace(s.plan, overrides={**s.plan.overrides,
                                                                                             **overrides})))


def _before_stop35(s: PipelineSettings) -> PipelineSettings:
    """``s`` with the cloud fit's and the placement rule's stop-35 choices and the wrap's stop-36
    thumb timing off (the mesh fit's thin handle, vmgrasp.objects.fit.THIN_HANDLE, reaches none
    of this search's views: benchmarks/subset_reach.py --pipeline)."""
    return _before_stop36(dataclasses.replace(s, rules=dataclasses.replace(s.rules, **STOP34_RULES),
                                              fit=dataclasses.replace(s.fit, **STOP34_FIT)))  # fmt: skip


def _before_stop34(s: PipelineSettings) -> PipelineSettings:
    """``s`` with the placement rule's stop-34 and stop-35 choices off."""
    return dataclasses.replace(_before_stop35(s), rules=dataclasses.replace(_before_stop35(s).rules, **STOP33_RULES))


def _before_stop33(s: PipelineSettings) -> PipelineSettings:
    """``s`` with the placement rule's stop-33 and stop-34 choices off."""
    return _before_stop34(dataclasses.replace(s, rules=dataclasses.replace(s.rules, **STOP32_RULES)))


def _before_stop32(s: PipelineSettings) -> PipelineSettings:
    """``s`` with the placement rule's stop-32 and stop-33 choices off."""
    return _before_stop33(dataclasses.replace(s, rules=dataclasses.replace(s.rules, **STOP31_RULES)))


def _with_fit(base: PipelineSettings, **changes) -> PipelineSettings:
    """``base`` with these changes of its cloud fit's settings (the stop-30, stop-31 and stop-32
    choices off unless changed)."""
    fit = dataclasses.replace(base.fit, **{**STOP29_FIT, **changes})
    return _before_stop32(dataclasses.replace(base, **STOP30, fit=fit))


def _fit(**changes) -> PipelineSettings:
    # (the hull's centre of mass 1 cm behind an edge, as these were compared)
    base = PipelineSettings(com_cell=0.0, seen_com_margin=0.01, seen_com_fallbacks=())
    return _with_fit(base, **{"seen_width_margin": -1.0, **changes})


def _today(**changes) -> PipelineSettings:
    """Stop 29's pipeline settings (the stop-30 fit choices off) with these changes of the cloud fit's."""
    return _with_fit(PipelineSettings(), **changes)


def _com(cell: float, margin: float) -> PipelineSettings:
    """The perceived centre of mass from columns ``cell`` wide (0: the hull's), ``margin`` behind an
    edge, no smaller margin after it (as these were compared)."""
    return _with_fit(PipelineSettings(com_cell=cell, seen_com_margin=margin, seen_com_fallbacks=()),
                     seen_width_margin=-1.0)


def _field_fit(cell: float) -> PipelineSettings:
    return _today(fit_surface="height_field", field_cell=cell)


def _wide_section(margin: float, *, upright: bool = True) -> PipelineSettings:
    """Stop 41's pipeline with the cloud fit's ``wide_section_margin`` at ``margin`` [m], for an
    upright cylinder too or (``upright`` False) a lying one only."""
    s = _before_stop42(PipelineSettings())
    fit = dataclasses.replace(s.fit, wide_section_margin=margin, wide_section_upright=upright)
    return dataclasses.replace(s, fit=fit)


def _seen_com(fallbacks: tuple[float, ...]) -> PipelineSettings:
    """Stop 41's pipeline with ``seen_com_fallbacks`` at ``fallbacks`` [m]."""
    return dataclasses.replace(_before_stop42(PipelineSettings()), seen_com_fallbacks=fallbacks)


def _oversize_sphere(margin: float, *, ranked: bool = True) -> PipelineSettings:
    """Stop 42's pipeline with the placement rule's ``oversize_sphere`` at ``margin`` [m], in the
    fit's ranking or (``ranked`` False) after every candidate within the hand's sizes."""
    s = _before_stop43(PipelineSettings())
    rules = dataclasses.replace(s.rules, oversize_sphere=margin, oversize_sphere_ranked=ranked)
    return dataclasses.replace(s, rules=rules)


def _oversize_centre(height: float) -> PipelineSettings:
    """Stop 43's pipeline with the placement rule's ``oversize_centre_height`` at ``height`` [m]."""
    s = _before_stop44(PipelineSettings())
    return dataclasses.replace(s, rules=dataclasses.replace(s.rules, oversize_centre_height=height))


def _seen_sphere_cap(cap: float) -> PipelineSettings:
    """Stop 41's pipeline with the cloud fit's ``sphere_span_cap`` at ``cap``."""
    s = _before_stop42(PipelineSettings())
    return dataclasses.replace(s, fit=dataclasses.replace(s.fit, sphere_span_cap=cap))


CANDIDATES = {
    # a cylinder's section: the circle through the seen wall, or the hull's section where the circle is wider
    # (run before the sphere rule existed: 12 / 54 against 16 / 54; hull_caps_circle adopted)
    "circle always": _fit(hull_caps_circle=False, sphere_rms=0.0, along_rays=()),
    "hull caps the circle": _fit(hull_caps_circle=True, sphere_rms=0.0, along_rays=()),
    # then: a graspable sphere fitting the seen points within sphere_rms goes first
    "hull caps, sphere within 2 mm first": _fit(hull_caps_circle=True, sphere_rms=0.002, along_rays=()),
    "hull caps, sphere within 3 mm first": _fit(hull_caps_circle=True, sphere_rms=0.003, along_rays=()),
    # then: circles and spheres refitted along the camera's rays (the depth noise's direction)
    # (90 trials: 21, 24 and 21 against 23; 3 mm adopted; cylinders only 22, spheres only 25: within three
    # trials of each other, both kinds kept for the fit errors they remove, docs/pipeline.md)
    "along the rays, within 4 mm": _fit(ray_shell=0.004),
    "along the rays, within 3 mm": _fit(ray_shell=0.003),
    "along the rays, within 6 mm": _fit(ray_shell=0.006),
    "along the rays, cylinders only": _fit(along_rays=("cylinder",)),
    "along the rays, spheres only": _fit(along_rays=("sphere",)),
    # then (along the rays within 3 mm): the perceived object's centre of mass, for a lying handle at a table's
    # edge, from a height field of the cloud instead of the completed cloud's hull's centroid
    "height-field centre of mass, 5 mm columns": _com(0.005, 0.01),
    "height-field centre of mass, 10 mm columns": _com(0.01, 0.01),
    # and the perceived centre of mass kept further behind the edge (one view misplaces a real one by 1-2 cm)
    "hull centre of mass, 2 cm behind the edge": _com(0.0, 0.02),
    "hull centre of mass, 3 cm behind the edge": _com(0.0, 0.03),
    "height-field centre of mass, 2 cm behind the edge": _com(0.005, 0.02),
    "height-field centre of mass, 3 cm behind the edge": _com(0.005, 0.03),
    "height-field centre of mass, 4 cm behind the edge": _com(0.005, 0.04),
    # then (stop 22): the templates first fitted to the cloud's height field instead of the completed cloud's
    # convex hull (vmgrasp.perception.height_field: a lying handle stays apart from its head or bowl); 37, 37 and
    # 32 of 90 against 36: a trial, not adopted
    "height-field fit, 3 mm columns": _field_fit(0.003),
    "height-field fit, 4 mm columns": _field_fit(0.004),
    "height-field fit, 6 mm columns": _field_fit(0.006),
    # then (stop 24): the visible surface decides between a round object's sphere and the hull's first candidate
    # (a pear: the completed hull's vertical walls rank a cylinder first); a sphere fitted free on one view of an
    # object that is not a ball comes out far too large (8.6 to 21 cm on the pear), one resting on the table does not
    "sphere within 0 mm of the first, free": _today(sphere_margin=0.0, sphere_on_table=False),
    "sphere within 0 mm of the first, resting on the table": _today(sphere_margin=0.0, sphere_on_table=True),
    "sphere within 1 mm of the first, resting on the table": _today(sphere_margin=0.001, sphere_on_table=True),
    "sphere resting on the table, no margin": _today(sphere_margin=-1.0, sphere_on_table=True),
    # then (stop 25): a seen sphere of 8 cm or more tilted 30 deg first, as the everyday objects' rule does
    # (PlacementRules.large_sphere, chosen on generated balls); the adopted keeps every seen sphere straight
    # from above first (PipelineSettings.seen_large_sphere = 1.0)
    "seen large spheres tilted first (the objects' rule)": _with_fit(PipelineSettings(
        seen_large_sphere=PlacementRules().large_sphere)),
    # then (stop 29): after every edge with the perceived centre of mass 3 cm behind it, the same with it 1 cm
    # behind (the everyday objects' and the ground truth's margin): a short lying handle (the 11.6 cm marker, a
    # generated 2 x 11 cm rod) has no grasp on its held part 3 cm behind, and none on the table
    "3 cm behind the edge, then 1 cm": _today(seen_width_margin=-1.0),
    # then (stop 29): the hull caps a cylinder's circle only where the circle is wider than the held band's
    # seen width across the view (a tapering bottle whose top is not seen whole has a hull thinner than its body:
    # a 6 cm bottle's circle fitted 6.0 cm, capped to the hull's 4.6-5.0 cm)
    "circle capped only beyond the seen width, 0 mm": _today(seen_width_margin=0.0),
    "circle capped only beyond the seen width, 5 mm (adopted at stop 29)": _today(),
    "circle capped only beyond the seen width, 10 mm": _today(seen_width_margin=0.01),
    # then (stop 29): an upright object's unseen back completed by the mirror image of its front through the
    # silhouette's plane (a flattened bottle seen from its narrow end is as deep as it is long, not as round);
    # not adopted (docs/pipeline.md): the plane's depth is not robust, the farthest 10 % of the silhouette's points
    # instead of their median took the mustard bottle from 4 of 5 to 2
    "upright objects mirrored": _today(mirror_upright=True),
    # then (stop 30): a lying tool's handle beside its head (a hammer, a knife, a spoon): the completed hull merges
    # them into one slab and ranks a flat box first; in the height field the handle's cylinder has a round section
    # but lies along the bounding box's axis, off the handle by up to 20 deg at some yaws, and both fits count
    # surfaces no camera sees (the cylinder's underside, the shadows' walls). Candidates: a lying cylinder's axis
    # refitted to its held band's seen points (3 passes), and each candidate scored on what the camera could see
    # of it (vmgrasp.perception.visible_score)
    "lying axis refitted": _today(lying_axis_refits=3),
    "lying axis refitted, scored on the seen surface": _today(lying_axis_refits=3, visible_score=True),
    "scored on the seen surface": _today(visible_score=True),
    "height-field fit 3 mm, lying axis refitted": _today(fit_surface="height_field", field_cell=0.003,
                                                         lying_axis_refits=3),
    "height-field fit 3 mm, scored on the seen surface": _today(fit_surface="height_field", field_cell=0.003,
                                                                visible_score=True),
    "height-field fit 3 mm, lying axis refitted, scored on the seen surface": _today(
        fit_surface="height_field", field_cell=0.003, lying_axis_refits=3, visible_score=True),
    "hull and height field 3 mm, lying axis refitted, scored on the seen surface": _today(
        fit_surface="both", field_cell=0.003, lying_axis_refits=3, visible_score=True),
    "hull and height field 4 mm, lying axis refitted, scored on the seen surface (adopted at stop 30)":
        _before_stop32(dataclasses.replace(PipelineSettings(), **STOP30)),
    "hull and height field 4 mm, every kind from either, lying axis refitted, scored on the seen surface": _today(
        fit_surface="both", field_cell=0.004, lying_axis_refits=3, visible_score=True, field_all_kinds=True),
    "hull and height field 3 mm, scored on the seen surface": _today(
        fit_surface="both", field_cell=0.003, visible_score=True),
    "height-field fit 4 mm, lying axis refitted, scored on the seen surface": _today(
        fit_surface="height_field", field_cell=0.004, lying_axis_refits=3, visible_score=True),
    # then (stop 31): a flat box's pinch band sized from the camera's points and their shadows instead of the
    # completed cloud's hull (whose top slopes from a flat tool's thick part over its thin one)
    "pinch band sized from the seen points (adopted at stop 31)": _before_stop32(PipelineSettings()),
    # then (stop 32): an upright cylinder too wide for the wrap taken from above as a sphere on its top
    # (PlacementRules.top_sphere, chosen on generated cylinders: benchmarks/tune_top_sphere.py)
    "a wide can's top as a sphere (adopted at stop 32)": _before_stop33(PipelineSettings()),
    # then (stop 33): a small ball on the table set further out along the fingers (PlacementRules.ball_centre_height,
    # chosen on generated balls: benchmarks/tune_ball_pregrasp.py)
    "a small ball further out along the fingers (adopted at stop 33)": _before_stop34(PipelineSettings()),
    # stop 34: a box standing on edge, or lying flat and at least twice as long as wide, taken by its cylinder
    "a standing box or a long flat box wrapped first (adopted at stop 34)": _before_stop35(PipelineSettings()),
    # stop 35: a refitted cylinder thinner than the wrap's least diameter planned at it, as the mesh fit
    # plans a thin handle (CloudFitSettings.thin_handle)
    "a thin handle planned at the wrap's least diameter (adopted at stop 35)": _before_stop36(PipelineSettings()),
    # stop 36: the medium wrap's thumb retimed to arrive with the first of the other fingers
    # (the registry's Params.thumb_sync 1; benchmarks/tune_wrap_thumb_sync.py)
    "the wrap's thumb arriving with the fingers (adopted at stop 36)": _before_stop37(PipelineSettings()),
    # stop 37: an approach whose open hand does not clear the seen object moved to every corner of a 1 cm,
    # 15 deg error takes the open thumb turned 0.3 rad further out (PlacementRules.jitter_thumb;
    # benchmarks/tune_thumb_open.py)
    "the open thumb turned out where the error's corners need it (adopted at stop 37)":
        _before_stop38(PipelineSettings()),
    # stop 38: a flat box lying flat at least 2.5 cm thick taken by the fit's sphere (under 8 cm) from above
    # before its end is pinched (PlacementRules.thick_box_sphere; benchmarks/tune_thick_box.py)
    "a thick flat box taken from above by the sphere (adopted at stop 38)": _before_stop40(PipelineSettings()),
    # stop 40: an upright cylinder's wrap moved towards its fingers' side by half of how far its held section
    # reaches beyond the template's circle there (PlacementRules.section_far_share; benchmarks/tune_section_width.py)
    "the wrap moved towards its fingers for a flattened section (adopted at stop 40)": _before_stop41(
        PipelineSettings()
    ),
    # stop 41: a sphere refitted to the seen points wider than N x the completed cloud's largest extent (a flat
    # top's free sphere is metres wide) gives way to the sphere of the fitted surface (the height field's),
    # so that the thick-box rule has the sphere the ground truth's fit gives it (CloudFitSettings.sphere_span_cap;
    # 2 adopted: the most trials of the three sets together, 266 of 350 as with 1, and no set below the stop-40
    # default, where 1 loses two trials of a spheroid among the shapes)
    "a seen sphere over 1 x the cloud's extent gives way to the height field's": _seen_sphere_cap(1.0),
    "a seen sphere over 1.5 x the cloud's extent gives way to the height field's": _seen_sphere_cap(1.5),
    "a seen sphere over 2 x the cloud's extent gives way to the height field's (adopted at stop 41)": _before_stop42(
        PipelineSettings()
    ),
    # then (stop 41): a refitted cylinder up to N mm wider than the wrap's largest diameter (8.5 cm) planned at it,
    # as a thin handle is planned at the least (one view's section is a few millimetres wide of the mesh fit's: the
    # potted meat can's 8.5-8.7 cm where its mesh fit's is 7.8, which then fell to a 10-12 cm sphere). 5 mm held
    # the most trials of the four sets, 283 of 400, against 281 without, 282 with 3 mm and 281 with 10 mm (which
    # loses a generated 9.5 cm can among the shapes), but not adopted: on the reported whole set it also takes
    # from the top-sphere rule the upright cups just over the limit (the ContactDB mug 5 -> 0; here only the
    # tuning objects' cup, still held): 254 of 385 against 256 (docs/decisions.md)
    "a seen section up to 3 mm over the wrap's largest planned at it": _wide_section(0.003),
    "a seen section up to 5 mm over the wrap's largest planned at it": _wide_section(0.005),
    "a seen section up to 10 mm over the wrap's largest planned at it": _wide_section(0.01),
    # stop 42: the same for a lying cylinder only (CloudFitSettings.wide_section_upright False): an upright
    # cup just over the limit stays with the top-sphere rule
    "a lying seen section up to 5 mm over the wrap's largest planned at it": _wide_section(0.005, upright=False),
    # (10 mm adopted: the most trials of the five sets, 318 of 440 against 313, and no set below stop 41's default;
    # on the reported whole set it gains the potted meat can, 2 -> 5)
    "a lying seen section up to 10 mm over the wrap's largest planned at it (adopted at stop 42)": _before_stop43(
        PipelineSettings()
    ),
    # stop 42, measured and not adopted: a lying handle whose seen centre of mass cannot stay 3 cm behind a table's
    # edge tried at 1.5 (or 2) cm before the everyday objects' 1 cm (PipelineSettings.seen_com_fallbacks; the new
    # --set handles of lying screwdrivers): 1.5 cm holds one trial more there, 2 cm none, both tie on the other
    # four sets; with the lying wide section, the camera's whole set holds 258 of 385 against its 259 alone
    # (the flat screwdriver 1 -> 2, the ContactDB airplane and eyeglasses a trial each lost; docs/decisions.md)
    "a seen centre of mass 1.5 cm behind the edge before 1 cm": _seen_com((0.015, 0.01)),
    "a seen centre of mass 2 cm behind the edge before 1 cm": _seen_com((0.02, 0.01)),
    # stop 43: a sphere (seen, or on a seen wide can's top) up to N mm over the power sphere's largest (12 cm)
    # planned at it (PlacementRules.oversize_sphere; the new --set oversize of balls and jars just over it)
    "a sphere up to 5 mm over the power sphere's largest planned at it": _oversize_sphere(0.005),
    "a sphere up to 10 mm over the power sphere's largest planned at it": _oversize_sphere(0.01),
    # (15 mm adopted: on the oversize set 29 of 50 against 11 off, 17 at 5 mm and 22 at 10; the everyday objects'
    # search on the same shapes, benchmarks/tune_oversize_sphere.py, 13 of 50 at 10 and 15 mm against 5 off)
    "a sphere up to 15 mm over the power sphere's largest planned at it (adopted at stop 43)": _before_stop44(
        PipelineSettings()
    ),
    # measured, not adopted: tried after every candidate within the hand's sizes (13 of 50 on the oversize set)
    "a sphere up to 15 mm over the power sphere's largest planned at it, after every candidate within the hand's "
    "sizes": _oversize_sphere(0.015, ranked=False),
    # stop 44: the oversize sphere's centre N cm along the open fingers instead of the registry's 8 cm
    # (PlacementRules.oversize_centre_height; the everyday objects' search on the same shapes,
    # benchmarks/tune_oversize_sphere.py)
    "an oversize sphere's centre 8.25 cm along the fingers": _oversize_centre(0.0825),
    "an oversize sphere's centre 8.5 cm along the fingers": _oversize_centre(0.085),
    # (8.75 cm adopted: the most trials on the oversize set, 29 of 50 against 28, 28 and 25, and with the mesh's
    # fit, benchmarks/tune_oversize_sphere.py, 30 of 50 against 21, 27 and 22; stop 43's 8 cm 29 and 13)
    "an oversize sphere's centre 8.75 cm along the fingers (adopted at stop 44)": _before_stop45(PipelineSettings()),
    "an oversize sphere's centre 9 cm along the fingers": _oversize_centre(0.09),
    # stop 45: an upright cylinder the wrap can take but at least 7.6 cm wide tried first as the sphere on its
    # top, straight down first (PlacementRules.top_sphere_from, top_sphere_tilts; chosen on generated cans
    # and mugs by benchmarks/tune_top_sphere_from.py, run here on the six sets as a guard)
    "a can near the wrap's largest taken by its top first, straight down (adopted at stop 45)": dataclasses.replace(
        PipelineSettings(), rules=dataclasses.replace(PipelineSettings().rules, **STOP45_RULES)
    ),
    # the same stop: from 7 cm instead of 7.6 (benchmarks/tune_top_sphere_narrow.py, on cylinders of 7-7.6 cm)
    ADOPTED: PipelineSettings(),
}


def objects() -> list[str]:
    """The tuning objects (the everyday objects' tuning subset less the paper set)."""
    paper = set(PAPER_SET)
    return [n for n in tuning_subset() if n not in paper]


SHAPES = {
    # name: (shape, sizes [m], category); the balls, upright cans and the lying rod guard the rest
    "ball_5cm": ("ellipsoid", (0.05, 0.05, 0.05), "toy"),
    "ball_6.5cm": ("ellipsoid", (0.065, 0.065, 0.065), "toy"),
    "ball_8cm": ("ellipsoid", (0.08, 0.08, 0.08), "toy"),
    "spheroid_10x6.6cm_lying": ("ellipsoid", (0.10, 0.066, 0.066), "fruit"),
    "spheroid_8x6cm_lying": ("ellipsoid", (0.08, 0.06, 0.06), "fruit"),
    "spheroid_6x4.5cm_lying": ("ellipsoid", (0.06, 0.045, 0.045), "fruit"),
    "oblate_7x6cm": ("ellipsoid", (0.07, 0.07, 0.06), "fruit"),
    "oblate_8x6.5cm": ("ellipsoid", (0.08, 0.08, 0.065), "fruit"),
    "can_6.5x12cm": ("cylinder", (0.065, 0.12), "can"),
    "can_9.5x11cm": ("cylinder", (0.095, 0.11), "can"),
    "bottle_5x15cm": ("cylinder", (0.05, 0.15), "bottle"),
    "rod_4x12cm_lying": ("rod", (0.04, 0.12), "tool"),
    "rod_2x11cm_lying": ("rod", (0.02, 0.11), "tool"),
    "rod_2.5x13cm_lying": ("rod", (0.025, 0.13), "tool"),
    "bottle_6x14cm_tapered": ("tapered", (0.06, 0.14), "bottle"),
    # a lying handle with a head across its end, both resting on the table (a hammer, a T-handle)
    "hammer_3x20cm_lying": ("hammer", (0.03, 0.20, 0.10), "tool"),
    "tee_2.5x16cm_lying": ("hammer", (0.025, 0.16, 0.08), "tool"),
    # flat on the table: a plain box, and a paddle (a thick handle and a thin, wider blade: two pieces)
    "box_2x7x12cm_flat": ("box", (0.12, 0.07, 0.02), "box"),
    "paddle_1.5x7x15cm_flat": ("paddle", (0.015, 0.07, 0.15), "kitchen"),
    # a 12 x 7 cm plate 8 mm thick with a 4 x 4 cm block 2.6 cm tall on its middle (two pieces)
    "plate_with_block_12x7cm_flat": ("plate", (0.12, 0.07, 0.008, 0.04, 0.026), "box"),
}
"""Synthetic shapes, generated (never reported): round objects that are not balls, and the
kinds a sphere rule must not take (`--set shapes`)."""


def slug(name: str) -> str:
    """A generated shape's display name as a file stem and object name ("bar 1.5 x 2 cm" ->
    "bar_1p5_x_2_cm")."""
    return name.replace(" ", "_").replace(".", "p").replace(",", "")


def export_pieces(folder: Path, name: str, parts, category: str) -> EverydayObject:
    """A generated object of several convex pieces (trimesh meshes), exported into ``folder``."""
    pieces = []
    for k, part in enumerate(parts):
        pieces.append(folder / f"{name}_{k}.obj")
        part.export(pieces[-1])
    return EverydayObject(name=name, pieces=tuple(pieces), category=category, source="generated")


def shape_objects(folder: Path) -> list[EverydayObject]:
    """The SHAPES as meshes in ``folder`` (resting on z = 0, centred on the z axis)."""
    import trimesh

    out = []
    for name, (shape, sizes, category) in SHAPES.items():
        if shape == "ellipsoid":
            mesh = trimesh.creation.icosphere(subdivisions=3)
            mesh.apply_scale(np.asarray(sizes) / 2)
        elif shape == "tapered":  # a bottle: its body, a shoulder tapering over the top 30 %, a 2.5 cm neck
            r, h = sizes[0] / 2, sizes[1]
            profile = [(0.0, 0.0), (r, 0.0), (r, 0.65 * h), (0.0125, 0.92 * h), (0.0125, h), (0.0, h)]
            mesh = trimesh.creation.revolve(np.array(profile), sections=48)
        elif shape == "hammer":  # two convex pieces: a handle along x, a head across its +x end, both as thick
            d, length, head = sizes
            mesh = trimesh.creation.cylinder(radius=d / 2, height=length, sections=48)
            mesh.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0.0, 1.0, 0.0]))
            block = trimesh.creation.box(extents=(d, head, d))
            block.apply_translation([length / 2 + d / 2 - 0.002, 0.0, 0.0])  # overlapping the handle's end by 2 mm
            for part in (mesh, block):
                part.apply_translation([-(d - 0.002) / 2, 0.0, d / 2])  # centred in x, resting on z = 0
            out.append(export_pieces(folder, name, (mesh, block), category))
            continue
        elif shape == "paddle":  # a handle 3 cm wide along -x, a blade 0.5 cm thick along +x, centred in x
            thick, width, length = sizes
            handle = trimesh.creation.box(extents=(0.4 * length, 0.03, thick))
            handle.apply_translation([-0.3 * length, 0.0, thick / 2])
            blade = trimesh.creation.box(extents=(0.6 * length + 0.002, width, 0.005))
            blade.apply_translation([0.2 * length - 0.001, 0.0, 0.0025])
            out.append(export_pieces(folder, name, (handle, blade), category))
            continue
        elif shape == "plate":  # a plate along x and a block on its middle, both resting on the table
            length, width, thick, block, tall = sizes
            plate = trimesh.creation.box(extents=(length, width, thick))
            plate.apply_translation([0.0, 0.0, thick / 2])
            top = trimesh.creation.box(extents=(block, block, tall))
            top.apply_translation([0.0, 0.0, tall / 2])
            out.append(export_pieces(folder, name, (plate, top), category))
            continue
        elif shape == "box":
            mesh = trimesh.creation.box(extents=sizes)
        else:
            mesh = trimesh.creation.cylinder(radius=sizes[0] / 2, height=sizes[1], sections=48)
            if shape == "rod":
                mesh.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0.0, 1.0, 0.0]))
        out.append(_resting(folder, name, mesh, category))
    return out


def _resting(folder: Path, name: str, mesh, category: str) -> EverydayObject:
    """A generated one-piece object: ``mesh`` (trimesh) moved to rest on z = 0 and exported into ``folder``."""
    mesh.apply_translation([0.0, 0.0, -mesh.bounds[0, 2]])
    path = folder / f"{name}.obj"
    mesh.export(path)
    return EverydayObject(name=name, pieces=(path,), category=category, source="generated")


WIDE = {
    # name: (shape, (length, width, height) [m] or (diameter, height), category): sections near the wrap's largest
    # diameter (8.5 cm), a flattened can lying on its side (a potted meat can), an oval tin, round cans
    "wide_box_10x5.5x8cm": ("box", (0.10, 0.055, 0.08), "can"),
    "wide_box_11x6x8.5cm": ("box", (0.11, 0.06, 0.085), "can"),
    "wide_box_9.5x6.5x8cm": ("box", (0.095, 0.065, 0.08), "box"),
    "wide_box_10.5x5x7.5cm": ("box", (0.105, 0.05, 0.075), "box"),
    "wide_oval_10x6x8cm": ("oval", (0.10, 0.06, 0.08), "can"),
    "wide_oval_11x5.5x8.5cm": ("oval", (0.11, 0.055, 0.085), "can"),
    "upright_can_8.2x11cm": ("upright", (0.082, 0.11), "can"),
    "upright_can_8.4x10cm": ("upright", (0.084, 0.10), "can"),
    "upright_can_8.7x10cm": ("upright", (0.087, 0.10), "can"),
    "upright_can_8.9x9cm": ("upright", (0.089, 0.09), "can"),
    "lying_can_8x11cm": ("lying", (0.08, 0.11), "can"),
    "lying_can_8.4x12cm": ("lying", (0.084, 0.12), "can"),
}
"""Generated shapes whose section lies near the wrap's largest diameter (``--set wide``, stop 41):
boxes and oval tins lying along x (length, width, height), round cans upright and lying (the
8.7 and 8.9 cm upright cans, just over the limit, added at stop 42)."""


def wide_objects(folder: Path) -> list[EverydayObject]:
    """The WIDE shapes as meshes in ``folder`` (resting on z = 0, centred on the z axis)."""
    import trimesh

    out = []
    for name, (shape, sizes, category) in WIDE.items():
        if shape == "box":
            mesh = trimesh.creation.box(extents=sizes)
        elif shape == "oval":  # an elliptic cylinder along x: width across y, height along z
            length, width, height = sizes
            mesh = trimesh.creation.cylinder(radius=1.0, height=length, sections=64)
            mesh.apply_scale((width / 2, height / 2, 1.0))
            mesh.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0.0, 1.0, 0.0]))
        else:
            mesh = trimesh.creation.cylinder(radius=sizes[0] / 2, height=sizes[1], sections=64)
            if shape == "lying":
                mesh.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0.0, 1.0, 0.0]))
        out.append(_resting(folder, name, mesh, category))
    return out


HANDLES = {
    # name: ((handle diameter, handle length, shaft diameter, shaft length) [m]): a lying screwdriver, its handle
    # and a thin shaft along x on one axis; it rests on its handle, the shaft in the air, and a height field of
    # the seen cloud, filled from the table up, weighs the shaft's columns as if solid
    "screwdriver_3.5x10+0.6x11cm": (0.035, 0.10, 0.006, 0.11),
    "screwdriver_3x9+0.5x9cm": (0.03, 0.09, 0.005, 0.09),
    "screwdriver_2.5x8+0.5x7cm": (0.025, 0.08, 0.005, 0.07),
    "screwdriver_4x11+0.8x12cm": (0.04, 0.11, 0.008, 0.12),
    "screwdriver_3x12+0.6x8cm": (0.03, 0.12, 0.006, 0.08),
    "screwdriver_2.8x10+0.4x10cm": (0.028, 0.10, 0.004, 0.10),
}
"""Generated lying handles with a thin shaft (``--set handles``, stop 42)."""


def screwdriver(
    folder: Path,
    name: str,
    d: float,
    handle: float,
    shaft_d: float,
    shaft: float,
    *,
    overlap: float = 0.004,
    sections: tuple[int, int] = (32, 32),
) -> EverydayObject:
    """A lying screwdriver exported into ``folder`` as ``name``: a handle ``d`` x ``handle`` [m]
    and a shaft ``shaft_d`` x ``shaft`` along +x beyond it, overlapping it by ``overlap`` [m],
    the whole centred in x, the handle's underside at z = 0; two convex pieces (``sections``
    around each), a tool."""
    import trimesh

    parts = []
    for diameter, length, x, n in ((d, handle, -shaft / 2, sections[0]),
                                   (shaft_d, shaft + overlap, handle / 2 - overlap / 2, sections[1])):  # fmt: skip
        part = trimesh.creation.cylinder(radius=diameter / 2, height=length, sections=n)
        part.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0.0, 1.0, 0.0]))
        part.apply_translation((x, 0.0, d / 2))
        parts.append(part)
    return export_pieces(folder, name, parts, "tool")


def handle_objects(folder: Path) -> list[EverydayObject]:
    """The HANDLES in ``folder`` (:func:`screwdriver`, the shaft overlapping the handle by 2 mm)."""
    return [screwdriver(folder, name, *spec, overlap=0.002, sections=(48, 24)) for name, spec in HANDLES.items()]


SETS = ("tuning", "shapes", "thick", "wide", "handles", "oversize")
"""The trial sets (``--set``)."""
SET_TEXT = {
    "tuning": ("the everyday objects' tuning subset less the paper set", "the tuning objects"),
    "shapes": ("the synthetic SHAPES of this script, generated by it", "synthetic shapes"),
    "thick": (
        "the thick flat shapes of benchmarks/tune_thick_box.py, generated by it, each as a packaged box and as a tool",
        "thick flat shapes",
    ),
    "wide": ("the WIDE shapes of this script, generated by it: sections near the wrap's largest", "wide sections"),
    "handles": ("the HANDLES of this script, generated by it: lying screwdrivers", "lying screwdrivers"),
    "oversize": (
        "the shapes of benchmarks/tune_oversize_sphere.py, generated by it: balls, spheroids and jars just over "
        "the power sphere's largest",
        "shapes just over the power sphere's largest",
    ),
}
"""Per set: what its objects are, and the report's title."""


def set_objects(which: str, folder: Path) -> list[EverydayObject | str]:
    """The objects of a trial set (SETS), generated shapes as meshes in ``folder``."""
    if which == "shapes":
        return shape_objects(folder)
    if which == "wide":
        return wide_objects(folder)
    if which == "handles":
        return handle_objects(folder)
    if which == "oversize":  # (imported here: tune_oversize_sphere imports this module)
        from tune_oversize_sphere import SHAPES as OVERSIZE
        from tune_oversize_sphere import shape

        return [shape(folder, name, *spec) for name, spec in OVERSIZE.items()]
    if which == "thick":  # (imported here: tune_thick_box imports this module)
        from tune_thick_box import thick_objects

        return thick_objects(folder, guards=False)[1]
    return objects()


def _one(args: tuple[str, EverydayObject | str, int]) -> tuple[str, str, int, bool, str, str]:
    cand, obj, seed = args
    t = run_trial(obj, seed=seed, settings=CANDIDATES[cand])
    kind = t.template.kind if t.template is not None else "-"
    return cand, t.name, seed, t.success, t.stage, kind


def _config(cand: str) -> str:
    """A digest of the candidate's settings (their repr, ``STOP35_REPR``'s override as none,
    less ``STOP45_REPR``, ``STOP44_REPR``, ``STOP43_REPR``, ``STOP42_REPR``, ``STOP41_REPR``, ``STOP40_REPR``,
    ``STOP39_REPR``, ``STOP38_REPR``, ``STOP37_REPR``, ``STOP36_REPR``, ``STOP34_REPR``,
    ``STOP33_REPR`` and ``STOP32_REPR``) that keys its cached trials."""
    text = repr(CANDIDATES[cand])
    text = text.replace(*STOP35_REPR)
    stops = (STOP45_REPR, *STOP44_REPR, *STOP43_REPR, STOP42_REPR, STOP41_REPR, STOP40_REPR, *STOP39_REPR, STOP38_REPR,
             STOP37_REPR, STOP36_REPR, *STOP34_REPR, STOP33_REPR, STOP32_REPR)  # fmt: skip
    for part in stops:
        text = text.replace(part, "")
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _cached(path: Path) -> dict[tuple[str, str, int], tuple[str, str, int, bool, str, str]]:
    """The finished trials of earlier runs whose candidate's settings and MuJoCo are today's."""
    done = {}
    if not path.exists():
        return done
    truncate_torn_tail(path)  # the half-written last line of an interrupted run: the next append starts afresh
    with path.open(newline="") as f:
        for r in csv.DictReader(f):
            if any(r.get(k) in (None, "") for k in COLUMNS):
                continue  # a damaged row
            c = r["candidate"]
            if c in CANDIDATES and r["config"] == _config(c) and r["mujoco"] == mujoco.__version__:
                key = (c, r["object"], int(r["seed"]))
                done[key] = (*key, r["success"] == "1", r["stage"], r["kind"])
    return done


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--only", nargs="*", help="candidate names to run (default: all)")
    ap.add_argument("--set", choices=SETS, default="tuning",
                    help="the tuning objects (scores.md), the synthetic SHAPES (scores_shapes.md), the thick flat "
                         "shapes of tune_thick_box.py (scores_thick.md), the WIDE sections (scores_wide.md), "
                         "the lying HANDLES (scores_handles.md) or the shapes of tune_oversize_sphere.py just over "
                         "the power sphere's largest (scores_oversize.md)")  # fmt: skip
    ap.add_argument("--fresh", action="store_true", help="discard the finished trials of earlier runs")
    args = ap.parse_args()
    err = Console(stderr=True)
    cands = args.only or list(CANDIDATES)
    unknown = [c for c in cands if c not in CANDIDATES]
    if unknown:
        err.print(f"error: unknown candidate {unknown[0]!r}", markup=False, highlight=False)
        raise SystemExit(2)
    OUT.mkdir(parents=True, exist_ok=True)
    cache = OUT / "trials.csv"
    if args.fresh:
        cache.unlink(missing_ok=True)
    done = _cached(cache)
    with tempfile.TemporaryDirectory(prefix="vmgrasp-shapes-") as tmp:
        objs = set_objects(args.set, Path(tmp))
        names = [o if isinstance(o, str) else o.name for o in objs]
        jobs = [(c, o, s) for c in cands for o, n in zip(objs, names, strict=True) for s in SEEDS
                if (c, n, s) not in done]  # fmt: skip
        start = time.perf_counter()
        new = not cache.exists() or cache.stat().st_size == 0
        with cache.open("a", newline="") as f, ProcessPoolExecutor(args.workers) as pool, Progress(console=err) as bar:
            out = csv.writer(f)
            if new:
                out.writerow(COLUMNS)
            task = bar.add_task(f"pipeline tuning ({args.set})", total=len(jobs))
            for fut in as_completed([pool.submit(_one, j) for j in jobs]):
                row = fut.result()
                done[row[:3]] = row
                out.writerow([row[0], _config(row[0]), mujoco.__version__, row[1], row[2], int(row[3]), row[4], row[5]])
                f.flush()
                bar.advance(task)
        wall = time.perf_counter() - start
    # the record: every candidate with all its trials done (the ones just run and those of earlier runs)
    cands = [c for c in CANDIDATES if all((c, n, s) in done for n in names for s in SEEDS)]
    rows = [done[(c, n, s)] for c in cands for n in names for s in SEEDS]
    what, title = SET_TEXT[args.set]
    lines = [
        "# Pipeline perception choices, on " + title,
        "",
        f"Objects: {', '.join(names)} ({what}); "
        f"seeds {', '.join(map(str, SEEDS))}; {len(rows)} trials, {len(jobs)} of them run by the last invocation "
        f"in {wall:.0f} s (`python benchmarks/tune_pipeline.py --workers {args.workers} --set {args.set}`); "
        f"MuJoCo {mujoco.__version__}.",
        "",
        "| candidate | trials succeeded |",
        "|---|---:|",
    ]
    for c in cands:
        ok = sum(r[3] for r in rows if r[0] == c)
        lines.append(f"| {c} | {ok} of {sum(r[0] == c for r in rows)} |")
    lines += ["", "| object | " + " | ".join(cands) + " |", "|---|" + "---:|" * len(cands)]
    for n in names:
        cells = []
        for c in cands:
            mine = [r for r in rows if r[0] == c and r[1] == n]
            stages = ",".join(sorted({r[4] for r in mine if not r[3]}))
            cells.append(f"{sum(r[3] for r in mine)}/{len(mine)} {mine[0][5]}" + (f" ({stages})" if stages else ""))
        lines.append(f"| {n} | " + " | ".join(cells) + " |")
    name = {"tuning": "scores.md", "shapes": "scores_shapes.md", "thick": "scores_thick.md", "wide": "scores_wide.md",
            "handles": "scores_handles.md", "oversize": "scores_oversize.md"}[args.set]  # fmt: skip
    (OUT / name).write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
