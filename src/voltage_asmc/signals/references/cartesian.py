"""``cartesian``: a task-space path of a named frame (:mod:`.task_paths`), resolved offline
to joint references by damped least-squares IK on the Pinocchio model (:mod:`.ik`).

The run [0, duration] is cut into samples t_k at most ``sample_period`` apart. At each,
the IK is iterated to convergence (|e| <= 1e-10, warm-started at the previous sample,
the first at ``posture``), and q_dot_k = J^+ x_d_dot, q_ddot_k = J^+ (x_d_ddot -
J_dot q_dot) (plus the null-space motion toward ``posture`` on a redundant arm). Between
the samples q_d is the C^2 quintic Hermite interpolant of (q_k, q_dot_k, q_ddot_k)
(:mod:`.hermite`): its derivatives are exact, and the frame's position error, checked at
every sample and midway between them, is at most :data:`MAX_PATH_ERROR` = 1e-6 m (else
a finer ``sample_period`` is asked for). A sample out of reach or at a singular
configuration stops with a ConfigError naming the time and the frame.
"""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
import pinocchio as pin
from pydantic import Field, model_validator

from ...config.fields import (
    FieldValueError,
    NonNegative,
    PerJoint,
    Positive,
    Real,
    Section,
    per_joint,
)
from ...errors import ConfigError
from . import ik
from .base import TRAJECTORIES, ReferenceContext, need
from .hermite import QuinticHermite
from .task_paths import (
    TaskPath,
    circle_axes,
    circle_path,
    line_path,
    time_law,
    waypoints_path,
)

#: the largest position error of the frame along the path [m]
MAX_PATH_ERROR = 1e-6
#: the most IK samples of one reference (10^6 take minutes)
MAX_SAMPLES = 1e6
#: the fields each path uses (beyond the common ones)
PATH_FIELDS = {
    "line": ("displacement", "duration", "time_law", "hold_before"),
    "circle": (
        "radius",
        "normal",
        "center_direction",
        "turns",
        "duration",
        "time_law",
        "hold_before",
    ),  # fmt: skip
    "waypoints": ("points", "times"),
}
Vector = list[Real]


class CartesianTrajectory(Section):
    """A task-space path of a frame (the end effector by default), starting where
    `posture` puts it: a `line` (`displacement`), a `circle` through the start
    (`radius`, `normal`, `center_direction`, `turns`) timed by `time_law` over
    `duration`, or `waypoints` (`points` relative to the start, at `times`, through a
    cubic spline). Resolved offline to q_d by damped least-squares IK on the robot's
    model; the frame's position error along the path is at most 1e-6 m. With
    `orientation: fixed` the frame also keeps its orientation at `posture`. A redundant
    arm stays near `posture` in the null space of the task."""

    example: ClassVar[str] = (
        "trajectory:\n  type: cartesian\n  frame: tool0\n"
        "  posture: [0.0, -1.2, 1.2, -1.5, -1.57, 0.0]\n  path: circle\n  radius: 0.05\n"
        "  normal: [0, 0, 1]\n  duration: 8.0\n  time_law: quintic"
    )

    type: Literal["cartesian"] = "cartesian"
    frame: str | None = Field(None, description="the frame that follows the path (default: "
                              "the model's last body frame, the end effector)")  # fmt: skip
    posture: PerJoint = Field(description="joint posture: the start of the path, the IK's "
                              "first guess and the null-space target [{q}]")  # fmt: skip
    path: Literal["line", "circle", "waypoints"] = Field(description="the path's shape")
    orientation: Literal["auto", "fixed", "free"] = Field(
        "auto", description="keep the frame's orientation at posture (fixed) or not (free); "
        "auto: fixed on arms of 6 joints or more"
    )  # fmt: skip
    displacement: Vector | None = Field(None, description="line: end minus start [m]")
    radius: Positive | None = Field(None, description="circle: radius [m]")
    normal: Vector = Field([0.0, 0.0, 1.0], description="circle: axis of its plane [-]")
    center_direction: Vector | None = Field(
        None, description="circle: direction from the start to the centre (default: world -x "
        "in the circle's plane) [-]"
    )  # fmt: skip
    turns: Positive = Field(1.0, description="circle: revolutions [-]")
    duration: Positive | None = Field(None, description="line, circle: length of the move [s]")
    time_law: Literal["quintic", "linear"] = Field(
        "quintic", description="line, circle: s(t) at rest at both ends (quintic) or at "
        "constant speed (linear)"
    )  # fmt: skip
    hold_before: NonNegative = Field(0.0, description="line, circle: wait at the start [s]")
    points: list[Vector] | None = Field(None, description="waypoints: positions relative to "
                                        "the start [m]")  # fmt: skip
    times: list[Positive] | None = Field(None, description="waypoints: their times [s]")
    sample_period: Positive = Field(0.005, description="spacing of the IK samples [s]")

    @model_validator(mode="after")
    def _path_fields(self) -> CartesianTrajectory:
        needed = {"line": ["displacement", "duration"], "circle": ["radius", "duration"],
                  "waypoints": ["points", "times"]}[self.path]  # fmt: skip
        for key in needed:
            if getattr(self, key) is None:
                raise FieldValueError(key, f"is required with path: {self.path}")
        for key, field in type(self).model_fields.items():  # a given value, not a default
            owners = [p for p, keys in PATH_FIELDS.items() if key in keys]
            if owners and self.path not in owners and getattr(self, key) != field.default:
                raise FieldValueError(key, f"is a field of path: {' or '.join(owners)}, "
                                      f"not of path: {self.path}")  # fmt: skip
        for key in ("displacement", "normal", "center_direction"):
            value = getattr(self, key)
            if value is not None and len(value) != 3:
                raise FieldValueError(key, f"must be [x, y, z], got {len(value)} values")
        if self.path == "waypoints":
            assert self.points is not None and self.times is not None  # needed, checked above
            if any(len(p) != 3 for p in self.points):
                raise FieldValueError("points", "each point must be [x, y, z] [m]")
            if len(self.points) != len(self.times):
                raise FieldValueError("points", f"needs one point per time: {len(self.times)} "
                                      f"times, {len(self.points)} points")  # fmt: skip
            if np.any(np.diff(self.times) <= 0):
                raise FieldValueError("times", "must increase strictly")
        return self


