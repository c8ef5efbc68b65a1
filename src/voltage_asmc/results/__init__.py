"""What a run leaves: the :class:`Result`, its metrics and atomic writing. Figures
(:mod:`.figures`, matplotlib) and the animation (:mod:`.animation`, meshcat) are imported
from their own modules, so that a run without them does not load those libraries."""

from __future__ import annotations

from .atomic import atomic_dir, atomic_write_text
from .metrics import METRICS, compute_metrics
from .result import Result, load_result

__all__ = [
    "METRICS",
    "Result",
    "atomic_dir",
    "atomic_write_text",
    "compute_metrics",
    "load_result",
]
