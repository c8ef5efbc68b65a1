"""Sweeps and Monte Carlo studies: many runs of one base config, in parallel.

A sweep file (YAML) names a base config and the values to vary::

    base: scara.yaml                  # relative to the sweep file
    out: ../results/my-sweep          # optional (default results/<sweep name>)
    grid:                             # every combination, first key slowest
      disturbance.amplitude: [0, 2, 5]
      controller.type: [asmc, dsmc]
    random:                           # `samples` draws, the same at every grid point
      samples: 100
      seed: 1
      plant.mass_scale: {uniform: [0.8, 1.2], size: 3}   # size: a list of 3 draws
      motors.Km: {normal: [0.26, 0.013]}
      motors.R: {uniform: [0.9, 1.1], size: 3, relative: true}  # x the base's value
      trajectory.amplitude: {choice: [0.4, 0.6]}

Keys are dotted config keys, applied to the base with
:func:`~voltage_asmc.config.apply_overrides` (as ``--set`` does), except that a
run with another ``controller.type`` than the base gets that controller's own
gains (:func:`run_data`). Run ``i`` is grid point ``i // samples``, sample
``i % samples``.

Reproducibility: every random value is drawn up front, in the parent, from one
``numpy.random.Generator(PCG64(seed))``, key by key in sorted key order, all
samples of a key in one call (:mod:`voltage_asmc.studies.sweep_spec`, which reads and
checks the sweep file). The samples therefore depend only on the seed and the
``random:`` section (not on the YAML key order, the machine or the workers).

Engine: joblib process workers (``jobs``, default all cores) or a Dask
distributed cluster (``scheduler``). A worker receives the base config as plain
data plus the run's values, builds the robot itself and caches it per process;
no Pinocchio object crosses a process boundary. The parent writes one CSV row
per finished run (:mod:`voltage_asmc.studies.sweep_table`) and the summary at the end
(:mod:`voltage_asmc.studies.sweep_summary`).
"""

from __future__ import annotations

import copy
import difflib
import json
import os
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from ..config import Config, apply_overrides
from ..controllers.gains import controller_type, switch_controller
from ..errors import ConfigError, VoltageAsmcError
from ..model.robot import Robot
from ..results.atomic import atomic_write_text
from ..results.metrics import METRICS
from ..sim.load import config_from_dict
from .sweep_spec import CONTROLLER_TYPE, Distribution, Run, Sweep, draw_samples, load_sweep

__all__ = [
    "Distribution",
    "Run",
    "Sweep",
    "SweepInterrupted",
    "SweepOutcome",
    "draw_samples",
    "load_sweep",
    "run_data",
    "run_one",
    "run_sweep",
    "run_tasks",
]


class SweepInterrupted(VoltageAsmcError):
    """Ctrl-C during a sweep: the finished runs are kept (exit code 130)."""

    exit_code = 130

    def __init__(self) -> None:
        super().__init__("interrupted; the finished runs are in sweep.csv, continue with --resume")


# ----------------------------------------------------------------- one run (in a worker)


def run_data(base_data: dict, values: dict[str, Any], file: Path | None = None) -> dict:
    """The config data of one run: the base with the run's values applied.

    A run whose ``controller.type`` differs from the base's gets that
    controller's own gains, from the base's ``controllers.<type>`` block if it
    has one, else the controller's defaults (the paper's values): the base's
    gains belong to another control law. Other swept ``controller.*`` keys apply
    on top.
    """
    data = copy.deepcopy(base_data)
    new_type = values.get(CONTROLLER_TYPE)
    if new_type is not None and new_type != controller_type(data):
        data = switch_controller(data, new_type)
    return apply_overrides(data, values, file)


@dataclass(frozen=True)
class Task:
    """What a worker needs for one run (plain data only: it is pickled)."""

    run_id: int
    base_data: dict
    base: str
    values: dict[str, Any]
    keep_dir: str | None = None


_ROBOTS: dict[tuple, Robot] = {}
_ROBOTS_LOCK = threading.Lock()


def cached_robot(cfg: Config) -> Robot:
    """The config's robot, built once per process (and per URDF file version)."""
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


