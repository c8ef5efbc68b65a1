"""The field's baselines on the paper's SCARA with the 2 V pulse, configs/scara.yaml.

    python docs/gen/baselines.py [--quick] [--out DIR]

Runs every controller with its default gains and the five baselines with the rough hand
gains of the benchmark's floor (issue 19: vcs kp 20, ladrc omega_c 20 / omega_o 100,
tde kp 20, fat kp 20 / gamma 1000 / five Legendre terms, ctc kp 100 / kd 20 / kpi 2 /
kii 200 at 1 kHz), and ctc with a 10 kHz current loop, and writes ``baselines_scara.md``:
max abs(e) after 1 s (the floor's figure), before the pulse (1-10 s) and in the pulse
window (10-14 s), per run. The 1 kHz runs share one batch.

``--quick`` shortens the runs to 3 s with the pulse at 1.5-2 s.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from _common import ROOT, ensure_src_on_path, fmt, generator_main, md_table, provenance

ensure_src_on_path()

import voltage_asmc as va  # noqa: E402
from voltage_asmc.sim import build  # noqa: E402
from voltage_asmc.sim.batch import run_batch  # noqa: E402

#: label -> (controller block, extra overrides, the floor's figure [rad] or "")
RUNS = {
    "asmc (defaults)": ("{type: asmc}", [], ""),
    "smc (defaults)": ("{type: smc}", [], ""),
    "dsmc (defaults)": ("{type: dsmc}", [], ""),
    "vcs (defaults)": ("{type: vcs}", [], ""),
    "vcs, kp 20": ("{type: vcs, kp: 20}", [], 6.6e-3),
    "fat (defaults)": ("{type: fat}", [], ""),
    "fat, kp 20, gamma 1000": ("{type: fat, kp: 20, gamma: 1000}", [], 3.4e-3),
    "ladrc (defaults)": ("{type: ladrc}", [], ""),
    "ladrc, omega_c 20, omega_o 100": ("{type: ladrc, omega_c: 20, omega_o: 100}", [], 1.6e-3),
    "tde (defaults)": ("{type: tde}", [], ""),
    "tde, kp 20, k_bar = K_hat": ("{type: tde, kp: 20, k_bar: 26}", [], 7.3e-3),
    "ctc (defaults: 1 kHz, kpi 2, kii 2000)": ("{type: ctc}", [], ""),
    "ctc, kpi 2, kii 200 (1 kHz)": ("{type: ctc, kpi: 2, kii: 200}", [], 4.2e-3),
    "ctc-10k (kpi 10, kii 5000, 10 kHz)": (
        "{type: ctc, kpi: 10, kii: 5000, current_period: 0.0001}",
        ["simulation.step=0.0001"],
        1.7e-4,
    ),
}

#: the pulse's window [s]: the pulse and as long again after it (quick: the short pulse)
PULSE = (10.0, 14.0)
PULSE_QUICK = (1.5, 2.5)


def configs(quick: bool) -> dict[str, object]:
    short = ["simulation.duration=3", "disturbance.start=1.5", "disturbance.width=0.5"]
    out = {}
    for label, (block, extra, _) in RUNS.items():
        sets = [f"controller={block}", *extra, *(short if quick else [])]
        out[label] = va.load_config(ROOT / "configs" / "scara.yaml", sets)
    return out


def windows(t: np.ndarray, e: np.ndarray, quick: bool) -> list[float]:
    start, stop = PULSE_QUICK if quick else PULSE
    after = np.abs(e[t >= 1.0]).max()
    before = np.abs(e[(t >= 1.0) & (t < start)]).max()
    pulse = np.abs(e[(t >= start) & (t <= stop)]).max()
    return [float(after), float(before), float(pulse)]


def measure(quick: bool, out: Path) -> dict:
    """One record per run of :data:`RUNS` (max abs(e) after 1 s, before the pulse, in
    its window [rad, m], or diverged), the pulse window [s], the wall [s]."""
    start = time.perf_counter()
    cfgs = configs(quick)
    setups = {label: build(cfg) for label, cfg in cfgs.items()}
    grid = [label for label in setups if not RUNS[label][1]]
    runs = dict(zip(grid, run_batch([setups[label] for label in grid], full=False), strict=True))
    for label in setups.keys() - set(grid):
        runs[label] = run_batch([setups[label]], full=False)[0]
    rows = []
    for label, (_, _, floor) in RUNS.items():
        run = runs[label]
        row = {"label": label, "floor": floor or None, "diverged": run.error is not None}
        row.update(after=None, before=None, pulse=None)
        if run.error is None:
            e = run.signals["q_d"] - run.signals["q"]
            row["after"], row["before"], row["pulse"] = windows(run.t, e, quick)
        rows.append(row)
    window = PULSE_QUICK if quick else PULSE
    return {"rows": rows, "pulse_window_s": list(window), "wall_s": time.perf_counter() - start}


def render(data: dict) -> dict[str, str]:
    rows = []
    for r in data["rows"]:
        floor = fmt(r["floor"], 2) if r["floor"] is not None else ""
        if r["diverged"]:
            rows.append([r["label"], "diverged", "", "", floor])
        else:
            rows.append([r["label"], *(fmt(r[k], 2) for k in ("after", "before", "pulse")), floor])
    start, stop = data["pulse_window_s"]
    head = [
        "controller",
        "max abs(e) after 1 s [rad, m]",
        f"before the pulse, 1-{start:g} s",
        f"pulse window, {start:g}-{stop:g} s",
        "the floor (issue 19)",
    ]
    wall = data["wall_s"]
    what = f"{len(rows)} runs of configs/scara.yaml with the 2 V pulse, {wall:.0f} s wall."
    cmd = 'voltage-asmc simulate configs/scara.yaml --set "controller={type: vcs, kp: 20}"'
    text = md_table(head, rows, "lrrrr") + "\n" + provenance(what, cmd, data, "3 s runs")
    return {"baselines_scara.md": text}


def main(argv: list[str] | None = None) -> int:
    return generator_main(__doc__, measure, render, argv)


if __name__ == "__main__":
    sys.exit(main())
