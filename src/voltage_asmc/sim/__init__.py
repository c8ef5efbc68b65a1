"""The closed loop: build a setup from a config, run the sampled loop, ``simulate``."""

from __future__ import annotations

from .simulator import Setup, build, run_loop, simulate

__all__ = [
    "Setup",
    "build",
    "run_loop",
    "simulate",
]
