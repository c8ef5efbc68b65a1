"""RK4 steppers: the fused SemiLinearRK4 and the generic in-place RK4 against the
allocating reference rk4_step, and RK4 against a closed form."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import voltage_asmc as va
from voltage_asmc.model.integrators import RK4, SemiLinearRK4, rk4_step
from voltage_asmc.model.plant import DoubleIntegrator, Plant
from voltage_asmc.signals.disturbance import Disturbance, Pulse, Sine
from voltage_asmc.sim import build

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "scara.yaml"
H = 5e-4


@pytest.fixture(scope="module")
def setup():
    return build(va.load_config(CONFIG))


def _reference(plant, x0, U, dist, t0, steps):
    """The loop's definition: rk4_step with the nudged stage times, d at every stage."""
    nudge = 1e-9 * H
    x = x0.copy()
    for j in range(steps):
        x = rk4_step(
            lambda t, xx: plant.derivative(t, xx, U, dist(t)), t0 + j * H + nudge, x, H - 2 * nudge
        )
    return x


def _disturbances(n):
    amp = np.array([2.0, -1.0, 0.5])[:n]
    return {
        "none": Disturbance(n),
        # edges at 10.0005 s (on a step boundary) and 10.00075 s (inside a step)
        "pulse": Pulse(amp, np.full(n, 10.0005), np.full(n, 0.00025)),
        "sine": Sine(amp, np.full(n, 50.0), np.zeros(n), np.full(n, 0.1), np.zeros(n)),
    }


@pytest.mark.parametrize("kind", ["none", "pulse", "sine"])
def test_fused_electric_robot_stepper_equals_rk4_step(setup, kind):
    """SemiLinearRK4 (eqs. 1-3 as A x + B (U - d) + ABA) is the same RK4 as rk4_step."""
    plant, n = setup.plant, setup.plant.n
    dist = _disturbances(n)[kind]
    x0 = np.array([0.3, -0.4, 0.05, 0.2, -0.1, 0.03, 1.5, -2.0, 0.4])
    U = np.array([12.0, -8.0, 3.0])
    stepper = plant.rk4_stepper(x0, H, dist)
    assert isinstance(stepper, SemiLinearRK4)
    stepper.set_input(U)
    stepper.advance(10.0, 4)
    np.testing.assert_allclose(
        stepper.x, _reference(plant, x0, U, dist, 10.0, 4), rtol=1e-12, atol=1e-13
    )


@pytest.mark.parametrize("kind", ["none", "pulse", "sine"])
def test_generic_stepper_equals_rk4_step(setup, kind):
    plant, n = setup.plant, setup.plant.n
    dist = _disturbances(n)[kind]
    x0 = np.array([0.3, -0.4, 0.05, 0.2, -0.1, 0.03, 1.5, -2.0, 0.4])
    U = np.array([12.0, -8.0, 3.0])
    stepper = RK4(plant, x0, H, dist)
    stepper.set_input(U)
    stepper.advance(10.0, 4)
    np.testing.assert_allclose(
        stepper.x, _reference(plant, x0, U, dist, 10.0, 4), rtol=1e-12, atol=1e-13
    )


def test_electric_robot_derivative_into_matches_eqs_1_to_3(setup):
    """x_dot = [q_dot, ABA(q, q_dot, Km/r Ia - Bm/r^2 q_dot), (U - R Ia - Km/r q_dot - d)/L]."""
    plant, mot = setup.plant, setup.motors
    q, v, ia = np.array([0.3, -0.4, 0.05]), np.array([0.2, -0.1, 0.03]), np.array([1.5, -2, 0.4])
    U, d = np.array([12.0, -8.0, 3.0]), np.array([2.0, 0.0, -1.0])
    tau = mot.Km / mot.r * ia - mot.Bm / mot.r**2 * v
    M = setup.robot.inertia(q) + np.diag(mot.armature)  # the URDF model has no armature
    a = np.linalg.solve(M, tau - setup.robot.nonlinear(q, v))
    expected = np.concatenate((v, a, (U - mot.R * ia - mot.Km / mot.r * v - d) / mot.L))
    out = np.empty(9)
    plant.derivative_into(0.0, np.concatenate((q, v, ia)), U, d, out)
    np.testing.assert_allclose(out, expected, rtol=1e-10)
    np.testing.assert_allclose(plant.derivative(0.0, np.concatenate((q, v, ia)), U, d), out)


def test_rk4_is_exact_on_a_double_integrator():
    """q_ddot = U - d with constant input: q(t) = q0 + v0 t + (U - d) t^2 / 2 (RK4 is exact
    for polynomials of degree <= 4)."""
    plant = DoubleIntegrator(2)
    x0 = np.array([0.1, -0.2, 1.0, 0.5])
    U = np.array([3.0, -4.0])
    stepper = plant.rk4_stepper(x0, 1e-3, Disturbance(2))
    assert isinstance(stepper, RK4)
    stepper.set_input(U)
    stepper.advance(0.0, 100)
    t = 100 * (1e-3 - 2e-12)  # the stepper's nudged step h - 2 nudge
    q = x0[:2] + x0[2:] * t + U * t**2 / 2
    np.testing.assert_allclose(stepper.x, np.concatenate((q, x0[2:] + U * t)), rtol=1e-12)


class _Allocating(Plant):
    """A plant with only ``derivative`` (the fallback path of derivative_into)."""

    n = 1

    def derivative(self, t, x, U, d):
        return np.array([x[1], -x[0] + U[0] - d[0]])


def test_generic_stepper_uses_derivative_fallback():
    """x_ddot = -x: x(t) = cos t, x_dot = -sin t (RK4 error O(h^4), ~1e-14 here)."""
    plant = _Allocating()
    steps, h = 6283, 2 * np.pi / 6283
    stepper = plant.rk4_stepper(np.array([1.0, 0.0]), h, Disturbance(1))
    stepper.advance(0.0, steps)
    t = steps * (h - 2e-9 * h)  # the stepper's nudged step h - 2 nudge
    np.testing.assert_allclose(stepper.x, [np.cos(t), -np.sin(t)], atol=1e-10)
