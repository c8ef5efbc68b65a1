"""Tables of the page "Sweeps and Monte Carlo", from real runs of ``voltage-asmc sweep``.

    python docs/gen/sweeps.py [--quick] [--out DIR]

Runs the two shipped sweeps through the command line and reads their ``sweep.csv``:

* ``configs/sweep-disturbance.yaml`` (5 pulse amplitudes x 3 controllers), once with
  ``--jobs 1`` and once with ``--jobs 2``: ``sweeps_disturbance.md`` (per controller and
  amplitude the disturbance peak error, and the steady RMS error outside the pulse's
  response) and ``sweeps_throughput.md`` (wall time of both);
* ``configs/montecarlo-scara.yaml`` (100 perturbed plants x 2 controllers, ``--jobs 2``):
  ``sweeps_montecarlo.md`` (the steady RMS error outside the pulse's response and the
  peak voltage over the plants).

``--quick`` runs the same sweep files shortened: 3 s runs (steady window from 1 s, the
pulse from 1 s to 1.5 s) and 3 Monte Carlo samples instead of 100.
"""

from __future__ import annotations

import math
import sys
import tempfile
from pathlib import Path

import numpy as np
import yaml
from _common import ROOT, fmt, generator_main, md_table, provenance, run_cli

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
#: the joints the tables show, with their units (the SCARA: a revolute and the prismatic)
SHOWN = (("joint1", "rad"), ("joint3", "m"))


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


def joints_of(rows: list[dict[str, str]]) -> list[str]:
    """The joint names of sweep.csv's columns, in joint order."""
    prefix = "steady_rms_error_"
    return [k.removeprefix(prefix) for k in rows[0] if k.startswith(prefix)]


def per_joint_values(row: dict[str, str], metric: str, joints: list[str]) -> list[float | None]:
    """``<metric>_<joint>`` of one row for each joint (None: the run cannot give it)."""
    values = [float(row[f"{metric}_{j}"]) for j in joints]
    return [v if math.isfinite(v) else None for v in values]


def base_value(rows: list[dict[str, str]], key: str, base: dict) -> float:
    """A config key of the runs: the swept value (the quick grid's) or the base config's."""
    section, name = key.split(".")
    return float(rows[0].get(key) or base[section][name])


def measure(quick: bool, out: Path) -> dict:
    """Both sweeps: per run its controller (and amplitude) and the metrics the tables
    show, per joint; the wall times [s]; the duration and steady_after [s] of the runs."""
    base = yaml.safe_load((DISTURBANCE.parent / "scara.yaml").read_text())
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        dist = sweep_file(DISTURBANCE, folder, quick)
        walls = {}
        for jobs in (1, 2):
            rows, walls[jobs] = run_sweep(dist, folder / f"dist-{jobs}", jobs)
        joints = joints_of(rows)
        disturbance = {
            "joints": joints,
            "runs": [
                {
                    "controller": r["controller.type"],
                    "amplitude": float(r["disturbance.amplitude"]),
                    "steady_rms_error": per_joint_values(r, "steady_rms_error", joints),
                    "disturbance_peak_error": per_joint_values(r, "disturbance_peak_error", joints),
                }
                for r in rows
            ],
            "wall_s": {str(jobs): wall for jobs, wall in walls.items()},
            "duration_s": base_value(rows, "simulation.duration", base),
            "steady_after_s": base_value(rows, "metrics.steady_after", base),
        }

        mc = sweep_file(MONTECARLO, folder, quick)
        rows, wall = run_sweep(mc, folder / "mc", 2)
        joints = joints_of(rows)
        montecarlo = {
            "joints": joints,
            "runs": [
                {
                    "controller": r["controller.type"],
                    "steady_rms_error": per_joint_values(r, "steady_rms_error", joints),
                    "max_abs_voltage": per_joint_values(r, "max_abs_voltage", joints),
                }
                for r in rows
            ],
            "wall_s": wall,
            "steady_after_s": base_value(rows, "metrics.steady_after", base),
        }
    return {"disturbance": disturbance, "montecarlo": montecarlo}


def steady_words(steady_after: float) -> str:
    return f"t ≥ {steady_after:g} s outside the pulse's response"


