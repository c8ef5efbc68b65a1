"""Switching functions for the sign() terms of sliding-mode controllers.

``sign`` is the paper's discontinuous switch. ``sat`` and ``tanh`` replace it
inside a boundary layer of width ``phi`` (same units as the sliding variable):
sat(s / phi) is linear for |s| < phi, tanh(s / phi) is smooth everywhere. Both
tend to sign(s) as phi -> 0 and trade chattering for a residual error of
order phi.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Literal

import numpy as np

Switching = Literal["sign", "sat", "tanh"]


def make_switch(
    kind: Switching = "sign", phi: float | np.ndarray = 0.0
) -> Callable[..., np.ndarray]:
    """The function ``switch(s, out=None)`` of the given kind and boundary-layer width
    phi (> 0 for sat and tanh); ``out`` avoids an allocation in the control loop.

    ``phi`` may be an array that broadcasts against s, e.g. one width per run of a
    batch, shape (B, 1), for s of shape (B, n)."""
    if kind == "sign":
        return np.sign
    if not np.all(np.asarray(phi) > 0):
        raise ValueError(f"switching '{kind}' needs a boundary-layer width phi > 0, got {phi}")
    inv = 1.0 / phi

    def sat(s: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        out = np.multiply(s, inv, out=out)
        return np.clip(out, -1.0, 1.0, out=out)

    def tanh(s: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        return np.tanh(np.multiply(s, inv, out=out), out=out)

    if kind == "sat":
        return sat
    if kind == "tanh":
        return tanh
    raise ValueError(f"unknown switching '{kind}'; allowed: sign, sat, tanh")


def stack_switch(kind: Switching, phis: list[float]) -> Callable[..., np.ndarray]:
    """The switch of a batch of B runs of one ``kind``, with run b's width ``phis[b]``
    (applied to s of shape (B, n))."""
    if kind == "sign":
        return np.sign
    return make_switch(kind, np.array(phis, dtype=float)[:, None])
