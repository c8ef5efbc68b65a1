"""``simulate``: build (if needed), run the loop, compute the metrics, make the Result.

This is the one place where a run's ``metrics.json`` content is made: the metrics of
:mod:`voltage_asmc.results.metrics` and the run facts (joint names and units,
controller, wall time, RK4 steps), whether the run comes from the API, the CLI or a
study.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from ..config import Config
from ..errors import SimulationError
from ..results.metrics import compute_metrics
from ..results.result import Result
from ..results.signals import result_units
from .load import resolved_dict
from .loop import Progress, run_loop
from .options import LoopOptions
from .setup import Setup, build


def run_setup(
    setup: Setup, progress: Progress | None = None
) -> tuple[np.ndarray, dict[str, np.ndarray], int]:
    """:func:`~voltage_asmc.sim.loop.run_loop` on a built setup with its config's
    ``simulation:`` options; (t [s], signals, rk4_steps)."""
    return run_loop(
        setup.plant,
        setup.controller,
        setup.trajectory,
        setup.disturbance,
        setup.motors.U_max,
        setup.x0,
        LoopOptions.from_config(setup.config.simulation, setup.robot.names),
        sensors=setup.sensors,
        events=setup.events,
        progress=progress,
    )


def run_metrics(
    setup: Setup, t: np.ndarray, signals: dict[str, np.ndarray], steps: int, wall: float
) -> dict[str, Any]:
    """The content of ``metrics.json``: per-joint metrics, then the run facts."""
    metrics: dict[str, Any] = compute_metrics(
        t,
        signals["q"],
        signals["q_d"],
        signals["U"],
        signals["U_cmd"],
        setup.motors.U_max,
        setup.config.metrics.steady_after,
    )
    metrics.update(
        joint_names=setup.robot.names,
        controller=setup.controller.name,
        wall_time_s=wall,
        steps=steps,
        joint_units=[j.unit for j in setup.robot.joints],
    )
    return metrics


def simulate(config: Config | Setup, progress: Progress | None = None) -> Result:
    """Run the config's closed loop; return a :class:`Result` with metrics.

    ``progress(k, N)`` is called about 200 times during the run.

    Raises:
        ConfigError: the config cannot be built (bad robot, lengths, limits).
        SimulationError: the run diverged (says when and in which joint).
    """
    setup = config if isinstance(config, Setup) else build(config)
    cfg = setup.config
    setup.controller.reset()
    start = time.perf_counter()
    try:
        t, signals, steps = run_setup(setup, progress)
    except SimulationError as exc:
        if cfg.source is None:
            raise
        raise SimulationError(f"{cfg.source}: {exc}", exc.time, exc.joint) from None
    wall = time.perf_counter() - start
    q_units = [j.unit for j in setup.robot.joints]
    return Result(
        t=t,
        signals=signals,
        units=result_units(signals, q_units, setup.plant.extra, setup.controller.logged),
        joint_names=setup.robot.names,
        joint_types=[j.type for j in setup.robot.joints],
        controller=setup.controller.name,
        config=resolved_dict(cfg),
        metrics=run_metrics(setup, t, signals, steps, wall),
    )
