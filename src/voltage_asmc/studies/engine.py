"""The run engine of every study: many runs of plain config data, in batches, serially,
on joblib processes or on a Dask cluster.

A :class:`Task` is one run (it is pickled): the config data, the dotted values
to apply to it (:func:`run_data`) and what to hand back (``returns``: the metric
columns, or also the whole :class:`Result`). A task may also carry a validated
:class:`Config` instead of data (run as it is, e.g. ``compare``'s per-controller
configs).
:func:`run_one` executes a task alone in whatever process it lands in and never
raises for a failing run: the failure becomes a :class:`RunRecord` with status
``failed`` and its reason, and the study goes on. :func:`run_tasks` runs a list, in
batches of runs advanced together (:mod:`.batch_runs`; ``batch_size=1``: each task
by :func:`run_one`):

* ``jobs=1``: here, in task order (the only path with per-sample progress);
* ``jobs>1``: joblib's (loky) worker processes, records as the batches finish; a
  worker that dies (killed, out of memory) costs only its batch (:mod:`.pool`);
* a Dask ``client`` (:func:`cluster`): the batches on a distributed cluster.

A worker builds the robot itself and keeps it per process and URDF version
(:func:`cached_robot`); no Pinocchio object crosses a process boundary. The same
task gives the same record on every path and for every batch size (the wall time
aside); with ``batch_size=1`` the record of :func:`run_one`, which agrees with it to
round-off (~1e-13 relative in the metrics).
"""

from __future__ import annotations

import copy
import copyreg
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from ..config import Config, apply_overrides
from ..controllers.gains import controller_type, switch_controller
from ..errors import ConfigError, MissingDependency, SimulationError, VoltageAsmcError
from ..results.metrics import METRICS
from ..sim import build, config_from_dict, simulate

if TYPE_CHECKING:
    from ..model.robot import Robot
    from ..results.result import Result

#: the dotted key that switches a run to another control law
CONTROLLER_TYPE = "controller.type"

#: per-sample progress of one run: (run id, samples done, samples total)
RunProgress = Callable[[int, int, int], None]


def run_data(base_data: dict, values: dict[str, Any], file: Path | None = None) -> dict:
    """The config data of one run: the base with the run's values applied.

    A run whose ``controller.type`` differs from the base's gets that
    controller's own gains, from the base's ``controllers.<type>`` block if it
    has one, else the controller's defaults (the paper's values): the base's
    gains belong to another control law. Other ``controller.*`` values apply
    on top.
    """
    data = copy.deepcopy(base_data)
    new_type = values.get(CONTROLLER_TYPE)
    if new_type is not None and new_type != controller_type(data):
        data = switch_controller(data, new_type)
    return apply_overrides(data, values, file)


def metric_column(metric: str, joint: str) -> str:
    """The column of one metric of one joint in the studies' tables: ``<metric>_<joint>``."""
    return f"{metric}_{joint}"


def metric_columns(joints: Iterable[str]) -> list[str]:
    """Every metric of :data:`METRICS` for every joint, metric-major."""
    joints = list(joints)
    return [metric_column(m, j) for m in METRICS for j in joints]


def one_line(text: object) -> str:
    """A message as one line (a CSV cell, a record): whitespace runs become one space."""
    return " ".join(str(text).split())


@dataclass(frozen=True)
class Task:
    """One run (it is pickled to reach a worker: plain data and pydantic models only).

    Attributes:
        run_id: The run's number in its study (records carry it back).
        data: Config data, as read from YAML; or a validated Config, run as it is.
        source: The file ``data`` came from (relative paths, messages), or ``None``.
        values: Dotted key -> value applied to ``data`` by :func:`run_data`.
        keep_dir: Also save the run's result folder there.
        returns: ``"metrics"``: the metric columns; ``"result"``: also the Result.
    """

    run_id: int
    data: dict | Config
    source: str | None = None
    values: dict[str, Any] = field(default_factory=dict)
    keep_dir: str | None = None
    returns: Literal["metrics", "result"] = "metrics"

    def __post_init__(self) -> None:
        if isinstance(self.data, Config) and self.values:
            raise ValueError("a task with a validated Config takes no values")

    def config(self) -> Config:
        """The run's validated config (raises ConfigError for a bad value)."""
        if isinstance(self.data, Config):
            return self.data
        source = None if self.source is None else Path(self.source)
        return config_from_dict(run_data(self.data, self.values, source), self.source)


