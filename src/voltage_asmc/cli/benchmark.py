"""``voltage-asmc benchmark``: robots x controllers x scenarios, a leaderboard and a report."""

from __future__ import annotations

import signal
from pathlib import Path
from typing import Annotated

import typer

from .checks import StrictOption, check_study
from .console import err, out
from .options import BatchSizeOption, SchedulerOption, SetOption, WorkersOption


def _terminate(signum, frame) -> None:  # a job scheduler's kill stops it like Ctrl-C
    raise KeyboardInterrupt


def benchmark(
    spec_file: Annotated[
        Path,
        typer.Argument(metavar="SPEC", help="Benchmark YAML, e.g. configs/benchmark.yaml"),
    ],
    jobs: WorkersOption = None,
    scheduler: SchedulerOption = None,
    resume: Annotated[
        bool,
        typer.Option("--resume", metavar="", help="Run only the runs missing from DIR/runs.jsonl."),
    ] = False,
    out_dir: Annotated[
        Path | None,
        typer.Option(
            "--out",
            metavar="DIR",
            help="Output folder (default: out: of the file, else results/<file name>).",
        ),
    ] = None,
    overrides: SetOption = None,
    batch_size: BatchSizeOption = None,
    robots: Annotated[
        str | None, typer.Option("--robots", metavar="A,B", help="Run only these robots.")
    ] = None,
    controllers: Annotated[
        str | None,
        typer.Option("--controllers", metavar="A,B", help="Run only these controllers."),
    ] = None,
    scenarios: Annotated[
        str | None, typer.Option("--scenarios", metavar="A,B", help="Run only these scenarios.")
    ] = None,
    strict: StrictOption = False,
) -> None:
    """Run every robot x controller x scenario of SPEC; write DIR/leaderboard.csv,
    leaderboard.json and report.html."""
    from ..studies.benchmark import BenchmarkInterrupted, load_benchmark, run_benchmark
    from .progress import DelayedProgress

    chosen = {"robots": robots, "controllers": controllers, "scenarios": scenarios}
    only = {k: [n.strip() for n in v.split(",") if n.strip()] for k, v in chosen.items() if v}
    bm = load_benchmark(spec_file, overrides, only)
    _check_runs(bm, strict)
    where = f"Dask at {scheduler}" if scheduler else f"{jobs or 'all'} local processes"
    bar = DelayedProgress(f"{len(bm.runs)} runs on {where}", err)
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        with bar:
            done = run_benchmark(bm, out_dir, jobs=jobs, scheduler=scheduler, resume=resume,
                                 batch_size=batch_size, progress=bar)  # fmt: skip
    except KeyboardInterrupt:
        raise BenchmarkInterrupted() from None
    finally:
        signal.signal(signal.SIGTERM, previous)
    out.print(
        f"{done.total} runs ({done.skipped} already recorded): {done.ok} ok, {done.diverged} "
        f"diverged, {done.failed} failed; written {done.out_dir}/leaderboard.csv, "
        "leaderboard.json, report.html",
        soft_wrap=True,
    )


def _check_runs(bm, strict: bool) -> None:
    """The pre-run checks of every run (robot/controller/scenario), before any runs."""
    from ..studies.prerun import task_checks
    from ..studies.runs import Task

    names = {run.run_id: f"{run.robot}/{run.controller}/{run.scenario}" for run in bm.runs}
    tasks = [Task(run.run_id, run.data, str(run.source)) for run in bm.runs]
    check_study([(names[i], checks) for i, checks in task_checks(tasks)], strict)
