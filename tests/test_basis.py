"""Legendre basis of the uncertainty estimator, eqs. (14)-(16).

References are numpy.polynomial.legendre (an independent implementation) and the
closed forms of the first polynomials; x = sin(omega0 t) as in Section III.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.polynomial import legendre as npleg

from voltage_asmc.controllers.basis import BASES, Legendre, legendre, make_basis

XS = np.concatenate(([-1.0, -0.5, 0.0, 0.5, 1.0], np.linspace(-1, 1, 41)[1::2]))


def numpy_legendre(x: float, m: int) -> np.ndarray:
    """P_0(x) .. P_m(x) from numpy's legval with unit coefficient vectors."""
    return np.array([npleg.legval(x, np.eye(m + 1)[i]) for i in range(m + 1)])


@pytest.mark.parametrize("m", range(9))
def test_legendre_matches_numpy(m):
    """eq. (14) Bonnet recurrence zeta_0..zeta_m equals numpy's Legendre P_0..P_m on [-1, 1]."""
    for x in XS:
        z = legendre(x, m)
        assert z.shape == (m + 1,)
        np.testing.assert_allclose(z, numpy_legendre(x, m), rtol=1e-13, atol=1e-14)


@pytest.mark.parametrize("x", [-1.0, -0.3, 0.0, 0.7, 1.0])
def test_legendre_first_terms_closed_form(x):
    """eq. (14): zeta_0 = 1, zeta_1 = x, zeta_2 = (3x^2 - 1)/2; zeta_3 = (5x^3 - 3x)/2,
    zeta_4 = (35x^4 - 30x^2 + 3)/8; zeta_i(1) = 1 and zeta_i(-1) = (-1)^i."""
    z = legendre(x, 4)
    expected = [1.0, x, 0.5 * (3 * x**2 - 1), 0.5 * (5 * x**3 - 3 * x),
                (35 * x**4 - 30 * x**2 + 3) / 8]  # fmt: skip
    np.testing.assert_allclose(z, expected, rtol=1e-14, atol=1e-15)
    if abs(x) == 1.0:
        np.testing.assert_allclose(legendre(x, 8), x ** np.arange(9), rtol=1e-14)


def test_legendre_out_buffer():
    """legendre(x, m, out) fills and returns the given buffer."""
    out = np.full(6, np.nan)
    z = legendre(0.3, 5, out)
    assert z is out
    np.testing.assert_allclose(out, numpy_legendre(0.3, 5), rtol=1e-14)


@pytest.mark.parametrize("terms", [0, 1, 4, 8])
@pytest.mark.parametrize("omega0", [np.pi / 14, 1.0])
def test_legendre_basis_of_time(terms, omega0):
    """Psi(t) of eq. (15) = [zeta_0 .. zeta_m](sin(omega0 t)), size m + 1 (Section III)."""
    basis = Legendre(terms, omega0)
    assert basis.m == terms and basis.size == terms + 1
    for t in [0.0, 0.7, 3.5, 7.0, 10.0, 21.0, 28.0, 100.0]:
        psi = basis.evaluate(t)
        assert psi.shape == (terms + 1,)
        np.testing.assert_allclose(
            psi, numpy_legendre(np.sin(omega0 * t), terms), rtol=1e-13, atol=1e-14
        )
        assert np.all(np.abs(psi) <= 1 + 1e-12)  # |P_i| <= 1 on [-1, 1]


def test_basis_registry_and_errors():
    """make_basis('legendre', ...) builds a Legendre basis; a negative m is refused."""
    assert BASES["legendre"] is Legendre
    b = make_basis("legendre", 4, np.pi / 14)
    assert isinstance(b, Legendre) and b.size == 5 and b.omega0 == pytest.approx(np.pi / 14)
    with pytest.raises(ValueError, match="terms must be >= 0"):
        Legendre(-1, 1.0)


def test_orthogonality():
    """int_{-1}^{1} P_i P_j dx = 2 / (2i + 1) delta_ij for i, j <= 8 (Gauss-Legendre with
    20 nodes is exact for degree <= 39)."""
    m = 8
    nodes, weights = npleg.leggauss(20)
    Z = np.array([legendre(x, m) for x in nodes])  # (nodes, m + 1)
    gram = Z.T @ (weights[:, None] * Z)
    np.testing.assert_allclose(gram, np.diag(2.0 / (2 * np.arange(m + 1) + 1)), atol=1e-14)


# ---------------------------------------------------------------- other orthogonal bases


@pytest.mark.parametrize("m", range(0, 9))
def test_chebyshev_recurrence_matches_numpy(m):
    """T_{i+1} = 2 x T_i - T_{i-1} against numpy.polynomial.chebyshev.chebval."""
    from numpy.polynomial import chebyshev as C

    from voltage_asmc.controllers.basis import chebyshev

    for x in np.linspace(-1, 1, 25):
        expected = [C.chebval(x, np.eye(m + 1)[i]) for i in range(m + 1)]
        np.testing.assert_allclose(chebyshev(x, m), expected, rtol=1e-12, atol=1e-13)


def test_chebyshev_closed_form_cos():
    """T_i(cos a) = cos(i a)."""
    from voltage_asmc.controllers.basis import chebyshev

    a = 0.7
    np.testing.assert_allclose(chebyshev(np.cos(a), 6), np.cos(np.arange(7) * a), atol=1e-13)


@pytest.mark.parametrize("harmonics", [0, 1, 3])
def test_fourier_basis_closed_form(harmonics):
    """Psi = [1, cos(k w t), sin(k w t)] for k = 1..m; orthogonal over one period."""
    from voltage_asmc.controllers.basis import Fourier

    w = np.pi / 14
    b = Fourier(harmonics, w)
    assert b.size == 2 * harmonics + 1
    t = 3.3
    expected = [1.0]
    for k in range(1, harmonics + 1):
        expected += [np.cos(k * w * t), np.sin(k * w * t)]
    np.testing.assert_allclose(b.evaluate(t), expected, atol=1e-15)
    ts = np.linspace(0, 2 * np.pi / w, 4001)[:-1]
    G = np.array([b.evaluate(x) for x in ts])
    gram = G.T @ G / len(ts)
    np.testing.assert_allclose(gram, np.diag([1.0] + [0.5] * (2 * harmonics)), atol=1e-12)


@pytest.mark.parametrize("name", sorted(BASES))
def test_every_basis_fills_and_returns_the_given_buffer(name):
    """evaluate(t, out) writes Psi(t) into out and returns it (the estimator reads Psi
    from its own buffer); without out it returns a new array with the same values."""
    basis = make_basis(name, 3, 0.4)
    for t in (0.0, 1.3, 7.0):
        out = np.full(basis.size, np.nan)
        psi = basis.evaluate(t, out)
        assert psi is out
        np.testing.assert_array_equal(out, basis.evaluate(t))