@dataclass
class RunRecord:
    """What one run gave: ok with its metrics, or failed with the reason.

    Attributes:
        metrics: :func:`metric_column` -> value [the metric's unit].
        wall_time_s: Wall-clock time of the run [s] (NaN if its worker died).
        result: The Result, for a task with ``returns="result"`` that ran.
        exception: The failure itself when it was one of the package's errors.
    """

    run_id: int
    status: Literal["ok", "failed"]
    error: str
    metrics: dict[str, float]
    wall_time_s: float
    result: Result | None = None
    exception: VoltageAsmcError | None = None

    @property
    def ok(self) -> bool:
        return self.status == "ok"


def _reduce_simulation_error(exc: SimulationError):
    # SimulationError(message, time, joint): default exception pickling would call
    # it with the message alone, so a record of a diverged run could not leave its worker
    return SimulationError, (str(exc), exc.time, exc.joint)


copyreg.pickle(SimulationError, _reduce_simulation_error)


# ----------------------------------------------------------------- one run (in a worker)

_ROBOTS: dict[tuple, Robot] = {}
_ROBOTS_LOCK = threading.Lock()


def cached_robot(cfg: Config) -> Robot:
    """The config's robot, built once per process (and per URDF file version)."""
    from ..model.robot import Robot

    rc = cfg.robot
    if rc.urdf is not None:
        path = cfg.resolve_path(rc.urdf)
        stat = path.stat() if path.is_file() else None
        source: tuple = (str(path), stat and stat.st_mtime_ns, stat and stat.st_size)
    else:
        source = ("example-robot-data", rc.example_robot_data)
    key = (
        source,
        None if rc.joints is None else tuple(rc.joints),
        tuple(sorted(rc.locked.items())),
    )
    with _ROBOTS_LOCK:
        robot = _ROBOTS.get(key)
    if robot is None:
        robot = Robot.from_config(cfg)
        with _ROBOTS_LOCK:
            _ROBOTS[key] = robot
    return robot


def run_one(task: Task, progress: Callable[[int, int], None] | None = None) -> RunRecord:
    """Build and simulate one task; never raises for a failing run.

    ``progress(done, total)`` is handed to the simulation (samples of the run).
    """
    start = time.perf_counter()
    try:
        cfg = task.config()
        result = simulate(build(cfg, robot=cached_robot(cfg)), progress=progress)
        return finished(task, result.metrics, result, time.perf_counter() - start)
    except Exception as exc:  # a diverging run, a bad value: recorded, the study goes on
        return failed(task, exc, time.perf_counter() - start)


def finished(task: Task, metrics: dict, result: Result | None, wall: float) -> RunRecord:
    """The record of a run that ended: its metric columns (from ``metrics.json``'s
    content ``metrics``); its result folder saved if the task asks (a failure to save
    fails the run). ``wall``: the run's wall time so far [s]."""
    start = time.perf_counter()
    columns: dict[str, float] = {}
    try:
        for name in METRICS:
            for joint, value in zip(metrics["joint_names"], metrics[name], strict=True):
                columns[metric_column(name, joint)] = value
        if task.keep_dir is not None:
            result.save(Path(task.keep_dir))
    except Exception as exc:
        return failed(task, exc, wall + time.perf_counter() - start)
    keep = result if task.returns == "result" else None
    wall += time.perf_counter() - start
    return RunRecord(task.run_id, "ok", "", columns, wall, keep, None)


def failed(task: Task, exc: Exception, wall: float) -> RunRecord:
    """The record of a run that failed with ``exc`` after ``wall`` seconds: the
    package's errors say why in their own words, anything else with its type."""
    if isinstance(exc, VoltageAsmcError):
        return RunRecord(task.run_id, "failed", str(exc), {}, wall, None, exc)
    return RunRecord(task.run_id, "failed", f"{type(exc).__name__}: {exc}", {}, wall)


# ----------------------------------------------------------------- local processes


def _cores() -> int:
    """Usable cores (joblib counts CPU quotas and affinity, unlike os.cpu_count)."""
    from joblib import cpu_count

    return cpu_count()


def _serial(tasks: list[Task], progress: RunProgress | None) -> Iterator[RunRecord]:
    for task in tasks:
        if progress is None:
            yield run_one(task)
            continue

        def report(done: int, total: int, _id: int = task.run_id) -> None:
            progress(_id, done, total)

        yield run_one(task, report)


