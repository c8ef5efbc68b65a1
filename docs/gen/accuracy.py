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
from pathlib import Path

import numpy as np
from _common import ROOT, ensure_src_on_path, fmt, generator_main, md_table, provenance

ensure_src_on_path()

import voltage_asmc as va  # noqa: E402

STEPS = [0.001, 0.0005, 0.00025]
REFERENCE = 0.000125
DEFAULT = 0.0005


def positions(step: float, quick: bool) -> np.ndarray:
    extra = ["simulation.duration=3"] if quick else []
    cfg = va.load_config(ROOT / "configs" / "scara.yaml", [f"simulation.step={step}", *extra])
    return va.simulate(cfg)["q"]


def measure(quick: bool, out: Path) -> dict:
    """The reference run and one run per step; {step, max abs(q - q_ref)} per step, the
    wall [s] of the four runs."""
    start = time.perf_counter()
    ref = positions(REFERENCE, quick)
    steps = [
        {"step": step, "max_diff": float(np.max(np.abs(positions(step, quick) - ref)))}
        for step in STEPS
    ]
    return {"reference": REFERENCE, "steps": steps, "wall_s": time.perf_counter() - start}


def render(data: dict) -> dict[str, str]:
    rows = []
    previous = None
    for run in data["steps"]:
        step, diff = run["step"], run["max_diff"]
        ratio = "" if previous is None else f"{previous / diff:.0f}x smaller"
        label = f"{step * 1e3:g} ms" + (" (default)" if step == DEFAULT else "")
        rows.append([label, fmt(diff, 2), ratio])
        previous = diff
    head = [
        "simulation.step",
        f"max abs(q - q_ref) [rad, m], q_ref at {data['reference'] * 1e3:g} ms",
        "halving the step",
    ]
    what = f"Four runs of configs/scara.yaml, {data['wall_s']:.0f} s wall."
    cmd = "voltage-asmc simulate configs/scara.yaml --set simulation.step=0.000125"
    text = md_table(head, rows) + "\n" + provenance(what, cmd, data, "3 s runs")
    return {"accuracy.md": text}


def main(argv: list[str] | None = None) -> int:
    return generator_main(__doc__, measure, render, argv)


if __name__ == "__main__":
    sys.exit(main())
