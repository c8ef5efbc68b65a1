"""``spline``: via points interpolated by a C^2 cubic spline (scipy ``CubicSpline``).

The spline passes through ``points`` at ``times`` with the end velocities clamped:
zero (rest to rest) unless ``start_velocity`` / ``end_velocity`` are given. Before the
first via time q_d holds the first point, after the last time the last point (a
non-zero end velocity is allowed only if the run ends by then, and a non-zero start
velocity only if the first time is 0, so that q_d_dot stays continuous). The four
derivatives are the spline's own (its third derivative is piecewise constant).

The clamped spline's error for a smooth f with spacing h (Hall and Meyer 1976):
``|f - s| <= 5/384 h^4 max|f''''|``, ``|f' - s'| <= 1/24 h^3 max|f''''|``,
``|f'' - s''| <= 3/8 h^2 max|f''''|``.
"""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field, model_validator

from ...config.fields import FieldValueError, NonNegative, PerJoint, Section, per_joint
from ...errors import ConfigError
from .base import TRAJECTORIES, ReferenceContext, as_time, shaped


class SplineTrajectory(Section):
    """Via points `points` at `times`, interpolated by a C2-continuous cubic spline with
    zero end velocities (or clamped to `start_velocity` / `end_velocity`); the first
    point is held before the first time, the last one after the last time."""

    example: ClassVar[str] = (
        "trajectory:\n  type: spline\n  times: [0.0, 2.0, 4.0, 6.0]\n"
        "  points:\n    - [0.0, 0.0, 0.0]\n    - [0.6, -0.4, 0.05]\n"
        "    - [1.0, 0.2, 0.1]\n    - [0.3, 0.0, 0.0]"
    )

    type: Literal["spline"] = "spline"
    times: list[NonNegative] = Field(description="times of the via points, increasing [s]")
    points: list[PerJoint] = Field(description="the via points, one per time (per joint) [{q}]")
    start_velocity: PerJoint = Field(0.0, description="q_d_dot at the first time [{q}/s]")
    end_velocity: PerJoint = Field(0.0, description="q_d_dot at the last time [{q}/s]")

    @model_validator(mode="after")
    def _matching(self) -> SplineTrajectory:
        if len(self.times) < 2:
            raise FieldValueError("times", f"needs at least 2 via times, got {len(self.times)}")
        steps = np.diff(self.times)
        if np.any(steps <= 0):
            k = int(np.argmax(steps <= 0)) + 1
            raise FieldValueError(
                "times",
                f"must increase strictly: times[{k}] = {self.times[k]:g} s follows "
                f"times[{k - 1}] = {self.times[k - 1]:g} s",
            )
        if len(self.points) != len(self.times):
            raise FieldValueError(
                "points",
                f"needs one point per time: {len(self.times)} times, {len(self.points)} points",
            )
        return self


@TRAJECTORIES.register
class Spline:
    """q_d(t): the clamped cubic spline through the via points (see :class:`SplineTrajectory`)."""

    name = "spline"
    Params = SplineTrajectory
    uses_context = True

    def __init__(self, times: np.ndarray, points: np.ndarray, v0: np.ndarray, v1: np.ndarray):
        self.times = np.asarray(times, dtype=float)
        self.points = np.asarray(points, dtype=float)  # (K, n)
        from scipy.interpolate import CubicSpline  # on use: scipy.interpolate is 23 MiB

        self.spline = CubicSpline(self.times, self.points, axis=0, bc_type=((1, v0), (1, v1)))
        self._rates = [self.spline.derivative(k) for k in (1, 2, 3)]

    @classmethod
    def from_config(
        cls,
        cfg: SplineTrajectory,
        n: int,
        file: Path | None = None,
        context: ReferenceContext | None = None,
    ) -> Spline:
        points = np.array(
            [
                per_joint(p, n, f"trajectory.points[{k}]", file=file)
                for k, p in enumerate(cfg.points)
            ]
        )
        v0 = per_joint(cfg.start_velocity, n, "trajectory.start_velocity", file=file)
        v1 = per_joint(cfg.end_velocity, n, "trajectory.end_velocity", file=file)
        if np.any(v0 != 0) and cfg.times[0] > 0:
            raise ConfigError(
                f"a non-zero start_velocity needs the first via time at 0 s (it is "
                f"{cfg.times[0]:g} s): before it the first point is held at rest",
                "trajectory.start_velocity",
                file,
            )
        duration = None if context is None else context.duration
        if np.any(v1 != 0) and duration is not None and duration > cfg.times[-1]:
            raise ConfigError(
                f"a non-zero end_velocity needs the run to end by the last via time "
                f"({cfg.times[-1]:g} s; the run lasts {duration:g} s): after it the last "
                f"point is held at rest",
                "trajectory.end_velocity",
                file,
            )
        return cls(np.array(cfg.times), points, v0, v1)

    def __call__(self, t):
        """(q_d, q_d_dot, q_d_ddot, q_d_dddot) at t [s]: shapes (n,) or (N, n)."""
        t, scalar = as_time(t)
        inside = ((t >= self.times[0]) & (t <= self.times[-1]))[:, None]
        tc = np.clip(t, self.times[0], self.times[-1])
        q = self.spline(tc)
        rates = [np.where(inside, r(tc), 0.0) for r in self._rates]
        return shaped((q, *rates), scalar)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The extremes of q_d: at the via times or where the spline's velocity vanishes."""
        lo, hi = self.points.min(axis=0), self.points.max(axis=0)
        velocity = self._rates[0]
        for j in range(self.points.shape[1]):
            from scipy.interpolate import PPoly  # on use: scipy.interpolate is 23 MiB

            roots = PPoly(velocity.c[:, :, j], velocity.x).roots(extrapolate=False)
            roots = roots[np.isfinite(roots)]
            if roots.size:
                values = self.spline(roots)[:, j]
                lo[j], hi[j] = min(lo[j], values.min()), max(hi[j], values.max())
        return lo, hi
