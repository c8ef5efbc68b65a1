"""Peak memory [bytes] that one call allocates (tracemalloc), for the documented
no-allocation contracts of the per-sample paths. Use arrays far larger than numpy's
fixed-size ufunc buffers (8192 elements), so that one array more or less is plain."""

from __future__ import annotations

import tracemalloc
from collections.abc import Callable


def peak_allocation(call: Callable[[], object]) -> int:
    """The peak of traced memory above its level before ``call()`` (called once before,
    untraced, so that caches and lazy imports are not counted)."""
    call()
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        call()
        return tracemalloc.get_traced_memory()[1] - base
    finally:
        tracemalloc.stop()
