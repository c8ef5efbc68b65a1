"""How the sampled loop runs: its times, its guard, what it logs (one frozen object)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ..config import SimulationConfig


@dataclass(frozen=True)
class LoopOptions:
    """The options of :func:`~voltage_asmc.sim.loop.run_loop`.

    Attributes:
        duration: T [s]; the control samples are t_k = k Ts, k = 0..floor(T / Ts).
        control_period: Ts [s], the controller's sampling period (zero-order hold).
        step: The RK4 step [s]; Ts / step is rounded to a whole number of steps.
        max_speed: Divergence guard on |q_dot| [rad/s or m/s].
        log_every: Keep every k-th control sample in the log (and the last one).
        delay_samples: D >= 0; the command of t_k is applied on [t_{k+D}, t_{k+D+1})
            (Remark 1), zero before the first one arrives.
        joint_names: Names for messages (default joint1, joint2, ...).
    """

    duration: float
    control_period: float
    step: float
    max_speed: float = 1e3
    log_every: int = 1
    delay_samples: int = 0
    joint_names: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        for name in ("duration", "control_period", "step", "max_speed"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)!r}")
        if int(self.log_every) != self.log_every or self.log_every < 1:
            raise ValueError(f"log_every must be a positive integer, got {self.log_every!r}")
        if int(self.delay_samples) != self.delay_samples or self.delay_samples < 0:
            raise ValueError(
                f"delay_samples must be a non-negative integer, got {self.delay_samples!r}"
            )
        if self.joint_names is not None:
            object.__setattr__(self, "joint_names", tuple(self.joint_names))

    @classmethod
    def from_config(
        cls, sim: SimulationConfig, joint_names: list[str] | tuple[str, ...] | None = None
    ) -> LoopOptions:
        """The options of a config's ``simulation:`` section."""
        return cls(
            duration=sim.duration,
            control_period=sim.control_period,
            step=sim.step,
            max_speed=sim.max_speed,
            log_every=sim.log_every,
            delay_samples=sim.delay_samples,
            joint_names=None if joint_names is None else tuple(joint_names),
        )

    @property
    def samples(self) -> int:
        """N: the number of control periods (samples k = 0..N)."""
        return int(math.floor(self.duration / self.control_period + 1e-9))

    @property
    def substeps(self) -> int:
        """RK4 steps per control period."""
        return int(round(self.control_period / self.step))

    def names(self, n: int) -> list[str]:
        """The joint names, or joint1..joint<n>."""
        return list(self.joint_names) if self.joint_names else [f"joint{i + 1}" for i in range(n)]

    def logged_samples(self) -> np.ndarray:
        """The control samples kept in the log: 0, log_every, 2 log_every, ... and N."""
        N = self.samples
        logged = np.arange(0, N + 1, int(self.log_every))
        if logged[-1] != N:
            logged = np.append(logged, N)
        return logged