def default_frame(model: pin.Model) -> str:
    """The name of the model's last body frame (the end effector of a serial arm)."""
    bodies = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
    return bodies[-1] if bodies else model.frames[len(model.frames) - 1].name


def desired_path(cfg: CartesianTrajectory, robot, file: Path | None = None):
    """(frame, x_d(t)) of a cartesian reference without solving its IK: the path starts
    at the frame's position at ``posture`` (for drawing a result's task-space path)."""
    frame = cfg.frame or default_frame(robot.model)
    posture = per_joint(cfg.posture, robot.n, "trajectory.posture", file=file)
    start = ik.FrameTask(robot, robot.model.getFrameId(frame), None).placement(posture)
    return frame, _task_path(cfg, start.translation.copy(), file)


def _task_path(cfg: CartesianTrajectory, p0: np.ndarray, file: Path | None):
    if cfg.path == "waypoints":
        return waypoints_path(p0, np.array(cfg.points), np.array(cfg.times))
    if cfg.duration is None:  # required with path: line or circle (_path_fields)
        raise ValueError(f"trajectory.duration is required with path: {cfg.path}")
    law = time_law(cfg.time_law, cfg.duration, cfg.hold_before)
    if cfg.path == "line":
        return line_path(p0, np.array(cfg.displacement), law)
    if cfg.radius is None:  # required with path: circle (_path_fields)
        raise ValueError("trajectory.radius is required with path: circle")
    try:
        n, d = circle_axes(np.array(cfg.normal), cfg.center_direction)
    except ValueError as exc:
        raise ConfigError(str(exc), "trajectory.center_direction", file) from None
    return circle_path(p0, cfg.radius, n, d, cfg.turns, law)


def _stopped(kind: str, t: float, frame: str, detail: str, file: Path | None) -> ConfigError:
    return ConfigError(
        f"the path of frame '{frame}' is {kind} at t = {t:.4g} s ({detail}); change the "
        f"path, or the posture the IK starts from (trajectory.posture)",
        "trajectory.path",
        file,
    )


