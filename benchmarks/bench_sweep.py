"""Throughput of a 20-run sweep: serial vs ``--jobs 2`` (joblib/loky processes).

    PYTHONPATH=src python benchmarks/bench_sweep.py [--duration 2.0] [--repeats 3]

The sweep: configs/scara.yaml shortened to ``--duration`` s of simulated time,
grid disturbance.amplitude (5 values) x controller.lambda (4 values) = 20 runs,
all ok. Timed through the Python API (``run_sweep``), each repeat into a fresh
folder, so the figures include the CSV rows, summary.md and summary.png.

* serial: ``jobs=1`` (in this process; the robot is cached after the first run);
* jobs 2, cold: fresh worker processes each repeat (what one CLI call pays:
  start-up and imports of the workers);
* jobs 2, warm: loky's reusable workers already running.

Printed: median wall time [s] and throughput [runs/min] of each, the speed-up
serial / jobs 2 and the scaling efficiency speed-up / 2. Other processes on
the machine lower the parallel figures, so the load average is printed before
and after. Load-independent, the CPU time
of the whole sweep (this process plus the reaped workers) serial vs jobs 2
cold says what the parallel engine costs on top of the runs themselves.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import tempfile
import time
from pathlib import Path

import yaml

from voltage_asmc.studies.sweep import run_sweep

ROOT = Path(__file__).resolve().parents[1]


def make_sweep(folder: Path, duration: float) -> Path:
    base = yaml.safe_load((ROOT / "configs" / "scara.yaml").read_text())
    base["robot"]["urdf"] = str(ROOT / "urdf" / "scara.urdf")
    base["simulation"]["duration"] = duration
    base["disturbance"].update(start=duration / 4, width=duration / 4)
    base["metrics"]["steady_after"] = duration / 4
    (folder / "base.yaml").write_text(yaml.safe_dump(base, sort_keys=False))
    spec = {
        "base": "base.yaml",
        "grid": {
            "disturbance.amplitude": [0, 2, 5, 10, 20],
            "controller.lambda": [5, 10, 15, 20],
        },
    }
    path = folder / "sweep.yaml"
    path.write_text(yaml.safe_dump(spec, sort_keys=False))
    return path


def cpu_seconds() -> float:
    """User + system CPU time of this process and of its reaped children [s]."""
    me, kids = (
        resource.getrusage(resource.RUSAGE_SELF),
        resource.getrusage(resource.RUSAGE_CHILDREN),
    )
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def timed(sweep: Path, out: Path, jobs: int, cpu: list[float] | None = None) -> float:
    if cpu is not None:
        fresh_workers()  # reap earlier workers first: their CPU time is not this sweep's
    c0 = cpu_seconds()
    start = time.perf_counter()
    outcome = run_sweep(sweep, out, jobs=jobs)
    wall = time.perf_counter() - start
    assert outcome.ok == 20, f"{outcome.failed} runs failed"
    if cpu is not None:
        fresh_workers()  # reap the workers so that their CPU time is counted
        cpu.append(cpu_seconds() - c0)
    return wall


def fresh_workers() -> None:
    from joblib.externals.loky import get_reusable_executor

    get_reusable_executor().shutdown(wait=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=2.0, help="simulated seconds per run")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    print(f"load average before: {os.getloadavg()[0]:.2f} ({os.cpu_count()} cores)")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        sweep = make_sweep(folder, args.duration)
        timed(sweep, folder / "warmup", 1)  # imports, robot cache, matplotlib
        times: dict[str, list[float]] = {"serial": [], "jobs 2, cold": [], "jobs 2, warm": []}
        cpu: dict[str, list[float]] = {"serial": [], "jobs 2, cold": []}
        for r in range(args.repeats):
            times["serial"].append(timed(sweep, folder / f"s{r}", 1, cpu["serial"]))
            times["jobs 2, cold"].append(timed(sweep, folder / f"c{r}", 2, cpu["jobs 2, cold"]))
            times["jobs 2, warm"].append(timed(sweep, folder / f"w{r}", 2))
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    print(f"20 runs of {args.duration:g} s simulated, median of {args.repeats} repeats")
    med = {k: statistics.median(v) for k, v in times.items()}
    for name, wall in med.items():
        spread = ", ".join(f"{t:.2f}" for t in times[name])
        print(f"  {name:<13} {wall:6.2f} s  {20 / wall * 60:7.1f} runs/min  ({spread})")
    for name in ("jobs 2, cold", "jobs 2, warm"):
        speedup = med["serial"] / med[name]
        print(f"  {name}: speed-up {speedup:.2f}x, scaling efficiency {speedup / 2:.0%}")
    c_serial, c_cold = (statistics.median(cpu[k]) for k in ("serial", "jobs 2, cold"))
    print(
        f"  CPU time of the sweep: serial {c_serial:.2f} s, jobs 2 cold {c_cold:.2f} s "
        f"(x{c_cold / c_serial:.2f}); on 2 idle cores the speed-up would be about "
        f"2 / {c_cold / c_serial:.2f} = {2 * c_serial / c_cold:.2f}x"
    )


if __name__ == "__main__":
    main()
