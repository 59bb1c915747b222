import math

import pytest

from vmgrasp.grasps import default_params
from vmgrasp.planning import force_laws
from vmgrasp.planning.mechanisms.common import stiffness_for, stiffness_ij


def test_relu_spring():
    # 1 cm compressed below a 3 cm rest length at 5 N/m pushes out with 0.05 N
    assert force_laws.relu_spring(0.02, 0.03, 5.0) == pytest.approx(0.05)
    assert force_laws.relu_spring(0.031, 0.03, 5.0) == 0.0
    assert force_laws.relu_spring_energy(0.02, 0.03, 5.0) == pytest.approx(0.5 * 5.0 * 0.01**2)


def test_relu_damping():
    # c_max / (gamma z_rest) * (gamma z_rest - |z|) at the rest length: 5/0.0315*0.0015
    assert force_laws.relu_damping_coefficient(0.03, 0.03, 5.0, 1.05) == pytest.approx(5 * 0.0015 / 0.0315)
    assert force_laws.relu_damping_coefficient(0.0, 0.03, 5.0, 1.05) == pytest.approx(5.0)
    assert force_laws.relu_damping_coefficient(0.0316, 0.03, 5.0, 1.05) == 0.0


def test_exponential_damping():
    tau = force_laws.tau_from_d(0.01)
    assert tau == pytest.approx(0.01 / math.log(5.0))
    assert tau == pytest.approx(0.0062133, rel=1e-4)
    # at |z| = d the exponential term is 20 % of c1
    assert force_laws.exp_damping_coefficient(0.01, 0.05, 0.1, 0.01) == pytest.approx(0.05 + 0.02)
    assert force_laws.exp_damping_coefficient(0.0, 0.05, 0.1, 0.01) == pytest.approx(0.15)


def test_contractive_force():
    # -k L - (c0 + c1 e^{-L/tau}) dL/dt at L = d, dL/dt = -0.1 m/s
    f = force_laws.contractive_force(0.01, -0.1, 0.05, 0.05, 0.1, 0.01)
    assert f == pytest.approx(-0.05 * 0.01 + 0.07 * 0.1)


def test_repulsive_force_combines_spring_and_damping():
    f = force_laws.repulsive_force(0.02, -0.1, 0.03, 5.0, 5.0, 1.05)
    c = 5.0 / 0.0315 * (0.0315 - 0.02)
    assert f == pytest.approx(0.05 + c * 0.1)


@pytest.mark.parametrize(
    "grasp, finger, phalanx, expected",
    [
        # medium wrap: k0 0.2 (the pace search's; the paper's 0.05), alpha 1.5, beta 0.5;
        # i = 1 little ... 5 thumb; j = 1 distal ... 3 proximal
        ("medium_wrap", "th", "distal", 0.2 * 1.5),
        ("medium_wrap", "lf", "distal", 0.2),
        ("medium_wrap", "lf", "proximal", 0.1),
        ("medium_wrap", "ff", "middle", 0.2 * 1.5**0.75 * 0.5**0.5),
        ("medium_wrap", "mf", "proximal", 0.2 * 1.5**0.5 * 0.5),
        # power sphere: alpha 1, beta 0.1
        ("power_sphere", "th", "middle", 0.05 * 0.1**0.5),
        ("power_sphere", "rf", "proximal", 0.005),
        # lateral pinch: k0 0.05 (the pace search's; the paper's 0.1), alpha = beta = 1
        ("lateral_pinch", "ff", "proximal", 0.05),
    ],
)
def test_stiffness_table(grasp, finger, phalanx, expected):
    assert stiffness_for(default_params(grasp), finger, phalanx) == pytest.approx(expected)


def test_alpha_advances_thumb_and_index():
    p = default_params("medium_wrap")
    ks = [stiffness_ij(p, i, 1) for i in range(1, 6)]
    assert ks == sorted(ks) and ks[-1] / ks[0] == pytest.approx(1.5)
