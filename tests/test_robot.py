"""Robot (Pinocchio) against an analytic SCARA model built from the URDF's own numbers.

The reference model is derived by hand here, not by Pinocchio: joints 1 and 2
are revolute about the vertical z axis, so the arm is a planar two-link arm
(link i: mass m_i, COM at distance c_i from its joint, inertia izz_i about the
COM) carrying link 3, a body of mass m3 and inertia izz3 at distance a2 from
joint 2 that slides along -z (q3 positive down). Only izz and the masses enter.

    alpha = izz1 + m1 c1^2 + izz2 + m2 (a1^2 + c2^2) + izz3 + m3 (a1^2 + a2^2)
    beta  = a1 (m2 c2 + m3 a2)
    delta = izz2 + m2 c2^2 + izz3 + m3 a2^2

    D(q) = [[alpha + 2 beta cos q2, delta + beta cos q2, 0],
            [delta + beta cos q2,   delta,               0],
            [0,                     0,                  m3]]

    C(q, q_dot) q_dot = beta sin q2 [-(2 q1_dot q2_dot + q2_dot^2), q1_dot^2, 0]

Potential energy V = const - m3 g q3 (gravity pulls q3 positive), so
G = dV/dq = [0, 0, -m3 g]: the holding force of joint 3 is negative.
"""

from __future__ import annotations

import numpy as np
import pytest

import voltage_asmc
from scara_model import (
    G0,
    analytic_Cqdot,
    analytic_D,
    analytic_D_dot,
    analytic_G,
    urdf_params,
)
from voltage_asmc.model.robot import Robot

N_STATES = 10


@pytest.fixture(scope="module")
def robot(scara_urdf) -> Robot:
    return Robot(scara_urdf)


@pytest.fixture(scope="module")
def params(scara_urdf) -> dict[str, float]:
    """Masses, COM offsets, izz and lengths read from the URDF with xml.etree."""
    return urdf_params(scara_urdf)


def test_urdf_numbers_are_the_papers(params):
    """Section V: m1 = 11.94, m2 = 37.973, m3 = 0.263 kg, a1 = 0.33, a2 = 0.27 m."""
    got = [params[k] for k in ("m1", "m2", "m3", "a1", "a2")]
    np.testing.assert_allclose(got, [11.94, 37.973, 0.263, 0.33, 0.27], rtol=0, atol=1e-12)
    assert params["c3"] == 0.0


def random_state(seed: int) -> tuple[np.ndarray, np.ndarray]:
    """q inside the URDF limits, q_dot of a few rad/s (m/s)."""
    rng = np.random.default_rng(seed)
    q = np.array([rng.uniform(-2.6, 2.6), rng.uniform(-2.6, 2.6), rng.uniform(-0.2, 1.4)])
    q_dot = rng.uniform(-3.0, 3.0, size=3)
    return q, q_dot


SEEDS = list(range(N_STATES))


def test_robot_shape(robot):
    """The SCARA has three actuated joints: two revolute, one prismatic (eq. 1, n = 3)."""
    assert robot.n == 3
    assert robot.names == ["joint1", "joint2", "joint3"]
    assert [j.type for j in robot.joints] == ["revolute", "revolute", "prismatic"]
    assert [j.unit for j in robot.joints] == ["rad", "rad", "m"]


