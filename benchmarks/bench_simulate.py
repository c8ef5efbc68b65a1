"""Cost of one closed-loop run, against Pinocchio's floor and the usual alternative.

For each config (default: configs/scara.yaml and configs/ur5.yaml, their own settings)
this prints, as medians of ``--repeats`` runs (default 5) interleaved in one process:

* ``run``: wall seconds per simulated second of ``voltage_asmc.simulate`` (the loop
  alone, as in ``metrics.json``'s wall_time_s), the real-time factor, and the cost of
  one RK4 plant step [us];
* ``floor``: a loop that makes only the Pinocchio calls one run makes - the same
  functions, the same count, the same model and data, the same recorded states - and
  nothing else (``for q, v, tau in zip(Q, V, TAU): pin.aba(model, data, q, v, tau)``);
  ratio run / floor;
* ``alternative``: the same closed loop (same controller, zero-order hold, same plant
  equations via ``plant.derivative``) written the way it is commonly done: scipy
  ``solve_ivp`` (RK45, rtol 1e-6, atol 1e-9) from each control sample to the next;
  ratio alternative / run, and how far its q is from the run's;
* memory: peak RSS of ``voltage-asmc simulate --no-plots --no-html`` (a fresh process
  per measurement, what the operating system sees) and the size of its folder, for the
  default duration and 10x it, and a 600 s SCARA run (every sample, and with
  ``simulation.log_every``).

Timings are noisy on a busy machine: the medians and the same-process ratios are the
figures to read; absolute seconds move with the load. ``--quick`` is a smoke run
(1 s runs, 2 repeats, a 20 s long run). ``--json FILE`` writes everything printed.

    PYTHONPATH=src python benchmarks/bench_simulate.py [--quick] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
from scipy.integrate import solve_ivp

import voltage_asmc as va
import voltage_asmc.model.plant as plant_module
from voltage_asmc.controllers import Reference
from voltage_asmc.sim import build

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = [ROOT / "configs" / "scara.yaml", ROOT / "configs" / "ur5.yaml"]
ALT_RTOL, ALT_ATOL = 1e-6, 1e-9
TARGETS = {
    "scara run/floor <= 2.5": ("scara", "run_over_floor", 2.5, "max"),
    "scara 28 s in < 1.9 s": ("scara", "run_wall_per_28_sim_s", 1.9, "max"),
    "ur5 run/floor <= 2.5": ("ur5", "run_over_floor", 2.5, "max"),
    "scara alternative/run >= 5": ("scara", "alternative_over_run", 5.0, "min"),
    "ur5 alternative/run >= 5": ("ur5", "alternative_over_run", 5.0, "min"),
    "600 s scara run peak RSS < 250 MiB": ("scara", "long_run_peak_mib", 250.0, "max"),
    "600 s / 28 s peak RSS <= 1.5": ("scara", "long_over_default_rss", 1.5, "max"),
}


# ----------------------------------------------------------------------------- floor


class _RecordingPin:
    """Stands in for the ``pinocchio`` module inside voltage_asmc.model.plant during one run:
    every Pinocchio function called there is recorded (copies of its array arguments)
    and forwarded."""

    def __init__(self):
        self.calls: dict[str, list[tuple]] = {}

    def __getattr__(self, name):
        real = getattr(pin, name)
        if not callable(real) or isinstance(real, type):
            return real

        def recorded(model, data, *args):
            self.calls.setdefault(name, []).append(tuple(np.array(a, copy=True) for a in args))
            return real(model, data, *args)

        return recorded


def record_pinocchio_calls(setup) -> dict[str, list[np.ndarray]]:
    """Run once with Pinocchio calls recorded: function name -> stacked argument arrays."""
    proxy = _RecordingPin()
    plant_module.pin = proxy
    try:
        va.simulate(setup)
    finally:
        plant_module.pin = pin
    return {
        name: [np.array(col) for col in zip(*calls, strict=True)]
        for name, calls in proxy.calls.items()
    }


def floor_loop(model, data, recorded: dict[str, list[np.ndarray]]) -> float:
    """Wall time [s] of the recorded Pinocchio calls alone."""
    start = time.perf_counter()
    for name, columns in recorded.items():
        fn = getattr(pin, name)
        for args in zip(*columns, strict=True):
            fn(model, data, *args)
    return time.perf_counter() - start


# ------------------------------------------------------------------------ alternative


def alternative_loop(setup) -> tuple[float, np.ndarray]:
    """The closed loop with scipy solve_ivp between control samples; (wall [s], q log)."""
    cfg, plant, ctrl = setup.config, setup.plant, setup.controller
    traj, dist, U_max = setup.trajectory, setup.disturbance, setup.motors.U_max
    Ts, n = cfg.simulation.control_period, plant.n
    N = cfg.simulation.samples
    ctrl.reset()
    start = time.perf_counter()
    x = setup.x0.copy()
    q_log = []
    for k in range(N + 1):
        t = k * Ts
        q, v = x[:n].copy(), x[n : 2 * n].copy()
        U = np.clip(ctrl.compute(t, q, v, Reference(*traj(t))), -U_max, U_max)
        q_log.append(q)
        if k == N:
            break
        sol = solve_ivp(
            lambda tt, xx, U=U: plant.derivative(tt, xx, U, dist(tt)),
            (t, t + Ts),
            x,
            method="RK45",
            rtol=ALT_RTOL,
            atol=ALT_ATOL,
        )
        x = sol.y[:, -1]
    return time.perf_counter() - start, np.array(q_log)


# ----------------------------------------------------------------------------- memory


#: Starts COMMAND from a small fresh interpreter and prints its peak RSS [KiB] and exit
#: code. A process forked from this (large) benchmark process would report this process's
#: peak as its own: Linux keeps the high-water mark of the memory it was forked with
#: across exec. A grandchild forked from a small launcher does not (as /usr/bin/time).
_LAUNCHER = """
import os, sys
pid = os.fork()
if pid == 0:
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)
    try:
        os.execv(sys.argv[1], sys.argv[1:])
    except OSError as exc:
        print(exc, file=sys.stderr)
        os._exit(127)
