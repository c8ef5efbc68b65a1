"""The tables of result folders read back: a comparison's ``comparison.csv`` (with its
controllers' folders) and a sweep's ``sweep.csv`` and ``sweep.yaml``, checked row by row
as :mod:`.reading` checks a run (a damaged row is a :class:`ResultError` naming the
file, the line and the column; no report is made of a garbage table).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..errors import echo
from .metrics import METRICS
from .reading import _fail, csv_rows, read_run, read_yaml_mapping

#: the columns of comparison.csv before the metrics
COMPARISON_KEYS = ("joint", "unit", "controller")
#: the columns of sweep.csv every sweep has
SWEEP_KEYS = ("run_id", "status", "error", "wall_time_s")


def _float(text: str, path: Path, line: int, column: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise _fail(path, f"line {line}, column {column}: {echo(text)} is not a number") from None
    return value


def read_comparison(folder: str | Path) -> list[dict[str, str]]:
    """The rows of a comparison's ``comparison.csv`` (joint, unit, controller, metrics),
    every metric a number, each controller's folder a readable run.

    Raises:
        ResultError: a damaged table (naming the line and column), or a controller
            whose folder is missing or damaged.
    """
    folder = Path(folder)
    path = folder / "comparison.csv"
    head, lines = csv_rows(path)
    metrics = [k for k in METRICS if k in head]
    if list(head[:3]) != list(COMPARISON_KEYS) or not metrics or len(set(head)) != len(head):
        raise _fail(path, f"has the header {echo(head)}; a comparison's begins with "
                    f"{', '.join(COMPARISON_KEYS)} and has the metrics' columns")  # fmt: skip
    if not lines:
        raise _fail(path, "has no rows")
    rows = []
    for number, line in enumerate(lines, start=2):
        if len(line) != len(head):
            raise _fail(path, f"line {number} has {len(line)} values for {len(head)} columns")
        row = dict(zip(head, line, strict=True))
        if not row["controller"] or not row["joint"]:
            raise _fail(path, f"line {number} names no controller or joint")
        for key in metrics:
            _float(row[key], path, number, key)
        rows.append(row)
    for name in dict.fromkeys(r["controller"] for r in rows):
        sub = folder / name
        if Path(name).name != name or name in (".", ".."):
            raise _fail(path, f"controller {echo(name)} is not a folder name")
        if not sub.is_dir():
            raise _fail(sub, f"is missing: comparison.csv lists controller '{name}', whose "
                        f"result folder is gone; run compare again")  # fmt: skip
        joints = read_run(sub, signals=False).meta["joint_names"]
        listed = [r["joint"] for r in rows if r["controller"] == name]
        if listed != joints:
            raise _fail(path, f"lists joints {echo(listed)} for '{name}', whose run has {joints}")
    return rows


def read_sweep_table(path: Path) -> list[dict[str, str]]:
    """The rows of a finished ``sweep.csv``: whole rows, a run id and a status each,
    numbers where a run that ended ``ok`` has its metrics."""
    head, lines = csv_rows(path)
    if any(k not in head for k in SWEEP_KEYS) or head[0] != "run_id":
        raise _fail(path, f"has the header {echo(head)}; a sweep's has the columns "
                    f"{', '.join(SWEEP_KEYS)}")  # fmt: skip
    metric_cols = [c for c in head if any(c.startswith(f"{m}_") for m in METRICS)]
    rows = []
    for number, line in enumerate(lines, start=2):
        if len(line) != len(head):
            raise _fail(path, f"line {number} has {len(line)} values for {len(head)} columns")
        row = dict(zip(head, line, strict=True))
        if not row["run_id"].isdigit() or row["status"] not in ("ok", "failed"):
            raise _fail(path, f"line {number} is not a run's row (run_id {echo(row['run_id'])}, "
                        f"status {echo(row['status'])})")  # fmt: skip
        if row["status"] == "ok":
            for col in metric_cols:
                _float(row[col], path, number, col)
        rows.append(row)
    return rows


def read_sweep_spec(folder: Path) -> dict[str, Any]:
    """A sweep folder's ``sweep.yaml`` (a mapping), with its ``sweep.csv`` checked."""
    spec = read_yaml_mapping(folder / "sweep.yaml")
    read_sweep_table(folder / "sweep.csv")
    return spec
