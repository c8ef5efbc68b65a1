"""The ``voltage-asmc`` command line: commands parse, call the API and print."""

from __future__ import annotations

from .app import main

__all__ = [
    "main",
]