_, status, usage = os.wait4(pid, 0)
print(usage.ru_maxrss, os.waitstatus_to_exitcode(status))
"""


def measure_memory(config: Path, duration: float, log_every: int = 1) -> dict:
    """Peak RSS [MiB] of ``voltage-asmc simulate CONFIG --no-plots --no-html`` of this run,
    a fresh process (interpreter, imports and all: what the operating system sees, as
    ``/usr/bin/time -v`` reports it), and the size of the folder it writes [MB]."""
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        sets = [f"simulation.duration={duration}", f"simulation.log_every={log_every}"]
        cmd = [sys.executable, "-m", "voltage_asmc.cli", "simulate", str(config)]
        cmd += ["--no-plots", "--no-html", "--out", str(out)]
        cmd += [arg for s in sets for arg in ("--set", s)]
        done = subprocess.run(
            [sys.executable, "-c", _LAUNCHER, *cmd], env=env, capture_output=True, text=True
        )
        said = done.stdout.split()
        if done.returncode != 0 or len(said) != 2 or said[1] != "0":
            code = said[1] if len(said) == 2 else f"launcher exit {done.returncode}"
            raise RuntimeError(f"{' '.join(cmd)} failed (exit {code}): {done.stderr}")
        rss_kib = int(said[0])
        size = sum(f.stat().st_size for f in out.rglob("*") if f.is_file())
    return {
        "peak_rss_mib": rss_kib / 1024,  # ru_maxrss is in KiB on Linux
        "folder_mb": size / 1e6,
        "samples": int(duration / 1e-3 / log_every) + 1,
    }


# ------------------------------------------------------------------------------- main


def bench_config(path: Path, repeats: int, duration: float | None) -> dict:
    overrides = [f"simulation.duration={duration}"] if duration else []
    setup = build(va.load_config(path, overrides))
    sim = setup.config.simulation
    va.simulate(setup)  # warm-up
    recorded = record_pinocchio_calls(setup)
    calls = sum(len(cols[0]) for cols in recorded.values())
    run, floor, alt, alt_q = [], [], [], None
    result = None
    for _ in range(repeats):
        result = va.simulate(setup)
        run.append(result.metrics["wall_time_s"])
        floor.append(floor_loop(setup.plant.model, setup.plant.data, recorded))
        wall, alt_q = alternative_loop(setup)
        alt.append(wall)
    steps = result.metrics["steps"]
    T = sim.duration
    r, f, a = (statistics.median(x) for x in (run, floor, alt))
    return {
        "config": str(path.relative_to(ROOT)),
        "joints": setup.plant.n,
        "duration_s": T,
        "step_s": sim.step,
        "rk4_steps": steps,
        "pinocchio_calls": {name: len(cols[0]) for name, cols in recorded.items()},
        "repeats": repeats,
        "run_wall_s": r,
        "run_s_per_sim_s": r / T,
        "run_wall_per_28_sim_s": r / T * 28.0,
        "real_time_factor": T / r,
        "us_per_step": r / steps * 1e6,
        "floor_wall_s": f,
        "floor_us_per_call": f / calls * 1e6,
        "run_over_floor": r / f,
        "run_over_floor_paired_median": statistics.median(
            x / y for x, y in zip(run, floor, strict=True)
        ),
        "alternative_wall_s": a,
        "alternative_over_run": a / r,
        "alternative_over_run_paired_median": statistics.median(
            x / y for x, y in zip(alt, run, strict=True)
        ),
        "alternative_max_abs_q_diff": float(np.abs(alt_q - result.signals["q"]).max()),
        "runs_s": run,
        "floors_s": floor,
        "alternatives_s": alt,
    }


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("configs", nargs="*", type=Path, default=CONFIGS)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument(
        "--quick", action="store_true", help="smoke run: 1 s runs, 2 repeats, 20 s long run"
    )
    ap.add_argument("--json", type=Path, help="also write the figures to this file")
    args = ap.parse_args(argv)

    repeats = 2 if args.quick else args.repeats
    duration = 1.0 if args.quick else None
    long_duration, long_every = (20.0, 10) if args.quick else (600.0, 10)
    report: dict = {"machine": {"cpus": os.cpu_count(), "load_avg": os.getloadavg()}}
    rows = {}
    for path in args.configs:
        path = path.resolve()
        name = path.stem
        print(f"[{name}] timing {repeats} runs, floors and alternatives ...", flush=True)
        row = bench_config(path, repeats, duration)
        T = row["duration_s"]
        print(f"[{name}] memory at {T:g} s and {10 * T:g} s ...", flush=True)
        row["memory"] = {
            f"{T:g}s": measure_memory(path, T),
            f"{10 * T:g}s": measure_memory(path, 10 * T),
        }
        if name == "scara":
            print(f"[{name}] memory of a {long_duration:g} s run ...", flush=True)
            for every in (1, long_every):
                row["memory"][f"{long_duration:g}s_log_every_{every}"] = measure_memory(
                    path, long_duration, every
                )
            long_rss = row["memory"][f"{long_duration:g}s_log_every_1"]["peak_rss_mib"]
            row["long_run_peak_mib"] = long_rss
            row["long_over_default_rss"] = long_rss / row["memory"][f"{T:g}s"]["peak_rss_mib"]
        rows[name] = row
    report["load_avg_end"] = os.getloadavg()
    report["configs"] = rows
    report["targets"] = {}
    for label, (name, key, limit, kind) in TARGETS.items():
        if name in rows and key in rows[name]:
            value = rows[name][key]
            ok = value <= limit if kind == "max" else value >= limit
            report["targets"][label] = {"value": value, "met": bool(ok)}

    print_table(report, long_duration, long_every)
    if args.json:
        args.json.write_text(json.dumps(report, indent=2) + "\n")
        print(f"written {args.json}")


def print_table(report: dict, long_duration: float, long_every: int) -> None:
    rows = report["configs"]
    names = list(rows)
    lines = [
        ("simulated [s]", "{duration_s:g}"),
        ("RK4 steps (0.5 ms)", "{rk4_steps}"),
        ("run: wall [s]", "{run_wall_s:.3f}"),
        ("run: wall s per simulated s", "{run_s_per_sim_s:.4f}"),
        ("run: real-time factor", "{real_time_factor:.1f}x"),
        ("run: us per plant step", "{us_per_step:.1f}"),
        ("floor: Pinocchio calls only [s]", "{floor_wall_s:.3f}"),
        ("floor: us per call", "{floor_us_per_call:.2f}"),
        ("run / floor", "{run_over_floor:.2f}"),
        ("run / floor (median of pairs)", "{run_over_floor_paired_median:.2f}"),
        ("alternative (solve_ivp) [s]", "{alternative_wall_s:.2f}"),
        ("alternative / run", "{alternative_over_run:.1f}x"),
        ("alternative max |q - q_run|", "{alternative_max_abs_q_diff:.1e}"),
    ]
    width = 34
    print()
    print("| figure".ljust(width + 2) + "".join(f"| {n:>12} " for n in names) + "|")
    print("|" + "-" * (width + 1) + "".join("|" + "-" * 14 for _ in names) + "|")
    for label, fmt in lines:
        cells = "".join(f"| {fmt.format(**rows[n]):>12} " for n in names)
        print(f"| {label:<{width}}" + cells + "|")
    for n in names:
        for key, mem in rows[n]["memory"].items():
            print(
                f"| peak RSS {n} {key} [MiB]".ljust(width + 2)
                + f"| {mem['peak_rss_mib']:>8.1f} (folder {mem['folder_mb']:.1f} MB, "
                f"{mem['samples']} samples)"
            )
    print()
    for label, t in report["targets"].items():
        print(f"target {label:<32} {t['value']:10.3f}  {'met' if t['met'] else 'NOT MET'}")
    print(f"load average start {report['machine']['load_avg']}, end {report['load_avg_end']}")


if __name__ == "__main__":
    main()
