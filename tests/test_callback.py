import mujoco
import numpy as np
import pytest

import vmgrasp
from vmgrasp import grasps
from vmgrasp.errors import PlanningError
from vmgrasp.planning import native_callback, numpy_callback
from vmgrasp.planning.callback import virtual_forces_installed
from vmgrasp.planning.coupled_model import build_coupled_model
from vmgrasp.planning.measure import repulsion_energy
from vmgrasp.planning.planner import simulate


@pytest.fixture(scope="module", params=[("cylinder", 0.05), ("sphere", 0.07)])
def coupled(request):
    kind, size = request.param
    template = vmgrasp.make_template(kind, diameter=size)
    entry = grasps.for_template(template.kind)
    return build_coupled_model(template, entry, entry.default_params())


_CLOSED = {}


def _closed_state(c):
    if id(c) not in _CLOSED:
        _CLOSED[id(c)] = simulate(c).qpos[-1]
    return _CLOSED[id(c)]


def _near_contact_state(c, rng):
    """The closed state of a plan plus noise, so that repulsions are active."""
    m = c.model
    d = mujoco.MjData(m)
    d.qpos[:] = _closed_state(c) + rng.normal(0, 0.001, m.nq)
    d.qvel[:] = rng.normal(0, 0.3, m.nv)
    mujoco.mj_forward(m, d)
    return d


def test_native_matches_numpy(coupled):
    rng = np.random.default_rng(0)
    m = coupled.model
    for _ in range(3):
        d = _near_contact_state(coupled, rng)
        d.ctrl[:] = 0
        d.xfrc_applied[:] = 0
        numpy_callback.apply_virtual_forces(m, d, coupled.table)
        ctrl, xfrc = d.ctrl.copy(), d.xfrc_applied.copy()
        d.ctrl[:] = 0
        d.xfrc_applied[:] = 0
        native_callback.apply_virtual_forces(m, d, coupled.table)
        assert np.abs(xfrc).max() > 0  # some repulsion is active
        np.testing.assert_allclose(d.ctrl, ctrl, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(d.xfrc_applied, xfrc, rtol=1e-10, atol=1e-15)


def test_point_velocity_matches_mujoco(coupled):
    rng = np.random.default_rng(1)
    m = coupled.model
    d = _near_contact_state(coupled, rng)
    _, n, _, rate = numpy_callback.repulsion_geometry(coupled.table, d)
    vel = np.zeros(6)
    for j, s in enumerate(coupled.table.rep_site):
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, s, vel, 0)
        assert rate[j] == pytest.approx(vel[3:] @ n[j], abs=1e-12)


def _potential(c, m, d, qpos):
    d.qpos[:] = qpos
    d.qvel[:] = 0
    mujoco.mj_fwdPosition(m, d)
    mujoco.mj_energyPos(m, d)
    return d.energy[0] + repulsion_energy(c, d)


def test_generalised_force_is_minus_energy_gradient(coupled):
    """J^T F that MuJoCo applies (tendon springs, joint springs, callback forces) equals
    -dE/dq by central finite differences, at rest (so no damping acts)."""
    rng = np.random.default_rng(2)
    m = coupled.model
    d = _near_contact_state(coupled, rng)
    qpos = d.qpos.copy()
    d.qvel[:] = 0
    with virtual_forces_installed(m, d, coupled.table):
        mujoco.mj_forward(m, d)
    assert np.abs(d.xfrc_applied).max() > 0
    qfrc = d.qfrc_smooth.copy()  # passive + actuator + xfrc; no bias at rest without gravity
    probe = mujoco.MjData(m)
    grad = np.zeros(m.nv)
    h = 1e-6
    for i in range(m.nv):
        dq = np.zeros(m.nq)
        dq[i] = h
        grad[i] = (_potential(coupled, m, probe, qpos + dq) - _potential(coupled, m, probe, qpos - dq)) / (2 * h)
    np.testing.assert_allclose(qfrc, -grad, atol=1e-7 + 1e-4 * np.abs(grad).max())


def test_callback_is_removed_even_on_error(coupled):
    m = coupled.model
    d = mujoco.MjData(m)
    with pytest.raises(RuntimeError):
        with virtual_forces_installed(m, d, coupled.table):
            assert mujoco.get_mjcb_control() is not None
            raise RuntimeError("boom")
    assert mujoco.get_mjcb_control() is None


def test_refuses_to_replace_a_foreign_callback(coupled):
    m = coupled.model
    d = mujoco.MjData(m)
    mujoco.set_mjcb_control(lambda m_, d_: None)
    try:
        with pytest.raises(PlanningError, match="another MuJoCo control callback"):
            with virtual_forces_installed(m, d, coupled.table):
                pass
    finally:
        mujoco.set_mjcb_control(None)