def disturbance_table(part: dict) -> str:
    runs, joints = part["runs"], part["joints"]
    shown = [joints.index(name) for name, _ in SHOWN]
    units = " / ".join(f"{name} [{unit}]" for name, unit in SHOWN)
    amplitudes = sorted({r["amplitude"] for r in runs})
    controllers = list(dict.fromkeys(r["controller"] for r in runs))

    def table(metric: str) -> str:
        body = []
        for name in controllers:
            cells = [name]
            for a in amplitudes:
                (run,) = [r for r in runs if r["controller"] == name and r["amplitude"] == a]
                cells.append(" / ".join(fmt(run[metric][j]) for j in shown))
            body.append(cells)
        return md_table(["controller", *(f"{a:g} V pulse" for a in amplitudes)], body)

    peak = table("disturbance_peak_error")
    steady = table("steady_rms_error")
    none = any(v is None for r in runs for v in r["disturbance_peak_error"])
    note = " (n/a: no pulse acts)" if none else ""
    return (
        f"**Disturbance peak error**, the largest abs(e) in the pulse's response, {units}{note}:"
        f"\n\n{peak}\n**Steady RMS error, {steady_words(part['steady_after_s'])}**, "
        f"{units}:\n\n{steady}"
    )


def montecarlo_table(part: dict) -> str:
    runs, joints = part["runs"], part["joints"]
    (j1, u1), (j3, u3) = SHOWN
    i1, i3 = joints.index(j1), joints.index(j3)
    table = []
    for name in dict.fromkeys(r["controller"] for r in runs):
        mine = [r for r in runs if r["controller"] == name]
        e1 = np.array([r["steady_rms_error"][i1] for r in mine], dtype=float)
        e3 = np.array([r["steady_rms_error"][i3] for r in mine], dtype=float)
        v1 = np.array([r["max_abs_voltage"][i1] for r in mine], dtype=float)
        table.append(
            [
                name,
                len(mine),
                " / ".join(fmt(v, 4) for v in (e1.min(), np.median(e1), e1.max())),
                " / ".join(fmt(v, 4) for v in (np.median(e3), e3.max())),
                " / ".join(fmt(v) for v in (v1.min(), np.median(v1), v1.max())),
            ]
        )
    head = [
        "controller",
        "plants",
        f"steady RMS error, {steady_words(part['steady_after_s'])}, {j1} [{u1}] "
        "min / median / worst",
        f"{j3} [{u3}] median / worst",
        f"max applied abs(U) {j1} [V] min / median / max",
    ]
    return md_table(head, table, "lrlll")


def throughput_table(runs: int, duration: float, walls: dict[str, float]) -> str:
    serial = walls["1"]
    table = []
    for jobs, wall in sorted(walls.items(), key=lambda item: int(item[0])):
        speedup = serial / wall
        table.append(
            [
                f"--jobs {jobs}",
                f"{wall:.1f}",
                f"{runs / wall * 60:.0f}",
                f"{speedup:.2f}",
                "-" if jobs == "1" else f"{100 * speedup / int(jobs):.0f} %",
            ]
        )
    head = ["engine", "wall [s]", "runs/min", "speed-up", "scaling efficiency"]
    note = (
        f"\n{runs} runs of {duration:g} s simulated, one `voltage-asmc sweep` call each "
        "(the wall time includes the start-up of the command and of the worker processes).\n"
    )
    return md_table(head, table, "lrrrr") + note


def render(data: dict) -> dict[str, str]:
    dist, mc = data["disturbance"], data["montecarlo"]
    runs = len(dist["runs"])
    cmd = "voltage-asmc sweep configs/sweep-disturbance.yaml --jobs 2"
    what = f"{runs} runs, {dist['wall_s']['2']:.0f} s wall with `--jobs 2`."
    disturbance = disturbance_table(dist) + "\n" + provenance(what, cmd, data, QUICK_NOTE)
    what = "The same sweep run serially and (`--jobs 2`) on two worker processes."
    cmd = "voltage-asmc sweep configs/sweep-disturbance.yaml --jobs 1"
    throughput = throughput_table(runs, dist["duration_s"], dist["wall_s"])
    throughput += "\n" + provenance(what, cmd, data, QUICK_NOTE)
    cmd = "voltage-asmc sweep configs/montecarlo-scara.yaml --jobs 2"
    what = f"{len(mc['runs'])} runs, 0 failed, {mc['wall_s']:.0f} s wall with `--jobs 2`."
    montecarlo = montecarlo_table(mc) + "\n" + provenance(what, cmd, data, QUICK_NOTE)
    return {
        "sweeps_disturbance.md": disturbance,
        "sweeps_throughput.md": throughput,
        "sweeps_montecarlo.md": montecarlo,
    }


def main(argv: list[str] | None = None) -> int:
    return generator_main(__doc__, measure, render, argv)


if __name__ == "__main__":
    sys.exit(main())