def _serial_batches(batches: list, progress: RunProgress | None) -> Iterator[RunRecord]:
    from .batch_runs import run_batch_tasks

    for batch in batches:
        yield from run_batch_tasks(batch.tasks, progress)


def _process_batches(batches: list, jobs: int) -> Iterator[RunRecord]:
    from .batch_runs import batch_died, run_batch
    from .pool import processes

    for records in processes(batches, jobs, run_batch, batch_died):
        yield from records


# ----------------------------------------------------------------- a Dask cluster


def connect(address: str):
    """A Dask distributed client of the scheduler at ``address`` (raises ConfigError)."""
    try:
        from dask.distributed import Client
    except ImportError:
        raise MissingDependency("--scheduler", "Dask", "dask") from None
    try:
        return Client(address, timeout="10s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise ConfigError(
            f"cannot reach the Dask scheduler at {address!r}: {exc}", "--scheduler"
        ) from None


@contextmanager
def cluster(scheduler: str | None) -> Iterator[Any]:
    """The Dask client of ``scheduler`` for the block (``None`` without one), closed after.

    It connects on entry, so an unreachable cluster fails before anything is written.
    """
    client = connect(scheduler) if scheduler else None
    try:
        yield client
    finally:
        if client is not None:
            client.close()


def _dask(tasks: list[Task], client) -> Iterator[RunRecord]:
    from dask.distributed import as_completed

    futures = client.map(run_one, tasks, pure=False)
    ids = {f.key: t.run_id for f, t in zip(futures, tasks, strict=True)}
    for fut in as_completed(futures):
        try:
            yield fut.result()
        except Exception as exc:  # the worker itself died (killed, out of memory)
            error = f"Dask worker failed: {type(exc).__name__}: {exc}"
            yield RunRecord(ids[fut.key], "failed", error, {}, float("nan"))
        fut.release()


def _dask_batches(batches: list, client) -> Iterator[RunRecord]:
    from dask.distributed import as_completed

    from .batch_runs import run_batch

    futures = client.map(run_batch, batches, pure=False)
    members = {f.key: b for f, b in zip(futures, batches, strict=True)}
    for fut in as_completed(futures):
        try:
            yield from fut.result()
        except Exception as exc:  # the worker itself died (killed, out of memory)
            error = f"Dask worker failed: {type(exc).__name__}: {exc}"
            for t in members[fut.key].tasks:
                yield RunRecord(t.run_id, "failed", error, {}, float("nan"))
        fut.release()


def run_tasks(
    tasks: list[Task],
    jobs: int | None = None,
    client=None,
    progress: RunProgress | None = None,
    batch_size: int | None = None,
) -> Iterator[RunRecord]:
    """Run tasks: on a Dask ``client`` if given, else on ``jobs`` local processes
    (default: all cores; 1 runs them here). Yields one :class:`RunRecord` per task as
    the runs finish (any order with more than one worker).

    Runs go in batches (:mod:`.batch_runs`: one joblib or Dask task each, many closed
    loops advanced together in one process) of ``batch_size`` runs (default: chosen
    from the number of runs and workers); ``batch_size=1`` runs each task alone on
    the serial loop (:func:`run_one`, the very numbers of ``simulate``).

    ``progress(run_id, done, total)`` reports the samples of each run; only the
    serial path (``jobs=1``, no client) calls it.
    """
    if not tasks:
        return iter(())
    if batch_size is not None and batch_size < 1:
        raise ValueError(f"batch_size must be >= 1, got {batch_size}")
    workers = max(1, min(jobs or _cores(), len(tasks)))
    if batch_size == 1:
        if client is not None:
            return _dask(tasks, client)
        if workers == 1:
            return _serial(tasks, progress)
        from .pool import processes

        return processes(tasks, workers, run_one, worker_died)
    from .batch_runs import plan

    if client is not None:
        threads = sum(client.nthreads().values()) or 1  # the cluster's workers
        return _dask_batches(plan(tasks, threads, batch_size), client)
    batches = plan(tasks, workers, batch_size)
    if workers == 1 or len(batches) == 1:
        return _serial_batches(batches, progress)
    return _process_batches(batches, workers)


def worker_died(task: Task, reason: str) -> RunRecord:
    """The record of a run whose worker process died under it (twice)."""
    return RunRecord(task.run_id, "failed", reason, {}, float("nan"))