@pytest.mark.parametrize("seed", SEEDS)
def test_inertia_matches_analytic(robot, params, seed):
    """D(q) of eq. (1) from CRBA equals the analytic planar two-link + quill D(q)."""
    q, _ = random_state(seed)
    np.testing.assert_allclose(robot.inertia(q), analytic_D(params, q), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("seed", SEEDS)
def test_gravity_matches_analytic(robot, params, seed):
    """G(q) of eq. (1) = [0, 0, -m3 g]: gravity pulls q3 positive (down)."""
    q, _ = random_state(seed)
    np.testing.assert_allclose(robot.gravity(q), analytic_G(params), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("seed", SEEDS)
def test_nonlinear_matches_analytic(robot, params, seed):
    """C(q, q_dot) q_dot + G(q) of eq. (1) equals the analytic Coriolis/centrifugal + gravity."""
    q, q_dot = random_state(seed)
    expected = analytic_Cqdot(params, q, q_dot) + analytic_G(params)
    np.testing.assert_allclose(robot.nonlinear(q, q_dot), expected, rtol=1e-12, atol=1e-11)


@pytest.mark.parametrize("seed", SEEDS)
def test_coriolis_matrix_times_qdot(robot, params, seed):
    """Pinocchio's C(q, q_dot) times q_dot equals the analytic C q_dot of eq. (1)."""
    q, q_dot = random_state(seed)
    np.testing.assert_allclose(
        robot.coriolis(q, q_dot) @ q_dot, analytic_Cqdot(params, q, q_dot), rtol=1e-12, atol=1e-11
    )


@pytest.mark.parametrize("seed", SEEDS)
def test_D_dot_minus_2C_is_skew(robot, params, seed):
    """Passivity property of eq. (1): N = dD/dt - 2 C(q, q_dot) satisfies N + N^T = 0.

    dD/dt is taken both as a central finite difference of robot.inertia along q_dot
    and from the analytic D(q); C comes from robot.coriolis.
    """
    q, q_dot = random_state(seed)
    h = 1e-6
    D_dot_fd = (robot.inertia(q + h * q_dot) - robot.inertia(q - h * q_dot)) / (2 * h)
    D_dot = analytic_D_dot(params, q, q_dot)
    np.testing.assert_allclose(D_dot_fd, D_dot, rtol=0, atol=1e-7)
    C = robot.coriolis(q, q_dot)
    for Dd, atol in ((D_dot, 1e-12), (D_dot_fd, 1e-7)):
        N = Dd - 2 * C
        np.testing.assert_allclose(N + N.T, np.zeros((3, 3)), rtol=0, atol=atol)
    # and the skew property is not trivially satisfied by a zero C
    assert np.abs(C).max() > 1e-3 or abs(np.sin(q[1])) < 1e-3


@pytest.mark.parametrize("seed", SEEDS[:4])
def test_forward_dynamics_matches_analytic(robot, params, seed):
    """ABA solves eq. (1): q_ddot = D^-1 (tau - C q_dot - G) with the analytic D, C q_dot, G."""
    q, q_dot = random_state(seed)
    tau = np.random.default_rng(100 + seed).uniform(-5, 5, size=3)
    expected = np.linalg.solve(
        analytic_D(params, q), tau - analytic_Cqdot(params, q, q_dot) - analytic_G(params)
    )
    np.testing.assert_allclose(
        robot.forward_dynamics(q, q_dot, tau), expected, rtol=1e-10, atol=1e-10
    )


@pytest.mark.parametrize("seed", SEEDS[:4])
def test_potential_energy(robot, params, seed):
    """V(q) = const - m3 g q3: independent of q1, q2, and dV/dq3 = G3 = -m3 g."""
    q, _ = random_state(seed)
    q_ref = np.zeros(3)
    expected = -params["m3"] * G0 * (q[2] - q_ref[2])
    np.testing.assert_allclose(
        robot.potential_energy(q) - robot.potential_energy(q_ref), expected, rtol=1e-10, atol=1e-10
    )


# ----------------------------------------------------------------- errors and reduced models


def test_missing_urdf_raises_robot_error(tmp_path):
    """A URDF path that does not exist raises RobotError naming the file."""
    missing = tmp_path / "no_such_robot.urdf"
    with pytest.raises(voltage_asmc.RobotError) as info:
        Robot(missing)
    assert "no_such_robot.urdf" in str(info.value)
    assert info.value.field == "robot.urdf"


def test_unknown_joint_lists_available(scara_urdf):
    """An unknown joint name in joints=[...] raises RobotError listing the real joints."""
    with pytest.raises(voltage_asmc.RobotError) as info:
        Robot(scara_urdf, joints=["joint1", "elbow"])
    msg = str(info.value)
    assert "elbow" in msg
    for name in ("joint1", "joint2", "joint3"):
        assert name in msg
    assert info.value.field == "robot.joints"


Q3_LOCKED = 0.3


@pytest.fixture(scope="module")
def reduced(scara_urdf) -> Robot:
    return Robot(scara_urdf, joints=["joint1", "joint2"], locked={"joint3": Q3_LOCKED})


@pytest.mark.parametrize("seed", SEEDS[:3])
def test_reduced_model(reduced, robot, params, seed):
    """joints=[joint1, joint2], joint3 locked at 0.3: n = 2, D (eq. 1) is the top-left 2x2
    of the full D at q3 = 0.3, and C q_dot is the analytic one with q3_dot = 0."""
    q3 = Q3_LOCKED
    assert reduced.n == 2
    assert reduced.names == ["joint1", "joint2"]
    q, q_dot = random_state(seed)
    q_full = np.array([q[0], q[1], q3])
    np.testing.assert_allclose(
        reduced.inertia(q[:2]), robot.inertia(q_full)[:2, :2], rtol=1e-12, atol=1e-12
    )
    np.testing.assert_allclose(
        reduced.inertia(q[:2]), analytic_D(params, q_full)[:2, :2], rtol=1e-12, atol=1e-12
    )
    # the locked quill still rides on link 2: planar gravity-free, same C q_dot
    np.testing.assert_allclose(
        reduced.nonlinear(q[:2], q_dot[:2]),
        analytic_Cqdot(params, q_full, np.array([q_dot[0], q_dot[1], 0.0]))[:2],
        rtol=1e-12,
        atol=1e-11,
    )
