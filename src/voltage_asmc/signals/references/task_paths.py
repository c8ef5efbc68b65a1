"""Task-space paths of a frame for the ``cartesian`` reference: x_d(t), x_d_dot(t) and
x_d_ddot(t) [m, m/s, m/s^2] in the world frame, each of shape (N, 3), exact derivatives.

Every path starts at p0, the frame's position at the reference's ``posture``:

* ``line``: ``x = p0 + s(t) displacement``;
* ``circle``: through p0 about the centre c = p0 + radius d (d: ``center_direction``
  made orthogonal to ``normal``, unit), in the plane orthogonal to ``normal``:
  ``x = c + radius (cos th u + sin th v)`` with u = -d, v = n x u and
  th = 2 pi turns s(t), so x_dot = radius th_dot (-sin th u + cos th v) and
  x_ddot = radius th_ddot (-sin th u + cos th v) - radius th_dot^2 (cos th u + sin th v);
* ``waypoints``: the clamped cubic spline (zero end velocities) through p0 at t = 0 and
  p0 + points[k] at times[k], the last point held after the last time.

The time law s(t) of line and circle goes from 0 to 1 over ``duration`` after
``hold_before``: ``quintic`` (at rest at both ends, :mod:`.quintic`) or ``linear``
(constant speed, starting and stopping at once).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from .quintic import quintic_law

#: t (N,) [s] -> x_d, x_d_dot, x_d_ddot, each (N, 3) [m, m/s, m/s^2]
TaskPath = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]


def time_law(kind: str, duration: float, hold_before: float):
    """t (N,) -> (s, s_dot, s_ddot) (N,): 0 before hold_before, 1 after the move."""
    law = quintic_law(duration)

    def s_of(t: np.ndarray):
        tau = np.clip(t - hold_before, 0.0, duration)
        moving = (t > hold_before) & (t < hold_before + duration)
        if kind == "linear":
            s, ds, dds = tau / duration, np.full(t.shape, 1 / duration), np.zeros(t.shape)
        else:
            s, ds, dds, _ = law(tau)
        return s, np.where(moving, ds, 0.0), np.where(moving, dds, 0.0)

    return s_of


def circle_axes(normal: ArrayLike, center_direction: ArrayLike | None) -> tuple[np.ndarray, ...]:
    """(n, d): the unit normal and the unit direction from p0 to the centre, orthogonal
    to n (default: world -x made orthogonal to n, or -y if n is along x)."""
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    candidates = [center_direction] if center_direction is not None else [[-1, 0, 0], [0, -1, 0]]
    for c in candidates:
        d = np.asarray(c, dtype=float)
        d = d - n * (d @ n)
        if np.linalg.norm(d) > 1e-6:
            return n, d / np.linalg.norm(d)
    raise ValueError("center_direction is parallel to normal")


def line_path(p0: np.ndarray, displacement: np.ndarray, law) -> TaskPath:
    def path(t):
        s, ds, dds = law(t)
        return (
            p0 + np.outer(s, displacement),
            np.outer(ds, displacement),
            np.outer(dds, displacement),
        )

    return path


def circle_path(p0, radius: float, n, d, turns: float, law) -> TaskPath:
    c, u = p0 + radius * d, -d
    v = np.cross(n, u)

    def path(t):
        s, ds, dds = law(t)
        k = 2 * np.pi * turns
        th, th1, th2 = k * s, k * ds, k * dds
        cos, sin = np.cos(th)[:, None], np.sin(th)[:, None]
        radial, tangent = cos * u + sin * v, -sin * u + cos * v
        return (
            c + radius * radial,
            radius * th1[:, None] * tangent,
            radius * (th2[:, None] * tangent - th1[:, None] ** 2 * radial),
        )

    return path


def waypoints_path(p0, points: np.ndarray, times: np.ndarray) -> TaskPath:
    knots = np.concatenate([[0.0], times])
    values = np.vstack([p0, p0 + points])
    from scipy.interpolate import CubicSpline  # on use: scipy.interpolate is 23 MiB

    spline = CubicSpline(knots, values, axis=0, bc_type="clamped")
    first, second = spline.derivative(1), spline.derivative(2)

    def path(t):
        inside = ((t >= 0) & (t <= knots[-1]))[:, None]
        tc = np.clip(t, 0.0, knots[-1])
        return spline(tc), np.where(inside, first(tc), 0.0), np.where(inside, second(tc), 0.0)

    return path