@TRAJECTORIES.register
class Cartesian(QuinticHermite):
    """A task-space path resolved to q_d (see :class:`CartesianTrajectory`).

    Attributes:
        frame: The frame's name.
        task_path: t (N,) -> (x_d, x_d_dot, x_d_ddot), each (N, 3) [m, m/s, m/s^2].
        path_error: The largest frame position error found along the path [m].
    """

    name = "cartesian"
    Params = CartesianTrajectory
    uses_context = True
    frame: str
    task_path: TaskPath
    path_error: float

    @classmethod
    def from_config(
        cls,
        cfg: CartesianTrajectory,
        n: int,
        file: Path | None = None,
        context: ReferenceContext | None = None,
    ) -> Cartesian:
        context = context or ReferenceContext()
        robot = need(context, "robot", "cartesian", file)
        duration = need(context, "duration", "cartesian", file)
        posture = per_joint(cfg.posture, n, "trajectory.posture", file=file)
        frame = cfg.frame or default_frame(robot.model)
        if not robot.model.existFrame(frame):
            names = ", ".join(f.name for f in robot.model.frames)
            raise ConfigError(f"no frame '{frame}' in the model; frames: {names}",
                              "trajectory.frame", file)  # fmt: skip
        fixed = cfg.orientation == "fixed" or (cfg.orientation == "auto" and n >= 6)
        start = ik.FrameTask(robot, robot.model.getFrameId(frame), None).placement(posture)
        task = ik.FrameTask(
            robot, robot.model.getFrameId(frame), start.rotation.copy() if fixed else None
        )
        path = _task_path(cfg, start.translation.copy(), file)
        steps = duration / cfg.sample_period
        if steps > MAX_SAMPLES:
            raise ConfigError(
                f"simulation.duration / sample_period = {steps:.3g} IK samples, more than "
                f"{MAX_SAMPLES:.0e}; give a sample_period of at least "
                f"{duration / MAX_SAMPLES:.3g} s",
                "trajectory.sample_period",
                file,
            )
        samples = max(2, int(np.ceil(steps)) + 1)
        t = np.linspace(0.0, duration, samples)
        q, v, a = _resolve(task, path, t, posture, frame, file)
        traj = cls(t, q, v, a)
        traj.frame, traj.task_path = frame, path
        traj.path_error = _check_path(traj, task, path, t, frame, cfg.sample_period, file)
        return traj


def _resolve(task, path, t, posture, frame, file):
    """q_k, q_dot_k, q_ddot_k (K, n) at the samples t (K,) (module docstring)."""
    x, xd, xdd = path(t)
    m, n = task.m, task.robot.n
    pad = np.zeros((len(t), m - 3))
    xd, xdd = np.hstack([xd, pad]), np.hstack([xdd, pad])
    q, inverses = np.empty((len(t), n)), []
    guess = posture
    for k in range(len(t)):
        guess, err, J = ik.solve(task, guess, x[k], posture)
        if not err <= ik.TOLERANCE * 10:
            raise _stopped("out of reach", t[k], frame, f"the IK stops {err:.3g} m or rad "
                           f"short of it after {ik.MAX_ITERATIONS} steps", file)  # fmt: skip
        pinv, N, sigma = ik.pseudo_inverse(J)
        if sigma < ik.SINGULAR:
            raise _stopped("singular", t[k], frame, f"the smallest singular value of the "
                           f"frame Jacobian is {sigma:.2g} < {ik.SINGULAR:g}", file)  # fmt: skip
        q[k] = guess
        inverses.append((pinv, N))
    # the null-space rates z1, z2: those of the samples' own motion (zero if n = m)
    redundant = n > m
    from scipy.interpolate import CubicSpline  # on use: scipy.interpolate is 23 MiB

    z1 = CubicSpline(t, q, axis=0)(t, 1) if redundant else np.zeros_like(q)
    v = np.array([ik.velocity(*inverses[k], xd[k], z1[k]) for k in range(len(t))])
    z2 = CubicSpline(t, v, axis=0)(t, 1) if redundant else np.zeros_like(q)
    a = np.array([ik.acceleration(task, q[k], v[k], *inverses[k], xdd[k], z2[k])
                  for k in range(len(t))])  # fmt: skip
    return q, v, a


def _check_path(traj, task, path, t, frame, sample_period, file) -> float:
    """The largest position error [m] at the samples and midway between them."""
    mid = np.concatenate([t, (t[1:] + t[:-1]) / 2])
    q = traj(mid)[0]
    desired = path(mid)[0]
    errors = np.array([np.linalg.norm(task.position(q[k]) - desired[k]) for k in range(len(mid))])
    worst = int(np.argmax(errors))
    if errors[worst] > MAX_PATH_ERROR:
        raise ConfigError(
            f"between the IK samples the frame '{frame}' leaves its path by "
            f"{errors[worst]:.3g} m at t = {mid[worst]:.4g} s (more than {MAX_PATH_ERROR:g} m); "
            f"give a smaller sample_period (now {sample_period:g} s)",
            "trajectory.sample_period",
            file,
        )
    return float(errors[worst])
