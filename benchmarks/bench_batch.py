"""Per-run cost of the batch engine against Pinocchio's floor, on the 28 s SCARA.

Rows (medians of ``--repeats`` interleaved measurements in one process):

* ``toolkit (serial)``: ``voltage_asmc.simulate`` of configs/scara.yaml, one run;
* ``Python floor``: the run's ABA calls alone, ``pin.aba(model, data, q, v, tau)`` in a
  Python loop over the recorded arguments (224,000 calls for 28 s);
* ``C++ closed loop``: the figure measured once for the same loop in C++ against the
  wheel's libpinocchio (quoted, not re-measured: building it needs a compiler);
* ``batch engine B = b``: :func:`voltage_asmc.sim.batch.run_batch` on b runs of a gain
  sweep (lambda x theta), wall time per run.

Ratios are against the floor measured in the same process. Wall and CPU (process)
seconds are both printed: on a shared machine the CPU column is the steadier one.

    PYTHONPATH=src python benchmarks/bench_batch.py [--duration 28] [--repeats 3]
"""

from __future__ import annotations

import argparse
import importlib.util
import statistics
import time
from pathlib import Path

import numpy as np

import voltage_asmc as va
from voltage_asmc.sim.batch import run_batch
from voltage_asmc.sim.simulator import build
from voltage_asmc.studies.sweep import cached_robot

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "configs" / "scara.yaml"
LOG_EVERY = int(__import__("os").environ.get("LOG_EVERY", "1"))
CPP_28S = 0.19  # [s], measured once (tech notes): same ASMC, same RK4, C++ against libpinocchio


def _bench_simulate():
    spec = importlib.util.spec_from_file_location(
        "bench_simulate", ROOT / "benchmarks" / "bench_simulate.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def sweep_configs(duration: float, count: int) -> list:
    """``count`` runs of a lambda x theta grid (8 x 8 for 64)."""
    side = int(np.ceil(np.sqrt(count)))
    lams = np.linspace(5.0, 20.0, side)
    thetas = np.geomspace(100.0, 3000.0, side)
    cfgs = []
    for i in range(count):
        lam, theta = lams[i // side], thetas[i % side]
        cfgs.append(
            va.load_config(
                CONFIG,
                [
                    f"simulation.duration={duration}",
                    f"simulation.log_every={LOG_EVERY}",
                    f"controller.lambda={lam}",
                    f"controller.theta={theta}",
                ],
            )
        )
    return cfgs


def timed(fn) -> tuple[float, float]:
    w, c = time.perf_counter(), time.process_time()
    fn()
    return time.perf_counter() - w, time.process_time() - c


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=28.0)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--batches", default="1,8,64")
    args = ap.parse_args(argv)
    T = args.duration
    sizes = [int(b) for b in args.batches.split(",")]
    cfgs = sweep_configs(T, max(sizes))
    robot = cached_robot(cfgs[0])
    serial_setup = build(va.load_config(CONFIG, [f"simulation.duration={T}"]), robot=robot)
    bs = _bench_simulate()
    recorded = bs.record_pinocchio_calls(serial_setup)
    calls = sum(len(cols[0]) for cols in recorded.values())
    model, data = serial_setup.plant.model, serial_setup.plant.data

    rows: dict[str, list[tuple[float, float]]] = {"serial": [], "floor": []}
    rows.update({f"B{b}": [] for b in sizes})
    for _ in range(args.repeats):
        rows["serial"].append(timed(lambda: va.simulate(serial_setup)))
        rows["floor"].append(timed(lambda: bs.floor_loop(model, data, recorded)))
        for b in sizes:
            setups = [build(c, robot=robot) for c in cfgs[:b]]
            w, c = timed(lambda setups=setups: run_batch(setups))
            rows[f"B{b}"].append((w / b, c / b))

    med = {
        k: (statistics.median(x[0] for x in v), statistics.median(x[1] for x in v))
        for k, v in rows.items()
    }
    fw, fc = med["floor"]
    scale = 28.0 / T
    print(
        f"28 s SCARA (runs of {T:g} s scaled to 28 s), {calls} ABA calls per run, "
        f"medians of {args.repeats}"
    )
    print(f"{'':28s} {'wall [s]':>9s} {'cpu [s]':>9s} {'wall/floor':>11s} {'cpu/floor':>10s}")

    def line(name, w, c):
        print(f"{name:28s} {w * scale:9.3f} {c * scale:9.3f} {w / fw:11.2f} {c / fc:10.2f}")

    line("toolkit (serial simulate)", *med["serial"])
    line("Python floor (pin.aba only)", fw, fc)
    print(f"{'C++ closed loop (quoted)':28s} {CPP_28S:9.3f} {'':9s} {CPP_28S / (fw * scale):11.2f}")
    for b in sizes:
        line(f"batch engine B = {b}", *med[f"B{b}"])


if __name__ == "__main__":
    main()
