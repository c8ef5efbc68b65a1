"""Table of the page "Performance", from ``benchmarks/bench_simulate.py``.

    python docs/gen/performance.py [--quick] [--render] [--out DIR]

Runs ``python benchmarks/bench_simulate.py --json FILE`` (``--quick`` is passed on: 1 s
runs, 2 repeats, a 20 s long run) and writes its figures as ``performance.md``.
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

from _common import ROOT, fmt, generator_main, md_table, provenance, run_timed

BENCH = ROOT / "benchmarks" / "bench_simulate.py"
QUICK_NOTE = "1 s runs, 2 repeats, a 20 s long run"
#: the benchmark's figures of each config that the table shows
FIGURES = (
    "joints",
    "repeats",
    "duration_s",
    "step_s",
    "run_s_per_sim_s",
    "real_time_factor",
    "us_per_step",
    "floor_wall_s",
    "floor_us_per_call",
    "run_over_floor",
    "alternative_wall_s",
    "alternative_over_run",
    "alternative_max_abs_q_diff",
)


def run_bench(quick: bool) -> tuple[dict, float]:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "bench.json"
        cmd = [sys.executable, str(BENCH), "--json", str(out), *(["--quick"] if quick else [])]
        _, wall = run_timed(cmd)
        return json.loads(out.read_text()), wall


def memory_runs(memory: dict) -> dict[str, list[dict]]:
    """The benchmark's memory figures ({"28s": ..., "600s_log_every_10": ...}) as lists of
    records: ``default`` (the runs of T and 10 T, as the benchmark ran them) and ``long``
    (the long run, by log_every)."""
    default, long = [], []
    for key, fig in memory.items():
        seconds, _, every = key.partition("s_log_every_")
        record = {
            "duration_s": float(seconds.removesuffix("s")),
            "peak_rss_mib": fig["peak_rss_mib"],
        }
        if every:
            long.append({**record, "log_every": int(every)})
        else:
            default.append(record)
    return {"default": default, "long": sorted(long, key=lambda r: r["log_every"])}


def measure(quick: bool, out: Path) -> dict:
    """The benchmark: per config (in its order) the figures of FIGURES and the memory
    runs; the wall of the whole benchmark [s]."""
    report, wall = run_bench(quick)
    configs = [
        {"name": name, **{k: row[k] for k in FIGURES}, "memory": memory_runs(row["memory"])}
        for name, row in report["configs"].items()
    ]
    return {"configs": configs, "wall_s": wall}


def table(configs: list[dict]) -> str:
    def line(label, make):
        return [label, *(make(r) for r in configs)]

    def memory(runs):
        return " / ".join(fmt(r["peak_rss_mib"]) for r in runs)

    def long_run(row):
        return memory(row["memory"]["long"]) if row["memory"]["long"] else "-"

    first = configs[0]
    T = first["duration_s"]
    longs = first["memory"]["long"]
    long_seconds = f"{longs[0]['duration_s']:g}" if longs else "long"
    body = [
        line(
            "simulated [s] (RK4 step [ms])",
            lambda r: f"{r['duration_s']:g} ({r['step_s'] * 1e3:g})",
        ),
        line("wall s per simulated s", lambda r: fmt(r["run_s_per_sim_s"])),
        line("real-time factor", lambda r: f"{r['real_time_factor']:.1f}x"),
        line("us per RK4 plant step (4 ABA calls)", lambda r: fmt(r["us_per_step"])),
        line(
            "floor: the run's Pinocchio calls alone [s] (us per call)",
            lambda r: f"{fmt(r['floor_wall_s'])} ({fmt(r['floor_us_per_call'])})",
        ),
        line("**run / floor**", lambda r: f"**{r['run_over_floor']:.2f}**"),
        line(
            "alternative: `solve_ivp` between control samples [s]",
            lambda r: fmt(r["alternative_wall_s"]),
        ),
        line("**alternative / run**", lambda r: f"**{r['alternative_over_run']:.1f}x**"),
        line(
            "alternative's max abs(q - q_run) [rad, m]",
            lambda r: fmt(r["alternative_max_abs_q_diff"], 2),
        ),
        line(
            f"peak RSS of `simulate --no-plots --no-html`, {T:g} s / {10 * T:g} s [MiB]",
            lambda r: memory(r["memory"]["default"][:2]),
        ),
        line(f"{long_seconds} s run, log_every 1 / 10 [MiB]", long_run),
    ]
    head = [
        "figure (median of the repeats)",
        *(f"{r['name']} ({r['joints']} joints)" for r in configs),
    ]
    return md_table(head, body)


def render(data: dict) -> dict[str, str]:
    repeats = data["configs"][0]["repeats"]
    what = (
        f"`benchmarks/bench_simulate.py`: medians of {repeats} interleaved runs per config, "
        f"{data['wall_s'] / 60:.0f} min wall in all."
    )
    cmd = "PYTHONPATH=src python benchmarks/bench_simulate.py --json bench.json"
    text = table(data["configs"]) + "\n" + provenance(what, cmd, data, QUICK_NOTE)
    return {"performance.md": text}


def main(argv: list[str] | None = None) -> int:
    return generator_main(__doc__, measure, render, argv)


if __name__ == "__main__":
    sys.exit(main())
