"""RK4 steppers of voltage_asmc.model.integrators.

* rk4_step, the allocating reference: order-4 convergence. The plant is integrated with
  fixed-step RK4 (docs/errata.md#decision-sampling: plant integrated with
  fixed-step RK4). Global error O(h^4): halving the step divides the error by about
  2^4 = 16.
* The fused SemiLinearRK4 and the generic in-place RK4 against rk4_step, and RK4 against
  a closed form.
"""

from __future__ import annotations

import numpy as np
import pytest

import voltage_asmc as va
from voltage_asmc.model.integrators import RK4, SemiLinearRK4, rk4_step
from voltage_asmc.model.motor import Motors
from voltage_asmc.model.plant import DoubleIntegrator, ElectricRobot, Plant
from voltage_asmc.model.robot import Robot
from voltage_asmc.signals.disturbance import Disturbance, Pulse, Sine

PAPER_MOTOR = dict(R=1.26, L=0.001, Km=0.26, Jm=2e-4, Bm=1e-3, r=0.01, U_max=40.0)
H = 5e-4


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
def scara_plant(scara_urdf) -> ElectricRobot:
    motors = Motors(**{k: np.full(3, v) for k, v in PAPER_MOTOR.items()})
    return ElectricRobot(Robot(scara_urdf), motors)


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


# ----------------------------------------------------------------- in-place steppers


@pytest.fixture(scope="module")
def setup(scara_config):
    return va.build(va.load_config(scara_config))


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


class _TimeVarying(Plant):
    """x' = [x1, -x0 + t + U - d]: the generic stepper must pass every stage time on."""

    n = 1

    def derivative(self, t, x, U, d):
        return np.array([x[1], -x[0] + t + U[0] - d[0]])


def test_generic_stepper_passes_each_stage_time_to_the_plant():
    plant, x0, U = _TimeVarying(), np.array([0.2, -0.1]), np.array([0.5])
    dist = Sine(np.ones(1), np.ones(1), np.zeros(1), np.zeros(1), np.zeros(1))
    stepper = plant.rk4_stepper(x0, H, dist)
    stepper.set_input(U)
    stepper.advance(3.0, 4)
    np.testing.assert_allclose(
        stepper.x, _reference(plant, x0, U, dist, 3.0, 4), rtol=1e-13, atol=1e-15
    )


class _JumpAt(Disturbance):
    """d = 1 from T on (0 before); ``promise``: constant until T (the jump, exclusive),
    else no promise at all (evaluated at every stage)."""

    def __init__(self, T: float, promise: bool):
        super().__init__(1)
        self.T, self.promise = T, promise

    def __call__(self, t):
        return np.where(np.asarray(t)[..., None] >= self.T, 1.0, 0.0)

    def constant_until(self, t: float) -> float:
        if not self.promise:
            return t
        return self.T if t < self.T else np.inf


def _stage_time(t0: float, step: int, c: float) -> float:
    """Stage time c of RK4 step ``step`` from t0, exactly as the steppers compute it."""
    nudge = 1e-9 * H
    return t0 + step * H + nudge + c * (H - 2.0 * nudge)


def _linear_plant():
    """[q, v, c]: q' = v, v' = aba(tau = c) = c, c' = U - d, as SemiLinearRK4 matrices."""
    A = np.zeros((3, 3))
    A[0, 1] = 1.0
    B = np.array([[0.0], [0.0], [1.0]])
    T = np.array([[0.0, 0.0, 1.0]])
    return A, B, T, (lambda model, data, q, v, tau: tau.copy(), None, None)


@pytest.mark.parametrize("stepper", ["generic", "fused"])
@pytest.mark.parametrize("c", [0.0, 0.5, 1.0])
def test_a_disturbance_is_evaluated_again_at_the_end_of_its_promise(stepper, c):
    """constant_until(t) = T promises d constant on [t, T) only: a stage exactly at T sees
    the new value (the same state as with no promise at all)."""
    T = _stage_time(1.0, 3, c)
    x0, U = np.array([0.1, 0.2, 0.3]), np.array([0.5])
    out = []
    for dist in (_JumpAt(T, True), _JumpAt(T, False), _JumpAt(np.inf, False)):
        if stepper == "fused":
            A, B, Tm, aba = _linear_plant()
            s = SemiLinearRK4(A, B, Tm, 1, aba, x0, H, dist)
        else:
            s = RK4(DoubleIntegrator(1), x0[:2], H, dist)
        s.set_input(U)
        s.advance(1.0, 6)
        out.append(s.x.copy())
    np.testing.assert_array_equal(out[0], out[1])
    assert (out[0] != out[2]).any()  # the jump acted within the six steps
