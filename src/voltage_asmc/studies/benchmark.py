"""``voltage-asmc benchmark``: robots x controllers x scenarios on the studies' engine.

The file's format is :mod:`voltage_asmc.studies.benchmark_spec`. Every run's config is
built and validated before anything runs; the runs then go to the sweep's engine
(:mod:`voltage_asmc.studies.engine`: batches of closed loops advanced together, joblib
processes or a Dask cluster, a worker that dies costing only its batch). A diverging run
is a row of the leaderboard, not an abort.

On disk (``DIR``, default ``results/<file name>``)::

    DIR/benchmark.yaml     what the benchmark is (checked on --resume)
    DIR/runs.jsonl         one line per finished run, appended as runs finish (resume)
    DIR/leaderboard.csv    one row per robot x controller x scenario (:mod:`.benchmark_table`)
    DIR/leaderboard.json   the same rows with the per-joint metrics
    DIR/report.html        rankings, heatmap, error overlays (:mod:`.benchmark_report`)

``runs.jsonl`` is the journal: each line is written whole and flushed, so a killed
benchmark loses at most the runs in flight, and ``--resume`` runs only the missing ones.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ..errors import ConfigError, SimulationError, VoltageAsmcError
from ..results.atomic import atomic_write_text
from ..results.metrics import METRICS
from ..results.outputs import OutputError, check_output, read_manifest
from .benchmark_spec import Benchmark, BenchmarkRun, load_benchmark
from .benchmark_table import COLUMNS, csv_cell, empty_figures, figures
from .claim import claim_folder
from .engine import RunRecord, Task, cluster, metric_column, run_tasks
from .trace import TraceSpec

__all__ = ["BenchmarkInterrupted", "BenchmarkOutcome", "load_benchmark", "run_benchmark"]

JOURNAL = "runs.jsonl"


class BenchmarkInterrupted(VoltageAsmcError):
    """Ctrl-C or SIGTERM during a benchmark: the finished runs are kept (exit code 130)."""

    exit_code = 130

    def __init__(self) -> None:
        super().__init__("interrupted; the finished runs are in runs.jsonl, continue with --resume")


@dataclass
class BenchmarkOutcome:
    """What :func:`run_benchmark` did."""

    out_dir: Path
    total: int
    skipped: int  # already recorded (resume)
    ok: int
    diverged: int
    failed: int
    rows: list[dict]


def row_of(run: BenchmarkRun, record: RunRecord) -> dict:
    """One leaderboard row (with its per-joint detail) of a finished run."""
    row: dict = {"robot": run.robot, "controller": run.controller, "scenario": run.scenario}
    diverged = isinstance(record.exception, SimulationError)
    if record.ok:
        prefix = "steady_rms_error_"  # one column per joint, in joint order
        joints = [k.removeprefix(prefix) for k in record.metrics if k.startswith(prefix)]
        per = {m: [record.metrics[metric_column(m, j)] for j in joints] for m in METRICS}
        trace = record.trace
        assert trace is not None  # a benchmark's tasks trace every run
        late = trace["max_after_settle"]
        row.update(figures(per, late, run.duration))
        row.update(diverged=False, status="ok", error="")
        row["joints"] = joints
        row["per_joint"] = {**per, "max_error": late}
        row["trace"] = {"t": trace["t"], "abs_e": trace["abs_e"]}
    else:
        row.update(empty_figures())
        row.update(diverged=diverged, status="diverged" if diverged else "failed",
                   error=record.error)  # fmt: skip
    row["wall_time_s"] = record.wall_time_s
    row["run_id"] = run.run_id
    return row


def run_benchmark(
    bench: str | Path | Benchmark,
    out_dir: str | Path | None = None,
    *,
    jobs: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    batch_size: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> BenchmarkOutcome:
    """Run every run of a benchmark not yet recorded in ``out_dir/runs.jsonl``; write the
    leaderboard and the report.

    Args:
        jobs: local worker processes (default: all cores); ignored with ``scheduler``.
        scheduler: address of a Dask distributed scheduler.
        resume: run only the runs missing from ``runs.jsonl`` (else a folder that holds
            a benchmark is an error).
        batch_size: runs advanced together in one process (default: automatic).
        progress: ``progress(runs recorded, runs in the benchmark)``.

    Raises:
        ConfigError: a bad benchmark file or run config, or an ``out_dir`` that holds
            something else (or this benchmark, without ``resume``).
    """
    bm = bench if isinstance(bench, Benchmark) else load_benchmark(bench)
    out = Path(out_dir).resolve() if out_dir is not None else bm.default_out()
    _check_out(out)
    with cluster(scheduler) as client:
        out.mkdir(parents=True, exist_ok=True)
        claim_folder(out, "benchmark", bm.identity(), resume, "the same benchmark file and configs")
        done = _read_journal(out / JOURNAL, bm)
        spec = TraceSpec(settle=bm.settle)
        tasks = [
            Task(run.run_id, run.data, str(run.source), trace=spec)
            for run in bm.runs
            if run.run_id not in done
        ]
        total, count = len(bm.runs), len(done)
        if progress is not None:
            progress(count, total)
        runs = {run.run_id: run for run in bm.runs}
        fd = os.open(out / JOURNAL, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o666)
        try:
            engine = {"jobs": jobs, "batch_size": batch_size, "client": client}
            for record in run_tasks(tasks, **engine) if tasks else ():
                row = row_of(runs[record.run_id], record)
                os.write(fd, (json.dumps(row, allow_nan=True) + "\n").encode())
                done[record.run_id] = row
                count += 1
                if progress is not None:
                    progress(count, total)
        finally:
            os.close(fd)
    rows = [done[run.run_id] for run in bm.runs]
    write_leaderboard(out, rows)
    from .benchmark_report import write_benchmark_report

    write_benchmark_report(out, bm, rows)
    ok = sum(r["status"] == "ok" for r in rows)
    diverged = sum(r["status"] == "diverged" for r in rows)
    return BenchmarkOutcome(out, total, total - len(tasks), ok, diverged,
                            total - ok - diverged, rows)  # fmt: skip


def write_leaderboard(out: Path, rows: list[dict]) -> None:
    """``leaderboard.csv`` (the figures) and ``leaderboard.json`` (with per-joint detail)."""
    import csv
    import io

    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(COLUMNS)
    for row in rows:
        writer.writerow([csv_cell(row[c]) for c in COLUMNS])
    atomic_write_text(out / "leaderboard.csv", buf.getvalue())
    slim = [{k: _json_value(v) for k, v in r.items() if k != "trace"} for r in rows]
    atomic_write_text(out / "leaderboard.json", json.dumps(slim, indent=1) + "\n")


def _json_value(value):
    """NaN as null (strict JSON), recursively."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, list):
        return [_json_value(v) for v in value]
    if isinstance(value, dict):
        return {k: _json_value(v) for k, v in value.items()}
    return value


