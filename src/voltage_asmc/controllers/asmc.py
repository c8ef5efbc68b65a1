"""The proposed adaptive sliding-mode controller (Section III of the paper).

Per joint i, with e = q_d - q (eq. 8) and s = e_dot + lambda e (eq. 9):

* U = q_ddot_d + Y_hat + d_hat + lambda e_dot + U_r              (eq. 12)
* Y_hat_i = P_hat[:, i]^T Psi(t), Psi = Legendre zeta_0..zeta_m   (eqs. 14-16)
  of x = sin(omega0 t)
* d_hat = rho_hat sign(s)                                          (eq. 18)
* U_r = eps_hat + k s                                               (eq. 25)
* P_hat_dot = theta s Psi (column i: theta s_i Psi)                (erratum 2, eq. 23)
* eps_hat_dot = vartheta s                                          (eq. 27)
* rho_hat_dot = eta |s|                                             (eq. 29)

The adaptive laws are integrated by forward Euler at the control period;
every estimator state starts at zero. Y_hat, d_hat, U_r are voltages [V].
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import Field

from ..basis import BASES, make_basis
from ..config import PerJointNonNegative, PerJointPositive
from . import register
from .base import Controller, Reference, SwitchingParams


class ASMCParams(SwitchingParams):
    """Gains of the proposed controller; paper values (Section V) as defaults."""

    lambda_: PerJointPositive = Field(10.0, alias="lambda")  # sliding-surface slope [1/s]
    eta: PerJointNonNegative = 0.001  # rho_hat adaptation rate, eq. (29)
    theta: PerJointNonNegative = 750.0  # Legendre coefficient rate, erratum 2
    vartheta: PerJointNonNegative = 1.0  # eps_hat adaptation rate, eq. (27)
    k: PerJointNonNegative = 1.0  # robust term gain, eq. (25) [V s/rad]
    omega0: float = Field(math.pi / 14, gt=0)  # x = sin(omega0 t) [rad/s]
    # m: polynomial degree (zeta_0..zeta_m) or, for fourier, the number of harmonics
    terms: int = Field(4, ge=0, le=50)
    basis: Literal[tuple(BASES)] = "legendre"  # type: ignore[valid-type]


@register
class ASMC(Controller):
    """Legendre-estimator adaptive sliding-mode controller, eq. (12)."""

    name = "asmc"
    Params = ASMCParams
    logged = {
        "s": "{q}/s",
        "P_hat": "V",
        "eps_hat": "V",
        "rho_hat": "V",
        "Y_hat": "V",
    }

    def __init__(self, params: ASMCParams, ctx, file=None):
        super().__init__(params, ctx, file)
        self.lam = self.gain("lambda_")
        self.eta = self.gain("eta")
        self.theta = self.gain("theta")
        self.vartheta = self.gain("vartheta")
        self.k = self.gain("k")
        self.basis = make_basis(params.basis, params.terms, params.omega0)
        n, size = self.n, self.basis.size
        self.P_hat = np.zeros((size, n))
        self.eps_hat = np.zeros(n)
        self.rho_hat = np.zeros(n)
        self._psi = np.empty(size)
        self._log = {
            "s": np.zeros(n),
            "P_hat": np.zeros((size, n)),
            "eps_hat": np.zeros(n),
            "rho_hat": np.zeros(n),
            "Y_hat": np.zeros(n),
        }

    def reset(self) -> None:
        self.P_hat[:] = 0.0
        self.eps_hat[:] = 0.0
        self.rho_hat[:] = 0.0

    def compute(self, t, q, q_dot, ref: Reference, q_ddot=None) -> np.ndarray:
        e = ref.q - q
        e_dot = ref.q_dot - q_dot
        s = e_dot + self.lam * e  # eq. (9)
        psi = self.basis.evaluate(t, self._psi)
        Y_hat = psi @ self.P_hat  # eq. (16), one column per joint
        d_hat = self.rho_hat * self.switch(s)  # eq. (18)
        U_r = self.eps_hat + self.k * s  # eq. (25)
        U = ref.q_ddot + Y_hat + d_hat + self.lam * e_dot + U_r  # eq. (12)

        log = self._log
        log["s"][:] = s
        log["P_hat"][:] = self.P_hat
        log["eps_hat"][:] = self.eps_hat
        log["rho_hat"][:] = self.rho_hat
        log["Y_hat"][:] = Y_hat

        Ts = self.Ts
        self.P_hat += Ts * np.outer(psi, self.theta * s)  # erratum 2
        self.eps_hat += Ts * self.vartheta * s  # eq. (27)
        self.rho_hat += Ts * self.eta * np.abs(s)  # eq. (29)
        return U

    def log_values(self) -> dict[str, np.ndarray]:
        return self._log
