"""Fixed-step explicit Runge-Kutta integration.

* :func:`rk4_step`: one classical RK4 step of any x_dot = f(t, x) (allocating, generic).
* :class:`RK4`: the same method advancing a :class:`~voltage_asmc.model.plant.Plant` in place
  through its ``derivative_into``; the fallback for every plant.
* :class:`SemiLinearRK4`: the same method for plants of the form
  x_dot = A x + B (U - d) + E a(q, q_dot, T x), with a from Pinocchio's ABA
  (the :class:`~voltage_asmc.model.plant.ElectricRobot` of eqs. 1-3). All linear terms
  (motor electrics, gear, friction, the input) are one matrix-vector product per
  stage, and nothing is allocated besides ABA's own result.

Hot paths call ``ndarray.dot`` (a C method) rather than ``np.dot``, whose
``__array_function__`` dispatch costs about as much as the product of these small
matrices itself.

Both steppers evaluate the disturbance at every stage time, but reuse its last value
while :meth:`~voltage_asmc.signals.disturbance.Disturbance.constant_until` promises it holds.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

#: Stage time offsets of classical RK4, in units of h.
_STAGE_C = (0.0, 0.5, 0.5, 1.0)


def rk4_step(f: Callable[[float, np.ndarray], np.ndarray], t: float, x: np.ndarray, h: float):
    """One classical 4th-order Runge-Kutta step of x_dot = f(t, x); global error O(h^4)."""
    k1 = f(t, x)
    k2 = f(t + 0.5 * h, x + 0.5 * h * k1)
    k3 = f(t + 0.5 * h, x + 0.5 * h * k2)
    k4 = f(t + h, x + h * k3)
    return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def _combinations(h: float) -> tuple[np.ndarray, np.ndarray]:
    """RK4 as linear combinations of the rows [x, k1, k2, k3, k4]: the coefficient rows of
    the states of stages 2-4 and of the update (one matrix-vector product each)."""
    stages = np.zeros((3, 5))
    stages[:, 0] = 1.0
    stages[0, 1] = 0.5 * h  # x + h/2 k1
    stages[1, 2] = 0.5 * h  # x + h/2 k2
    stages[2, 3] = h  # x + h k3
    w = h / 6.0
    update = np.array([1.0, w, 2.0 * w, 2.0 * w, w])  # x + h/6 (k1 + 2 k2 + 2 k3 + k4)
    return stages, update


class _Stepper:
    """Shared parts: step size, stage times, the held input and the disturbance cache.

    A step from t uses stage times t + nudge + c h' with h' = h - 2 nudge and
    nudge = 1e-9 h: a jump of d on a step boundary (a pulse edge) is then seen from
    the correct side despite rounding in t; for smooth d the shift is far below
    RK4's own error.
    """

    def __init__(self, n: int, h: float, disturbance):
        self.nudge = 1e-9 * h
        self.h_nominal = h
        self.h = h - 2.0 * self.nudge
        self.disturbance = disturbance
        self.d = np.zeros(n)  # last evaluated d [V]
        self._d_until = -np.inf  # d is known to equal self.d for stage times below this
        self.stages, self.update = _combinations(self.h)

    def _refresh_d(self, t: float) -> bool:
        """Make self.d = d(t); True if it had to be evaluated (it may have changed)."""
        if t < self._d_until:
            return False
        self.disturbance.evaluate_into(t, self.d)
        self._d_until = self.disturbance.constant_until(t)
        return True

    def advance(self, t0: float, steps: int) -> None:
        """``steps`` RK4 steps from t0 [s] with the held input."""
        h0, nudge = self.h_nominal, self.nudge
        for j in range(steps):
            self._step(t0 + j * h0 + nudge)

    def _step(self, t: float) -> None:
        raise NotImplementedError


class RK4(_Stepper):
    """Classical RK4 of any plant, in place, through ``plant.derivative_into``.

    Attributes:
        x: The state [q, q_dot, extra...], a view updated in place by :meth:`advance`.
    """

    def __init__(self, plant, x0: np.ndarray, h: float, disturbance):
        super().__init__(plant.n, h, disturbance)
        m = plant.state_size
        self._f = plant.derivative_into
        self._rows = np.zeros((5, m))  # [x, k1, k2, k3, k4]
        self._rows[0] = x0
        self.x = self._rows[0]
        self._k = [self._rows[i] for i in range(1, 5)]
        self._xs = np.empty(m)
        self._new = np.empty(m)
        self.U = np.zeros(plant.n)

    def set_input(self, U: np.ndarray) -> None:
        """Hold the applied voltage U [V] until the next call."""
        self.U[:] = U

    def _step(self, t: float) -> None:
        f, rows, k, xs, h, U, d = self._f, self._rows, self._k, self._xs, self.h, self.U, self.d
        self._refresh_d(t)
        f(t, self.x, U, d, k[0])
        for i, c in enumerate(_STAGE_C[1:]):
            ts = t + c * h
            self._refresh_d(ts)
            self.stages[i].dot(rows, out=xs)
            f(ts, xs, U, d, k[i + 1])
        self.update.dot(rows, out=self._new)
        self.x[:] = self._new


class SemiLinearRK4(_Stepper):
    """Classical RK4 of x_dot = A x + B (U - d) + E a, a = aba(q, q_dot, tau), tau = T x.

    Layout (m = state size, n joints): every stage works on one row
    ``[x (m) | 1 | tau (n)]``; the single matrix ``M`` maps a stage state row to its
    derivative row ``[A x + B (U - d) (m) | 0 | T x (n)]`` (the constant 1 carries the
    input column), so each stage is: stage state (one product of RK4 coefficients with
    the rows [x, k1..k4]), derivative and torque (one product with M), one ABA call,
    and one copy of a into the q_ddot block.

    Args:
        A: (m, m) linear part of x_dot (zero in the q_ddot rows).
        B: (m, n) input map, U - d [V] -> x_dot.
        T: (n, m) joint torque tau [N m | N] as a linear function of x.
        n: Joints; q = x[:n], q_dot = x[n:2n] and a enters x_dot[n:2n].
        aba: ``(pin.aba, model, data)``: q_ddot = aba(model, data, q, q_dot, tau), called
            with the three arguments directly (a wrapper would cost more than the rest).
    """

    def __init__(self, A, B, T, n: int, aba, x0: np.ndarray, h: float, disturbance):
        super().__init__(n, h, disturbance)
        m = A.shape[0]
        width = m + 1 + n
        # Fortran order keeps the input column contiguous (it is rewritten with out=).
        M = np.zeros((width, width), order="F")
        M[:m, :m] = A
        M[m + 1 :, :m] = T
        self._M = M
        self._B = np.asarray(B, dtype=float)
        self._input = M[:m, m]  # B (U - d), refreshed when U or d changes
        self._rows = np.zeros((5, width))  # [x | 1 | -], [k_i | 0 | tau_i]
        self._rows[0, :m] = x0
        self._rows[0, m] = 1.0
        self.x = self._rows[0, :m]
        self._xs = np.zeros(width)
        self._new = np.zeros(width)
        self._aba, self._model, self._data = aba
        r, xs = self._rows, self._xs
        # Views fixed once. Stage 1 works on x itself: (x row, q, q_dot, derivative row
        # k1, its tau slot, its q_ddot slot). Stages 2-4 work on the stage state xs:
        # (time offset / h, coefficients of xs on the rows, derivative row, tau slot,
        # q_ddot slot).
        k1 = r[1]
        self._first = (r[0], r[0, :n], r[0, n : 2 * n], k1, k1[m + 1 :], k1[n : 2 * n])
        self._xs_qv = (xs[:n], xs[n : 2 * n])
        self._later = [
            (_STAGE_C[i], self.stages[i - 1], r[i + 1], r[i + 1, m + 1 :], r[i + 1, n : 2 * n])
            for i in (1, 2, 3)
        ]
        self.U = np.zeros(n)
        self._Umd = np.zeros(n)

    def set_input(self, U: np.ndarray) -> None:
        """Hold the applied voltage U [V] until the next call."""
        self.U[:] = U
        self._set_input_column()

    def _update_d(self, t: float) -> None:
        if self._refresh_d(t):
            self._set_input_column()

    def _set_input_column(self) -> None:
        np.subtract(self.U, self.d, out=self._Umd)
        self._B.dot(self._Umd, out=self._input)

    def advance(self, t0: float, steps: int) -> None:
        """``steps`` RK4 steps from t0 [s] with the held input (the hot loop of a run)."""
        M, rows, xs, h = self._M, self._rows, self._xs, self.h
        aba, model, data = self._aba, self._model, self._data
        x_row, q0, v0, k1, tau1, acc1 = self._first
        q, v = self._xs_qv
        x, new, new_x = self.x, self._new, self._new[: self.x.shape[0]]
        h0, nudge = self.h_nominal, self.nudge
        for j in range(steps):
            t = t0 + j * h0 + nudge
            if t >= self._d_until:
                self._update_d(t)
            M.dot(x_row, out=k1)  # [A x + B (U - d) | 0 | T x]
            acc1[:] = aba(model, data, q0, v0, tau1)  # the q_ddot block, eq. (1)
            for c, coef, k, tau, acc in self._later:
                ts = t + c * h
                if ts >= self._d_until:
                    self._update_d(ts)
                coef.dot(rows, out=xs)  # stage state x + c h k_prev
                M.dot(xs, out=k)
                acc[:] = aba(model, data, q, v, tau)
            self.update.dot(rows, out=new)
            x[:] = new_x
