"""Tables of the page "Sweeps and Monte Carlo", from real runs of ``voltage-asmc sweep``.

    python docs/gen/sweeps.py [--quick] [--out DIR]

Runs the two shipped sweeps through the command line and reads their ``sweep.csv``:

* ``configs/sweep-disturbance.yaml`` (5 pulse amplitudes x 3 controllers), once with
  ``--jobs 1`` and once with ``--jobs 2``: ``sweeps_disturbance.md`` (rms_error_steady
  per controller and amplitude) and ``sweeps_throughput.md`` (wall time of both);
* ``configs/montecarlo-scara.yaml`` (100 perturbed plants x 2 controllers, ``--jobs 2``):
  ``sweeps_montecarlo.md``.

``--quick`` runs the same sweep files shortened: 3 s runs (steady window from 1 s, the
pulse from 1 s to 1.5 s) and 3 Monte Carlo samples instead of 100.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np
import yaml
from _common import ROOT, fmt, md_table, parser, provenance, run_cli, write

DISTURBANCE = ROOT / "configs" / "sweep-disturbance.yaml"
MONTECARLO = ROOT / "configs" / "montecarlo-scara.yaml"
QUICK_NOTE = "3 s runs, pulse from 1 s to 1.5 s, 3 Monte Carlo samples"
#: grid keys with one value each: they shorten a run without adding runs
QUICK_GRID = {
    "simulation.duration": [3.0],
    "metrics.steady_after": [1.0],
    "disturbance.start": [1.0],
    "disturbance.width": [0.5],
}


def sweep_file(path: Path, folder: Path, quick: bool) -> Path:
    """The sweep file itself, or (quick) a shortened copy in ``folder``."""
    if not quick:
        return path
    spec = yaml.safe_load(path.read_text())
    spec["base"] = str((path.parent / spec["base"]).resolve())
    spec.pop("out", None)
    spec["grid"] = {**QUICK_GRID, **spec.get("grid", {})}
    if "random" in spec:
        spec["random"]["samples"] = 3
    copy = folder / path.name
    copy.write_text(yaml.safe_dump(spec, sort_keys=False))
    return copy


def run_sweep(path: Path, out: Path, jobs: int) -> tuple[list[dict[str, str]], float]:
    """``voltage-asmc sweep PATH --jobs N --out OUT``; (rows of sweep.csv, wall [s])."""
    args = ["sweep", str(path), "--jobs", str(jobs), "--out", str(out)]
    rows, wall = run_cli(args, out / "sweep.csv")
    failed = [r for r in rows if r["status"] != "ok"]
    if failed:
        raise SystemExit(f"{len(failed)} runs of {path.name} failed: {failed[0]['error']}")
    return rows, wall


def _values(rows, key: str) -> np.ndarray:
    return np.array([float(r[key]) for r in rows])


def disturbance_table(rows: list[dict[str, str]]) -> str:
    amplitudes = sorted({float(r["disturbance.amplitude"]) for r in rows})
    controllers = list(dict.fromkeys(r["controller.type"] for r in rows))
    table = []
    for name in controllers:
        cells = [name]
        for a in amplitudes:
            (row,) = [
                r
                for r in rows
                if r["controller.type"] == name and float(r["disturbance.amplitude"]) == a
            ]
            j1, j3 = float(row["rms_error_steady_joint1"]), float(row["rms_error_steady_joint3"])
            cells.append(f"{fmt(j1)} / {fmt(j3)}")
        table.append(cells)
    head = ["pulse amplitude [V]", *(f"{a:g}" for a in amplitudes)]
    return md_table(head, table) + (
        "\nrms_error_steady per controller and pulse amplitude, joint1 [rad] / joint3 [m].\n"
    )


def montecarlo_table(rows: list[dict[str, str]]) -> str:
    table = []
    for name in dict.fromkeys(r["controller.type"] for r in rows):
        mine = [r for r in rows if r["controller.type"] == name]
        e1 = _values(mine, "rms_error_steady_joint1")
        e3 = _values(mine, "rms_error_steady_joint3")
        u1 = _values(mine, "max_abs_voltage_joint1")
        table.append(
            [
                name,
                len(mine),
                " / ".join(fmt(v, 4) for v in (e1.min(), np.median(e1), e1.max())),
                " / ".join(fmt(v, 4) for v in (np.median(e3), e3.max())),
                " / ".join(fmt(v) for v in (u1.min(), np.median(u1), u1.max())),
            ]
        )
    head = [
        "controller",
        "plants",
        "rms_error_steady joint1 [rad] min / median / worst",
        "joint3 [m] median / worst",
        "max applied abs(U) joint1 [V] min / median / max",
    ]
    return md_table(head, table, "lrlll")


def throughput_table(runs: int, duration: float, walls: dict[int, float]) -> str:
    serial = walls[1]
    table = []
    for jobs, wall in walls.items():
        speedup = serial / wall
        table.append(
            [
                f"--jobs {jobs}",
                f"{wall:.1f}",
                f"{runs / wall * 60:.0f}",
                f"{speedup:.2f}",
                "-" if jobs == 1 else f"{100 * speedup / jobs:.0f} %",
            ]
        )
    head = ["engine", "wall [s]", "runs/min", "speed-up", "scaling efficiency"]
    note = (
        f"\n{runs} runs of {duration:g} s simulated, one `voltage-asmc sweep` call each "
        "(the wall time includes the start-up of the command and of the worker processes).\n"
    )
    return md_table(head, table, "lrrrr") + note


def main(argv: list[str] | None = None) -> int:
    args = parser(__doc__.splitlines()[0]).parse_args(argv)
    quick = args.quick
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        dist = sweep_file(DISTURBANCE, folder, quick)
        walls = {}
        for jobs in (1, 2):
            rows, walls[jobs] = run_sweep(dist, folder / f"dist-{jobs}", jobs)
        base = yaml.safe_load((DISTURBANCE.parent / "scara.yaml").read_text())
        duration = float(rows[0].get("simulation.duration") or base["simulation"]["duration"])
        cmd = "voltage-asmc sweep configs/sweep-disturbance.yaml --jobs 2"
        what = f"{len(rows)} runs, {walls[2]:.0f} s wall with `--jobs 2`."
        text = disturbance_table(rows) + "\n" + provenance(what, cmd, quick, QUICK_NOTE)
        write(args.out, "sweeps_disturbance.md", text)
        what = "The same sweep run serially and (`--jobs 2`) on two worker processes."
        text = throughput_table(len(rows), duration, walls)
        cmd = "voltage-asmc sweep configs/sweep-disturbance.yaml --jobs 1"
        write(
            args.out, "sweeps_throughput.md", text + "\n" + provenance(what, cmd, quick, QUICK_NOTE)
        )

        mc = sweep_file(MONTECARLO, folder, quick)
        rows, wall = run_sweep(mc, folder / "mc", 2)
        cmd = "voltage-asmc sweep configs/montecarlo-scara.yaml --jobs 2"
        what = f"{len(rows)} runs, 0 failed, {wall:.0f} s wall with `--jobs 2`."
        text = montecarlo_table(rows) + "\n" + provenance(what, cmd, quick, QUICK_NOTE)
        write(args.out, "sweeps_montecarlo.md", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
