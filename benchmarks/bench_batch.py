"""Per-run cost of the batch engine against Pinocchio's floor, on the 28 s SCARA.

Rows (medians of ``--repeats`` measurements interleaved in one process):

* ``toolkit, one run``: ``voltage_asmc.simulate`` of configs/scara.yaml (the serial loop);
* ``Python floor``: the run's ABA calls alone, ``pin.aba(model, data, q, v, tau)`` in a
  Python loop over the recorded arguments (224,000 calls for 28 s);
* ``C++ closed loop`` and ``MuJoCo``: figures measured once for the same loop (quoted:
  building the first needs a compiler, the second another simulator);
* ``batch engine, B runs``: the engine of the studies
  (:func:`voltage_asmc.studies.batch_runs.run_batch_tasks`: build, batch loop, metrics)
  on B runs of a lambda x theta gain sweep, per run; ``B plants`` draws
  ``plant.mass_scale`` per run as the Monte Carlo study does (then every run has its
  own model: one ``pin.aba`` per run and stage instead of one ``pin.abaInParallel``).

``--cli`` adds the 64-run gain sweep through ``voltage-asmc sweep SPEC --jobs 1`` run in
this process (``cli.main``, its files included), per run, against the floor measured
between its repeats.

Ratios are against the floor of the same process. Wall and CPU (process) seconds are
both printed: on a shared machine the CPU column is the steadier one; the load average
is printed before and after.

    PYTHONPATH=src python benchmarks/bench_batch.py [--duration 28] [--repeats 3] [--cli]
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import io
import os
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

import voltage_asmc as va
from voltage_asmc.cli import main as cli_main
from voltage_asmc.sim import build
from voltage_asmc.studies.batch_runs import run_batch_tasks
from voltage_asmc.studies.engine import Task

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "configs" / "scara.yaml"
#: [s per 28 s run], measured once on this machine (see the tech notes)
QUOTED = {"C++ closed loop (quoted)": 0.19, "MuJoCo + numpy (quoted)": 1.7}


def _bench_simulate():
    spec = importlib.util.spec_from_file_location(
        "bench_simulate", ROOT / "benchmarks" / "bench_simulate.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def gain_values(count: int) -> list[dict]:
    """``count`` points of a lambda x theta grid (8 x 8 for 64)."""
    side = int(np.ceil(np.sqrt(count)))
    lams, thetas = np.linspace(5.0, 20.0, side), np.geomspace(100.0, 3000.0, side)
    return [
        {"controller.lambda": float(lams[i // side]), "controller.theta": float(thetas[i % side])}
        for i in range(count)
    ]


def plant_values(count: int) -> list[dict]:
    """``count`` plants: mass_scale uniform in [0.8, 1.2] per link (seeded)."""
    rng = np.random.default_rng(20240521)
    return [{"plant.mass_scale": rng.uniform(0.8, 1.2, 3).tolist()} for _ in range(count)]


def timed(fn) -> tuple[float, float]:
    w, c = time.perf_counter(), time.process_time()
    fn()
    return time.perf_counter() - w, time.process_time() - c


def write_sweep(folder: Path, duration: float) -> Path:
    """The 64-run gain sweep spec of the SCARA (its base: configs/scara.yaml)."""
    values = gain_values(64)
    spec = {
        "base": str(CONFIG),
        "grid": {
            "controller.lambda": sorted({v["controller.lambda"] for v in values}),
            "controller.theta": sorted({v["controller.theta"] for v in values}),
        },
    }
    if duration != 28.0:
        base = yaml.safe_load(CONFIG.read_text())
        base["robot"]["urdf"] = str(ROOT / "urdf" / "scara.urdf")
        base["simulation"]["duration"] = duration
        (folder / "base.yaml").write_text(yaml.safe_dump(base, sort_keys=False))
        spec["base"] = "base.yaml"
    path = folder / "gain-sweep.yaml"
    path.write_text(yaml.safe_dump(spec, sort_keys=False))
    return path


def cli_sweep(spec: Path, out: Path) -> None:
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        code = cli_main(["sweep", str(spec), "--jobs", "1", "--out", str(out)])
    if code != 0:
        raise RuntimeError(f"voltage-asmc sweep exited with {code}")


def measure(args) -> tuple[dict, int]:
    T = args.duration
    sizes = [int(b) for b in args.batches.split(",")]
    data = yaml.safe_load(CONFIG.read_text())
    short = {"simulation.duration": T}
    serial_setup = build(va.load_config(CONFIG, [f"simulation.duration={T}"]))
    bs = _bench_simulate()
    recorded = bs.record_pinocchio_calls(serial_setup)
    calls = sum(len(cols[0]) for cols in recorded.values())
    model, data_ = serial_setup.plant.model, serial_setup.plant.data
    batches = {f"batch engine, {b} runs": gain_values(b) for b in sizes}
    batches[f"batch engine, {args.plants} plants"] = plant_values(args.plants)
    rows: dict[str, list[tuple[float, float]]] = {"toolkit, one run": [], "floor": []}
    rows.update({k: [] for k in batches})
    tmp = Path(tempfile.mkdtemp(prefix="bench-batch-"))
    spec = write_sweep(tmp, T) if args.cli else None
    if spec is not None:
        rows["voltage-asmc sweep, 64 runs, --jobs 1"] = []
    for r in range(args.repeats):
        rows["toolkit, one run"].append(timed(lambda: va.simulate(serial_setup)))
        rows["floor"].append(timed(lambda: bs.floor_loop(model, data_, recorded)))
        for name, values in batches.items():
            tasks = [Task(i, data, str(CONFIG), {**v, **short}) for i, v in enumerate(values)]
            w, c = timed(lambda tasks=tasks: run_batch_tasks(tasks))
            rows[name].append((w / len(tasks), c / len(tasks)))
        if spec is not None:
            w, c = timed(lambda r=r: cli_sweep(spec, tmp / f"out{r}"))
            rows["voltage-asmc sweep, 64 runs, --jobs 1"].append((w / 64, c / 64))
            rows["floor"].append(timed(lambda: bs.floor_loop(model, data_, recorded)))
    med = {
        k: (statistics.median(x[0] for x in v), statistics.median(x[1] for x in v))
        for k, v in rows.items()
    }
    return med, calls


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=28.0, help="simulated seconds per run")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--batches", default="8,16,64", help="batch sizes of the gain sweep")
    ap.add_argument("--plants", type=int, default=50, help="runs of the plant batch")
    ap.add_argument("--cli", action="store_true", help="also the 64-run sweep command")
    args = ap.parse_args(argv)
    load = os.getloadavg()
    med, calls = measure(args)
    scale = 28.0 / args.duration
    fw, fc = med.pop("floor")
    print(
        f"28 s SCARA (runs of {args.duration:g} s scaled to 28 s), {calls} ABA calls per run, "
        f"medians of {args.repeats}; load average {load[0]:.2f} before, "
        f"{os.getloadavg()[0]:.2f} after"
    )
    print()
    print("| implementation | s per run (wall) | CPU s per run | wall / floor | CPU / floor |")
    print("| --- | --- | --- | --- | --- |")

    def line(name, w, c):
        print(f"| {name} | {w * scale:.3f} | {c * scale:.3f} | {w / fw:.2f} | {c / fc:.2f} |")

    line("toolkit, one run", *med.pop("toolkit, one run"))
    line(f"Python floor: the run's {calls} pin.aba calls alone", fw, fc)
    for name, seconds in QUOTED.items():
        print(f"| {name} | {seconds:.2f} | | {seconds / (fw * scale):.2f} | |")
    for name, (w, c) in med.items():
        line(name, w, c)


if __name__ == "__main__":
    main()
