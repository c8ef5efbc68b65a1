"""The consoles of the command line: results on stdout, messages and progress on stderr."""

from __future__ import annotations

from rich.console import Console
from rich.markup import escape
from rich.table import Table

out = Console()
err = Console(stderr=True)


def print_warnings(warnings: list[str]) -> None:
    """One line per warning on stderr (what runs but looks wrong)."""
    for text in warnings:
        err.print(f"[yellow]warning:[/yellow] {escape(text)}", highlight=False, soft_wrap=True)


def print_wide(table: Table) -> None:
    """Print a table without squeezing it into an 80-column non-terminal console:
    a pipe or file gets the whole table, a terminal gets its own width."""
    if out.is_terminal:
        out.print(table)
        return
    width = out.measure(table, options=out.options.update_width(10_000)).maximum
    Console(width=max(out.width, width)).print(table)
