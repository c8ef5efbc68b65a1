"""The consoles of the command line: results on stdout, messages and progress on stderr."""

from __future__ import annotations

from rich.console import Console
from rich.table import Table

out = Console()
err = Console(stderr=True)


def print_wide(table: Table) -> None:
    """Print a table without squeezing it into an 80-column non-terminal console:
    a pipe or file gets the whole table, a terminal gets its own width."""
    if out.is_terminal:
        out.print(table)
        return
    width = out.measure(table, options=out.options.update_width(10_000)).maximum
    Console(width=max(out.width, width)).print(table)
