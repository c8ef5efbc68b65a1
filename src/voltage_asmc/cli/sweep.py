"""``voltage-asmc sweep``: a grid / Monte Carlo sweep and its summary."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .checks import StrictOption, check_study
from .console import err, out, print_wide
from .options import BatchSizeOption, SchedulerOption, SetOption, WorkersOption

_Resume = Annotated[
    bool, typer.Option("--resume", metavar="", help="Skip the runs already in DIR/sweep.csv.")
]
_RetryFailed = Annotated[
    bool,
    typer.Option("--retry-failed", metavar="", help="With --resume: run the failed runs again."),
]


def sweep(
    sweep_file: Annotated[
        Path,
        typer.Argument(metavar="SWEEP", help="Sweep YAML, e.g. configs/sweep-disturbance.yaml"),
    ],
    jobs: WorkersOption = None,
    scheduler: SchedulerOption = None,
    resume: _Resume = False,
    retry_failed: _RetryFailed = False,
    out_dir: Annotated[
        Path | None,
        typer.Option(
            "--out",
            metavar="DIR",
            help="Output folder (default: out: of the sweep file, else results/<sweep name>)",
        ),
    ] = None,
    keep_timeseries: Annotated[
        bool,
        typer.Option(
            "--keep-timeseries", metavar="", help="Also save every run to DIR/runs/<id>/."
        ),
    ] = False,
    metric: Annotated[
        str,
        typer.Option(
            "--metric",
            metavar="METRIC",
            help="Metric of the summary, a metrics.json key: rms_error, steady_rms_error, "
            "steady_max_error, disturbance_peak_error, disturbance_recovery_time, iae, "
            "rms_voltage, max_abs_voltage, saturation_fraction, chattering (deprecated, "
            "for this release: rms_error_steady, max_abs_error_steady).",
        ),
    ] = "steady_rms_error",
    overrides: SetOption = None,
    batch_size: BatchSizeOption = None,
    strict: StrictOption = False,
) -> None:
    """Run a grid / Monte Carlo sweep; write DIR/sweep.csv, summary.md, summary.png,
    report.html."""
    from ..studies.sweep import SweepInterrupted, load_sweep, run_sweep
    from .progress import DelayedProgress
    from .tables import sweep_table

    sw = load_sweep(sweep_file, overrides)
    _check_runs(sw, strict)
    where = f"Dask at {scheduler}" if scheduler else f"{jobs or 'all'} local processes"
    bar = DelayedProgress(f"{len(sw.runs)} runs on {where}", err)
    try:
        with bar:
            done = run_sweep(
                sw,
                out_dir,
                jobs=jobs,
                scheduler=scheduler,
                resume=resume,
                keep_timeseries=keep_timeseries,
                metric=metric,
                progress=bar,
                retry_failed=retry_failed,
                batch_size=batch_size,
            )
    except KeyboardInterrupt:
        raise SweepInterrupted() from None
    print_wide(sweep_table(done), keep=len(done.summary[0].values) + 3 if done.summary else 1)
    out.print(
        f"{done.total} runs ({done.skipped} already recorded): {done.ok} ok, {done.failed} "
        f"failed; written {done.out_dir}/sweep.csv, summary.md, summary.png, report.html",
        soft_wrap=True,
    )


def _check_runs(sw, strict: bool) -> None:
    """The pre-run checks of every run of the sweep, before any runs (a few ms each)."""
    from ..studies.prerun import task_checks
    from ..studies.runs import Task

    tasks = [Task(run.run_id, sw.base_data, str(sw.base), run.values) for run in sw.runs]
    check_study([(f"run {i}", checks) for i, checks in task_checks(tasks)], strict)
