"""Generic N-joint DC-motor model, eqs. (2)-(3) of the paper.

Per joint i (all arrays of length n):

* eq. (2) divided by r: ``(D + Jm/r^2) q_ddot = Km/r Ia - Bm/r^2 q_dot - C q_dot - G``,
  so the rotor inertia enters Pinocchio as armature ``Jm / r^2`` and the
  joint torque fed to ABA is ``Km Ia / r - Bm q_dot / r^2``;
* eq. (3): ``L Ia_dot = U_sat - R Ia - Km/r q_dot - d`` with
  ``U_sat = clip(U, -U_max, U_max)``.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from ..config import MotorsConfig, per_joint


@dataclass(frozen=True)
class Motors:
    """Motor constants, arrays of shape (n,).

    R [ohm], L [H], Km [N m/A], Jm [kg m^2], Bm [N m s/rad], r [-] (joint speed =
    r x motor speed), U_max [V].
    """

    R: np.ndarray
    L: np.ndarray
    Km: np.ndarray
    Jm: np.ndarray
    Bm: np.ndarray
    r: np.ndarray
    U_max: np.ndarray

    @classmethod
    def from_config(cls, cfg: MotorsConfig, n: int, file=None) -> Motors:
        """Broadcast scalars / check list lengths (field ``motors.<name>``)."""
        return cls(
            **{
                f.name: per_joint(getattr(cfg, f.name), n, f"motors.{f.name}", file=file)
                for f in fields(cls)
            }
        )

    @property
    def n(self) -> int:
        return self.R.shape[0]

    @property
    def armature(self) -> np.ndarray:
        """Reflected rotor inertia Jm / r^2 [kg m^2 | kg], added to D(q)."""
        return self.Jm / self.r**2

    @property
    def torque_constant(self) -> np.ndarray:
        """Km / r: joint torque per ampere [N m/A] and back-EMF per joint speed [V s/rad]."""
        return self.Km / self.r

    @property
    def joint_damping(self) -> np.ndarray:
        """Bm / r^2: rotor friction seen at the joint [N m s/rad]."""
        return self.Bm / self.r**2

    def saturate(self, U: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """|U_i| <= U_max_i [V]."""
        return np.clip(U, -self.U_max, self.U_max, out=out)

    def joint_torque(self, Ia: np.ndarray, q_dot: np.ndarray) -> np.ndarray:
        """tau = Km Ia / r - Bm q_dot / r^2 [N m | N] (eq. 2 divided by r)."""
        return self.torque_constant * Ia - self.joint_damping * q_dot

    def current_rate(
        self, U_sat: np.ndarray, Ia: np.ndarray, q_dot: np.ndarray, d: np.ndarray
    ) -> np.ndarray:
        """Ia_dot = (U_sat - R Ia - Km/r q_dot - d) / L [A/s] (eq. 3)."""
        return (U_sat - self.R * Ia - self.torque_constant * q_dot - d) / self.L
