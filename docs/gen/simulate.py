"""What ``voltage-asmc simulate configs/scara.yaml`` prints and writes (page "Getting started").

    python docs/gen/simulate.py [--quick] [--out DIR]

Runs the command into a temporary folder and writes ``simulate_output.md``: the table it
prints and the files it writes with their sizes; and (not with ``--quick``) the run's
``figures/errors.png`` as ``scara_errors.png`` beside the fragments' folder (``docs/``,
the picture of the home page). ``--quick`` simulates 3 s, the steady window from 1 s
and the pulse at 1.5 s to 2 s, so that it writes every file the full run writes.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from _common import generator_main, provenance, run_timed


def size(n: int) -> str:
    for unit, scale in (("MB", 1e6), ("kB", 1e3)):
        if n >= scale:
            return f"{n / scale:.1f} {unit}"
    return f"{n} B"


def measure(quick: bool, out: Path) -> dict:
    """Run the command; what it printed, the files it wrote {path: bytes}, its wall [s]."""
    short = ["simulation.duration=3", "metrics.steady_after=1", "disturbance.start=1.5",
             "disturbance.width=0.5"]  # fmt: skip
    extra = [x for o in short for x in ("--set", o)] if quick else []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "scara"
        cmd = [sys.executable, "-m", "voltage_asmc.cli", "simulate", "configs/scara.yaml"]
        cmd += ["--out", str(folder), *extra]
        stdout, wall = run_timed(cmd, {"COLUMNS": "100"})
        printed = stdout.replace(str(folder), "/home/me/voltage-asmc/results/scara")
        files = {
            p.relative_to(folder).as_posix(): p.stat().st_size
            for p in sorted(folder.rglob("*"))
            if p.is_file()
        }
        if not quick:
            picture = out.parent / "scara_errors.png"
            picture.write_bytes((folder / "figures" / "errors.png").read_bytes())
    return {"extra": extra, "printed": printed, "files": files, "wall_s": wall}


def render(data: dict) -> dict[str, str]:
    shown = "voltage-asmc simulate configs/scara.yaml"
    shown += (" " + " ".join(data["extra"])) if data["extra"] else ""
    listing = "\n".join(f"{path:32s} {size(n)}" for path, n in data["files"].items())
    text = (
        f"```text\n$ {shown}\n{data['printed'].rstrip()}\n```\n\n"
        f"The result folder `results/scara/`:\n\n```text\n{listing}\n```\n\n"
    )
    what = (
        f"The output of the command, {data['wall_s']:.0f} s wall (the wall time in the "
        "table's title is the simulation loop alone)."
    )
    note = "a 3 s run, the pulse at 1.5 s"
    return {"simulate_output.md": text + provenance(what, shown, data, note)}


def main(argv: list[str] | None = None) -> int:
    return generator_main(__doc__, measure, render, argv)


if __name__ == "__main__":
    sys.exit(main())