def run_one(task: Task) -> dict[str, Any]:
    """Build and simulate one run; never raises for a failing run.

    Returns {run_id, status ('ok' | 'failed'), error, metrics: {column: value},
    wall_time_s} where metric columns are ``<metric>_<joint name>``.
    """
    from ..sim import build, simulate

    start = time.perf_counter()
    metrics: dict[str, float] = {}
    status, error = "ok", ""
    try:
        data = run_data(task.base_data, task.values, Path(task.base))
        cfg = config_from_dict(data, task.base)
        result = simulate(build(cfg, robot=cached_robot(cfg)))
        for name in METRICS:
            for joint, value in zip(result.joint_names, result.metrics[name], strict=True):
                metrics[f"{name}_{joint}"] = value
        if task.keep_dir is not None:
            result.save(Path(task.keep_dir))
    except VoltageAsmcError as exc:  # a diverging run, a bad value: recorded, the sweep goes on
        status, error = "failed", str(exc)
    except Exception as exc:  # anything else in one run must not stop the others either
        status, error = "failed", f"{type(exc).__name__}: {exc}"
    return {
        "run_id": task.run_id,
        "status": status,
        "error": error,
        "metrics": metrics,
        "wall_time_s": time.perf_counter() - start,
    }


# ----------------------------------------------------------------- engines

_WATCHDOG: threading.Thread | None = None


def _exit_with_parent(parent_pid: int) -> None:
    """In a pool worker: exit as soon as the sweep that started it is gone.

    joblib's (loky) workers of a killed parent neither die nor stop working
    through their queue; a daemon thread that watches the parent pid ends them.
    """
    global _WATCHDOG
    if _WATCHDOG is not None or os.getpid() == parent_pid:
        return

    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(0.2)
        os._exit(1)

    _WATCHDOG = threading.Thread(target=watch, name="voltage-asmc-parent-watch", daemon=True)
    _WATCHDOG.start()


def _pool_run(task: Task, parent_pid: int) -> dict[str, Any]:
    _exit_with_parent(parent_pid)
    return run_one(task)


def _cores() -> int:
    """Usable cores (joblib counts CPU quotas and affinity, unlike os.cpu_count)."""
    from joblib import cpu_count

    return cpu_count()


def _local(tasks: list[Task], jobs: int) -> Iterator[dict]:
    if jobs == 1:
        for task in tasks:
            yield run_one(task)
        return
    from joblib import Parallel, delayed

    # one task per dispatch so that each row is written as soon as its run ends
    parallel = Parallel(n_jobs=jobs, backend="loky", batch_size=1, return_as="generator_unordered")
    yield from parallel(delayed(_pool_run)(task, os.getpid()) for task in tasks)


def connect(address: str):
    """A Dask distributed client of the scheduler at ``address`` (raises ConfigError)."""
    try:
        from dask.distributed import Client
    except ImportError:
        raise ConfigError(
            "--scheduler needs Dask: pip install 'voltage-asmc[dask]'", "--scheduler"
        ) from None
    try:
        return Client(address, timeout="10s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise ConfigError(
            f"cannot reach the Dask scheduler at {address!r}: {exc}", "--scheduler"
        ) from None


def _dask(tasks: list[Task], client) -> Iterator[dict]:
    from dask.distributed import as_completed

    futures = client.map(run_one, tasks, pure=False)
    ids = {f.key: t.run_id for f, t in zip(futures, tasks, strict=True)}
    for fut in as_completed(futures):
        try:
            yield fut.result()
        except Exception as exc:  # the worker itself died (killed, out of memory)
            yield {
                "run_id": ids[fut.key],
                "status": "failed",
                "error": f"Dask worker failed: {type(exc).__name__}: {exc}",
                "metrics": {},
                "wall_time_s": float("nan"),
            }
        fut.release()


def run_tasks(tasks: list[Task], jobs: int | None = None, client=None) -> Iterator[dict]:
    """Run tasks on the sweep engine: a Dask ``client`` if given, else ``jobs`` local
    processes (default: all cores; 1 runs them here, in order). Yields the
    :func:`run_one` results as runs finish (any order with more than one worker)."""
    if client is not None:
        return _dask(tasks, client)
    return _local(tasks, max(1, min(jobs or _cores(), len(tasks))))


# ----------------------------------------------------------------- the sweep


@dataclass
class SweepOutcome:
    """What :func:`run_sweep` did."""

    out_dir: Path
    total: int
    skipped: int  # already recorded (resume)
    ok: int
    failed: int
    metric: str
    joints: list[str]
    summary: list = field(default_factory=list)  # sweep_summary.GroupStats


