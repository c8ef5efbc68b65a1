"""``voltage-asmc report``: write a result folder's report.html again."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .console import out


def report(
    result_dir: Annotated[
        Path,
        typer.Argument(metavar="RESULT_DIR", help="A folder written by simulate, compare or sweep"),
    ],
) -> None:
    """Write RESULT_DIR/report.html again from the folder's files (a comparison's
    controllers get theirs too), without simulating."""
    from ..results.report import write_report

    path = write_report(result_dir)
    out.print(f"report written to {path}")
