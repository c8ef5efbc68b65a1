"""Table of the page "Performance", from ``benchmarks/bench_simulate.py``.

    python docs/gen/performance.py [--quick] [--out DIR]

Runs ``python benchmarks/bench_simulate.py --json FILE`` (``--quick`` is passed on: 1 s
runs, 2 repeats, a 20 s long run) and writes its figures as ``performance.md``.
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

from _common import ROOT, fmt, md_table, parser, provenance, run_timed, write

BENCH = ROOT / "benchmarks" / "bench_simulate.py"
QUICK_NOTE = "1 s runs, 2 repeats, a 20 s long run"


def run_bench(quick: bool) -> tuple[dict, float]:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "bench.json"
        cmd = [sys.executable, str(BENCH), "--json", str(out), *(["--quick"] if quick else [])]
        _, wall = run_timed(cmd)
        return json.loads(out.read_text()), wall


def long_seconds(row: dict) -> str:
    """Duration of the long-run memory figures, from their keys ('600s_log_every_10')."""
    keys = [k for k in row["memory"] if "log_every" in k]
    return keys[0].split("s_", 1)[0] if keys else "long"


def table(report: dict) -> str:
    rows = report["configs"]
    names = list(rows)

    def line(label, make):
        return [label, *(make(rows[n]) for n in names)]

    def memory(row, key):
        return fmt(row["memory"][key]["peak_rss_mib"])

    def long_run(row):
        keys = sorted(k for k in row["memory"] if "log_every" in k)
        return " / ".join(memory(row, k) for k in keys) if keys else "-"

    first = rows[names[0]]
    T = first["duration_s"]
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
            lambda r: " / ".join(memory(r, k) for k in list(r["memory"])[:2]),
        ),
        line(f"{long_seconds(first)} s run, log_every 1 / 10 [MiB]", long_run),
    ]
    head = ["figure (median of the repeats)", *(f"{n} ({rows[n]['joints']} joints)" for n in names)]
    return md_table(head, body)


def main(argv: list[str] | None = None) -> int:
    args = parser(__doc__.splitlines()[0]).parse_args(argv)
    report, wall = run_bench(args.quick)
    repeats = next(iter(report["configs"].values()))["repeats"]
    what = (
        f"`benchmarks/bench_simulate.py`: medians of {repeats} interleaved runs per config, "
        f"{wall / 60:.0f} min wall in all."
    )
    cmd = "PYTHONPATH=src python benchmarks/bench_simulate.py --json bench.json"
    text = table(report) + "\n" + provenance(what, cmd, args.quick, QUICK_NOTE)
    write(args.out, "performance.md", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
