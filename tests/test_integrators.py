"""Classical RK4 (voltage_asmc.model.integrators.rk4_step): order-4 convergence.

The plant is integrated with fixed-step RK4 (paper-notes "What the paper leaves
open": plant integrated with fixed-step RK4). Global error O(h^4): halving the
step divides the error by about 2^4 = 16.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from voltage_asmc.model.integrators import rk4_step
from voltage_asmc.model.motor import Motors
from voltage_asmc.model.plant import ElectricRobot
from voltage_asmc.model.robot import Robot

ROOT = Path(__file__).parents[1]
PAPER_MOTOR = dict(R=1.26, L=0.001, Km=0.26, Jm=2e-4, Bm=1e-3, r=0.01, U_max=40.0)


def integrate(f, x0, T, steps):
    x = np.array(x0, dtype=float)
    h = T / steps
    for k in range(steps):
        x = rk4_step(f, k * h, x, h)
    return x


def ratios(errors):
    e = np.asarray(errors)
    return e[:-1] / e[1:]


# ----------------------------------------------------------------- closed forms

ZETA, OMEGA = 0.1, 2 * np.pi


def damped_oscillator(t, x):
    """x'' + 2 zeta omega x' + omega^2 x = 0 as a first-order system."""
    return np.array([x[1], -2 * ZETA * OMEGA * x[1] - OMEGA**2 * x[0]])


def damped_oscillator_exact(t):
    """x(0) = 1, x'(0) = 0: x = exp(-zeta w t) (cos(wd t) + zeta w / wd sin(wd t))."""
    wd = OMEGA * np.sqrt(1 - ZETA**2)
    a = ZETA * OMEGA
    e = np.exp(-a * t)
    x = e * (np.cos(wd * t) + a / wd * np.sin(wd * t))
    v = -e * (OMEGA**2 / wd) * np.sin(wd * t)
    return np.array([x, v])


def forced_decay(t, x):
    """x' = -2 x + cos(3 t) (non-autonomous: checks the stage times t + h/2, t + h)."""
    return -2 * x + np.cos(3 * t)


def forced_decay_exact(t):
    """x(0) = 1: x = 11/13 exp(-2 t) + (2 cos 3t + 3 sin 3t) / 13."""
    return np.array([11 / 13 * np.exp(-2 * t) + (2 * np.cos(3 * t) + 3 * np.sin(3 * t)) / 13])


@pytest.mark.parametrize(
    "f, exact, x0, T, steps",
    [
        (damped_oscillator, damped_oscillator_exact, [1.0, 0.0], 2.0, [50, 100, 200, 400]),
        (forced_decay, forced_decay_exact, [1.0], 3.0, [60, 120, 240, 480]),
    ],
    ids=["damped-oscillator", "forced-decay"],
)
def test_rk4_order_on_closed_form(f, exact, x0, T, steps):
    """RK4 global error on a linear ODE with known solution shrinks ~16x per halved step."""
    errors = [np.max(np.abs(integrate(f, x0, T, s) - exact(T))) for s in steps]
    assert errors[0] < 1e-2  # in the asymptotic range, far from rounding
    assert errors[-1] > 1e-13
    r = ratios(errors)
    assert np.all((r > 12) & (r < 20)), f"error ratios {r}, errors {errors}"


@pytest.mark.parametrize("t0, h", [(0.0, 0.1), (0.5, 0.3), (-1.0, 0.05)])
def test_rk4_single_step_is_simpson(t0, h):
    """For x' = f(t) RK4 is Simpson's rule: exact for cubics, and for f = t^4 the
    one-step error is h^5 f''''/2880 = h^5/120 (Simpson's error term)."""

    def cubic(t, x):
        return np.array([1 + 2 * t - 3 * t**2 + 4 * t**3])

    def F(t):  # antiderivative of the cubic
        return t + t**2 - t**3 + t**4

    x1 = rk4_step(cubic, t0, np.array([0.7]), h)
    np.testing.assert_allclose(x1, 0.7 + F(t0 + h) - F(t0), rtol=1e-14, atol=1e-14)
    x1 = rk4_step(lambda t, x: np.array([t**4]), t0, np.array([0.0]), h)
    exact = ((t0 + h) ** 5 - t0**5) / 5
    np.testing.assert_allclose(x1 - exact, h**5 / 120, rtol=1e-6, atol=1e-16)


# ----------------------------------------------------------------- the SCARA plant


@pytest.fixture(scope="module")
def scara_plant() -> ElectricRobot:
    motors = Motors(**{k: np.full(3, v) for k, v in PAPER_MOTOR.items()})
    return ElectricRobot(Robot(ROOT / "urdf" / "scara.urdf"), motors)


def test_rk4_order_on_scara_plant(scara_plant):
    """RK4 on eqs. (1)-(3) (SCARA + motors) under a smooth prescribed U(t): the error
    against a 1/32-step reference shrinks ~16x per halved step."""
    amp = np.array([8.0, -6.0, 10.0])  # [V]
    w = np.array([20.0, 30.0, 40.0])  # [rad/s]
    d = np.zeros(3)

    def f(t, x):
        return scara_plant.derivative(t, x, amp * np.sin(w * t), d)

    x0 = scara_plant.initial_state([0.2, -0.4, 0.1], [0.0, 0.0, 0.0])
    T = 0.1
    steps = [256, 512, 1024]  # h = 3.9e-4 .. 9.8e-5 s
    ref = integrate(f, x0, T, 32 * steps[0])
    scale = np.maximum(np.abs(ref), 1e-3)
    errors = [np.max(np.abs(integrate(f, x0, T, s) - ref) / scale) for s in steps]
    assert errors[0] < 1e-4
    r = ratios(errors)
    assert np.all((r > 12) & (r < 20)), f"error ratios {r}, errors {errors}"
