import numpy as np
import pytest

import vmgrasp
from vmgrasp.execution import evaluate_traced
from vmgrasp.planning import plan_run
from vmgrasp.viz import record_execution, record_plan

chunk = pytest.importorskip("rerun.chunk")


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    path = tmp_path_factory.mktemp("rrd") / "plan.rrd"
    run = plan_run(vmgrasp.Cylinder(diameter=0.05))
    record_plan(run, path)
    plan = run.plan
    chunks = list(chunk.RrdReader(str(path)).store().stream())
    return plan, path, chunks


def _entities(chunks):
    return {c.entity_path for c in chunks}


def test_recording_holds_the_plan_entities(recorded):
    plan, path, chunks = recorded
    assert not list(path.parent.glob(".*.tmp"))
    entities = _entities(chunks)
    expected = {
        "/world/template/shape",
        "/world/hand/rh_ffdistal",
        "/world/hand/rh_ffdistal/rh_ffdistal_c",
        "/world/hand/rh_thmiddle",
        "/world/terminals",
        "/world/elements/contractive",
        "/world/elements/repulsive",
        "/joints/rh_FFJ3",
        "/forces/contractive/vm_thdistal",
        "/forces/repulsive/rh_rep_fftip",
    }
    assert expected <= entities
    assert sum(e.startswith("/joints/") for e in entities) == 24


def _column(chunks, entity, component, static=False):
    for c in chunks:
        if c.entity_path == entity and c.is_static == static:
            batch = c.to_record_batch()
            if component in batch.schema.names:
                return batch.column(batch.schema.names.index(component)).to_pylist()
    raise AssertionError(f"{entity}:{component} not recorded")


def test_joint_series_match_the_plan(recorded):
    plan, _, chunks = recorded
    values = np.array(_column(chunks, "/joints/rh_FFJ3", "Scalars:scalars")).ravel()
    np.testing.assert_allclose(values, plan.q[:, plan.joint_names.index("rh_FFJ3")])


def test_element_lines_per_sample_and_colours(recorded):
    plan, _, chunks = recorded
    strips = _column(chunks, "/world/elements/contractive", "LineStrips3D:strips")
    assert len(strips) == len(plan.times) and len(strips[0]) == 14  # 14 contractive springs
    red = _column(chunks, "/world/elements/contractive", "LineStrips3D:colors", static=True)
    blue = _column(chunks, "/world/elements/repulsive", "LineStrips3D:colors", static=True)
    assert red != blue


def test_execution_recording(plan_of, tmp_path):
    path = tmp_path / "run.rrd"
    trace = evaluate_traced(plan_of("cylinder", 0.05))
    record_execution(trace, path)
    outcome = trace.outcome
    assert outcome.success
    chunks = list(chunk.RrdReader(str(path)).store().stream())
    entities = _entities(chunks)
    assert {
        "/world/object",
        "/world/object/object_geom",
        "/world/hand/rh_thdistal",
        "/world/support/support_table",
        "/world/contacts/points",
        "/world/contacts/forces",
        "/outcome",
    } <= entities
    points = _column(chunks, "/world/contacts/points", "Points3D:positions")
    # contacts exist while the object is held (the end of the recording is the hold)
    assert len(points[-1]) >= 2
    text = _column(chunks, "/outcome", "TextDocument:text", static=True)
    assert "status: success" in text[0][0]


def test_pipeline_recording_holds_what_the_camera_saw_and_the_execution(tmp_path):
    from vmgrasp.sweeps.pipeline import run_trial_traced
    from vmgrasp.viz import record_pipeline

    trial, trace = run_trial_traced("ycb_apple", seed=3, trace_execution=True)
    path = record_pipeline(trial, trace, tmp_path / "trial.rrd")
    chunks = list(chunk.RrdReader(str(path)).store().stream())
    entities = _entities(chunks)
    expected = {"/world/camera", "/world/camera/depth", "/world/cloud", "/world/segmented", "/world/seen_hull",
                "/world/template", "/pipeline", "/outcome", "/world/object", "/plan/joints/rh_FFJ3"}  # fmt: skip
    assert expected <= entities
    q = np.array(_column(chunks, "/plan/joints/rh_FFJ3", "Scalars:scalars")).ravel()
    np.testing.assert_allclose(q, trace.plan.q[:, trace.plan.joint_names.index("rh_FFJ3")])
    points = np.array(_column(chunks, "/world/segmented", "Points3D:positions", static=True)).reshape(-1, 3)
    np.testing.assert_allclose(points, trace.segmentation.object_points.astype(np.float32), atol=1e-6)
