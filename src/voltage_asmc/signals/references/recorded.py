"""``file``: a reference recorded on the real arm or planned elsewhere, replayed from a CSV
or npz table of t and q (optionally q_dot and q_ddot), read and checked by
:mod:`.recorded_read`.

Between the samples q_d is the C^2 piecewise quintic Hermite interpolant of
(q, q_dot, q_ddot) (:mod:`.hermite`), so the file's samples are replayed exactly and
the four derivatives are exact derivatives of one another. Missing derivatives come from
a quintic smoothing spline of q (scipy ``UnivariateSpline``, k = 5) whose residual is
bounded by ``tolerance``: sum_k (s(t_k) - q_k)^2 <= K tolerance^2 over the K rows (an
RMS deviation of ``tolerance``; 0 interpolates the samples). Given q_dot but not q_ddot,
q_ddot is the derivative of the cubic spline through q_dot.
"""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from ...config.fields import NonNegative, Section
from ...errors import ConfigError
from .base import TRAJECTORIES, ReferenceContext, need
from .hermite import QuinticHermite
from .recorded_read import Table, read_table


class FileTrajectory(Section):
    """A recorded reference: a CSV or npz file with a column `t` [s] and one column per
    actuated joint named by the joint [rad or m], optionally `<joint>_dot` and
    `<joint>_ddot`. It must start at 0 s (or before) and last the run. Missing derivatives
    come from a quintic smoothing spline whose RMS deviation from the file's q is at most
    `tolerance`. A CSV has a header line; an npz one 1-D array per column."""

    example: ClassVar[str] = (
        "trajectory:\n  type: file\n  file: recorded/pick.csv   # t,joint1,joint2,joint3\n"
        "  tolerance: 1.0e-4"
    )

    type: Literal["file"] = "file"
    file: str = Field(description="the CSV or npz file, relative to the config file")
    tolerance: NonNegative = Field(
        0.0,
        description="RMS deviation of the smoothing spline from the file's q when q_dot is "
        "not given (0: interpolate) [{q}]",
    )


def smoothed(t: np.ndarray, q: np.ndarray, tolerance: float) -> tuple[np.ndarray, ...]:
    """q, q_dot, q_ddot at the samples from a quintic smoothing spline per joint with
    sum of squared residuals <= len(t) tolerance^2."""
    from scipy.interpolate import UnivariateSpline  # on use: scipy.interpolate is 23 MiB

    out = np.empty((3, *q.shape))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # FITPACK's notes on s; the residual is checked
        for j in range(q.shape[1]):
            # FITPACK meets s to 0.1 %: aim 0.2 % low so that the bound holds
            # (an absurd tolerance: at most 1e300, the least-squares quintic)
            s = min(0.998 * len(t) * min(tolerance, 1e150) ** 2, 1e300)
            spline = UnivariateSpline(t, q[:, j], k=5, s=s)
            for k in range(3):
                out[k, :, j] = spline(t, nu=k)
    return tuple(out)


@TRAJECTORIES.register
class Recorded(QuinticHermite):
    """A recorded reference (see :class:`FileTrajectory`)."""

    name = "file"
    Params = FileTrajectory
    uses_context = True

    @classmethod
    def from_table(cls, table: Table, tolerance: float = 0.0) -> Recorded:
        t, q, v, a = table.t, table.q, table.q_dot, table.q_ddot
        if v is None:
            q, v, a = smoothed(t, q, tolerance)
        elif a is None:
            from scipy.interpolate import CubicSpline  # on use: 23 MiB

            a = CubicSpline(t, v, axis=0)(t, 1)
        return cls(t, q, v, a)

    @classmethod
    def from_config(
        cls,
        cfg: FileTrajectory,
        n: int,
        file: Path | None = None,
        context: ReferenceContext | None = None,
    ) -> Recorded:
        context = context or ReferenceContext()
        robot = need(context, "robot", "file", file)
        path = Path(cfg.file).expanduser()
        if not path.is_absolute() and file is not None:
            path = Path(file).parent / path
        table = read_table(path, robot.names, context.duration, 6, file)
        traj = cls.from_table(table, cfg.tolerance)
        if table.q_dot is None:
            deviation = float(np.sqrt(np.mean((traj(table.t)[0] - table.q) ** 2)))
            if deviation > cfg.tolerance * (1 + 1e-6) + 1e-12:
                raise ConfigError(
                    f"{path}: the smoothing spline deviates {deviation:.3g} (RMS) from the "
                    f"file's q, more than tolerance = {cfg.tolerance:g}",
                    "trajectory.tolerance",
                    file,
                )
        return traj
