"""Rerun recordings of a pipeline trial: what the camera saw, what was segmented and
fitted, and the execution.

Entity paths (besides the execution's, vmgrasp.viz.execution_recording):
    world/camera                 the camera's pose and pinhole, with its depth image
    world/cloud                  the whole point cloud (grey)
    world/segmented              the object's points (green)
    world/seen_hull              the completed cloud's hull the placement checked against
    world/template               the fitted template, as planned for
    plan/joints/<joint>          the plan's joint trajectory q(t) [rad], on the timeline ``plan_time``
    pipeline                     the trial's summary as text
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import rerun as rr

from vmgrasp.sweeps.pipeline import PipelineTrace, PipelineTrial
from vmgrasp.viz.execution_recording import log_execution
from vmgrasp.viz.geometry import write_recording, xyzw

CLOUD_STRIDE = 4
"""Every how-many-th point of the whole cloud is recorded (the object's points all are)."""


def record_pipeline(trial: PipelineTrial, trace: PipelineTrace, path: str | Path) -> Path:
    """Write a Rerun recording of one pipeline trial to ``path`` (an .rrd file), atomically."""
    return write_recording(path, "pipeline", lambda rec: _write(rec, trial, trace))


def _write(rec: rr.RecordingStream, trial: PipelineTrial, trace: PipelineTrace) -> None:
    cam = trace.camera
    pose = cam.pose
    rec.log("world/camera", rr.Transform3D(translation=pose.position, quaternion=xyzw(np.asarray(pose.quaternion))[0]),
            static=True)  # fmt: skip
    rec.log("world/camera", rr.Pinhole(focal_length=[cam.fx, cam.fy], width=cam.width, height=cam.height,
                                       camera_xyz=rr.ViewCoordinates.RDF), static=True)  # fmt: skip
    rec.log("world/camera/depth", rr.DepthImage(trace.depth.astype(np.float32), meter=1.0), static=True)
    rec.log("world/cloud", rr.Points3D(trace.cloud[::CLOUD_STRIDE], colors=[(150, 150, 150)], radii=[0.001]),
            static=True)  # fmt: skip
    if trace.segmentation is not None:
        rec.log("world/segmented", rr.Points3D(trace.segmentation.object_points, colors=[(60, 200, 90)],
                                               radii=[0.0015]), static=True)  # fmt: skip
    if trace.cloud_fit is not None:
        rec.log("world/seen_hull", rr.Mesh3D(vertex_positions=trace.cloud_fit.hull_vertices,
                                             triangle_indices=trace.cloud_fit.hull_faces,
                                             albedo_factor=[0.3, 0.8, 0.4, 0.35]), static=True)  # fmt: skip
    template = trial.placement.template if trial.placement is not None else None
    if template is not None:
        _log_template(rec, template)
    if trace.plan is not None:
        plan = trace.plan
        times = rr.TimeColumn("plan_time", duration=np.asarray(plan.times, dtype=float))
        for j, name in enumerate(plan.joint_names):
            rec.send_columns(f"plan/joints/{name}", indexes=[times], columns=rr.Scalars.columns(scalars=plan.q[:, j]))
    rec.log("pipeline", rr.TextDocument(json.dumps(trial.to_dict(), indent=1)), static=True)
    if trace.execution is not None:
        log_execution(rec, trace.execution)


def _log_template(rec: rr.RecordingStream, template) -> None:
    pose = template.pose
    rec.log("world/template", rr.Transform3D(translation=pose.position,
                                             quaternion=xyzw(np.asarray(pose.quaternion))[0]), static=True)  # fmt: skip
    color = (80, 140, 255)
    sizes = template.sizes
    if template.kind == "cylinder":
        shape = rr.Cylinders3D(lengths=[sizes["height"]], radii=[sizes["diameter"] / 2], colors=[color])
    elif template.kind == "sphere":
        shape = rr.Ellipsoids3D(half_sizes=[[sizes["diameter"] / 2] * 3], colors=[color])
    else:
        shape = rr.Boxes3D(half_sizes=[[sizes["width"] / 2, sizes["length"] / 2, sizes["thickness"] / 2]],
                           colors=[color])  # fmt: skip
    rec.log("world/template", shape, static=True)
