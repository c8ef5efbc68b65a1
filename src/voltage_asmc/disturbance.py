"""External disturbance d [V] entering the voltage equation (3).

The paper's Fig. 3 shows "a pulse signal" without numbers; the project's
default is a 2 V rectangular pulse on every motor from t = 10 s to t = 12 s.
Every class maps time(s) t [s] to d of shape (n,) (scalar t) or (N, n).
"""

from __future__ import annotations

import numpy as np

from . import config as C
from .config import per_joint


class Disturbance:
    """d(t) = 0."""

    def __init__(self, n: int):
        self.n = n

    def __call__(self, t) -> np.ndarray:
        return np.zeros(np.shape(t) + (self.n,))


class Pulse(Disturbance):
    """amplitude for start <= t < start + width (repeated every ``period`` if set)."""

    def __init__(self, amplitude, start, width, period=None):
        self.amplitude, self.start, self.width = amplitude, start, width
        self.period = period
        super().__init__(len(amplitude))

    def __call__(self, t) -> np.ndarray:
        tau = np.subtract.outer(t, self.start)
        if self.period is not None:
            tau = np.where(tau >= 0, np.mod(tau, self.period), tau)
        on = (tau >= 0) & (tau < self.width)
        return np.where(on, self.amplitude, 0.0)


class Step(Disturbance):
    """amplitude for t >= start."""

    def __init__(self, amplitude, start):
        self.amplitude, self.start = amplitude, start
        super().__init__(len(amplitude))

    def __call__(self, t) -> np.ndarray:
        return np.where(np.subtract.outer(t, self.start) >= 0, self.amplitude, 0.0)


class Sine(Disturbance):
    """offset + amplitude sin(2 pi f (t - start) + phase) for t >= start."""

    def __init__(self, amplitude, frequency, phase, offset, start):
        self.amplitude, self.frequency, self.phase = amplitude, frequency, phase
        self.offset, self.start = offset, start
        super().__init__(len(amplitude))

    def __call__(self, t) -> np.ndarray:
        tau = np.subtract.outer(t, self.start)
        value = self.offset + self.amplitude * np.sin(2 * np.pi * self.frequency * tau + self.phase)
        return np.where(tau >= 0, value, 0.0)


def make_disturbance(cfg, n: int, file=None) -> Disturbance:
    """The disturbance of ``disturbance:`` with per-joint values checked."""

    def pj(name):
        return per_joint(getattr(cfg, name), n, f"disturbance.{name}", file=file)

    if isinstance(cfg, C.NoDisturbance):
        return Disturbance(n)
    if isinstance(cfg, C.PulseDisturbance):
        period = None if cfg.period is None else pj("period")
        return Pulse(pj("amplitude"), pj("start"), pj("width"), period)
    if isinstance(cfg, C.StepDisturbance):
        return Step(pj("amplitude"), pj("start"))
    if isinstance(cfg, C.SineDisturbance):
        return Sine(pj("amplitude"), pj("frequency"), pj("phase"), pj("offset"), pj("start"))
    raise TypeError(f"unknown disturbance config {cfg!r}")