def run_sweep(
    sweep: str | Path | Sweep,
    out_dir: str | Path | None = None,
    *,
    jobs: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    keep_timeseries: bool = False,
    metric: str = "rms_error_steady",
    progress: Callable[[int, int], None] | None = None,
) -> SweepOutcome:
    """Run every run of a sweep not yet recorded in ``out_dir/sweep.csv``.

    Writes ``sweep.csv`` (one row per run, appended as runs finish, sorted by
    run id at the end), ``sweep.yaml`` (what the sweep was), ``summary.md``,
    ``summary.png`` and, with ``keep_timeseries``, ``runs/<run id>/``.

    Args:
        jobs: local worker processes (default: all cores); ignored with ``scheduler``.
        scheduler: address of a Dask distributed scheduler, e.g. ``tcp://host:8786``.
        resume: skip the runs already in ``sweep.csv`` (else an existing one is an error).
        metric: metric of the summary (a key of :data:`voltage_asmc.results.metrics.METRICS`).

    Raises:
        ConfigError: bad sweep file, base config, metric, or an out_dir that holds
            another sweep (or this one, without ``resume``).
    """
    if metric not in METRICS:
        close = difflib.get_close_matches(metric, list(METRICS), n=1)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        raise ConfigError(
            f"unknown metric '{metric}'{hint} Allowed: {', '.join(METRICS)}", "--metric"
        )
    sw = sweep if isinstance(sweep, Sweep) else load_sweep(sweep)
    out = Path(out_dir).resolve() if out_dir is not None else sw.default_out()
    # the base config must be valid by itself: it fixes the joints (the CSV columns)
    base_cfg = config_from_dict(sw.base_data, sw.base)
    robot = cached_robot(base_cfg)
    # reach the cluster before anything is written
    client = connect(scheduler) if scheduler else None
    try:
        return _run(sw, out, client, jobs, resume, keep_timeseries, metric, progress, robot)
    finally:
        if client is not None:
            client.close()


def _run(
    sw: Sweep,
    out: Path,
    client,
    jobs: int | None,
    resume: bool,
    keep_timeseries: bool,
    metric: str,
    progress: Callable[[int, int], None] | None,
    robot: Robot,
) -> SweepOutcome:
    from .sweep_summary import summarize, write_summary
    from .sweep_table import SweepTable

    joints, units = robot.names, [j.unit for j in robot.joints]
    header = (
        ["run_id", *sw.keys]
        + [f"{m}_{j}" for m in METRICS for j in joints]
        + ["status", "error", "wall_time_s"]
    )
    out.mkdir(parents=True, exist_ok=True)
    _claim(out, sw, resume)
    table = SweepTable.open(out / "sweep.csv", header, resume=resume)
    done = table.recorded_ids()
    width = max(4, len(str(len(sw.runs) - 1)))
    tasks = [
        Task(
            run.run_id,
            sw.base_data,
            str(sw.base),
            run.values,
            str(out / "runs" / f"{run.run_id:0{width}d}") if keep_timeseries else None,
        )
        for run in sw.runs
        if run.run_id not in done
    ]
    values = {run.run_id: run.values for run in sw.runs}
    total, count = len(sw.runs), len(done)
    if progress is not None:
        progress(count, total)
    if tasks:
        engine = run_tasks(tasks, jobs, client)
        try:
            for res in engine:
                table.append(_row(res, values[res["run_id"]], sw.keys, header))
                count += 1
                if progress is not None:
                    progress(count, total)
        finally:
            table.close()
    else:
        table.close()
    rows = table.finish()  # sorted by run id, rewritten atomically
    controller = controller_type(sw.base_data)
    stats = summarize(rows, sw.grid_keys, controller, metric, joints)
    write_summary(out, stats, rows, sw, metric, joints, units)
    ok = sum(r["status"] == "ok" for r in rows)
    return SweepOutcome(out, total, len(done), ok, len(rows) - ok, metric, joints, stats)


def cell(value: Any) -> str:
    """A swept value as CSV text: strings as they are, anything else as JSON."""
    return value if isinstance(value, str) else json.dumps(value)


def _row(res: dict, values: dict[str, Any], keys: list[str], header: list[str]) -> list[str]:
    row = {"run_id": str(res["run_id"]), **{k: cell(values[k]) for k in keys}}
    row.update({k: repr(float(v)) for k, v in res["metrics"].items()})
    # one line per record: a message never breaks a row
    row["status"] = res["status"]
    row["error"] = " ".join(str(res["error"]).split())
    row["wall_time_s"] = f"{res['wall_time_s']:.4f}"
    return [row.get(col, "") for col in header]


def _claim(out: Path, sw: Sweep, resume: bool) -> None:
    """Write DIR/sweep.yaml, or check that DIR holds this very sweep."""
    marker = out / "sweep.yaml"
    ident = sw.identity()
    if marker.is_file():
        old = yaml.safe_load(marker.read_text())
        if not resume:
            raise ConfigError(
                f"{out} already holds a sweep; pass --resume to finish it, or choose another --out",
                "--out",
            )
        if old != ident:
            changed = sorted(k for k in ident if (old or {}).get(k) != ident[k])
            raise ConfigError(
                f"{out} holds a different sweep (changed: {', '.join(changed)}); "
                f"--resume needs the same sweep file and base config, or choose another --out",
                "--out",
            )
        return
    atomic_write_text(marker, yaml.safe_dump(ident, sort_keys=False))
