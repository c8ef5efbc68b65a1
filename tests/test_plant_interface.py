"""The Plant interface (model/plant.py) on small plants with known answers.

* the state layout x = [q, q_dot, extra blocks in the order of ``Plant.extra``];
* the generic parts every plant inherits pass the time t on: ``acceleration`` is
  x_dot[n:2n] of ``derivative(t, ...)`` and ``derivative_into`` writes ``derivative(t, ...)``;
* the Coulomb torque of the ElectricRobot: tau_c sgn(q_dot) with the exact sign by default
  (zero at rest), tau_c tanh(q_dot / w) with a width w > 0, zero without Coulomb friction.
"""

from __future__ import annotations

import numpy as np
import pytest

from voltage_asmc.config import MotorsConfig
from voltage_asmc.model.integrators import RK4
from voltage_asmc.model.motor import Motors
from voltage_asmc.model.plant import ElectricRobot, Plant
from voltage_asmc.model.robot import Robot
from voltage_asmc.signals.disturbance import Disturbance


class TimeVarying(Plant):
    """n = 2, two extra blocks: q_dot' = U - d + t q, a' = t b, b' = -a (only derivative
    is written: everything else is the base class's)."""

    n = 2
    extra = {"a": "A", "b": "V"}

    def derivative(self, t, x, U, d):
        q, v, a, b = x[:2], x[2:4], x[4:6], x[6:8]
        return np.concatenate((v, U - d + t * q, t * b, -a))


def test_initial_state_puts_each_extra_block_in_its_place():
    plant = TimeVarying()
    assert plant.state_size == 8
    x = plant.initial_state([1, 2], [3, 4], {"a": np.array([5, 6]), "b": np.array([7, 8])})
    np.testing.assert_array_equal(x, np.arange(1, 9, dtype=float))
    x = plant.initial_state([1, 2], [3, 4], {"b": np.array([7, 8])})  # a block not given: 0
    np.testing.assert_array_equal(x, [1, 2, 3, 4, 0, 0, 7, 8])
    np.testing.assert_array_equal(plant.initial_state([1, 2], [3, 4]), [1, 2, 3, 4, 0, 0, 0, 0])


def test_acceleration_is_the_q_ddot_block_of_the_derivative_at_t():
    plant = TimeVarying()
    x = np.arange(1.0, 9.0)
    U, d = np.array([0.5, -1.0]), np.array([0.25, 0.0])
    for t in (0.0, 2.0):
        acc = plant.acceleration(t, x, U, d)
        np.testing.assert_array_equal(acc, U - d + t * x[:2])
        np.testing.assert_array_equal(acc, plant.derivative(t, x, U, d)[2:4])


def test_derivative_into_writes_the_derivative_at_t():
    plant = TimeVarying()
    x = np.arange(1.0, 9.0)
    U, d = np.array([0.5, -1.0]), np.zeros(2)
    out = np.full(8, np.nan)
    assert plant.derivative_into(3.0, x, U, d, out) is out
    np.testing.assert_array_equal(out, plant.derivative(3.0, x, U, d))
    np.testing.assert_array_equal(out[4:6], 3.0 * x[6:8])


def test_a_plant_gets_the_generic_rk4_stepper():
    plant = TimeVarying()
    stepper = plant.rk4_stepper(np.ones(8), 0.01, Disturbance(2))
    assert type(stepper) is RK4
    np.testing.assert_array_equal(stepper.x, np.ones(8))


@pytest.fixture(scope="module")
def robot(scara_urdf) -> Robot:
    return Robot(scara_urdf)


def motors(n: int) -> Motors:
    return Motors.from_config(MotorsConfig(), n)


def test_coulomb_friction_takes_the_exact_sign_by_default(robot):
    tau_c = np.array([1.0, 2.0, 3.0])
    plant = ElectricRobot(robot, motors(3), friction_coulomb=tau_c)
    assert plant.coulomb_smoothing == 0.0
    q_dot = np.array([0.5, -1e-6, 0.0])
    np.testing.assert_array_equal(plant.coulomb_torque(q_dot), [1.0, -2.0, 0.0])


def test_smoothed_coulomb_friction_is_tanh_of_the_speed_over_the_width(robot):
    tau_c = np.array([1.0, 2.0, 3.0])
    plant = ElectricRobot(robot, motors(3), friction_coulomb=tau_c, coulomb_smoothing=0.1)
    q_dot = np.array([0.05, -0.2, 0.0])
    np.testing.assert_allclose(plant.coulomb_torque(q_dot), tau_c * np.tanh(q_dot / 0.1))


def test_without_coulomb_friction_its_torque_is_zero_per_joint(robot):
    for tau_c in (None, np.zeros(3)):
        plant = ElectricRobot(robot, motors(3), friction_coulomb=tau_c)
        assert plant.coulomb is None
        torque = plant.coulomb_torque(np.array([1.0, -1.0, 0.0]))
        np.testing.assert_array_equal(torque, np.zeros(3))
        assert torque.shape == (3,)
