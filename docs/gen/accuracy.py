"""How far the fixed-step integration is from a finer one, on configs/scara.yaml.

    python docs/gen/accuracy.py [--quick] [--out DIR]

Runs the default config at ``simulation.step`` = 1 ms, 0.5 ms (the default) and
0.25 ms against a reference run at 0.125 ms, and writes ``accuracy.md``: the largest
difference of the joint positions over the run, per step.

``--quick`` shortens the runs to 3 s.
"""

from __future__ import annotations

import sys
import time

import numpy as np
from _common import ROOT, ensure_src_on_path, fmt, md_table, parser, provenance, write

ensure_src_on_path()

import voltage_asmc as va  # noqa: E402

STEPS = [0.001, 0.0005, 0.00025]
REFERENCE = 0.000125


def positions(step: float, quick: bool) -> np.ndarray:
    extra = ["simulation.duration=3"] if quick else []
    cfg = va.load_config(ROOT / "configs" / "scara.yaml", [f"simulation.step={step}", *extra])
    return va.simulate(cfg)["q"]


def main(argv: list[str] | None = None) -> int:
    args = parser(__doc__.splitlines()[0]).parse_args(argv)
    start = time.perf_counter()
    ref = positions(REFERENCE, args.quick)
    rows = []
    previous = None
    for step in STEPS:
        diff = float(np.max(np.abs(positions(step, args.quick) - ref)))
        ratio = "" if previous is None else f"{previous / diff:.0f}x smaller"
        label = f"{step * 1e3:g} ms" + (" (default)" if step == 0.0005 else "")
        rows.append([label, fmt(diff, 2), ratio])
        previous = diff
    wall = time.perf_counter() - start
    head = [
        "simulation.step",
        f"max abs(q - q_ref) [rad, m], q_ref at {REFERENCE * 1e3:g} ms",
        "halving the step",
    ]
    what = f"Four runs of configs/scara.yaml, {wall:.0f} s wall."
    cmd = "voltage-asmc simulate configs/scara.yaml --set simulation.step=0.000125"
    text = md_table(head, rows) + "\n" + provenance(what, cmd, args.quick, "3 s runs")
    write(args.out, "accuracy.md", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
