"""Placement-rule fields pinned to the values they had before a stop adopted a new one.

A generated-shape search records its scores under the placement rule of the stop it ran
at. When a later stop changes a default that moves or reorders that search's placements,
the search pins the field back, so that it reruns as recorded (its committed scores.md
stays the evidence of the choice it made). Each dict is merged into the search's rules
(``dataclasses.replace(PlacementRules(), **pins)``).
"""

from __future__ import annotations

STOP38_PINNED = {"thick_box_sphere": 0.0}
"""Before stop 38's thick flat box taken from above (benchmarks/tune_thick_box.py): pinned
by the searches holding shapes whose placement candidates it reorders (tune_clearance.py,
tune_jitter_clearance.py, tune_thumb_open.py and tune_long_box_span.py)."""

STOP40_PINNED = {"section_far_share": 0.0}
"""Before stop 40's wrap moved towards its fingers' side for a flattened section
(``PlacementRules.section_far_share`` 0.5, benchmarks/tune_section_width.py). It moves every
upright cylinder's wrap whose held section reaches beyond the template's circle, a round
can's by a fraction of a millimetre, so every generated-shape search run before it pins it
off."""

STOP43_PINNED = {"oversize_sphere": 0.0}
"""Before stop 43's sphere just over the power sphere's largest planned at it
(``PlacementRules.oversize_sphere`` 0.015, benchmarks/tune_oversize_sphere.py). It adds a
12 cm sphere to the placement candidates of an object whose fitted sphere, or upright
cylinder, is 12-13.5 cm across (of the generated shapes' mesh fits only the pipeline search's
plate with a block's, as a last fallback), so every generated-shape search run before it pins
it off."""

STOP44_PINNED = {"oversize_centre_height": 0.0}
"""Before stop 44's oversize sphere placed further out along the open fingers
(``PlacementRules.oversize_centre_height``, benchmarks/tune_oversize_sphere.py). It moves only
the pre-grasp of a sphere planned by ``oversize_sphere``, which every generated-shape search run
before stop 43 pins off (``STOP43_PINNED``); stop 43's candidates of the oversize search pin
it."""

STOP45_PINNED = {"top_sphere_from": 0.0, "top_sphere_tilts": ()}
"""Before stop 45's upright cylinder near the wrap's largest taken by its top, straight down
first (``PlacementRules.top_sphere_from`` 7 cm, 7.6 cm as first adopted, and
``top_sphere_tilts``; benchmarks/tune_top_sphere_from.py, tune_top_sphere_narrow.py). It adds a
sphere ahead of every upright cylinder fitted 7 cm or wider and reorders the tilts of every
top's sphere, so every generated-shape search run before it pins it off."""
