"""B electric robots (eqs. 1-3) integrated together by classical RK4, one run per row.

Layout: the state is X (5, B, n), blocks [q, q_dot, Ia, 1, pad]; a stage derivative is
K (5, B, n), blocks [q_dot, q_ddot, Ia_dot, 0, tau]. The constant block 1 carries the
input: per joint,

    [q_dot; Ia_dot; tau] = C [q_dot; Ia; 1],   C = [[1, 0, 0], [c_v, c_I, u], [-b, k_t, 0]]

with c_v = -k_t / L, c_I = -R / L, u = (U - d) / L, k_t = Km / r, b = Bm / r^2 (plus
viscous friction): one broadcast product and one sum over the input axis per stage,
then one ``pin.abaInParallel`` call per group of runs that share a Pinocchio model
(``pin.aba`` per run otherwise) for the q_ddot block, eq. (1).

Every operation is elementwise with one order for every row, so a run's numbers do
not depend on the batch it is in (B = 1 included): + - * / are exact IEEE operations
at any vector width, sums over a non-contiguous axis are accumulated in index order,
and ABA uses the WORLD convention everywhere (``abaInParallel`` does; ``pin.aba`` is
told to).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from ..model.plant import ElectricRobot

_WORLD = pin.Convention.WORLD
#: block indices of X and K
Q, V, IA, ONE, TAU = 0, 1, 2, 3, 4


def batchable(plant) -> bool:
    """True if ``plant`` is an ElectricRobot the batched stepper handles (no continuous
    joint, whose Pinocchio configuration is (cos, sin); no Coulomb friction)."""
    return (
        isinstance(plant, ElectricRobot)
        and not plant.robot.has_continuous
        and plant.coulomb is None
    )


class _Group:
    """A contiguous slice of runs for ABA: one ModelPool if they share a model."""

    def __init__(self, plants: Sequence[ElectricRobot], start: int):
        self.start, self.stop = start, start + len(plants)
        self.plants = list(plants)
        self.shared = len(plants) > 1
        self.refresh()

    def refresh(self) -> None:
        """(Re)build the pool from the model (after a payload event changed it)."""
        self.pool = pin.ModelPool(self.plants[0].model, 1) if self.shared else None


class BatchPlant:
    """B ElectricRobots with the same joints, advanced in place by RK4 of step h [s].

    Args:
        plants: one plant per run (each :func:`batchable`); adjacent runs whose models
            are equal (``pin.Model ==``) and whose ``share`` labels are equal share one
            ABA call.
        x0: (B, 3n) initial states [q, q_dot, Ia] (the serial layout).
        share: a label per run (default: all equal); runs with other labels never share
            a pool (e.g. runs whose payload events differ).
    """

    def __init__(self, plants: Sequence[ElectricRobot], x0: np.ndarray, h: float, share=None):
        n, B = plants[0].n, len(plants)
        self.n, self.B, self.h = n, B, h
        self.plants = list(plants)
        kt = np.array([p._kt for p in plants])
        b = np.array([p._b for p in plants])
        R = np.array([p._R for p in plants])
        self.invL = np.array([p._invL for p in plants])
        one, zero = np.ones((B, n)), np.zeros((B, n))
        # C[out, in]: out = [q_dot, Ia_dot, tau], in = [q_dot, Ia, 1]
        self.C = np.stack(
            [
                np.stack([one, zero, zero]),
                np.stack([-kt * self.invL, -R * self.invL, zero]),
                np.stack([-b, kt, zero]),
            ]
        )
        self.u = self.C[1, 2]  # (U - d) / L [A/s]
        self.X = np.zeros((5, B, n))
        x0 = np.asarray(x0, dtype=float)
        self.X[Q], self.X[V], self.X[IA] = x0[:, :n], x0[:, n : 2 * n], x0[:, 2 * n :]
        self.X[ONE] = 1.0
        self.U = np.zeros((B, n))
        self.D = np.zeros((B, n))
        self._S = self.X.copy()
        self._K = np.zeros((4, 5, B, n))
        self._acc_K = np.zeros((5, B, n))
        self._T = np.empty((3, 3, B, n))
        self._tmp = np.empty((5, B, n))
        self._T4 = np.empty((4, 3, B, n))
        self._acc = np.empty((3, B, n))
        labels = [0] * B if share is None else list(share)
        self.groups = self._groups(labels)
        self._bind()

    def _groups(self, labels) -> list[_Group]:
        groups, start = [], 0
        while start < self.B:
            stop = start + 1
            while (
                stop < self.B
                and labels[stop] == labels[start]
                and self.plants[stop].model == self.plants[start].model
            ):
                stop += 1
            groups.append(_Group(self.plants[start:stop], start))
            start = stop
        return groups

    def _bind(self) -> None:
        """Fixed views for the hot loop: for each (state buffer, derivative buffer) the
        input of the product, the output blocks and the ABA arguments."""
        self._calls = {}
        for key, Z in (("x", self.X), ("s", self._S)):
            for j, K in enumerate([*self._K, self._acc_K]):
                self._calls[key, j] = (Z[V : ONE + 1][None], K[0::2], self._aba_args(Z, K))

    def _aba_args(self, Z: np.ndarray, K: np.ndarray) -> list[tuple]:
        q, v, tau, a = Z[Q], Z[V], K[TAU], K[V]
        args = []
        for g in self.groups:
            sl = slice(g.start, g.stop)
            if g.shared:
                args.append((True, g, q[sl].T, v[sl].T, tau[sl].T, a[sl].T))
            else:
                p, i = g.plants[0], g.start
                args.append((False, p, q[i], v[i], tau[i], a[i]))
        return args

    # ---------------------------------------------------------------- views of the state

    @property
    def q(self) -> np.ndarray:
        return self.X[Q]

    @property
    def q_dot(self) -> np.ndarray:
        return self.X[V]

    @property
    def Ia(self) -> np.ndarray:
        return self.X[IA]

    # ---------------------------------------------------------------- input

    def set_input(self, U: np.ndarray) -> None:
        """Hold the applied voltages U (B, n) [V]."""
        self.U[...] = U
        self.refresh_input()

    def refresh_input(self) -> None:
        """u = (U - d) / L after U or d changed."""
        np.subtract(self.U, self.D, out=self.u)
        np.multiply(self.u, self.invL, out=self.u)

    def refresh_models(self) -> None:
        """Rebuild the pools after a model changed in place (a payload event)."""
        for g in self.groups:
            g.refresh()
        self._bind()

    # ---------------------------------------------------------------- dynamics

    def _derivative(self, key: str, j: int) -> None:
        Z, P, args = self._calls[key, j]
        T = self._T
        np.multiply(self.C, Z, out=T)
        np.add.reduce(T, axis=1, out=P)  # (C0 z0 + C1 z1) + C2 z2, in that order
        for shared, g, q, v, tau, a in args:
            if shared:
                pin.abaInParallel(1, g.pool, q, v, tau, a)
            else:
                a[:] = pin.aba(g.model, g.data, q, v, tau, _WORLD)

    def acceleration(self) -> np.ndarray:
        """q_ddot (B, n) at the current state with the held input (a new array)."""
        self._derivative("x", 4)
        return self._acc_K[V].copy()

    def advance(self, t0: float, steps: int, disturbances) -> None:
        """``steps`` RK4 steps of h from t0 [s] with the held input; ``disturbances``
        keeps D = d(t) at every stage time (``update(t, D) -> changed``)."""
        X, S, tmp, K = self.X, self._S, self._tmp, self._K
        h0 = self.h
        nudge = 1e-9 * h0  # as the serial stepper: stage times off step boundaries
        h = h0 - 2.0 * nudge
        half = 0.5 * h
        w = h / 6.0
        W = np.array([w, 2.0 * w, 2.0 * w, w])[:, None, None, None]
        deriv = self._derivative
        x3, k3, T4, acc = X[:3], K[:, :3], self._T4, self._acc
        D, update = self.D, disturbances.update
        for j in range(steps):
            t = t0 + j * h0 + nudge
            if update(t, D):
                self.refresh_input()
            deriv("x", 0)
            np.multiply(K[0], half, out=tmp)
            np.add(X, tmp, out=S)
            if update(t + half, D):
                self.refresh_input()
            deriv("s", 1)
            np.multiply(K[1], half, out=tmp)
            np.add(X, tmp, out=S)
            deriv("s", 2)
            np.multiply(K[2], h, out=tmp)
            np.add(X, tmp, out=S)
            if update(t + h, D):
                self.refresh_input()
            deriv("s", 3)
            # x + (((w k1 + 2w k2) + 2w k3) + w k4), w = h / 6
            np.multiply(k3, W, out=T4)
            np.add.reduce(T4, axis=0, out=acc)
            np.add(x3, acc, out=x3)
