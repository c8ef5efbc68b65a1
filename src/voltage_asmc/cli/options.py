"""Options shared by several commands (typer ``Annotated`` types)."""

from __future__ import annotations

from typing import Annotated

import typer

SetOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        metavar="KEY=VALUE",
        help="Override a config value: key.path=value (YAML value), e.g. controller.lambda=5. "
        "Repeatable.",
    ),
]

FormatOption = Annotated[
    str, typer.Option("--format", metavar="FORMAT", help="Figure file format: png, svg or pdf.")
]

ForceOption = Annotated[
    bool,
    typer.Option(
        "--force",
        metavar="",
        help="Replace a previous result of voltage-asmc in the output folder "
        "(never a file or a folder with other content).",
    ),
]

FpsOption = Annotated[
    float,
    typer.Option(
        "--fps", metavar="N", help="Frames per second of the animation.", min=0.1, max=240
    ),
]

BatchSizeOption = Annotated[
    int | None,
    typer.Option(
        "--batch-size",
        min=1,
        metavar="N",
        help="Runs advanced together in one process (default: automatic; 1: one at a time).",
    ),
]

CsvOption = Annotated[
    bool,
    typer.Option("--csv", metavar="", help="Also write DIR/timeseries.csv (every signal as text)."),
]

WorkersOption = Annotated[
    int | None,
    typer.Option(
        "--jobs",
        min=1,
        metavar="N",
        help="Local worker processes (default: all cores; ignored with --scheduler).",
    ),
]

SchedulerOption = Annotated[
    str | None,
    typer.Option(
        "--scheduler",
        metavar="ADDRESS",
        help="Run on a Dask distributed cluster (tcp://host:8786).",
    ),
]
