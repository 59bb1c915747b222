import mujoco
import numpy as np
import pytest

from vmgrasp.hand import JOINT_NAMES, j0_columns
from vmgrasp.resources import hand_model_path


@pytest.fixture(scope="module")
def hand():
    model = mujoco.MjModel.from_xml_path(str(hand_model_path()))
    return model, mujoco.MjData(model)


def test_joint_names_are_the_real_hands(hand):
    model, _ = hand
    assert tuple(model.joint(i).name for i in range(model.njnt)) == JOINT_NAMES
    assert len(JOINT_NAMES) == 24


@pytest.mark.parametrize(
    "name, lo, hi",
    [
        ("rh_WRJ2", -0.523599, 0.174533),
        ("rh_WRJ1", -0.698132, 0.488692),
        ("rh_FFJ4", -0.349066, 0.349066),
        ("rh_MFJ3", -0.261799, 1.5708),
        ("rh_RFJ2", 0.0, 1.5708),
        ("rh_LFJ1", 0.0, 1.5708),
        ("rh_LFJ5", 0.0, 0.785398),
        ("rh_THJ5", -1.0472, 1.0472),
        ("rh_THJ4", 0.0, 1.22173),
        ("rh_THJ3", -0.20944, 0.20944),
        ("rh_THJ2", -0.698132, 0.698132),
        ("rh_THJ1", -0.261799, 1.5708),
    ],
)
def test_joint_ranges(hand, name, lo, hi):
    model, _ = hand
    np.testing.assert_allclose(model.joint(name).range, [lo, hi])


def test_masses(hand):
    model, _ = hand
    assert model.body("rh_ffproximal").mass[0] == pytest.approx(0.030)
    assert model.body("rh_thproximal").mass[0] == pytest.approx(0.040)
    assert model.body("rh_palm").mass[0] == pytest.approx(0.3)
    np.testing.assert_allclose(model.body("rh_ffproximal").ipos, [0, 0, 0.0225])


def _in_palm(model, data, point):
    palm = model.body("rh_palm").id
    return data.xmat[palm].reshape(3, 3).T @ (point - data.xpos[palm])


def test_fingertips_at_zero_posture(hand):
    model, data = hand
    data.qpos[:] = 0
    mujoco.mj_kinematics(model, data)
    # knuckle + proximal 0.045 + middle 0.025 + distal to the tip 0.026, along the palm's z.
    expected = {
        "ff": (0.033, 0.0, 0.095 + 0.045 + 0.025 + 0.026),
        "mf": (0.011, 0.0, 0.099 + 0.096),
        "rf": (-0.011, 0.0, 0.095 + 0.096),
        # little finger: metacarpal origin (z 0.02071) + knuckle offset 0.06579 along z
        "lf": (-0.033, 0.0, 0.02071 + 0.06579 + 0.096),
    }
    for finger, point in expected.items():
        b = model.body(f"rh_{finger}distal").id
        tip = data.xpos[b] + data.xmat[b].reshape(3, 3) @ np.array([0, 0, 0.026])
        np.testing.assert_allclose(_in_palm(model, data, tip), point, atol=1e-6)


def test_thumb_tip_at_zero_posture(hand):
    model, data = hand
    data.qpos[:] = 0
    mujoco.mj_kinematics(model, data)
    # thbase at (0.034, -0.00858, 0.029) rotated 45 deg about y: the thumb points along
    # (sin 45, 0, cos 45); proximal 0.038 + middle 0.032 + distal tip 0.0275.
    length = 0.038 + 0.032 + 0.0275
    s = np.sqrt(0.5)
    expected = np.array([0.034 + s * length, -0.00858, 0.029 + s * length])
    b = model.body("rh_thdistal").id
    tip = data.xpos[b] + data.xmat[b].reshape(3, 3) @ np.array([0, 0, 0.0275])
    np.testing.assert_allclose(_in_palm(model, data, tip), expected, atol=1e-6)


def test_flexion_moves_fingertip_to_palmar_side(hand):
    model, data = hand
    data.qpos[:] = 0
    data.qpos[model.joint("rh_FFJ3").qposadr[0]] = 0.5
    mujoco.mj_kinematics(model, data)
    tip = _in_palm(model, data, data.site("rh_rep_fftip").xpos)
    assert tip[1] < -0.02  # palmar side is -y


def test_j0_is_j1_plus_j2():
    q = np.zeros((2, 24))
    i1, i2 = JOINT_NAMES.index("rh_FFJ1"), JOINT_NAMES.index("rh_FFJ2")
    q[1, i1], q[1, i2] = 0.3, 0.5
    j0 = j0_columns(JOINT_NAMES, q)
    np.testing.assert_allclose(j0["rh_FFJ0"], [0.0, 0.8])
    assert set(j0) == {"rh_FFJ0", "rh_MFJ0", "rh_RFJ0", "rh_LFJ0"}


def test_place_hand_with_a_deviated_wrist_keeps_the_palm_pose():
    from vmgrasp.hand import load_hand_spec, place_hand
    from vmgrasp.poses import Pose, quat_from_axis_angle

    palm = Pose((0.1, -0.2, 0.3), tuple(quat_from_axis_angle((1.0, 2.0, 0.5), 0.7)))
    wrist = {"rh_WRJ2": 0.17, "rh_WRJ1": -0.4}
    spec = load_hand_spec()
    forearm = place_hand(spec, palm, wrist)
    model = spec.compile()
    data = mujoco.MjData(model)
    for name, angle in wrist.items():
        data.qpos[model.joint(name).qposadr[0]] = angle
    mujoco.mj_kinematics(model, data)
    np.testing.assert_allclose(data.body("rh_palm").xpos, palm.position, atol=1e-12)
    assert abs(abs(float(np.dot(data.body("rh_palm").xquat, palm.quaternion))) - 1.0) < 1e-12
    # the forearm moved: 0.17 rad of WRJ2 swings the root about the wrist
    straight = place_hand(load_hand_spec(), palm)
    assert np.linalg.norm(np.subtract(forearm.position, straight.position)) > 0.02
