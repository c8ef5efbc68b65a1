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
gains (:func:`~voltage_asmc.studies.engine.run_data`). Run ``i`` is grid point
``i // samples``, sample ``i % samples``.

Reproducibility: every random value is drawn up front, in the parent, from one
``numpy.random.Generator(PCG64(seed))``, key by key in sorted key order, all
samples of a key in one call (:mod:`voltage_asmc.studies.sweep_spec`, which reads and
checks the sweep file). The samples therefore depend only on the seed and the
``random:`` section (not on the YAML key order, the machine or the workers).

Engine (:mod:`voltage_asmc.studies.engine`): joblib process workers (``jobs``,
default all cores) or a Dask distributed cluster (``scheduler``), each given batches
of runs (``batch_size``, default automatic) that it advances together
(:mod:`voltage_asmc.studies.batch_runs`). A worker receives the base config as plain
data plus the runs' values, builds the robot itself and caches it per process; no
Pinocchio object crosses a process boundary. The parent writes one CSV row per finished run
(:mod:`voltage_asmc.studies.sweep_table`) and the summary at the end
(:mod:`voltage_asmc.studies.sweep_summary`, its figure :mod:`voltage_asmc.studies.sweep_figure`).
"""

from __future__ import annotations

import difflib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from ..controllers.gains import controller_type
from ..errors import ConfigError, VoltageAsmcError, option
from ..model.robot import Robot
from ..results.metrics import DEPRECATED, METRICS, REPORTED
from ..results.outputs import (
    OutputError,
    check_output,
    read_manifest,
    remove_leftovers,
)
from ..sim import config_from_dict
from .claim import claim_folder
from .engine import Task, cached_robot, cluster, run_data, run_tasks
from .sweep_spec import Distribution, Run, Sweep, draw_samples, load_sweep

__all__ = [
    "Distribution",
    "Run",
    "Sweep",
    "SweepInterrupted",
    "SweepOutcome",
    "draw_samples",
    "load_sweep",
    "run_data",
    "run_sweep",
]


class SweepInterrupted(VoltageAsmcError):
    """Ctrl-C during a sweep: the finished runs are kept (exit code 130)."""

    exit_code = 130

    def __init__(self) -> None:
        super().__init__(
            f"interrupted; the finished runs are in sweep.csv, continue with "
            f"{option('--resume', 'resume=True')}"
        )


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


def check_metric(metric: str) -> None:
    """Raise ConfigError (field ``--metric``) unless ``metric`` is a key of METRICS."""
    if metric not in METRICS:
        close = difflib.get_close_matches(metric, list(METRICS), n=1)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        raise ConfigError(
            f"unknown metric '{metric}'{hint} Allowed: {', '.join(REPORTED)} (deprecated, "
            f"for this release: {', '.join(DEPRECATED)})",
            option("--metric", "metric"),
        )


def run_sweep(
    sweep: str | Path | Sweep,
    out_dir: str | Path | None = None,
    *,
    jobs: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    keep_timeseries: bool = False,
    metric: str = "steady_rms_error",
    progress: Callable[[int, int], None] | None = None,
    retry_failed: bool = False,
    batch_size: int | None = None,
) -> SweepOutcome:
    """Run every run of a sweep not yet recorded in ``out_dir/sweep.csv``.

    Writes ``sweep.csv`` (one row per run, appended as runs finish, sorted by
    run id at the end), ``sweep.yaml`` (what the sweep was), ``summary.md``,
    ``summary.png``, ``report.html`` and, with ``keep_timeseries``, ``runs/<run id>/``.

    Args:
        jobs: local worker processes (default: all cores); ignored with ``scheduler``.
        scheduler: address of a Dask distributed scheduler, e.g. ``tcp://host:8786``.
        resume: skip the runs already in ``sweep.csv`` (else an existing one is an error).
        retry_failed: with ``resume``, run the runs recorded as failed again.
        metric: metric of the summary (a key of :data:`voltage_asmc.results.metrics.METRICS`).
        progress: ``progress(runs recorded, runs in the sweep)``.
        batch_size: runs advanced together in one process (default: chosen from the
            number of runs and workers; 1: each run alone, as ``simulate`` runs it).

    Raises:
        ConfigError: bad sweep file, base config, metric, or an out_dir that holds
            another sweep (or this one, without ``resume``).
    """
    check_metric(metric)
    if retry_failed and not resume:
        retry, res = option("--retry-failed", "retry_failed"), option("--resume", "resume")
        raise ConfigError(f"{retry} goes with {res} (it re-runs a sweep's failed runs)", retry)
    from ..errors import expect

    expect(sweep, (str, Path, Sweep), "run_sweep", "sweep", "a sweep file's path or a Sweep")
    if out_dir is not None:
        expect(out_dir, (str, Path), "run_sweep", "out_dir", "a folder path (str or Path) or None")
    sw = sweep if isinstance(sweep, Sweep) else load_sweep(sweep)
    out = Path(out_dir).resolve() if out_dir is not None else sw.default_out()
    _check_out(out)  # before anything runs
    # the base config must be valid by itself: it fixes the joints (the CSV columns)
    robot = cached_robot(config_from_dict(sw.base_data, sw.base))
    if batch_size is not None and batch_size < 1:
        name = option("--batch-size", "batch_size")
        raise ConfigError(f"{name} must be >= 1, got {batch_size}", name)
    engine = {"jobs": jobs, "batch_size": batch_size}
    with cluster(scheduler) as client:  # reach the cluster before anything is written
        how = (resume, retry_failed, keep_timeseries)
        return _run(sw, out, client, engine, how, metric, progress, robot)


def _tasks(sw: Sweep, out: Path, done: set[int], keep_timeseries: bool) -> list[Task]:
    """The tasks of the runs not yet recorded; ``runs/<id>/`` for their time series."""
    width = max(4, len(str(len(sw.runs) - 1)))
    return [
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


def _run(
    sw: Sweep,
    out: Path,
    client,
    engine: dict,
    how: tuple[bool, bool, bool],
    metric: str,
    progress: Callable[[int, int], None] | None,
    robot: Robot,
) -> SweepOutcome:
    from ..results.report import write_report
    from .sweep_figure import write_png
    from .sweep_summary import summarize, write_summary
    from .sweep_table import SweepTable, header, record_row

    joints, units = robot.names, [j.unit for j in robot.joints]
    columns = header(sw.keys, joints)
    out.mkdir(parents=True, exist_ok=True)
    resume, retry_failed, keep_timeseries = how  # --resume, --retry-failed, --keep-timeseries
    claim_folder(out, "sweep", sw.identity(), resume, "the same sweep file and base config")
    if resume:  # what a killed run left: half-written run folders, temporary files
        remove_leftovers(out)
        remove_leftovers(out / "runs")
    table = SweepTable.open(out / "sweep.csv", columns, resume=resume, retry_failed=retry_failed)
    done = table.recorded_ids()
    tasks = _tasks(sw, out, done, keep_timeseries)
    values = {run.run_id: run.values for run in sw.runs}
    total, count = len(sw.runs), len(done)
    if progress is not None:
        progress(count, total)
    try:
        for record in run_tasks(tasks, client=client, **engine) if tasks else ():
            table.append(record_row(record, values[record.run_id], sw.keys, columns))
            count += 1
            if progress is not None:
                progress(count, total)
    finally:
        table.close()
    rows = table.finish()  # sorted by run id, rewritten atomically
    stats = summarize(rows, sw.grid_keys, controller_type(sw.base_data), metric, joints)
    write_summary(out, stats, rows, sw, metric, joints, units)
    write_png(out / "summary.png", stats, metric, joints, units)
    write_report(out)
    ok = sum(r["status"] == "ok" for r in rows)
    return SweepOutcome(out, total, len(done), ok, len(rows) - ok, metric, joints, stats)


def _check_out(out: Path) -> None:
    """DIR may be new, empty or a previous sweep (``--resume`` decides, :func:`claim_folder`);
    never a file, a folder of other files or another kind of result."""
    check_output(out, "sweep", force=True)
    if out.is_dir() and any(out.iterdir()):
        found = read_manifest(out)
        kind = (found or {}).get("kind", "voltage-asmc")
        if kind != "sweep" and not (out / "sweep.yaml").is_file():
            raise OutputError(
                f"{out} holds a previous {kind} result, not a sweep; choose another "
                f"{option('--out', 'out_dir')}"
            )
