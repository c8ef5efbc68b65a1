"""The closed loop: the complete config check, build a setup from a config, run the
sampled loop, ``simulate``."""

from __future__ import annotations

from .load import check_config, config_from_dict, load_config, resolved_dict
from .simulator import Setup, build, run_loop, simulate

__all__ = [
    "Setup",
    "build",
    "check_config",
    "config_from_dict",
    "load_config",
    "resolved_dict",
    "run_loop",
    "simulate",
]
