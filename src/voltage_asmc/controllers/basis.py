"""Orthogonal-function bases for the uncertainty estimator, eqs. (14)-(16).

A basis maps time t [s] to the regressor Psi(t) of length m + 1 (shared by
all joints, docs/errata.md#decision-shapes). The paper uses Legendre
polynomials zeta_0..zeta_m of x = sin(omega0 t), which maps [0, inf) into
[-1, 1]. Chebyshev polynomials of the same x and a Fourier series in
omega0 t are the alternatives (``controller.basis``). New bases subclass
:class:`Basis` and register in :data:`BASES`.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod

import numpy as np


class Basis(ABC):
    """Psi(t) in R^(m+1)."""

    def __init__(self, terms: int, omega0: float):
        if terms < 0:
            raise ValueError(f"terms must be >= 0, got {terms}")
        self.m = int(terms)
        self.omega0 = float(omega0)
        self.size = self.m + 1

    @abstractmethod
    def evaluate(self, t: float, out: np.ndarray | None = None) -> np.ndarray:
        """Psi(t), shape (m + 1,)."""


def legendre(x: float, m: int, out: np.ndarray | None = None) -> np.ndarray:
    """zeta_0(x) .. zeta_m(x) by Bonnet's recurrence, eq. (14):
    (i + 1) zeta_{i+1} = (2i + 1) x zeta_i - i zeta_{i-1}, zeta_0 = 1, zeta_1 = x."""
    z = np.empty(m + 1) if out is None else out
    # Python floats: for m ~ 4 this is several times faster than element writes.
    x = float(x)
    vals = [1.0, x]
    for i in range(1, m):
        vals.append(((2 * i + 1) * x * vals[i] - i * vals[i - 1]) / (i + 1))
    z[:] = vals[: m + 1]
    return z


class Legendre(Basis):
    """Legendre polynomials of x = sin(omega0 t) (Section III)."""

    def evaluate(self, t: float, out: np.ndarray | None = None) -> np.ndarray:
        # math.sin: t is a scalar here, and numpy's scalar path costs ~1 us per call
        return legendre(math.sin(self.omega0 * float(t)), self.m, out)


def chebyshev(x: float, m: int, out: np.ndarray | None = None) -> np.ndarray:
    """T_0(x) .. T_m(x), Chebyshev polynomials of the first kind:
    T_{i+1} = 2 x T_i - T_{i-1}, T_0 = 1, T_1 = x."""
    z = np.empty(m + 1) if out is None else out
    z[0] = 1.0
    if m >= 1:
        z[1] = x
    for i in range(1, m):
        z[i + 1] = 2 * x * z[i] - z[i - 1]
    return z


class Chebyshev(Basis):
    """Chebyshev polynomials (first kind) of x = sin(omega0 t), the estimator of [33]."""

    def evaluate(self, t: float, out: np.ndarray | None = None) -> np.ndarray:
        return chebyshev(np.sin(self.omega0 * t), self.m, out)


class Fourier(Basis):
    """Truncated Fourier series in omega0 t with m harmonics (the estimator of [26]):
    Psi = [1, cos(w t), sin(w t), ..., cos(m w t), sin(m w t)], length 2m + 1."""

    def __init__(self, terms: int, omega0: float):
        super().__init__(terms, omega0)
        self.size = 2 * self.m + 1
        self._k = np.arange(1, self.m + 1, dtype=float)

    def evaluate(self, t: float, out: np.ndarray | None = None) -> np.ndarray:
        z = np.empty(self.size) if out is None else out
        z[0] = 1.0
        angle = self._k * (self.omega0 * t)
        z[1::2] = np.cos(angle)
        z[2::2] = np.sin(angle)
        return z


BASES: dict[str, type[Basis]] = {"legendre": Legendre, "chebyshev": Chebyshev, "fourier": Fourier}


def make_basis(name: str, terms: int, omega0: float) -> Basis:
    """The basis registered as ``name``."""
    return BASES[name](terms, omega0)
