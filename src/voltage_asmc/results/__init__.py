"""What a run leaves: the :class:`Result`, its metrics, the registry of signal names and
units (:mod:`.signals`) and atomic writing. Figures (:mod:`.figures`, matplotlib) and the
animation (:mod:`.animation`, meshcat) are imported from their own modules, so that a run
without them does not load those libraries."""

from __future__ import annotations

from .atomic import atomic_dir, atomic_file, atomic_write_bytes, atomic_write_text
from .metrics import METRICS, compute_metrics, metric_units
from .result import Result, load_result
from .signals import SIGNALS, Signal, joint_units, reserved_names, result_units

__all__ = [
    "METRICS",
    "SIGNALS",
    "Result",
    "Signal",
    "atomic_dir",
    "atomic_file",
    "atomic_write_bytes",
    "atomic_write_text",
    "compute_metrics",
    "joint_units",
    "load_result",
    "metric_units",
    "reserved_names",
    "result_units",
]
