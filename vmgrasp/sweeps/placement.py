"""Grasp placement on an object resting on a table: which template, from which side the
hand comes, and what supports the object.

A fitted template fixes the object's part the hand holds, but not the hand's side: the
pre-grasp of every grasp type is fixed in the template's frame, so turning the template
about its symmetries turns the hand around the object. The rule, the same for every
object (no per-object table):

1. **Template kind**: the fit's candidates in their ranking, the first whose sizes the
   hand can grasp (a box too thick for the pinch falls back to its cylinder, say); a box
   standing on edge (its normal further than ``upright_angle`` from vertical: a cereal
   or a sugar box on its end) gives way to the fit's cylinder when that is graspable
   (``standing_box_wrap``): a person wraps such a box (from the side, across its thin
   direction, when it stands on its end) rather than pinching its top edge; so does a
   flat box lying flat at least ``long_box_ratio`` times as long as it is wide (a
   toothbrush, a wrench, a ruler), wrapped as a handle at a table's edge rather than
   pinched at its end; a flat box lying flat at least ``thick_box_sphere`` thick (a
   computer mouse, a clamp) gives way to the fit's sphere when that is graspable and
   under ``thick_box_sphere_below``: a person takes it from above with the whole hand
   rather than pinching its end at a table's edge. An
   upright cylinder too wide for the wrap but within the power sphere's sizes (a 10 cm
   can) takes its place in the ranking as a sphere of its diameter on its top
   (``top_sphere``): a person takes a wide can or jar from above, the fingers spread
   around its rim; the sphere's centre lies ``top_sphere_drop`` of its radius below the
   cylinder's top, so that the fingers close on the wall below the rim; it is approached
   as a sphere is, at ``top_sphere_headings`` headings (the open thumb meets a square
   block's corners at some), straight down first (``top_sphere_tilts``). An upright
   cylinder the wrap can take but at least ``top_sphere_from`` wide (a mug, a wide can)
   gets that sphere too, tried before its wrap. A sphere, fitted or on such a top, up to
   ``oversize_sphere`` wider than the power sphere's largest (a 12.6 cm soccer ball) is
   planned at the largest, the fingers closing a few millimetres deeper into it, with its centre
   ``oversize_centre_height`` along the open fingers (the thumb clears a ball wider than the
   pre-grasp opens for).
2. **Approach**, tried in a fixed order of preference per kind; the first whose open hand
   clears the table by ``table_clearance`` and the object by ``object_clearance`` wins:

   * sphere: from above (the palm facing down), then tilted towards the thumb's side in
     steps, at four headings (a sphere of ``large_sphere`` or more: tilted 30 deg first);
     then from the side, thumb up; a sphere under ``ball_centre_below`` (not a top's) is
     planned with its centre ``ball_centre_height`` along the open fingers, so that they
     close round a small ball instead of curling onto the table beyond it;
   * upright cylinder (axis within ``upright_angle`` of vertical): from the side, thumb
     up, first across the section's thin direction (the palm on a flattened bottle's
     wide face), then at the other headings; then the same with the grasp raised along
     the axis in ``axial_shifts``, so the little finger clears the table; each moved
     towards its fingers' side by ``section_far_share`` of how far the held section
     reaches beyond the template's circle there (a flattened section's far end where the
     fingers curl);
   * lying cylinder: first, if thinner than ``lying_edge_diameter``, at a table's edge,
     one end overhanging it (a person slides a hammer or a pen to the edge, and the fingers
     curl under the handle where the table is not): the edge across the axis, the
     object's centre of mass ``com_margin`` behind it and inside what the object rests on
     there (no end whose footprint would leave it tipping over the edge),
     the grasp ``lying_overhangs`` beyond it along the held part, from above, tilted about
     the axis in steps, either end overhanging, the thumb towards the table first
     (``lying_thumb_inward``), then towards the overhanging end (and again with the centre
     of mass each of ``com_margin_fallbacks`` behind the edge); then on the table, from
     above, tilted in the same steps, the grasp first moved ``lying_shift`` along the axis
     away from the thumb (so that the thumb closes on a short object, not past its end),
     then centred;
   * flat box lying flat: the object at a table's edge, the grasped end overhanging it
     by ``overhang`` (the index curls under it, as on the sweeps' platform): each of the
     four ends in turn, the thickest first where the pinch closes (the box sized from the
     object's hull surface within ``pinch_band`` of that edge), ties short ends first;
   * box standing on edge: its top edge, pinched from above, thumb on either face.

   An edge is only tried where the object, left there alone, rests (``rest_kinds``: the
   judge's world simulates it for ``rest_time`` with nothing else touching it): an object
   of several pieces rests on the pieces that touch the table, which its hull's footprint
   does not show (a banana on its two ends), and a short box whose centre of mass lies
   beyond the edge would fall before any hand arrived.

   When no approach clears, the one with the most clearance is kept, and the judge says
   why it is invalid. The approach that wins is also checked against the perception error
   (the object ``jitter_shift`` and ``jitter_yaw`` off the pose it was planned for): where
   its open hand would start inside the moved object, the open thumb is turned
   ``jitter_thumb`` further out when that leaves it more room.

The real setup this describes: the object on a table, a flat or lying object pushed to
the table's edge first (a person slides a phone to the edge to pick it up), the arm free
to come from any side. The centre of mass is the object's collision hulls' (of what the
camera saw, in the pipeline), uniform density.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from vmgrasp.errors import PlanningError, TemplateError
from vmgrasp.execution.evaluate import start_clearance
from vmgrasp.execution.objects import MeshShape, RealObject, TableEdge, jittered
from vmgrasp.execution.rest import rest_motion
from vmgrasp.execution.world import build_world
from vmgrasp.hand import load_hand_spec
from vmgrasp.objects import TemplateCandidate, TemplateFit
from vmgrasp.plan_file import Plan
from vmgrasp.planning.coupled_model import build_coupled_model
from vmgrasp.planning.planner import plan as make_plan
from vmgrasp.planning.planner import resolve_grasp, resolve_params
from vmgrasp.poses import Pose
from vmgrasp.templates import Cylinder, FlatBox, Sphere, Template

UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class PlacementRules:
    """The placement rule's numbers (module docstring).

    Attributes:
        table_clearance: [m] least gap between the open hand and the table.
        object_clearance: [m] least gap between the open hand and the object (beyond
            the planner's own 2 mm from the template).
        upright_angle: [deg] a cylinder axis (box normal) within this of vertical is upright (lying flat).
        sphere_tilts: [deg] tilts of a sphere's from-above approach about the fingers' axis, in order.
        large_sphere: [m] a sphere of at least this diameter tries ``large_sphere_tilts``
            instead (chosen on synthetic balls on a table: benchmarks/tune_large_sphere.py).
        large_sphere_tilts: [deg] the tilts of a large sphere, in order (tilted first: from
            straight above, the fingers of an open hand close on a large ball's upper half).
        sphere_headings: headings of the fingers around a sphere, evenly spaced.
        cylinder_tilts: [deg] tilts of a lying cylinder's from-above approach about its axis, in order.
        lying_edge: grasp a lying cylinder at a table's edge (before trying it on the table).
        lying_edge_first: the table's edge before the table (False: after it).
        lying_edge_diameter: [m] only a lying cylinder thinner than this is tried at a
            table's edge: the fingers curl under a thin handle there, and from above on the
            table the wrap encloses a thick one (chosen on synthetic lying cylinders:
            benchmarks/tune_lying_cylinder.py).
        lying_thumb_inward: at a table's edge, the thumb towards the table first, then
            towards the overhanging end. The wrap's thumb closes about 7 cm along the axis
            from the middle finger: towards the overhanging end, past it, and the fingers
            curling under the end push the object unopposed (a round one rolls off the
            edge); towards the table, on the part that rests there (same search).
        lying_shift: [m] a lying cylinder's from-above grasp is first moved this far along
            the axis away from the thumb's end (at most half the held part's height), then
            tried centred: the wrap's thumb closes about 7 cm along the axis from the
            middle finger, past the end of a short object, and the fingers then push the
            object unopposed (same search).
        lying_overhangs: [m] how far beyond the edge a lying cylinder's grasp centre lies,
            in order (the fingers' half span and a margin; the grasp stays on the held part).
        com_margin: [m] how far behind the edge the object's centre of mass stays, and how far
            inside what it rests on (its footprint on the table).
        com_margin_fallbacks: [m] smaller such margins, tried in order after every edge at
            ``com_margin`` (a short handle whose grasp, ``com_margin`` behind, would leave the
            held part; empty: none).
        footprint_angle: [deg] the faces of the object's convex hull within this of facing
            straight down are what it rests on (a mesh as shipped rests to within a few degrees).
        cylinder_headings: headings of the side approach around an upright cylinder, evenly spaced.
        axial_shifts: [m] raises of an upright cylinder's grasp along its axis, in order
            (at most half the template's height).
        overhang: [m] how far a flat box's grasped end overhangs the table's edge (the
            sweeps' platform: vmgrasp.execution.world.OVERHANG).
        diameter_along_approach: an upright cylinder's template diameter is at most the held
            part's depth along the approach (a flattened bottle approached across its thin
            direction is planned for that thickness: the grip closes across it).
        section_width_share: [0, 1] with ``diameter_along_approach``, that share of the held
            section's excess width across the approach over its depth is added to the
            diameter, up to the wrap's largest (0: the depth alone): the fingers of a wrap
            planned for a flattened bottle's 5.8 cm depth curl onto its 9.7 cm wide face
            before the thumb arrives and push it 2-6 cm along the palm. Searched at stop 39
            and not adopted: on 22 generated upright shapes (benchmarks/tune_section_width.py)
            0.15 and 0.2 hold 18 shapes in 85 and 82 of 110 trials against 18 in 89 with stop
            39's rule (the depth alone, centred), a quarter 17 in 80, 0.5 11 in 53; no outcome
            on the objects' tuning subset changes.
        section_far_share: [0, 1] an upright cylinder's wrap is moved towards its fingers' side
            by that share of how far the held section reaches beyond the template's circle
            there (0: centred on the held part): the far end of a flattened bottle, wider
            than the depth the wrap closes across, then lies where the fingers are planned
            to curl round the circle, and the object nearer the palm's heel. Searched at
            stop 39 (benchmarks/tune_section_width.py): 0.4 / 0.5 / 0.6 hold 19 of 22
            generated upright shapes in 94 / 96 / 95 of 110 trials against 18 in 89 (0.25,
            0.75, 1.0: 18 in 92, 91, 88; its three mugs, whose farthest point is the handle's,
            7 -> 10 of 15 trials at 0.5), and 0.5 holds 14 of 20 subset objects in 68 of 100
            trials against 14 in 67 (the ContactDB cup 4 -> 5). Adopted at stop 40: 0.5.
        pinch_band: [m] if positive, a flat box is sized (thickness, mid-plane) from the
            object's hull surface within this of the grasped edge, where the pinch closes.
        thickest_end_first: try a flat box's ends in the order of that thickness, thickest first.
        box_long_sides_first: try a flat box's long sides before its short ends (a
            shorter lever from the pinch to the centre of mass).
        rest_kinds: template kinds whose object, put at a table's edge, must rest there
            unaided: simulated alone on that table for ``rest_time``, its frame moves
            less than ``rest_tolerance``; an edge where it does not is not tried
            (a person who slides an object to a table's edge does not let it fall; a
            short box whose centre of mass lay beyond the edge rested on the pinch's
            open index finger, under its overhanging end, which no real setup arranges).
        rest_time: [s] how long the object is left alone at the edge.
        rest_tolerance: [m] the most its frame may move while it rests.
        top_sphere: an upright cylinder too wide for the wrap, within the power sphere's
            diameters, is grasped from above as a sphere of its diameter on its top
            (module docstring, rule 1).
        top_sphere_drop: that sphere's centre below the cylinder's top, as a fraction of
            its radius (1: the centre at the top's depth of a ball; smaller: the hand
            higher, the fingers closing nearer the rim).
        top_sphere_headings: headings of the fingers around that sphere, evenly spaced
            (instead of ``sphere_headings``): a square block's corners, which a ball does
            not have, stop the open thumb at some headings.
        top_sphere_from: [m] an upright cylinder at least this wide that the wrap can take
            is tried first as the sphere on its top too, the wrap after it (0: only one
            too wide for the wrap, over its 8.5 cm): near its largest diameter the wrap
            leaves a heavy can or a mug on the table.
        top_sphere_tilts: the tilts [deg] that sphere is approached at, in order (empty: as
            a sphere of its size is, ``sphere_tilts`` or ``large_sphere_tilts``, a sphere
            of 8 cm or more tilted 30 deg first). Both chosen at stop 45 on generated
            shapes (benchmarks/tune_top_sphere_from.py: 24 upright cylinders of 7.6-8.5 cm,
            half of them with a mug's handle, and 26 guards): from 7.6 cm, straight down
            first, the cylinders hold 120 of 120 trials against 33, the guards 84 of 130
            against 77; from 7.6 cm at a ball's tilts 62 and 74, from 8 cm 85 and 84, the
            tilts alone 33 and 77. Then, from 7.6 cm down to 7 cm on 24 upright cylinders
            of 7-7.6 cm from another seed (benchmarks/tune_top_sphere_narrow.py, prompted by
            the unseen shapes' narrower mugs): from 7 cm they hold 119 of 120 trials against
            85, from 7.2 and 7.4 cm 111; its 46 guards (the 7.6-8.5 cm cylinders and the
            section-width search's upright shapes) 224 of 230 against 220.
        ball_centre_height: [m] a fitted sphere's power-sphere pre-grasp on a table puts
            the sphere's centre this far along the fingers
            (``PowerSpherePregrasp.centre_height``; 0: the registry's 8 cm, chosen on
            balls on a bead stand). On a table, the fingers cannot reach under a small
            ball: with its centre 8 cm along them, a 4-5 cm ball lies under the palm and
            the fingers curl onto the table beyond it; further out they close round it
            (chosen on synthetic balls and round shapes on a table:
            benchmarks/tune_ball_pregrasp.py). A
            sphere on a cylinder's top keeps the registry's (its drop was chosen with it).
        ball_centre_below: [m] ``ball_centre_height`` applies to a fitted sphere smaller
            than this diameter; a larger ball keeps the registry's 8 cm: tilted first
            (``large_sphere``), the fingers reach round it, and a 10-11 cm ball set further
            out slips from their tips (benchmarks/tune_ball_pregrasp.py).
        preferred_clearance: [m] the first approach whose open hand clears by this much
            more than the clearances above wins; when none does, the first that clears at
            all, else the one with the most clearance (0: the first that clears). Meant
            for the perception error the trials add (the object up to 1 cm and 15 deg off
            the pose it was planned for); not adopted: on generated shapes 2-8 mm hold
            157-158 of 195 trials against 159, a later approach with more room often
            being a worse grasp (benchmarks/tune_clearance.py).
        jitter_shift: [m] with ``jitter_yaw``, the perception error the open hand is
            checked against (0, 0: the nominal pose alone): the object moved to every
            corner of that error (shifted +-jitter_shift along each horizontal axis and
            turned +-jitter_yaw about the vertical through the template's centre, as the
            trials of ``vmgrasp objects run`` jitter it: 1 cm, 15 deg). What a first
            approach that clears at the nominal pose but not at every corner does is
            ``jitter_thumb`` and ``jitter_search``.
        jitter_yaw: [deg] see ``jitter_shift``.
        jitter_search: search past such an approach for one whose open hand clears every
            corner; when none does, the first that clears at the nominal pose is taken.
            Compared at stop 36, not adopted (False: the approach is chosen at the nominal
            pose): on generated shapes 1 cm and 15 deg hold 162 of 195 trials against 165
            (an 8 cm mug, taken by a later approach, 5 -> 0 of 5), 0.5 cm and 7.5 deg 165
            (benchmarks/tune_jitter_clearance.py); on the objects' tuning subset 13 of 20,
            58 of 100 against 12, 57 (the game controller 2 -> 4 of 5).
        jitter_thumb: [rad] such an approach is also tried with the open thumb's base
            rotation (``open_posture``'s ``rh_THJ5``) this much further towards its lower
            limit (0: off), which swings the open thumb of the wrap and the sphere away
            from the fingers; the approach takes that thumb (the placement's own
            ``pregrasp``) when its open hand still clears at the nominal pose and leaves
            more room at the worst corner. The thumb is what the open hand starts inside
            most often in the trials (the wrap's -0.7 rad and the sphere's -0.4 leave it
            close to a box's corners and a controller's grips), and since the thumb arrives
            with the first finger (``Params.thumb_sync``) a thumb that starts further out
            does not lead the fingers by more. A grasp type whose open posture does not
            set ``rh_THJ5`` (the lateral pinch) keeps its thumb. Chosen at stop 37 on
            generated shapes (benchmarks/tune_thumb_open.py: 0.3 rad 173 of 195 trials
            against 165, 0.2 rad 169, 0.4 rad 170; 0.3 rad against half the error 171;
            the wrap's thumb at -1.0 everywhere 166; with ``jitter_search`` 167) and on the
            objects' tuning subset (13 of 20, 63 of 100 against 12, 57).
        thick_box_sphere: [m] a flat box lying flat (rule 1) at least this thick (the
            fit's box thickness) is taken by the fit's sphere, from above as a ball on the
            table is, before its end is pinched, when that sphere is graspable (0: never):
            a person takes a computer mouse, a padlock or a clamp lying on a table with the
            whole hand from above; the lateral pinch, its thumb on top and its index under
            the edge, carries 0.3 kg of a matched 2 cm box at friction 0.7
            (benchmarks/results/payload.md), and left the shipped mouse and large clamp,
            3.7-3.9 cm thick, on the table or let them slide out. Chosen at stop 38 on
            generated thick flat shapes (benchmarks/tune_thick_box.py: 2.5 cm with
            ``thick_box_sphere_below`` 8 cm holds 24 of 35 shapes in 109 of 175 trials
            against 20 in 102 off; 3 cm 22 in 105, 2 cm 104; any sphere 22 in 99) and on
            the objects' tuning subset (14 of 20, 67 of 100 against 13, 63: the large clamp).
        thick_box_sphere_below: [m] the thick-box rule takes only a fitted sphere smaller
            than this: a larger one is planned as a large ball is (tilted first, the
            registry's centre 8 cm along the fingers), and on generated shapes the 9 x 7 x
            4 cm boxes, whose fitted sphere is 8.2 cm, are held by the pinch in 5 and 4 of
            5 trials and by that sphere in none.
        thick_box_sphere_least: [m] the sphere the thick-box rule takes is at least this
            across: a smaller fitted sphere is enlarged to it, about the same centre (0:
            the fit's own). The fit's sphere is the least-squares sphere of the surface,
            which for a small flat body (a padlock: 7.1 x 5.5 x 2.9 cm, sphere 4.8 cm) is
            smaller than its footprint, and a sphere under ``ball_centre_below`` is planned
            as a small ball, the fingers closing round a 4-5 cm ball on the object's top.
            Searched at stop 39 and not adopted: on generated thick flat shapes
            (benchmarks/tune_thick_box.py) 5 / 5.5 / 6 / 6.5 cm hold 24 / 23 / 24 / 23 of 35
            shapes in 109 / 110 / 111 / 108 of 175 trials against 24 in 109, and on the
            objects' tuning subset every floor holds 14 of 20 as today (the padlock 0, 2, 0
            and 1 of 5 against 0).
        thick_box_centre_height: [m] the sphere the thick-box rule moves ahead of a thick
            flat box (:func:`thick_box_sphere`) is planned with its centre this far along the
            open fingers instead of ``ball_centre_height`` (0: as a small ball is, 11 cm;
            a ball whose fit ranks its sphere first is not the rule's). A flat body's sphere
            reaches far below it, into the table, where a ball's lower half is. Searched at
            stop 44 and not adopted: on the generated thick flat shapes
            (benchmarks/tune_thick_centre.py; the rule takes a sphere for 24 of the 35)
            9.5 / 10 / 10.5 cm hold 23 / 24 / 22 shapes in 109 / 109 / 108 of 175 trials
            against 24 in 109 as a small ball; 8 / 9 / 12 cm 59 / 87 / 87. 22 of the same shapes
            under other names, so with other seeded jitters, held 61 and 67 of 110 trials
            at 11 and 10 cm in an uncommitted probe: gains of a few trials are within the
            trials' noise.
        oversize_sphere: [m] a sphere up to this much wider than the power sphere's largest
            (``Sphere.limits``, 12 cm), fitted or on a wide can's top (``top_sphere``), is
            planned at the largest (0: off): the fingers then close a few millimetres deeper
            into the ball than the squeeze asks, as they do into a ball fitted a few
            millimetres small (a 12.6 cm soccer ball planned at 12 cm). Chosen at stop 43 on
            generated balls, spheroids and jars of 12.2-13.5 cm (benchmarks/tune_oversize_sphere.py:
            with the mesh's fit, 5 / 10 / 15 mm hold 11 / 13 / 13 of 50 trials against 5 off;
            through the camera, benchmarks/tune_pipeline.py --set oversize, 17 / 22 / 29
            against 11, one view seeing a large ball smaller than it is); most of the
            failed trials left start with the open thumb inside the object (the 12 cm
            pre-grasp is the widest the power sphere opens).
        oversize_sphere_ranked: such a sphere takes its place in the fit's ranking (False:
            it is tried after every candidate within the hand's sizes).
        oversize_centre_height: [m] such a sphere is planned with its centre this far along
            the open fingers (``PowerSpherePregrasp.centre_height``, the placement's own
            pre-grasp; 0: the registry's 8 cm): the open hand stands further back along the
            fingers, and the thumb clears a ball wider than the 12 cm the pre-grasp opens for.
            Chosen at stop 44 on stop 43's generated shapes: with the mesh's fit 8.25 / 8.5 /
            8.75 / 9 cm hold 21 / 27 / 30 / 22 of 50 trials against 13 at 8 cm; through the
            camera (``--set oversize``) 28 / 28 / 29 / 25 against 29, a seen ball mostly
            planned within the hand's sizes.
        long_box_ratio: a flat box lying flat at least this many times as long as it is
            wide (rule 1) is taken by the fit's cylinder along its length, a handle
            wrapped at a table's edge as lying cylinders are, before its end is pinched,
            when that cylinder is graspable (0: never): a long bar pinched at one end, its
            centre of mass a lever's length from the pinch, slips out during the lift
            (chosen on generated flat bars: benchmarks/tune_long_box.py).
        long_box_span: the long-box rule takes only a cylinder at least this share of
            the box's length long: the object's own length, a handle, not a feature on it
            (a block on a plate); 0: any. Not adopted: on generated flat shapes every span
            loses a paddle's handle and plates whose blocks are held when wrapped
            (benchmarks/tune_long_box_span.py).
        standing_box_wrap: a box standing on edge (rule 1) is taken by the fit's cylinder
            (along its longest side: on its end, wrapped from the side across its thin
            direction; on its long side, from above) before its top edge is pinched,
            when that cylinder is graspable: from above, the lateral pinch lifts
            few standing boxes thicker than 2.5 cm (chosen on generated standing boxes:
            benchmarks/tune_standing_box.py).
    """

    table_clearance: float = 0.002
    object_clearance: float = 0.003
    upright_angle: float = 45.0
    sphere_tilts: tuple[float, ...] = (0.0, 15.0, -15.0, 30.0, -30.0, 45.0, -45.0)
    large_sphere: float = 0.08
    large_sphere_tilts: tuple[float, ...] = (30.0, -30.0, 15.0, -15.0, 45.0, -45.0, 0.0)
    sphere_headings: int = 4
    cylinder_tilts: tuple[float, ...] = (0.0, -20.0, 20.0, -40.0, 40.0, -60.0, 60.0)
    lying_edge: bool = True
    lying_edge_first: bool = True
    lying_edge_diameter: float = 0.055
    lying_thumb_inward: bool = True
    lying_shift: float = 0.05
    lying_overhangs: tuple[float, ...] = (0.045, 0.055, 0.065)
    com_margin: float = 0.01
    com_margin_fallbacks: tuple[float, ...] = ()
    footprint_angle: float = 5.0
    cylinder_headings: int = 8
    axial_shifts: tuple[float, ...] = (0.0, 0.01, 0.02, 0.03)
    overhang: float = 0.045
    diameter_along_approach: bool = True
    section_width_share: float = 0.0
    section_far_share: float = 0.5
    box_long_sides_first: bool = False
    pinch_band: float = 0.015
    thickest_end_first: bool = True
    rest_kinds: tuple[str, ...] = ("cylinder", "box")
    rest_time: float = 1.0
    rest_tolerance: float = 0.01
    top_sphere: bool = True
    top_sphere_drop: float = 0.7
    top_sphere_headings: int = 8
    top_sphere_from: float = 0.07
    top_sphere_tilts: tuple[float, ...] = (0.0, 15.0, -15.0, 30.0, -30.0, 45.0, -45.0)
    ball_centre_height: float = 0.11
    ball_centre_below: float = 0.08
    preferred_clearance: float = 0.0
    standing_box_wrap: bool = True
    long_box_ratio: float = 2.0
    long_box_span: float = 0.0
    jitter_shift: float = 0.01
    jitter_yaw: float = 15.0
    jitter_search: bool = False
    jitter_thumb: float = 0.3
    thick_box_sphere: float = 0.025
    thick_box_sphere_below: float = 0.08
    thick_box_sphere_least: float = 0.0
    thick_box_centre_height: float = 0.0
    oversize_sphere: float = 0.015
    oversize_sphere_ranked: bool = True
    oversize_centre_height: float = 0.0875


@dataclass(frozen=True)
class PlanSettings:
    """What to plan with, per grasp type, instead of the registry's defaults (a tuning
    candidate; see benchmarks/tune_objects.py).

    Attributes:
        pregrasp: grasp type -> pre-grasp fields to change.
        overrides: grasp type -> Params fields to change.
        planner: what makes the plan: "vmc", the "interp" ablation or the "contact"
            baseline (vmgrasp.plan_file.PLANNERS).
        variant: the contact-point baseline's seeded start (0 for the other planners).
    """

    pregrasp: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    overrides: Mapping[str, Mapping[str, float]] = field(default_factory=dict)
    planner: str = "vmc"
    variant: int = 0

    def pregrasp_for(self, grasp: str) -> Mapping[str, Any] | None:
        """The pre-grasp changes for one grasp type (None: its default)."""
        return self.pregrasp.get(grasp) or None

    def overrides_for(self, grasp: str) -> dict[str, float] | None:
        """The parameter changes for one grasp type (None: its defaults)."""
        return dict(self.overrides[grasp]) if self.overrides.get(grasp) else None


@dataclass(frozen=True)
class Placement:
    """Where the hand grasps an object.

    Attributes:
        candidate: the fit candidate planned for.
        template: the template in the world, turned to the approach.
        support: the table's edge for an overhanging flat object or lying cylinder, else
            None (a table).
        approach: a short label ("above, tilt 15 deg", "side", "table edge", ...).
        margin: [m] the open hand's least gap to the table or the object beyond the rule's
            clearances (negative: closer than they allow, or overlapping).
        closest: which hand geom comes closest, to what.
        tried: how many approaches were tried.
        pregrasp: pre-grasp fields the placement plans with, over the settings' own
            (a ball's ``centre_height`` on a table: ``PlacementRules.ball_centre_height``;
            the open thumb turned out for the perception error: ``jitter_thumb``).
    """

    candidate: TemplateCandidate
    template: Template
    support: TableEdge | None
    approach: str
    margin: float
    closest: str
    tried: int
    pregrasp: Mapping[str, Any] = field(default_factory=dict)

    @property
    def clear(self) -> bool:
        """Whether the open hand starts with the rule's clearances."""
        return self.margin >= 0.0

    def pregrasp_with(self, settings: PlanSettings) -> dict[str, Any] | None:
        """The pre-grasp changes to plan this placement with: the settings' for its grasp
        type, then the placement's own (None: the registry's pre-grasp)."""
        return _pregrasp_fields(settings, resolve_grasp(self.template, None).name, self.pregrasp)

    def plan(self, settings: PlanSettings, *, variant: int | None = None) -> Plan:
        """The plan of this placement's template with ``settings`` (their parameters for its
        grasp type, :meth:`pregrasp_with`, their planner; ``variant``: the contact
        baseline's seeded start, default the settings')."""
        grasp = resolve_grasp(self.template, None).name
        variant = settings.variant if variant is None else variant
        return make_plan(self.template, overrides=settings.overrides_for(grasp), pregrasp=self.pregrasp_with(settings),
                         planner=settings.planner, variant=variant)  # fmt: skip

    def to_dict(self) -> dict:
        """JSON-ready."""
        out = {
            "approach": self.approach,
            "margin": self.margin,
            "closest": self.closest,
            "support": "table edge" if self.support is not None else "table",
            "template": self.template.to_dict(),
        }
        if self.pregrasp:
            out["pregrasp"] = dict(self.pregrasp)
        return out


def _pregrasp_fields(settings: PlanSettings, grasp: str, own: Mapping[str, Any] | None) -> dict[str, Any] | None:
    """``settings``' pre-grasp changes for ``grasp``, then ``own`` over them (None: none)."""
    return {**(settings.pregrasp_for(grasp) or {}), **(own or {})} or None


TOP_SPHERE = "top of a wide cylinder, "
"""The approach label's prefix of a sphere on an upright cylinder's top (rule 1)."""


def top_sphere(candidate: TemplateCandidate, object_pose: Pose, rules: PlacementRules) -> TemplateCandidate | None:
    """The sphere on the top of ``candidate``, a fitted cylinder too wide for the wrap, if
    it stands upright at ``object_pose`` (the object's frame in the world) and its diameter
    is within the power sphere's, or at most ``rules.oversize_sphere`` over its largest
    (then planned at the largest; module docstring, rule 1); else None. The sphere is
    in the object's frame, as the fit's candidates are."""
    if candidate.kind != "cylinder":
        return None
    diameter, height = candidate.sizes["diameter"], candidate.sizes["height"]
    lo, hi = Sphere.limits["diameter"]
    wide = Cylinder.limits["diameter"][1] < diameter
    if candidate.graspable and not (0.0 < rules.top_sphere_from <= diameter):
        return None
    if not ((wide or candidate.graspable) and lo <= diameter):
        return None
    rot = candidate.pose.rotation
    up_world = object_pose.rotation @ rot[:, 2]
    if abs(up_world @ UP) < np.cos(np.radians(rules.upright_angle)):
        return None
    axis = rot[:, 2] if up_world @ UP > 0 else -rot[:, 2]  # in the object's frame, pointing up
    centre = np.asarray(candidate.pose.position) + axis * (height / 2 - rules.top_sphere_drop * diameter / 2)
    held = candidate.reason.split("; not graspable: ")[0]
    sphere = dataclasses.replace(
        candidate,
        kind="sphere",
        sizes={"diameter": diameter},
        pose=Pose(tuple(float(v) for v in centre), candidate.pose.quaternion),
        graspable=diameter <= hi,
        derived_from="cylinder",
        reason=(f"sphere on the top of an upright cylinder too wide to wrap (diameter {diameter * 100:.1f} cm, "
                f"the wrap's largest {Cylinder.limits['diameter'][1] * 100:g} cm)" if wide else
                f"sphere on the top of an upright cylinder at least {rules.top_sphere_from * 100:g} cm wide "
                f"(diameter {diameter * 100:.1f} cm; top_sphere_from), tried before the wrap")
        + f", its centre {rules.top_sphere_drop * diameter / 2 * 1000:.0f} mm below the top; the {held}",
    )
    return sphere if sphere.graspable else oversize_sphere(sphere, rules)


def oversize_sphere(candidate: TemplateCandidate, rules: PlacementRules) -> TemplateCandidate | None:
    """``candidate``, a sphere (fitted, or on a wide can's top: :func:`top_sphere`) wider than
    the power sphere's largest by at most ``rules.oversize_sphere``, planned at the largest
    (about the same centre); else None."""
    hi = Sphere.limits["diameter"][1]
    if candidate.kind != "sphere" or candidate.graspable:
        return None
    if not hi < candidate.sizes["diameter"] <= hi + rules.oversize_sphere:
        return None
    fitted = candidate.reason.split("; not graspable: ")[0]
    return dataclasses.replace(
        candidate,
        sizes={"diameter": hi},
        graspable=True,
        reason=f"{fitted}; planned at the power sphere's largest, {hi * 100:g} cm, from "
        f"{candidate.sizes['diameter'] * 100:.1f} cm (oversize_sphere)",
    )


def placement_candidates(
    fit: TemplateFit, object_pose: Pose, rules: PlacementRules, kind: str | None = None
) -> list[TemplateCandidate]:
    """The candidates :func:`place` tries, in order: the fit's graspable ones in its ranking
    (a sphere just over the power sphere's largest planned at it, :func:`oversize_sphere`),
    with an upright cylinder too wide for the wrap replaced by the sphere on its top
    (:func:`top_sphere`, when ``rules.top_sphere``) and the first cylinder moved ahead of a
    long flat box lying flat (``rules.long_box_ratio``) or of a box standing on edge
    (``rules.standing_box_wrap``), then the fit's sphere ahead of a thick flat box lying
    flat (``rules.thick_box_sphere``), enlarged to ``rules.thick_box_sphere_least``; only
    ``kind`` if given."""
    return _ranked(fit, object_pose, rules, kind).candidates


def thick_box_sphere(
    fit: TemplateFit, object_pose: Pose, rules: PlacementRules, kind: str | None = None
) -> TemplateCandidate | None:
    """The sphere the thick-box rule moves ahead of a thick flat box lying flat (as
    :func:`placement_candidates` returns it), or None when the rule moves none (the fit
    already ranks its sphere first, say: a ball, not a flat object)."""
    return _ranked(fit, object_pose, rules, kind).thick_box_sphere


@dataclass(frozen=True)
class _Ranked:
    """What :func:`_ranked` finds.

    Attributes:
        candidates: :func:`placement_candidates`.
        thick_box_sphere: :func:`thick_box_sphere`.
        oversize: the candidates :func:`oversize_sphere` made (fitted over the power
            sphere's largest, planned at it).
    """

    candidates: list[TemplateCandidate]
    thick_box_sphere: TemplateCandidate | None
    oversize: tuple[TemplateCandidate, ...]


def _ranked(fit: TemplateFit, object_pose: Pose, rules: PlacementRules, kind: str | None) -> _Ranked:
    """:func:`placement_candidates`, :func:`thick_box_sphere` and the oversize spheres together."""
    out, late, oversize = [], [], []
    largest = Sphere.limits["diameter"][1]
    for fitted in fit.candidates:
        c = fitted
        if not c.graspable and rules.oversize_sphere > 0:
            c = oversize_sphere(c, rules) or c
        if not c.graspable and rules.top_sphere:
            c = top_sphere(c, object_pose, rules) or c
        elif c.graspable and rules.top_sphere and rules.top_sphere_from > 0:  # its top's sphere first
            ahead = top_sphere(c, object_pose, rules)
            if ahead is not None and (kind is None or ahead.kind == kind):
                out.append(ahead)
        if c.graspable and (kind is None or c.kind == kind):
            stretched = not fitted.graspable and fitted.sizes.get("diameter", 0.0) > largest
            (late if stretched and not rules.oversize_sphere_ranked else out).append(c)
            if stretched:
                oversize.append(c)
    promoted = None
    wraps = [k for k, c in enumerate(out) if c.kind == "cylinder"]
    if wraps:  # the fit's cylinder ahead of a long flat box or a box standing on edge
        wrap = out[wraps[0]]
        boxes = [k for k, c in enumerate(out) if c.kind == "box" and _wrapped_first(c, wrap, object_pose, rules)]
        _move_ahead(out, wraps, boxes)
    if rules.thick_box_sphere > 0:  # the fit's sphere ahead of a thick flat box lying flat
        spheres = [k for k, c in enumerate(out) if c.kind == "sphere" and not c.derived_from
                   and c.sizes["diameter"] < rules.thick_box_sphere_below]  # fmt: skip
        thick = [k for k, c in enumerate(out) if c.kind == "box" and not _standing(c, object_pose, rules)
                 and c.sizes["thickness"] >= rules.thick_box_sphere]  # fmt: skip
        if spheres and thick and spheres[0] > thick[0]:
            out[spheres[0]] = promoted = _at_least(out[spheres[0]], rules.thick_box_sphere_least)
        _move_ahead(out, spheres, thick)
    return _Ranked(out + late, promoted, tuple(oversize))


def _sphere_centre(candidate: TemplateCandidate, template: Template, ranked: _Ranked,
                   rules: PlacementRules) -> dict[str, float]:  # fmt: skip
    """The placement's own pre-grasp for ``candidate`` (``template`` in the world): a sphere's
    centre along the open fingers: ``rules.oversize_centre_height`` for a sphere
    :func:`oversize_sphere` made; ``rules.ball_centre_height`` for a fitted sphere under
    ``rules.ball_centre_below`` (``rules.thick_box_centre_height`` instead for the thick-box
    rule's sphere, when set); none otherwise (0: off, the registry's)."""
    if any(candidate is c for c in ranked.oversize):
        return {"centre_height": rules.oversize_centre_height} if rules.oversize_centre_height > 0 else {}
    centre = rules.ball_centre_height
    if candidate is ranked.thick_box_sphere and rules.thick_box_centre_height > 0:
        centre = rules.thick_box_centre_height
    if (isinstance(template, Sphere) and not candidate.derived_from and centre > 0
            and template.diameter < rules.ball_centre_below):  # fmt: skip
        return {"centre_height": centre}
    return {}


def _at_least(sphere: TemplateCandidate, diameter: float) -> TemplateCandidate:
    """``sphere`` enlarged to ``diameter`` [m] about its centre when it is smaller (the
    thick-box rule's ``thick_box_sphere_least``)."""
    if sphere.sizes["diameter"] >= diameter:
        return sphere
    grown = f"; enlarged to {diameter * 100:.1f} cm for a thick flat box (thick_box_sphere_least)"
    return dataclasses.replace(sphere, sizes={"diameter": diameter}, reason=sphere.reason + grown)


def _move_ahead(out: list[TemplateCandidate], movers: list[int], blocked: list[int]) -> None:
    """Move ``out``'s candidate at ``movers[0]`` to ``blocked[0]`` when it comes later (in place;
    the indices are into ``out``; nothing when either is empty)."""
    if movers and blocked and movers[0] > blocked[0]:
        out.insert(blocked[0], out.pop(movers[0]))


def _wrapped_first(
    box: TemplateCandidate, cylinder: TemplateCandidate, object_pose: Pose, rules: PlacementRules
) -> bool:
    """Whether the fit's ``cylinder`` is tried before ``box``: a box standing on edge
    (``rules.standing_box_wrap``), or lying flat, at least ``rules.long_box_ratio`` times as
    long as it is wide, with the cylinder at least ``rules.long_box_span`` of its length."""
    if _standing(box, object_pose, rules):
        return rules.standing_box_wrap
    length = box.sizes["length"]
    return (rules.long_box_ratio > 0 and length >= rules.long_box_ratio * box.sizes["width"]
            and cylinder.sizes["height"] >= rules.long_box_span * length)  # fmt: skip


def _standing(candidate: TemplateCandidate, object_pose: Pose, rules: PlacementRules) -> bool:
    """Whether a box candidate stands on edge at ``object_pose``: its normal further than
    ``upright_angle`` from vertical."""
    normal = object_pose.rotation @ candidate.pose.rotation[:, 2]
    return abs(normal @ UP) < np.cos(np.radians(rules.upright_angle))


def _frame(x: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Rotation whose x axis is ``x`` and whose z axis is ``z`` orthogonalised."""
    x = x / np.linalg.norm(x)
    z = z - (z @ x) * x
    z = z / np.linalg.norm(z)
    return np.column_stack([x, np.cross(z, x), z])


def _turned(template: Template, rot: np.ndarray, position: np.ndarray | None = None, **sizes: float) -> Template:
    pos = np.asarray(template.pose.position) if position is None else position
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rot).reshape(-1))
    pose = Pose(tuple(float(v) for v in pos), tuple(float(v) for v in quat))
    return type(template)(**{**template.sizes, **sizes}, pose=pose)


def _headings(n: int, start: np.ndarray, axis: np.ndarray) -> list[np.ndarray]:
    """``n`` unit vectors around ``axis``, evenly spaced, from ``start`` (perpendicular to it)."""
    other = np.cross(axis, start)
    return [np.cos(a) * start + np.sin(a) * other for a in 2 * np.pi * np.arange(n) / n]


def _perpendicular(axis: np.ndarray) -> np.ndarray:
    ref = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    v = np.cross(axis, ref)
    return v / np.linalg.norm(v)


BAND_MARGIN = 0.005
"""[m] points this far beyond the held part's ends still count for its section (a mesh's
vertices often lie exactly on the ends: a can's rims)."""


def _sized_at_pinch(box: FlatBox, surface: np.ndarray, band: float) -> tuple[FlatBox, float]:
    """The box sized from the object's band under the pinch: within ``band`` [m] of its near
    edge (its -y end), the thickness and mid-plane of the hull surface there (5th to 95th
    percentile along the normal); the plan then closes on what the pinch will hold."""
    local = box.pose.inverse().apply(surface)
    near = local[(local[:, 1] <= -box.length / 2 + band) & (np.abs(local[:, 0]) <= box.width / 2)]
    if len(near) < 20:
        return box, box.thickness
    lo_z, hi_z = np.percentile(near[:, 2], [5, 95])
    depth = float(max(FlatBox.limits["thickness"][0], min(box.thickness, hi_z - lo_z)))
    centre = box.pose.apply(np.array([0.0, 0.0, (lo_z + hi_z) / 2]))
    return _turned(box, box.pose.rotation, centre, thickness=depth), depth


def _held_band(points: np.ndarray, centre: np.ndarray, axis: np.ndarray, half: float) -> np.ndarray:
    """The object's points [m, relative to ``centre``] within the held part's ends (all of
    them when fewer than three are)."""
    rel = points - centre
    band = rel[np.abs(rel @ axis) <= half + BAND_MARGIN]
    return band if len(band) >= 3 else rel


def _thin_direction(band: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """The section's thinnest horizontal direction (perpendicular to ``axis``) over the
    held band (its principal axes in the section plane)."""
    u = _perpendicular(axis)
    v = np.cross(axis, u)
    flat = np.column_stack([band @ u, band @ v])
    flat = flat - flat.mean(axis=0)
    _, vecs = np.linalg.eigh(flat.T @ flat)
    minor = vecs[:, 0]
    return minor[0] * u + minor[1] * v


def _lying_above(
    template: Cylinder, rules: PlacementRules, shift: float = 0.0
) -> Iterator[tuple[str, Template, TableEdge | None]]:
    """A lying cylinder from above, tilted about its axis, thumb towards either end; the
    grasp moved ``shift`` [m] along the axis away from the thumb's end."""
    axis = template.pose.rotation[:, 2]
    centre = np.asarray(template.pose.position)
    for tilt in rules.cylinder_tilts:
        for sign in (1.0, -1.0):
            end = sign * axis
            down = -UP - (-UP @ end) * end
            down /= np.linalg.norm(down)
            t = np.radians(tilt)
            x = np.cos(t) * down + np.sin(t) * np.cross(end, down)
            label = f"above, tilt {tilt:g} deg" + (f", shifted {shift * 100:.1f} cm" if shift else "")
            yield label, _turned(template, _frame(x, end), centre - shift * end), None


FOOTPRINT_HEIGHT = 0.002
"""[m] when no face of the hull faces down (a faceted cylinder resting on an edge of its
facets), the points within this of the lowest are what the object rests on."""


def footprint(points: np.ndarray, angle: float) -> np.ndarray:
    """What an object resting on a table rests on: the vertices [m] of the faces of the
    convex hull of ``points`` [m] that face down to within ``angle`` [deg] (its support
    polygon's corners); when no face does, or qhull refuses the points, the points within
    ``FOOTPRINT_HEIGHT`` of the lowest (a lying cylinder's bottom line)."""
    import trimesh

    low = points[points[:, 2] <= points[:, 2].min() + FOOTPRINT_HEIGHT]
    try:
        hull = trimesh.convex.convex_hull(points)
    except Exception:  # noqa: BLE001 - qhull refuses flat or tiny point sets
        return low
    down = hull.face_normals[:, 2] <= -np.cos(np.radians(angle))
    return hull.vertices[np.unique(hull.faces[down])] if down.any() else low


def _rests_on_table(rest: np.ndarray, com: float, margin: float) -> bool:
    """Whether an object whose footprint ``rest`` (the points it rests on, [m] along the
    outward direction from the edge) and centre of mass ``com`` [m, same axis] stays on the
    table: the centre of mass within the footprint's part on the table (reaching the edge
    when the footprint crosses it), ``margin`` [m] inside it."""
    table = rest[rest <= 0.0]
    if table.size == 0:
        return False
    near = 0.0 if (rest > 0.0).any() else float(table.max())
    return float(table.min()) + margin <= com <= near - margin + 1e-9


def _lying_edges(
    template: Cylinder,
    above: list[tuple[str, Template, TableEdge | None]],
    rules: PlacementRules,
    com: np.ndarray,
    points: np.ndarray,
    margin: float,
) -> Iterator[tuple[str, Template, TableEdge]]:
    """Each from-above approach of ``above`` with either end of the lying cylinder over a
    table's edge: the edge across the axis ``margin`` [m] beyond the centre of mass
    ``com`` [m], the grasp moved along the held part to each of ``lying_overhangs`` beyond
    the edge (skipped where that leaves the held part). An end is skipped when the object
    would not rest on the table: the centre of mass must lie over the footprint's part on
    the table (:func:`footprint` of the object's vertices ``points`` [m]) by ``margin``
    (an object resting on its middle, say, cannot have that middle over the edge)."""
    centre = np.asarray(template.pose.position)
    axis = template.pose.rotation[:, 2]
    flat = np.linalg.norm(axis[:2])
    if flat < 1e-6:  # an upright axis has no end to overhang
        return
    low = footprint(points, rules.footprint_angle)[:, :2] - centre[:2]
    for label, turned, _ in above:
        for sign in (1.0, -1.0):
            out = sign * axis[:2] / flat  # from the table out over the edge, horizontal
            edge = float((com[:2] - centre[:2]) @ out) + margin
            if not _rests_on_table(low @ out - edge, -margin, margin):
                continue
            for overhang in rules.lying_overhangs:
                along = edge + overhang  # the grasp centre's horizontal distance from the held part's centre
                if abs(along) / flat > template.height / 2:
                    continue
                position = centre + (along / flat) * sign * axis
                point = centre[:2] + edge * out
                yield (f"table edge, {label}", _turned(turned, turned.pose.rotation, position),
                       TableEdge((float(point[0]), float(point[1])), (float(out[0]), float(out[1]))))  # fmt: skip


def approaches(
    template: Template,
    points: np.ndarray,
    rules: PlacementRules,
    surface: np.ndarray | None = None,
    com: np.ndarray | None = None,
    sphere_headings: int | None = None,
    sphere_tilts: tuple[float, ...] = (),
) -> Iterator[tuple[str, Template, TableEdge | None]]:
    """The approaches to try for ``template`` (in the world), in the rule's order: (label,
    turned template, support). ``points`` are the object's vertices in the world [m],
    ``surface`` points sampled on its collision hulls (for the pinch's band; None: not used),
    ``com`` its centre of mass [m] (for a lying cylinder at a table's edge; None: not used),
    ``sphere_headings`` how many headings around a sphere (None: ``rules.sphere_headings``),
    ``sphere_tilts`` its tilts [deg] in order (empty: by its size, ``rules.sphere_tilts`` or
    ``rules.large_sphere_tilts``)."""
    cos_up = np.cos(np.radians(rules.upright_angle))
    rot = template.pose.rotation
    centre = np.asarray(template.pose.position)
    if isinstance(template, Sphere):
        tilts = sphere_tilts or (rules.large_sphere_tilts if template.diameter >= rules.large_sphere
                                 else rules.sphere_tilts)  # fmt: skip
        n_headings = rules.sphere_headings if sphere_headings is None else sphere_headings
        for tilt in tilts:
            for heading in _headings(n_headings, np.array([1.0, 0.0, 0.0]), UP):
                t = np.radians(tilt)
                yield f"above, tilt {tilt:g} deg", _turned(template, _frame(-np.cos(t) * UP + np.sin(t) * heading,
                                                                            heading)), None  # fmt: skip
        for heading in _headings(n_headings, np.array([1.0, 0.0, 0.0]), UP):
            yield "side", _turned(template, _frame(heading, UP)), None
    elif isinstance(template, Cylinder):
        axis = rot[:, 2]
        if abs(axis @ UP) >= cos_up:
            axis = axis if axis @ UP > 0 else -axis
            band = _held_band(points, centre, axis, template.height / 2)
            thin = _thin_direction(band, axis)
            sides = [(heading, *_side_wrap(template, band, axis, heading, rules))
                     for heading in _headings(rules.cylinder_headings, thin, axis)]  # fmt: skip
            for shift in rules.axial_shifts:
                if shift > template.height / 2:
                    continue
                for heading, sizes, move in sides:
                    at = centre + shift * axis
                    if move is not None:
                        at = at + move
                    yield (f"side, raised {shift * 100:g} cm" if shift else "side",
                           _turned(template, _frame(heading, axis), at, **sizes), None)  # fmt: skip
        else:
            above = list(_lying_above(template, rules))
            use_edge = rules.lying_edge and com is not None and template.diameter < rules.lying_edge_diameter
            edges = []
            margins = dict.fromkeys((rules.com_margin, *rules.com_margin_fallbacks)) if use_edge else {}
            for margin in margins:
                group = list(_lying_edges(template, above, rules, com, points, margin))
                if rules.lying_thumb_inward:  # stable: the thumb towards the table first, in the order above
                    group.sort(key=lambda e: float(e[1].pose.rotation[:2, 2] @ np.asarray(e[2].outward)) >= 0.0)
                edges += group
            shift = min(rules.lying_shift, template.height / 2)
            if shift > 0:  # the thumb onto a short object first, then centred
                above = list(_lying_above(template, rules, shift)) + above
            yield from (edges + above) if rules.lying_edge_first else (above + edges)
    elif isinstance(template, FlatBox):
        normal = rot[:, 2]
        if abs(normal @ UP) >= cos_up:
            x0 = rot[:, 0] - (rot[:, 0] @ UP) * UP
            x0 /= np.linalg.norm(x0)
            # the short ends (k = 0, 2: the fitted width along the fingers), and the long sides
            ends = []
            for k in (1, 3, 0, 2) if rules.box_long_sides_first else (0, 2, 1, 3):
                x = _headings(4, x0, UP)[k]
                sizes = {} if k % 2 == 0 else {"width": template.length, "length": template.width}
                try:
                    turned = _turned(template, _frame(x, UP), **sizes)
                except TemplateError:  # a long side wider than the pinch can span
                    continue
                if surface is not None and rules.pinch_band > 0:
                    turned, depth = _sized_at_pinch(turned, surface, rules.pinch_band)
                else:
                    depth = turned.thickness
                ends.append((depth, turned))
            if rules.thickest_end_first:
                ends.sort(key=lambda e: -round(e[0], 3))  # stable: ties keep the order above
            for _, turned in ends:
                y = turned.pose.rotation[:, 1]
                edge = centre - y * (turned.length / 2 - rules.overhang)
                yield "table edge", turned, TableEdge((float(edge[0]), float(edge[1])), (float(-y[0]), float(-y[1])))
        else:
            flat = normal - (normal @ UP) * UP
            flat /= np.linalg.norm(flat)
            for sign in (1.0, -1.0):
                z = sign * flat
                y = -UP
                yield "top edge", _turned(template, np.column_stack([np.cross(y, z), y, z])), None


def _side_wrap(
    template: Cylinder, band: np.ndarray, axis: np.ndarray, heading: np.ndarray, rules: PlacementRules
) -> tuple[dict[str, float], np.ndarray | None]:
    """An upright cylinder's side wrap at ``heading`` (the same at every axial shift): its
    sizes (the diameter at most the held ``band``'s depth along the approach, with
    ``rules.diameter_along_approach``, widened by ``section_width_share``) and its move [m]
    towards the fingers' side (the template's -y) by ``section_far_share`` of how far the
    band reaches beyond the template's circle there (None when that share is 0)."""
    sizes = {}
    if rules.diameter_along_approach:
        depth = float(np.ptp(band @ heading))  # the held part's depth along the approach
        lo, hi = Cylinder.limits["diameter"]
        diameter = min(template.diameter, depth)
        if rules.section_width_share > 0:  # towards the section's width across the approach
            width = float(np.ptp(band @ np.cross(axis, heading)))
            diameter = min(hi, diameter + rules.section_width_share * max(0.0, width - depth))
        sizes = {"diameter": max(lo, diameter)}
    if rules.section_far_share <= 0:
        return sizes, None
    fingers = -np.cross(axis, heading)
    radius = sizes.get("diameter", template.diameter) / 2
    return sizes, rules.section_far_share * max(0.0, float(np.max(band @ fingers)) - radius) * fingers


def _open_hand(
    template: Template, settings: PlanSettings, pregrasp: Mapping[str, Any] | None
) -> tuple[Pose, dict[str, float], np.ndarray] | None:
    """(palm pose, wrist angles, 24 joint angles [rad]) of the open hand for ``template``;
    None when the planner refuses the start (the hand inside the template). ``pregrasp``: the
    placement's own pre-grasp changes, over the settings'."""
    entry = resolve_grasp(template, None)
    try:
        params = resolve_params(entry, None, settings.overrides_for(entry.name))
        fields = _pregrasp_fields(settings, entry.name, pregrasp)
        coupled = build_coupled_model(template, entry, params, entry.pregrasp_from(fields))
    except PlanningError:
        return None
    return coupled.palm, coupled.pregrasp.wrist, coupled.hand_q(coupled.qpos0)[0]


def _hand_margin(hand: tuple[Pose, dict[str, float], np.ndarray], real: RealObject, rules: PlacementRules
                 ) -> tuple[float, str]:  # fmt: skip
    """(margin [m], closest pair) of the open hand ``hand`` (:func:`_open_hand`) by ``real``:
    its least gap to the table minus ``table_clearance`` or to the object minus
    ``object_clearance``."""
    palm, wrist, q0 = hand
    world = build_world(palm, real, wrist)
    worst = (np.inf, "")
    for geoms, margin in ((world.support_geoms, rules.table_clearance), (world.object_geoms, rules.object_clearance)):
        name, other, dist = start_clearance(world, q0, REACH, others=geoms)
        if dist - margin < worst[0]:
            worst = (dist - margin, f"{name} to {other}")
    return worst


def _margin(
    template: Template,
    real: RealObject,
    rules: PlacementRules,
    settings: PlanSettings,
    pregrasp: Mapping[str, Any] | None = None,
) -> tuple[float, str] | None:
    """(margin [m], closest pair) of the open hand for ``template`` (:func:`_hand_margin`);
    None when the planner refuses the start (the hand inside the template). ``pregrasp``: the
    placement's own pre-grasp changes, over the settings'."""
    hand = _open_hand(template, settings, pregrasp)
    return None if hand is None else _hand_margin(hand, real, rules)


def _worst_jitter_margin(
    template: Template,
    placed: RealObject,
    rules: PlacementRules,
    settings: PlanSettings,
    own: Mapping[str, Any],
) -> float:
    """[m] The open hand's least margin (:func:`_margin`) for ``template`` over ``placed``
    (the object on the placement's support) moved to every corner of the rule's perception
    error (``jitter_shift``, ``jitter_yaw``; +inf when off, -inf when the planner refuses the
    start). The open hand is built once: only the object moves."""
    if rules.jitter_shift <= 0.0 and rules.jitter_yaw <= 0.0:
        return np.inf
    hand = _open_hand(template, settings, own)
    if hand is None:
        return -np.inf
    centre = template.pose.position
    corners = [(dx, dy, yaw) for dx in (-rules.jitter_shift, rules.jitter_shift)
               for dy in (-rules.jitter_shift, rules.jitter_shift) for yaw in (-rules.jitter_yaw, rules.jitter_yaw)]
    return float(min(_hand_margin(hand, jittered(placed, centre, *c), rules)[0] for c in corners))


@functools.cache
def _thumb_base_lower() -> float:
    """[rad] The lower limit of the thumb's base rotation (rh_THJ5) in the hand's model."""
    return float(load_hand_spec().joint(THUMB_BASE).range[0])


THUMB_BASE = "rh_THJ5"
"""The thumb's base rotation joint that ``PlacementRules.jitter_thumb`` turns."""


def _thumb_out(template: Template, settings: PlanSettings, own: Mapping[str, Any], delta: float) -> dict | None:
    """The placement's own pre-grasp changes ``own`` with the open thumb's base rotation
    ``delta`` [rad] further towards its lower limit (None: the grasp type's open posture does
    not set it, or it is at the limit already)."""
    entry = resolve_grasp(template, None)
    config = entry.pregrasp_from(_pregrasp_fields(settings, entry.name, own))
    opened = dict(getattr(config, "open_posture", {}) or {})
    if THUMB_BASE not in opened:
        return None
    turned = max(_thumb_base_lower(), opened[THUMB_BASE] - delta)
    if turned >= opened[THUMB_BASE]:
        return None
    return {**own, "open_posture": {**opened, THUMB_BASE: turned}}


def _wider_thumb(
    here: Placement, placed: RealObject, rules: PlacementRules, settings: PlanSettings, worst: float
) -> tuple[Placement, float]:
    """``here`` with the open thumb turned out by ``rules.jitter_thumb`` when that clears the
    rule's clearances at the nominal pose and leaves more room than ``worst`` [m] at the
    worst corner of the perception error; else ``here``. Returns (placement, its worst
    corner's margin [m])."""
    wide = _thumb_out(here.template, settings, here.pregrasp, rules.jitter_thumb)
    if wide is None:
        return here, worst
    result = _margin(here.template, placed, rules, settings, wide)
    if result is None or result[0] < rules.preferred_clearance:
        return here, worst
    wide_worst = _worst_jitter_margin(here.template, placed, rules, settings, wide)
    if wide_worst <= worst:
        return here, worst
    return dataclasses.replace(here, margin=result[0], closest=result[1], pregrasp=wide), wide_worst


REACH = 0.02
"""[m] gaps beyond this are not resolved (they clear every rule)."""


def object_points(real: RealObject) -> np.ndarray:
    """The object's vertices in the world [m] (a primitive's centre for a template object)."""
    if isinstance(real.shape, MeshShape):
        return real.pose.apply(np.vstack([v for v, _ in real.shape.vertices_faces()]))
    return np.asarray(real.pose.position, dtype=float)[None]


@functools.lru_cache(maxsize=64)
def _piece_hulls(shape: MeshShape) -> tuple:
    """The convex hulls of a mesh object's pieces in its mesh frame, as MuJoCo collides
    them (shared by the centre of mass and the surface samples; callers pass the shape at
    the identity pose, so that the cache does not depend on where it lies)."""
    import trimesh

    return tuple(trimesh.Trimesh(v, f).convex_hull for v, f in shape.vertices_faces())


def object_com(real: RealObject) -> np.ndarray:
    """The object's centre of mass [m] in the world at uniform density: its pieces' convex
    hulls, as MuJoCo collides them (a primitive's centre for a template object)."""
    if not isinstance(real.shape, MeshShape):
        return np.asarray(real.pose.position, dtype=float)
    hulls = _piece_hulls(real.shape.with_pose(Pose()))
    volumes = np.array([h.volume for h in hulls])
    centres = np.array([h.center_mass for h in hulls])
    local = centres.mean(axis=0) if volumes.sum() <= 0 else (volumes @ centres) / volumes.sum()
    return real.pose.apply(local[None])[0]


SURFACE_SAMPLES = 20000
"""Points sampled on an object's collision hulls for the pinch's band (seeded)."""


def object_surface(real: RealObject) -> np.ndarray:
    """Points [m] on the object's collision surface in the world: its pieces' convex hulls,
    as MuJoCo collides them (a primitive's centre for a template object)."""
    if not isinstance(real.shape, MeshShape):
        return np.asarray(real.pose.position, dtype=float)[None]
    import trimesh

    hull = trimesh.util.concatenate(list(_piece_hulls(real.shape.with_pose(Pose()))))
    samples, _ = trimesh.sample.sample_surface(hull, SURFACE_SAMPLES, seed=0)
    return real.pose.apply(np.asarray(samples))


def rests_at_edge(real: RealObject, edge: TableEdge, rules: PlacementRules) -> bool:
    """Whether ``real`` (in the world) rests unaided on a table whose edge is ``edge``
    (vmgrasp.execution.rest): its frame moves less than ``rules.rest_tolerance``
    in ``rules.rest_time``."""
    motion = rest_motion(dataclasses.replace(real, support=edge), rules.rest_time)
    return motion.displacement < rules.rest_tolerance


def place(
    fit: TemplateFit,
    real: RealObject,
    *,
    kind: str | None = None,
    rules: PlacementRules | None = None,
    settings: PlanSettings | None = None,
    com: np.ndarray | None = None,
    surface: np.ndarray | None = None,
) -> Placement | None:
    """Choose the template and the approach for an object on a table (module docstring).

    Args:
        fit: the object's template fit (in the object's own frame).
        real: the object in the world; its support is the placement's.
        kind: only this template kind.
        rules: the rule's numbers.
        settings: per grasp type, the pre-grasp fields and parameters to plan with.
        com: [m] the object's centre of mass in the world (default: its collision hulls'
            at uniform density; the pipeline passes what the camera's cloud says).
        surface: [m] points on the object's surface in the world, for the pinch's band
            (default: samples on its collision hulls; the pipeline can pass the camera's
            points and their shadows, :func:`vmgrasp.perception.cloud_fit.completed_cloud`).

    Returns:
        The first placement that clears (its open thumb turned out by
        ``rules.jitter_thumb`` where that leaves more room at the worst corner of the
        perception error; with ``rules.jitter_search``, the first that clears every corner,
        else the first that clears at the nominal pose), or the one with the largest margin
        if none does; None when no candidate is graspable.
    """
    rules = rules or PlacementRules()
    settings = settings or PlanSettings()
    points = object_points(real)
    if rules.pinch_band <= 0:
        surface = None
    elif surface is None:
        surface = object_surface(real)
    if not rules.lying_edge:
        com = None
    elif com is None:
        com = object_com(real)
    best: Placement | None = None
    first_clear: Placement | None = None
    tried = 0
    rests: dict[TableEdge, bool] = {}
    ranked = _ranked(fit, real.pose, rules, kind)
    for candidate in ranked.candidates:
        template = candidate.template()
        template = template.with_pose(real.pose.compose(template.pose))
        prefix, headings, tilts = ((TOP_SPHERE, rules.top_sphere_headings, rules.top_sphere_tilts)
                                   if candidate.derived_from else ("", None, ()))  # fmt: skip
        own = _sphere_centre(candidate, template, ranked, rules)
        for label, turned, support in approaches(template, points, rules, surface, com, headings, tilts):
            label = prefix + label
            if support is not None and template.kind in rules.rest_kinds:
                if support not in rests:
                    rests[support] = rests_at_edge(real, support, rules)
                if not rests[support]:
                    continue
            tried += 1
            placed = dataclasses.replace(real, support=support)
            result = _margin(turned, placed, rules, settings, own)
            if result is None:
                continue
            here = Placement(candidate, turned, support, label, result[0], result[1], tried, own)
            if best is None or here.margin > best.margin:
                best = here
            if here.margin >= rules.preferred_clearance:
                worst = _worst_jitter_margin(turned, placed, rules, settings, own)
                if worst < 0.0 and rules.jitter_thumb > 0.0:
                    here, worst = _wider_thumb(here, placed, rules, settings, worst)
                if worst >= 0.0 or not rules.jitter_search:
                    return dataclasses.replace(here, tried=tried)
            if here.margin >= 0.0 and first_clear is None:
                first_clear = here
    chosen = first_clear or best
    return None if chosen is None else dataclasses.replace(chosen, tried=tried)
