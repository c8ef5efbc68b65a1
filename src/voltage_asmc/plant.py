"""Plants: what the simulator integrates. One interface, two implementations.

* :class:`ElectricRobot`: the paper's coupled plant, eqs. (1)-(3) (exact, no
  lumping; paper-notes "Plant used in simulation"). State x = [q, q_dot, Ia].
* :class:`DoubleIntegrator`: q_ddot = U - d, an ideal plant with known
  uncertainty for controller tests. State x = [q, q_dot].

A plant maps (t, x, U_sat, d) to x_dot. Positions and velocities are the
first two blocks of x for every plant.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np
import pinocchio as pin

from .motor import Motors
from .robot import Robot


class Plant(ABC):
    """x_dot = f(t, x, U, d) with x = [q, q_dot, extra...]."""

    n: int
    #: extra state blocks after q, q_dot: name -> unit (logged by the simulator)
    extra: dict[str, str] = {}

    @property
    def state_size(self) -> int:
        return self.n * (2 + len(self.extra))

    def initial_state(self, q0, q_dot0, extra0: dict[str, np.ndarray] | None = None) -> np.ndarray:
        x = np.zeros(self.state_size)
        x[: self.n] = q0
        x[self.n : 2 * self.n] = q_dot0
        for i, name in enumerate(self.extra):
            if extra0 and name in extra0:
                x[(2 + i) * self.n : (3 + i) * self.n] = extra0[name]
        return x

    @abstractmethod
    def derivative(self, t: float, x: np.ndarray, U: np.ndarray, d: np.ndarray) -> np.ndarray:
        """x_dot for the applied (saturated) voltage U [V] and disturbance d [V]."""

    def acceleration(self, t: float, x: np.ndarray, U: np.ndarray, d: np.ndarray) -> np.ndarray:
        """q_ddot at state x (the 'measured acceleration' signal)."""
        return self.derivative(t, x, U, d)[self.n : 2 * self.n]


class ElectricRobot(Plant):
    """Rigid robot (Pinocchio) driven by DC motors through gears, eqs. (1)-(3).

    (D + Jm/r^2) q_ddot = Km/r Ia - Bm/r^2 q_dot - C q_dot - G  (ABA, armature Jm/r^2)
    L Ia_dot = U - R Ia - Km/r q_dot - d
    """

    extra = {"Ia": "A"}

    def __init__(self, robot: Robot, motors: Motors):
        if motors.n != robot.n:
            raise ValueError(f"{motors.n} motors for {robot.n} joints")
        self.robot = robot
        self.motors = motors
        self.n = robot.n
        # The plant owns a copy of the model: the armature is a property of the
        # motors, not of the URDF.
        self.model = pin.Model(robot.model)
        self.model.armature = motors.armature.copy()
        self.data = self.model.createData()
        self._kt = motors.torque_constant
        self._b = motors.joint_damping
        self._R = motors.R
        self._invL = 1.0 / motors.L

    def derivative(self, t, x, U, d):
        n = self.n
        q, v, Ia = x[:n], x[n : 2 * n], x[2 * n :]
        tau = self._kt * Ia - self._b * v
        a = pin.aba(self.model, self.data, self.robot.pin_q(q), v, tau)
        Ia_dot = (U - self._R * Ia - self._kt * v - d) * self._invL
        return np.concatenate((v, a, Ia_dot))

    def energy(self, x: np.ndarray) -> float:
        """Stored energy [J]: 1/2 q_dot^T (D + Jm/r^2) q_dot + potential + sum 1/2 L Ia^2."""
        n = self.n
        q, v, Ia = x[:n], x[n : 2 * n], x[2 * n :]
        qp = self.robot.pin_q(q)
        M = pin.crba(self.model, self.data, qp)
        pot = pin.computePotentialEnergy(self.model, self.data, qp)
        return float(0.5 * v @ M @ v + pot + 0.5 * np.sum(self.motors.L * Ia**2))


class DoubleIntegrator(Plant):
    """n decoupled unit double integrators q_ddot = U - d (a test plant)."""

    def __init__(self, n: int):
        self.n = n

    def derivative(self, t, x, U, d):
        n = self.n
        return np.concatenate((x[n:], U - d))