def _check_out(out: Path) -> None:
    """DIR may be new, empty or a previous benchmark (``--resume`` decides)."""
    check_output(out, "benchmark", force=True)
    if out.is_dir() and any(out.iterdir()):
        found = read_manifest(out)
        kind = (found or {}).get("kind", "voltage-asmc")
        if kind != "benchmark":
            raise OutputError(
                f"{out} holds a previous {kind} result, not a benchmark; choose another --out"
            )


def _read_journal(path: Path, bm: Benchmark) -> dict[int, dict]:
    """The runs already recorded: a partial last line (a killed write) is dropped."""
    if not path.is_file():
        return {}
    raw = path.read_bytes()
    end = raw.rfind(b"\n") + 1
    if end < len(raw):
        os.truncate(path, end)
    names = {r.run_id: (r.robot, r.scenario, r.controller) for r in bm.runs}
    done: dict[int, dict] = {}
    for number, line in enumerate(raw[:end].decode().splitlines(), start=1):
        try:
            row = json.loads(line)
            key = (row["robot"], row["scenario"], row["controller"])
            ok = names.get(row["run_id"]) == key
        except (ValueError, KeyError, TypeError):
            ok = False
        if not ok:
            raise ConfigError(f"line {number} is damaged; remove it to resume", None, path)
        done[row["run_id"]] = row
    return done
