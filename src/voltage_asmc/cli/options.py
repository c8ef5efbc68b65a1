"""Options shared by several commands (typer ``Annotated`` types)."""

from __future__ import annotations

from typing import Annotated

import typer

SetOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        help="Override a config value: key.path=value (YAML value), e.g. controller.lambda=5. "
        "Repeatable.",
    ),
]

FormatOption = Annotated[str, typer.Option("--format", help="Figure file format: png, svg or pdf.")]

FpsOption = Annotated[
    float, typer.Option("--fps", help="Frames per second of the animation.", min=0.1, max=240)
]
