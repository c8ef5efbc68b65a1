"""The control laws of asmc, smc and dsmc over a leading batch axis: arrays (B, n).

A batch law is built from B controllers of one class and structure (basis, terms,
switching kind, acceleration source, anti-windup) and stacks their gains; every
operation is elementwise (or a per-run matmul of fixed shape), in the order of the
serial law, so that row b equals run b alone.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..controllers import Controller, Reference
from ..controllers.asmc import ASMC
from ..controllers.dsmc import DSMC
from ..controllers.smc import SMC


def _stack(ctrls, name):
    return np.stack([getattr(c, name) for c in ctrls])


class BatchSwitch:
    """sign(s), or sat / tanh of s / phi with one phi per run."""

    def __init__(self, ctrls: Sequence[Controller]):
        kinds = {getattr(c.params, "switching", "sign") for c in ctrls}
        if len(kinds) != 1:
            raise ValueError("one switching kind per batch")
        self.kind = kinds.pop()
        phi = np.array([getattr(c.params, "phi", 0.0) for c in ctrls], dtype=float)
        self.inv = (1.0 / np.where(phi > 0, phi, 1.0))[:, None]

    def __call__(self, s: np.ndarray, out: np.ndarray) -> np.ndarray:
        if self.kind == "sign":
            return np.sign(s, out=out)
        np.multiply(s, self.inv, out=out)
        if self.kind == "sat":
            return np.clip(out, -1.0, 1.0, out=out)
        return np.tanh(out, out=out)


class BatchLaw:
    """Base: B runs of one controller structure."""

    needs_acceleration = False

    def __init__(self, ctrls: Sequence[Controller]):
        self.B = len(ctrls)
        self.n = ctrls[0].n
        self.Ts = ctrls[0].Ts
        self.name = ctrls[0].name
        self.ctrls = list(ctrls)

    def log_values(self) -> dict[str, np.ndarray]:
        return self._log


class BatchASMC(BatchLaw):
    """eq. (12) with the adaptive laws of eqs. (23), (27), (29), for B runs.

    The estimator states are one array (size + 2, B, n): P_hat (size rows), eps_hat,
    rho_hat, the batch axis second to last as in every logged signal.
    """

    def __init__(self, ctrls: Sequence[ASMC]):
        super().__init__(ctrls)
        B, n = self.B, self.n
        self.size = size = ctrls[0].basis.size
        self.lam, self.k = _stack(ctrls, "lam"), _stack(ctrls, "k")
        self.switch = BatchSwitch(ctrls)
        self._gain = np.stack([c._gain for c in ctrls], axis=1)  # (size + 2, B, n)
        # Psi(t): one evaluation per distinct basis (omega0), gathered per run
        keys = [c.basis.omega0 for c in ctrls]
        uniq = list(dict.fromkeys(keys))
        self._bases = [next(c.basis for c in ctrls if c.basis.omega0 == w) for w in uniq]
        self._which = np.array([uniq.index(w) for w in keys])
        self._shared = len(uniq) == 1
        self._psis = np.zeros((len(uniq), size))
        # coef = [Psi; 1; 1], broadcast over runs and joints
        self._coef = np.ones((size + 2, 1, 1) if self._shared else (size + 2, B, 1))
        self._psi = self._coef[:size]
        self._states = np.zeros((size + 2, B, n))
        self.P_hat = self._states[:size]
        self.eps_hat, self.rho_hat = self._states[size], self._states[size + 1]
        self._drive = np.empty((size + 2, B, n))
        self._drive_s, self._drive_abs = self._drive[: size + 1], self._drive[size + 1]
        self._rate = np.empty((size + 2, B, n))
        self._terms = np.empty((size, B, n))
        self._e, self._e_dot, self._tmp, self._U = (np.empty((B, n)) for _ in range(4))
        self._logged_states = np.zeros((size + 2, B, n))
        self._s = np.zeros((B, n))
        self._Y = np.zeros((B, n))
        self._log = {
            "s": self._s,
            "P_hat": self._logged_states[:size],
            "eps_hat": self._logged_states[size],
            "rho_hat": self._logged_states[size + 1],
            "Y_hat": self._Y,
        }

    def reset(self) -> None:
        self._states[:] = 0.0

    def _evaluate_psi(self, t: float) -> None:
        for i, basis in enumerate(self._bases):
            basis.evaluate(t, self._psis[i])
        if self._shared:
            self._psi[:, 0, 0] = self._psis[0]
        else:
            self._psi[:, :, 0] = self._psis[self._which].T

    def compute(self, t, q, q_dot, ref: Reference, q_ddot=None) -> np.ndarray:
        tmp = self._tmp
        e = np.subtract(ref.q, q, out=self._e)  # eq. (8)
        e_dot = np.subtract(ref.q_dot, q_dot, out=self._e_dot)
        s = np.multiply(self.lam, e, out=self._s)
        s += e_dot  # eq. (9)
        self._evaluate_psi(t)
        # eq. (16): Y_hat = sum_j Psi_j P_hat[j], accumulated in j order
        np.multiply(self._psi, self.P_hat, out=self._terms)
        np.add.reduce(self._terms, axis=0, out=self._Y)
        U = np.add(ref.q_ddot, self._Y, out=self._U)  # eq. (12), in this order
        U += np.multiply(self.rho_hat, self.switch(s, tmp), out=tmp)
        U += np.multiply(self.lam, e_dot, out=tmp)
        U += np.add(self.eps_hat, np.multiply(self.k, s, out=tmp), out=tmp)
        self._logged_states[...] = self._states
        self._drive_s[...] = s
        np.abs(s, out=self._drive_abs)
        rate = np.multiply(self._gain, self._drive, out=self._rate)
        rate *= self._coef
        self._states += rate
        return U


class BatchSMC(BatchLaw):
    """eq. (32) for B runs."""

    def __init__(self, ctrls: Sequence[SMC]):
        super().__init__(ctrls)
        self.lam, self.gamma = _stack(ctrls, "lam"), _stack(ctrls, "gamma")
        self.switch = BatchSwitch(ctrls)
        B, n = self.B, self.n
        self._s = np.zeros((B, n))
        self._e, self._e_dot, self._tmp, self._U = (np.empty((B, n)) for _ in range(4))
        self._log = {"s": self._s}

    def reset(self) -> None:
        pass

    def compute(self, t, q, q_dot, ref: Reference, q_ddot=None) -> np.ndarray:
        tmp = self._tmp
        e = np.subtract(ref.q, q, out=self._e)
        e_dot = np.subtract(ref.q_dot, q_dot, out=self._e_dot)
        s = np.multiply(self.lam, e, out=self._s)
        s += e_dot  # eq. (9) (serial: e_dot + lam e, the same sum)
        U = np.multiply(self.lam, e_dot, out=self._U)
        np.add(ref.q_ddot, U, out=U)
        U += np.multiply(self.gamma, self.switch(s, tmp), out=tmp)  # eq. (32)
        return U


class BatchDSMC(BatchLaw):
    """eqs. (33)-(34), erratum 4, for B runs."""

    def __init__(self, ctrls: Sequence[DSMC]):
        super().__init__(ctrls)
        accel = {c.needs_acceleration for c in ctrls}
        windup = {c.anti_windup for c in ctrls}
        if len(accel) != 1 or len(windup) != 1:
            raise ValueError("one acceleration source and anti-windup setting per batch")
        self.needs_acceleration = accel.pop()
        self.anti_windup = windup.pop()
        for name in ("rho1", "rho2", "b1", "b2", "L", "delta1", "delta2", "delta3", "delta4"):
            setattr(self, name, _stack(ctrls, name))
        self._beta = np.array([c._beta for c in ctrls])[:, None]
        self.U_max = np.stack([c.ctx.U_max for c in ctrls])
        self.switch = BatchSwitch(ctrls)
        B, n = self.B, self.n
        self.U = np.zeros((B, n))
        self.int_e = np.zeros((B, n))
        self.int_sigma1 = np.zeros((B, n))
        self._e_dot_prev: np.ndarray | None = None
        self._e_ddot_est = np.zeros((B, n))
        self._tmp = np.empty((B, n))
        self._log = {name: np.zeros((B, n)) for name in DSMC.logged}

    def reset(self) -> None:
        self.U[:] = 0.0
        self.int_e[:] = 0.0
        self.int_sigma1[:] = 0.0
        self._e_dot_prev = None
        self._e_ddot_est[:] = 0.0

    def _e_ddot(self, e_dot, ref, q_ddot):
        if self.needs_acceleration:
            return ref.q_ddot - q_ddot
        if self._e_dot_prev is None:
            self._e_dot_prev = e_dot.copy()
        quotient = (e_dot - self._e_dot_prev) / self.Ts
        self._e_ddot_est += self._beta * (quotient - self._e_ddot_est)
        self._e_dot_prev[:] = e_dot
        return self._e_ddot_est.copy()

    def compute(self, t, q, q_dot, ref: Reference, q_ddot=None) -> np.ndarray:
        e = ref.q - q
        e_dot = ref.q_dot - q_dot
        e_ddot = self._e_ddot(e_dot, ref, q_ddot)
        sigma1 = e_dot + self.rho1 * e + self.rho2 * self.int_e
        sigma1_dot = e_ddot + self.rho1 * e_dot + self.rho2 * e
        sigma2 = sigma1_dot + self.b1 * sigma1 + self.b2 * self.int_sigma1
        Lam = ref.q_ddot - self.U
        U_dot = (
            ref.q_dddot
            + self.delta1 * Lam
            + self.delta2 * e_dot
            + self.delta3 * e
            + self.delta4 * self.int_e
            + self.L * self.switch(sigma2, self._tmp)
        )
        U = self.U.copy()
        log = self._log
        log["sigma1"][:] = sigma1
        log["sigma2"][:] = sigma2
        log["U_internal"][:] = U
        log["U_dot"][:] = U_dot
        log["int_e"][:] = self.int_e
        log["int_sigma1"][:] = self.int_sigma1
        log["e_ddot"][:] = e_ddot
        Ts = self.Ts
        self.U += Ts * U_dot
        if self.anti_windup:
            np.clip(self.U, -self.U_max, self.U_max, out=self.U)
        self.int_e += Ts * e
        self.int_sigma1 += Ts * sigma1
        return U


class PerRun(BatchLaw):
    """Any controller, one ``compute`` call per run (a law without a batch form)."""

    def __init__(self, ctrls: Sequence[Controller]):
        super().__init__(ctrls)
        self.needs_acceleration = any(c.needs_acceleration for c in ctrls)
        self._U = np.zeros((self.B, self.n))
        self._log: dict[str, np.ndarray] = {}

    def reset(self) -> None:
        for c in self.ctrls:
            c.reset()

    def compute(self, t, q, q_dot, ref: Reference, q_ddot=None) -> np.ndarray:
        for b, c in enumerate(self.ctrls):
            r = Reference(ref.q[b], ref.q_dot[b], ref.q_ddot[b], ref.q_dddot[b])
            acc = None if q_ddot is None or not c.needs_acceleration else q_ddot[b].copy()
            self._U[b] = c.compute(t, q[b].copy(), q_dot[b].copy(), r, acc)
        return self._U

    def log_values(self) -> dict[str, np.ndarray]:
        values = [c.log_values() for c in self.ctrls]
        return {name: np.stack([v[name] for v in values], axis=-2) for name in values[0]}


_LAWS = {ASMC: BatchASMC, SMC: BatchSMC, DSMC: BatchDSMC}


def batch_key(ctrl: Controller) -> tuple:
    """Controllers with equal keys can share one batch law."""
    p = ctrl.params
    kind = type(ctrl)
    if kind is ASMC:
        return (kind, p.basis, p.terms, p.switching)
    if kind is DSMC:
        return (kind, p.acceleration, p.anti_windup, p.switching)
    if kind is SMC:
        return (kind, p.switching)
    return (PerRun, kind)


def make_batch_law(ctrls: Sequence[Controller]) -> BatchLaw:
    """The batch law of controllers with one :func:`batch_key`."""
    law = _LAWS.get(type(ctrls[0]), PerRun)
    return law(ctrls)


__all__ = ["BatchLaw", "PerRun", "batch_key", "make_batch_law"]
