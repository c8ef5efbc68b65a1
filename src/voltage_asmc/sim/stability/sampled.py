"""The sampled closed loop of one joint: the exact zero-order-hold discretisation of the
joint's linear plant, inductance included, closed by a controller's linear discrete law.

Per joint, with J = D_jj(q0) + Jm/r^2, b = Bm/r^2 + b_v, K = Km/r and x = [q, q_dot, Ia]
(eqs. 1-3 linearised, decoupled, without gravity and Coriolis terms)::

    q_dot' = q_dot,   J q_ddot = K Ia - b q_dot,   L Ia_dot = U - R Ia - K q_dot

held U over each period h: x_{k+1} = Phi x_k + Gam U_k (Phi, Gam from the matrix
exponential). A controller's law, linear with the reference and the disturbance at zero
and its saturation and switching terms left out, is a discrete state space
xi_{k+1} = Ac xi_k + Bc x_k, U_k = Cc xi_k + Dc x_k on the measured x (ideal sensors).
The loop is stable when every eigenvalue of

    M = [[Phi + Gam Dc, Gam Cc], [Bc, Ac]]

lies inside the unit circle. The voltage-level baselines (vcs, ladrc, tde, ctc) are
sampled laws whose stability depends on Ts and L, hence this form rather than a
continuous one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class JointMotor:
    """The constants of one joint's plant: J [kg m^2 | kg], b [N m s/rad], K = Km/r
    [N m/A = V s/rad], R [ohm], L [H]."""

    J: float
    b: float
    K: float
    R: float
    L: float

    def continuous(self) -> tuple[np.ndarray, np.ndarray]:
        """(A, B) of x_dot = A x + B U, x = [q, q_dot, Ia]."""
        J, b, K, R, L = self.J, self.b, self.K, self.R, self.L
        A = np.array([[0.0, 1.0, 0.0], [0.0, -b / J, K / J], [0.0, -K / L, -R / L]])
        return A, np.array([0.0, 0.0, 1.0 / L])

    def held(self, h: float) -> tuple[np.ndarray, np.ndarray]:
        """(Phi, Gam): x_{k+1} = Phi x_k + Gam U_k with U held for h [s] (exact)."""
        A, B = self.continuous()
        from scipy.linalg import expm  # only when a sampled law is checked: 28 MiB

        E = expm(np.block([[A, B[:, None]], [np.zeros((1, 4))]]) * h)
        return E[:3, :3], E[:3, 3]


@dataclass(frozen=True)
class DiscreteLaw:
    """xi_{k+1} = Ac xi_k + Bc x_k, U_k = Cc xi_k + Dc x_k (x = [q, q_dot, Ia])."""

    Ac: np.ndarray
    Bc: np.ndarray
    Cc: np.ndarray
    Dc: np.ndarray

    @classmethod
    def static(cls, Dc) -> DiscreteLaw:
        """U_k = Dc x_k, no state."""
        return cls(np.zeros((0, 0)), np.zeros((0, 3)), np.zeros(0), np.asarray(Dc, float))


def loop_matrix(motor: JointMotor, law: DiscreteLaw, h: float) -> np.ndarray:
    """M of the closed loop over one period h."""
    Phi, Gam = motor.held(h)
    nx = law.Ac.shape[0]
    M = np.zeros((3 + nx, 3 + nx))
    M[:3, :3] = Phi + np.outer(Gam, law.Dc)
    M[:3, 3:] = np.outer(Gam, law.Cc)
    M[3:, :3] = law.Bc
    M[3:, 3:] = law.Ac
    return M


def spectral_radius(M: np.ndarray) -> float:
    """The largest modulus of the eigenvalues of M."""
    return float(np.max(np.abs(np.linalg.eigvals(M)))) if M.size else 0.0
