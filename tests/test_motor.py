"""DC-motor model, eqs. (2)-(3): per-joint constants, saturation, torque and current rate.

References are the paper's equations written out by hand:

    eq. (2): Jm r^-1 q_ddot + Bm r^-1 q_dot + r tau_l = Km Ia
    eq. (3): R Ia + Km r^-1 q_dot + L Ia_dot + d = U
"""

from __future__ import annotations

from dataclasses import fields

import numpy as np
import pytest

from voltage_asmc import ConfigError
from voltage_asmc.config import MotorsConfig
from voltage_asmc.model.motor import Motors

PAPER = dict(R=1.26, L=0.001, Km=0.26, Jm=2e-4, Bm=1e-3, r=0.01, U_max=40.0)
NAMES = [f.name for f in fields(Motors)]


def test_field_names():
    """Motors carries exactly the constants of eqs. (2)-(3) plus the voltage limit."""
    assert NAMES == ["R", "L", "Km", "Jm", "Bm", "r", "U_max"]


@pytest.mark.parametrize("n", [1, 3, 6])
def test_from_config_broadcasts_scalars(n):
    """A scalar in the config means the same value on every joint (errata.md#decision-shapes)."""
    m = Motors.from_config(MotorsConfig(**PAPER), n)
    assert m.n == n
    for name, value in PAPER.items():
        arr = getattr(m, name)
        assert arr.shape == (n,) and arr.dtype == float
        np.testing.assert_array_equal(arr, np.full(n, value))


def test_from_config_defaults_are_the_papers():
    """The default MotorsConfig is Section V's motor: R = 1.26, L = 0.001, Km = 0.26,
    Jm = 0.0002, Bm = 0.001, r = 0.01, U_max = 40 V."""
    m = Motors.from_config(MotorsConfig(), 3)
    for name, value in PAPER.items():
        np.testing.assert_array_equal(getattr(m, name), np.full(3, value))


def test_from_config_per_joint_lists():
    """A list gives one value per joint, in joint order; scalars and lists can mix."""
    m = Motors.from_config(MotorsConfig(R=[1.0, 2.0, 3.0], r=[0.01, 0.02, 0.05]), 3)
    np.testing.assert_array_equal(m.R, [1.0, 2.0, 3.0])
    np.testing.assert_array_equal(m.r, [0.01, 0.02, 0.05])
    np.testing.assert_array_equal(m.Km, np.full(3, 0.26))


@pytest.mark.parametrize("name", ["R", "Km", "U_max"])
@pytest.mark.parametrize("length", [2, 4])
def test_from_config_wrong_length(name, length):
    """A list whose length is not n raises ConfigError naming the field 'motors.<name>'."""
    cfg = MotorsConfig(**{name: [1.0] * length})
    with pytest.raises(ConfigError) as info:
        Motors.from_config(cfg, 3, file="robot.yaml")
    err = info.value
    assert err.field == f"motors.{name}"
    assert f"motors.{name}" in str(err)
    assert "robot.yaml" in str(err)
    assert "3 values" in str(err)


@pytest.fixture
def motors() -> Motors:
    """Three different motors, so per-joint indexing mistakes show."""
    return Motors(
        R=np.array([1.26, 2.0, 0.5]),
        L=np.array([1e-3, 2e-3, 5e-4]),
        Km=np.array([0.26, 0.1, 0.4]),
        Jm=np.array([2e-4, 1e-4, 3e-4]),
        Bm=np.array([1e-3, 2e-3, 0.0]),
        r=np.array([0.01, 0.02, 0.05]),
        U_max=np.array([40.0, 24.0, 12.0]),
    )


@pytest.mark.parametrize(
    "U, expected",
    [
        ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
        ([39.9, -23.9, 11.9], [39.9, -23.9, 11.9]),
        ([40.0, -24.0, 12.0], [40.0, -24.0, 12.0]),
        ([100.0, -100.0, 100.0], [40.0, -24.0, 12.0]),
        ([-41.0, 25.0, -12.5], [-40.0, 24.0, -12.0]),
    ],
)
def test_saturate(motors, U, expected):
    """|U_i| <= U_max_i per joint (docs/errata.md#erratum-saturation), inside values unchanged."""
    U = np.array(U)
    np.testing.assert_array_equal(motors.saturate(U), expected)
    out = np.empty(3)
    assert motors.saturate(U, out=out) is out
    np.testing.assert_array_equal(out, expected)


def test_derived_constants(motors):
    """Armature Jm/r^2, torque constant Km/r, joint damping Bm/r^2 (eq. 2 divided by r)."""
    np.testing.assert_allclose(motors.armature, [2e-4 / 1e-4, 1e-4 / 4e-4, 3e-4 / 2.5e-3])
    np.testing.assert_allclose(motors.torque_constant, [26.0, 5.0, 8.0])
    np.testing.assert_allclose(motors.joint_damping, [10.0, 5.0, 0.0])


@pytest.mark.parametrize("seed", range(4))
def test_joint_torque_is_eq_2(motors, seed):
    """eq. (2) solved for the load torque: tau_l = (Km Ia - Jm/r q_ddot - Bm/r q_dot) / r.
    joint_torque(Ia, q_dot) = Km Ia / r - Bm q_dot / r^2 is tau_l + (Jm/r^2) q_ddot."""
    rng = np.random.default_rng(seed)
    Ia, q_dot, q_ddot = rng.uniform(-5, 5, 3), rng.uniform(-2, 2, 3), rng.uniform(-10, 10, 3)
    Km, Jm, Bm, r = motors.Km, motors.Jm, motors.Bm, motors.r
    tau_l = (Km * Ia - Jm / r * q_ddot - Bm / r * q_dot) / r
    np.testing.assert_allclose(
        motors.joint_torque(Ia, q_dot) - Jm / r**2 * q_ddot, tau_l, rtol=1e-12, atol=1e-12
    )
    # and eq. (2) itself holds with that tau_l
    np.testing.assert_allclose(
        Jm / r * q_ddot + Bm / r * q_dot + r * tau_l, Km * Ia, rtol=1e-12, atol=1e-12
    )


@pytest.mark.parametrize("seed", range(4))
def test_current_rate_is_eq_3(motors, seed):
    """eq. (3): R Ia + Km/r q_dot + L Ia_dot + d = U for Ia_dot = current_rate(U, Ia, q_dot, d)."""
    rng = np.random.default_rng(seed)
    U, Ia = rng.uniform(-40, 40, 3), rng.uniform(-5, 5, 3)
    q_dot, d = rng.uniform(-2, 2, 3), rng.uniform(-2, 2, 3)
    Ia_dot = motors.current_rate(U, Ia, q_dot, d)
    lhs = motors.R * Ia + motors.Km / motors.r * q_dot + motors.L * Ia_dot + d
    np.testing.assert_allclose(lhs, U, rtol=1e-12, atol=1e-10)


def test_current_rate_hand_values():
    """eq. (3) on one paper motor: U = 10 V, Ia = 2 A, q_dot = 0.1 rad/s, d = 1 V:
    Ia_dot = (10 - 2.52 - 2.6 - 1) / 0.001 = 3880 A/s."""
    m = Motors(**{k: np.array([v]) for k, v in PAPER.items()})
    got = m.current_rate(np.array([10.0]), np.array([2.0]), np.array([0.1]), np.array([1.0]))
    np.testing.assert_allclose(got, [3880.0], rtol=1e-12)
    tau = m.joint_torque(np.array([2.0]), np.array([0.1]))
    np.testing.assert_allclose(tau, [2.0 * 26.0 - 0.1 * 10.0], rtol=1e-12)  # 51 N m
