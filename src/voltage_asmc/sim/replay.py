"""Saved results again, without simulating: the animation of a result folder."""

from __future__ import annotations

from pathlib import Path

from ..model.robot import Robot
from ..results.animation import write_animation
from ..results.result import load_result
from .load import load_config


def reanimate(folder: str | Path, out_file: str | Path | None = None, fps: float = 30.0) -> Path:
    """Write the animation of a result folder again (default ``folder/animation.html``)
    at ``fps`` [1/s], with the robot of its ``config.yaml``; returns the file's path.

    Raises:
        ConfigError: not a result folder, or its config no longer loads.
    """
    folder = Path(folder)
    result = load_result(folder)
    robot = Robot.from_config(load_config(folder / "config.yaml"))
    target = out_file if out_file is not None else folder / "animation.html"
    return write_animation(result, target, robot, fps)
