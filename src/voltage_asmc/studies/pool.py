"""Runs on local worker processes (joblib's loky executor) that survive a dying worker.

A worker process may die in the middle of a run: killed (SIGKILL, the OOM killer) or
crashed in native code. loky then fails every run in flight. This module keeps at most
one run per worker in flight, so that the runs a death interrupted are known; it runs
each of them again alone in a fresh process, and the one that kills its process again
is recorded as failed, with the reason, while the study goes on.

Workers exit by themselves when the study that started them is gone (a daemon thread
watches the parent's pid): loky's workers of a killed parent would work on otherwise.
"""

from __future__ import annotations

import os
import threading
import time
from collections import deque
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, wait
from typing import Any

#: one run in a worker: task -> record (module level, so that workers import it)
Run = Callable[[Any], Any]
#: the record of a task whose worker died twice: (task, reason) -> record
Failed = Callable[[Any, str], Any]

_WATCHDOG: threading.Thread | None = None


def _exit_with_parent(parent_pid: int) -> None:
    """In a pool worker: exit as soon as the study that started it is gone."""
    global _WATCHDOG
    if _WATCHDOG is not None or os.getpid() == parent_pid:
        return

    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(0.2)
        os._exit(1)

    _WATCHDOG = threading.Thread(target=watch, name="voltage-asmc-parent-watch", daemon=True)
    _WATCHDOG.start()


def pool_run(run: Run, task: Any, parent_pid: int) -> Any:
    """``run(task)`` in a worker process that exits with its parent."""
    _exit_with_parent(parent_pid)
    return run(task)


def _executor(workers: int):
    from joblib.externals.loky import get_reusable_executor

    # a broken executor (a dead worker) is replaced by a fresh one here
    return get_reusable_executor(max_workers=workers, timeout=60)


#: how long the runs in flight get to settle once the pool broke [s]
_SETTLE_S = 10.0


def _died(exc: BaseException) -> bool:
    from concurrent.futures.process import BrokenProcessPool

    return isinstance(exc, BrokenProcessPool)


def _alone(run: Run, task: Any, failed: Failed) -> Any:
    """Run a task whose worker died once again, alone in a fresh process; a second
    death is its own: the run is recorded as failed with the reason."""
    from joblib.externals.loky import ProcessPoolExecutor

    try:
        with ProcessPoolExecutor(max_workers=1) as alone:
            return alone.submit(pool_run, run, task, os.getpid()).result()
    except Exception as exc:
        if not _died(exc):
            raise
        reason = " ".join(str(exc).split())
        return failed(
            task,
            f"its worker process died during the run (killed, e.g. out of memory, or crashed): "
            f"{reason}",
        )


def processes(tasks: list, jobs: int, run: Run, failed: Failed) -> Iterator[Any]:
    """``run(task)`` for each task on ``jobs`` worker processes; yield each record as
    its run ends (``failed(task, reason)`` for a task whose worker died twice).

    At most ``jobs`` runs are in flight; when a worker dies, the runs in flight are run
    again one by one (:func:`_alone`), and the others go on on a fresh pool.
    """
    pending = deque(tasks)
    running: dict[Future, Any] = {}
    while pending or running:
        executor = _executor(jobs)
        while pending and len(running) < jobs:
            task = pending.popleft()
            running[executor.submit(pool_run, run, task, os.getpid())] = task
        finished, _ = wait(list(running), return_when=FIRST_COMPLETED)
        suspects = []
        for future in finished:
            task = running.pop(future)
            try:
                yield future.result()
            except Exception as exc:
                if not _died(exc):
                    raise
                suspects.append(task)
        if suspects:  # the pool is broken: the runs still in flight are lost with it
            wait(list(running), timeout=_SETTLE_S)
            for future, task in list(running.items()):
                del running[future]
                if future.done() and not future.cancelled() and future.exception() is None:
                    yield future.result()  # it finished before the pool broke
                else:
                    future.cancel()
                    suspects.append(task)
            for task in sorted(suspects, key=lambda t: t.run_id):
                yield _alone(run, task, failed)
